site_name: "Rodrigues' formula, from the exponential"
site_description: >-
  Rodrigues' rotation formula derived step by step from the exponential of a skew-symmetric
  matrix, with the convergence and floating-point behaviour of the series measured by a small
  exact Python library.
site_author: The rodrigues authors
# The public address of the site: the one setting, read by every page, notebook, PDF and
# citation (the repository's is extra.repository). Unset (a plain build), whatever depends on
# it is left out. Instant navigation needs site_url to match the serving origin: `make serve`
# sets it to its local address for serving only.
site_url: !ENV [RODRIGUES_SITE_URL, null]
copyright: >-
  Text and figures CC BY 4.0, code MIT &middot; The rodrigues authors
# The URLs are part of every citation: page.html#eq-label. They stay this way for good.
use_directory_urls: false
strict: true
# The formatter's settings for the pages' Python sessions, and the theme's templates
# (theme.custom_dir): not part of the site.
exclude_docs: |
  ruff.toml
  overrides/

theme:
  name: material
  # Material's templates, its bundle deferred (the only override).
  custom_dir: docs/overrides
  # No font CDN: the theme's system font stack is used.
  font: false
  language: en
  icon:
    logo: material/rotate-3d-variant
  palette:
    - media: "(prefers-color-scheme: light)"
      scheme: default
      primary: indigo
      accent: deep orange
      toggle:
        icon: material/weather-night
        name: Switch to the dark palette
    - media: "(prefers-color-scheme: dark)"
      scheme: slate
      primary: indigo
      accent: deep orange
      toggle:
        icon: material/weather-sunny
        name: Switch to the light palette
  features:
    - navigation.instant
    - navigation.sections
    - navigation.footer
    - navigation.top
    - toc.follow
    - search.highlight
    - content.code.copy

nav:
  - Home: index.md
  - Derivation:
      - rotations-as-exponentials.md
      - cross-product-matrix.md
      - exponential-series.md
      - euler-formula.md
      - powers.md
      - rodrigues-formula.md
      - geometry.md
  - Numerics:
      - convergence.md
      - floating-point.md
      - inverse.md
  - exercises.md
  - original-derivation.md
  - Appendix:
      - appendix.md
  - solutions.md
  - teaching.md
  - notation.md
  - references.md
  - performance.md
  - API reference:
      - api/index.md
      - api/cross.md
      - api/series.md
      - api/closed_form.md
      - api/inverse.md
      - api/error.md
      - api/reference.md
  - cite.md
  - changelog.md

markdown_extensions:
  - abbr
  - admonition
  - attr_list
  - def_list
  - footnotes
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.details
  - pymdownx.highlight:
      anchor_linenums: false
  - pymdownx.inlinehilite
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.superfences

plugins:
  - search
  - offline
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_toc_entry: false
            heading_level: 2
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: false
            # Docstrings link a name in scope as [`exp`][], anything else by its public path
            # ([`rodrigues.exp`][]): short in help() and on the site (mkdocstrings-python >= 2.0).
            scoped_crossrefs: true
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            filters: ["!^_"]

hooks:
  - scripts/hooks/katex.py
  - scripts/hooks/figures.py
  - scripts/hooks/exercises.py
  - scripts/hooks/teaching.py
  - scripts/hooks/slides.py
  - scripts/hooks/notebooks.py
  - scripts/hooks/sitemap_root.py
  - scripts/hooks/site_address.py
  - scripts/hooks/search_math.py
  - scripts/hooks/citations.py
  - scripts/hooks/pdfs.py

extra_css:
  - stylesheets/extra.css
  - stylesheets/print.css
  - stylesheets/interactive.css
# Deferred: run once the page is parsed, in this order, after Material's bundle (deferred
# too, docs/overrides/main.html), so a long page is not held at its end while they run.
extra_javascript:
  - path: javascripts/equations.js
    defer: true
  - path: javascripts/figures.js
    defer: true
  # Fetches the interactive figures' scripts (docs/javascripts/interactive/) on the pages
  # that have one, and on those that instant navigation brings in.
  - path: javascripts/interactive/loader.js
    defer: true

watch:
  - src
  - scripts
  - CHANGELOG.md

extra:
  # The repository's public address, the one setting of it (not MkDocs' repo_url: with it,
  # Material's header would fetch the repository's stars from the host's API on every page).
  repository: !ENV [RODRIGUES_REPO_URL, null]
  # Print the book and the handouts into the site, linked under each chapter's title
  # (RODRIGUES_PDF=1: `make pdf` and the release do; a plain build prints none).
  pdf: !ENV [RODRIGUES_PDF, false]
  # Offline search's shim, served from the site (the offline plugin would load it remotely).
  polyfills:
    - assets/javascripts/iframe-worker-shim.js
  # Material's version selector, for the versioned site that mike deploys (one frozen copy
  # per release under /X.Y.Z/, plus the alias latest). Only a deploy turns it on, by setting
  # RODRIGUES_VERSION_PROVIDER=mike: a plain build has no versions.json to fetch, and the
  # failed request would be a console error on every page (and over file://).
  version:
    provider: !ENV [RODRIGUES_VERSION_PROVIDER, null]
    default: latest
    alias: true
