# Every push and every pull request runs the README's test command, `make test`, on a clean
# checkout, and the library's own tests on the oldest and newest supported Python and numpy
# and on macOS and Windows. A push to main also publishes the unreleased state of the site as
# the version `dev` of the versioned site (gh-pages, with mike); releases are made by
# release.yml. Any branch can be run by hand (workflow_dispatch).
name: CI

on:
  push:
    # Branches only: a version tag is tested (and published) by release.yml.
    branches: ["**"]
  pull_request:
  workflow_dispatch:

permissions: {}

concurrency:
  group: ci-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test:
    name: make test
    runs-on: ubuntu-24.04
    timeout-minutes: 45
    permissions:
      contents: read
    steps:
      - name: Check out
        uses: actions/checkout@8e8c483db84b4bee98b60c0593521ed34d9990e8 # v6.0.1
        with:
          persist-credentials: false
      - name: Set up Python
        uses: actions/setup-python@e797f83bcb11b83ae66e0230d6156d7c80228e7c # v6.0.0
        with:
          python-version: "3.11"
      - name: Set up Node
        uses: actions/setup-node@2028fbc5c25fe9cf00d9f06a71cc4710d4507903 # v6.0.0
        with:
          node-version: "20"
          package-manager-cache: false
      # The runner image ships Chromium as /usr/bin/chromium; pdftotext is the one tool of
      # `make browser` it lacks. Installing it here keeps `make browser` from reinstalling
      # Chromium through apt.
      - name: Install pdftotext
        run: |
          sudo apt-get update -qq
          sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq poppler-utils
      - name: make test
        run: make test

  library:
    # The library needs numpy only; its tests need the test group. The site, figure, release
    # and quality tests need the build stack and Linux, and run in `make test` above.
    name: library (${{ matrix.os }}, Python ${{ matrix.python }}, ${{ matrix.numpy }})
    runs-on: ${{ matrix.os }}
    timeout-minutes: 30
    permissions:
      contents: read
    strategy:
      fail-fast: false
      matrix:
        include:
          # The oldest supported: requires-python and the numpy floor of pyproject.toml.
          - { os: ubuntu-24.04, python: "3.10", numpy: "numpy==1.24.*", scipy: "scipy==1.11.*" }
          # The newest releases of both.
          - { os: ubuntu-24.04, python: "3.14", numpy: "numpy", scipy: "scipy" }
          - { os: macos-15, python: "3.13", numpy: "numpy", scipy: "scipy" }
          - { os: windows-2025, python: "3.13", numpy: "numpy", scipy: "scipy" }
    defaults:
      run:
        shell: bash
    steps:
      - name: Check out
        uses: actions/checkout@8e8c483db84b4bee98b60c0593521ed34d9990e8 # v6.0.1
        with:
          persist-credentials: false
      - name: Set up Python
        uses: actions/setup-python@e797f83bcb11b83ae66e0230d6156d7c80228e7c # v6.0.0
        with:
          python-version: ${{ matrix.python }}
      - name: Install the package and the test group
        env:
          NUMPY: ${{ matrix.numpy }}
          SCIPY: ${{ matrix.scipy }}
        run: |
          python -m pip install --upgrade "pip>=25.1"
          python -m pip install --group test -e . "$NUMPY" "$SCIPY"
          python -m pip list
      - name: The library's tests and doctests
        run: >-
          python -m pytest -p no:cacheprovider src README.md tests/library

  docs-dev:
    name: Publish the dev version of the site
    needs: test
    if: github.event_name == 'push' && github.ref == 'refs/heads/main'
    runs-on: ubuntu-24.04
    timeout-minutes: 20
    permissions:
      contents: write # push the gh-pages branch
    concurrency:
      group: gh-pages
      cancel-in-progress: false
    steps:
      - name: Check out (all branches, so that mike starts from origin/gh-pages)
        uses: actions/checkout@8e8c483db84b4bee98b60c0593521ed34d9990e8 # v6.0.1
        with:
          fetch-depth: 0
          persist-credentials: false
      - name: Set up Python
        uses: actions/setup-python@e797f83bcb11b83ae66e0230d6156d7c80228e7c # v6.0.0
        with:
          python-version: "3.11"
      - name: Set up Node
        uses: actions/setup-node@2028fbc5c25fe9cf00d9f06a71cc4710d4507903 # v6.0.0
        with:
          node-version: "20"
          package-manager-cache: false
      - name: Install the locked environment
        run: make env
      - name: Build the site into gh-pages as the version dev
        env:
          # mkdocs.yml turns Material's version selector on when this is set.
          RODRIGUES_VERSION_PROVIDER: mike
          # The published address, for site_url (`!ENV [RODRIGUES_SITE_URL, ...]` in
          # mkdocs.yml): canonical links, the sitemap and instant navigation need it.
          RODRIGUES_SITE_URL: https://${{ github.repository_owner }}.github.io/${{ github.event.repository.name }}/
          NO_MKDOCS_2_WARNING: "1"
        run: |
          git config user.name "github-actions[bot]"
          git config user.email "41898282+github-actions[bot]@users.noreply.github.com"
          .venv/bin/mike deploy --title "dev (unreleased)" dev
      # Credentials exist only in this step, after the build has run the project's code.
      - name: Push gh-pages
        env:
          GH_TOKEN: ${{ github.token }}
        run: git push "https://x-access-token:${GH_TOKEN}@github.com/${GITHUB_REPOSITORY}.git" gh-pages
