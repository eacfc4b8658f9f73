# A version tag (v1.2.3, equal to src/rodrigues/_version.py) makes a release:
#   1. `make test` on the tagged commit;
#   2. the wheel and the sdist, checked by twine;
#   3. the site built with mike into gh-pages as a frozen copy under /1.2.3/, with its PDFs
#      (the book and each chapter's handout, linked under the chapters' titles), the alias
#      `latest` moved to it and the site root redirecting to `latest`;
#   4. a GitHub release carrying the wheel, the sdist and the CHANGELOG section;
#   5. the wheel and the sdist published to the package index by trusted publishing
#      (needs the environment `pypi` and a trusted publisher set up for this workflow).
name: Release

on:
  push:
    tags: ["v[0-9]+.[0-9]+.[0-9]+"]

permissions: {}

concurrency:
  group: release-${{ github.ref }}
  cancel-in-progress: false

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
      - name: Install pdftotext (Chromium comes with the runner image)
        run: |
          sudo apt-get update -qq
          sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq poppler-utils
      - name: make test
        run: make test

  dist:
    name: Wheel and sdist
    needs: test
    runs-on: ubuntu-24.04
    timeout-minutes: 15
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
      - name: Install the locked environment
        run: make .venv/.synced
      - name: The tag names the version in src/rodrigues/_version.py
        run: |
          version="$(.venv/bin/python -c 'import runpy; print(runpy.run_path("src/rodrigues/_version.py")["__version__"])')"
          if [ "v${version}" != "${GITHUB_REF_NAME}" ]; then
            echo "::error::tag ${GITHUB_REF_NAME} does not match _version.py (${version})"
            exit 1
          fi
      - name: The CHANGELOG has a section for the version
        run: |
          grep -E "^## \[${GITHUB_REF_NAME#v}\]" CHANGELOG.md || {
            echo "::error::CHANGELOG.md has no section '## [${GITHUB_REF_NAME#v}]'"
            exit 1
          }
      - name: Build
        run: .venv/bin/python -m build --outdir dist .
      - name: twine check
        run: .venv/bin/twine check --strict dist/*
      - name: Upload the distributions
        uses: actions/upload-artifact@b7c566a772e6b6bfb58ed0dc250532a479d7789f # v6.0.0
        with:
          name: dist
          path: dist/
          if-no-files-found: error

  docs:
    name: Publish the versioned site, with its PDFs
    needs: dist
    runs-on: ubuntu-24.04
    timeout-minutes: 40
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
      - name: Build the site into gh-pages under its version, move latest to it
        env:
          # mkdocs.yml turns Material's version selector on when this is set.
          RODRIGUES_VERSION_PROVIDER: mike
          # The published addresses, for site_url and extra.repository (`!ENV [RODRIGUES_SITE_URL, ...]`
          # in mkdocs.yml): canonical links, the sitemap, instant navigation, the notebooks'
          # and PDFs' links and the citations take them from there.
          RODRIGUES_SITE_URL: https://${{ github.repository_owner }}.github.io/${{ github.event.repository.name }}/
          RODRIGUES_REPO_URL: ${{ github.server_url }}/${{ github.repository }}
          # The book and the handouts, printed by Chromium into the site (extra.pdf).
          RODRIGUES_PDF: "1"
          NO_MKDOCS_2_WARNING: "1"
        run: |
          git config user.name "github-actions[bot]"
          git config user.email "41898282+github-actions[bot]@users.noreply.github.com"
          version="${GITHUB_REF_NAME#v}"
          .venv/bin/mike deploy --update-aliases "${version}" latest
          .venv/bin/mike set-default latest
      # Credentials exist only in this step, after the build has run the project's code.
      - name: Push gh-pages
        env:
          GH_TOKEN: ${{ github.token }}
        run: git push "https://x-access-token:${GH_TOKEN}@github.com/${GITHUB_REPOSITORY}.git" gh-pages

  github-release:
    name: GitHub release
    needs: [dist, docs]
    runs-on: ubuntu-24.04
    timeout-minutes: 10
    permissions:
      contents: write # create the release and attach the files
    steps:
      - name: Check out
        uses: actions/checkout@8e8c483db84b4bee98b60c0593521ed34d9990e8 # v6.0.1
        with:
          persist-credentials: false
      - name: Download the distributions
        uses: actions/download-artifact@37930b1c2abaa49bbe596cd826c3c89aef350131 # v7.0.0
        with:
          name: dist
          path: dist/
      - name: Release notes from the CHANGELOG section
        run: |
          awk -v head="## [${GITHUB_REF_NAME#v}]" '
            index($0, head) == 1 { keep = 1; next }
            keep && /^## \[/ { exit }
            keep { print }
          ' CHANGELOG.md > release-notes.md
          test -s release-notes.md
      - name: Create the release
        env:
          GH_TOKEN: ${{ github.token }}
        run: >-
          gh release create "${GITHUB_REF_NAME}" dist/*
          --repo "${GITHUB_REPOSITORY}" --verify-tag
          --title "rodrigues ${GITHUB_REF_NAME#v}" --notes-file release-notes.md

  pypi:
    name: Publish to the package index
    needs: [dist, docs]
    runs-on: ubuntu-24.04
    timeout-minutes: 10
    environment:
      name: pypi
    permissions:
      id-token: write # trusted publishing
    steps:
      - name: Download the distributions
        uses: actions/download-artifact@37930b1c2abaa49bbe596cd826c3c89aef350131 # v7.0.0
        with:
          name: dist
          path: dist/
      - name: Publish
        uses: pypa/gh-action-pypi-publish@ba38be9e461d3875417946c167d0b5f3d385a247 # v1.14.1
