# The front door. Two commands matter (see README.md):
#   make serve   build the figures and the site, serve it with live reload on 127.0.0.1:8000
#   make test    install what the tests need (Chromium included) and run every test
# Everything is installed from the lock files (uv.lock, package-lock.json) on first use.

SHELL := /bin/bash
.DEFAULT_GOAL := help

UV_VERSION := 0.13.14
TOOLS := .tools
UV := $(shell command -v uv 2>/dev/null || echo $(TOOLS)/bin/uv)
RUN := $(UV) run --locked --no-sync
export NO_MKDOCS_2_WARNING := 1
export UV_LINK_MODE := copy
# Compile bytecode at install: every later python process (tests, mkdocs) starts faster.
export UV_COMPILE_BYTECODE := 1

.PHONY: help env serve build test pdf weight bench browser rehearse mutation clean

help:
	@echo "make serve   build figures + site, serve with live reload at http://127.0.0.1:8000"
	@echo "make test    install what the tests need and run the whole test suite"
	@echo "make build   build the site into site/ (no server)"
	@echo "make pdf     build the site with its PDFs: the book site/rodrigues.pdf, each chapter site/NAME.pdf"
	@echo "             (with its problem sheet, site/NAME-exercises.pdf, and site/solutions.pdf),"
	@echo "             and each lecture's slides, 16:9, site/slides/PLAN-lecture-N.pdf"
	@echo "make weight  build the site, then measure what Chromium downloads for each page and how"
	@echo "             fast it opens, as ratios to the 404 page (REPEAT=N: the median of N loads;"
	@echo "             FORMS=1: each page also as MathML only, without math, and rendered once parsed)"
	@echo "make bench   benchmark the library against scipy, write docs/data/bench.json"
	@echo "             (QUICK=1: fewer samples and repeats, writes no file)"
	@echo "make rehearse  deploy two versions with mike into a throwaway repo, check them in Chromium"
	@echo "make mutation  mutation testing of src/ and scripts/rodrigues_site/figures/ (hours; MUTANTS=PATTERN to select)"

$(TOOLS)/bin/uv:
	python3 -m venv $(TOOLS)
	$(TOOLS)/bin/python -m pip install --quiet "uv==$(UV_VERSION)"

.venv/.synced: uv.lock pyproject.toml | $(UV)
	$(UV) sync --locked
	@touch $@

node_modules/.package-lock.json: package-lock.json package.json
	npm ci --no-audit --no-fund

env: .venv/.synced node_modules/.package-lock.json

# The local address is site_url for serving only (instant navigation needs it); builds have none.
serve: env
	RODRIGUES_SITE_URL=http://127.0.0.1:8000/ $(RUN) mkdocs serve --dev-addr 127.0.0.1:8000 --livereload

build: env
	$(RUN) mkdocs build --strict

# The browser tests need Debian's Chromium (and its headless-only build, which they drive);
# PDF checks need pdftotext (poppler-utils).
browser:
	@need=""; \
	command -v chromium >/dev/null || need="$$need chromium"; \
	command -v chromium-headless-shell >/dev/null || need="$$need chromium-headless-shell"; \
	command -v pdftotext >/dev/null || need="$$need poppler-utils"; \
	if [ -n "$$need" ]; then \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  echo "installing$$need with apt-get"; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$need; \
	fi

# The tests drive Chromium's headless-only build: the same engine as the browser, about a
# quarter less CPU per page (test_pages: 196 CPU-s against 265). CHROMIUM=PATH overrides it.
# tests/site, tests/build and the library's tests run side by side (rodrigues_site/test_suite.py).
test: env browser
	CHROMIUM=$${CHROMIUM:-/usr/bin/chromium-headless-shell} $(RUN) python -m rodrigues_site.test_suite

# The site with its PDFs, as the release publishes it: the book and one handout per chapter
# (NAME.pdf beside NAME.html), printed by Chromium and linked under each chapter's title, and
# each lecture's deck (slides/PLAN-lecture-N.pdf, linked beside the deck's links).
pdf: env browser
	RODRIGUES_PDF=1 $(RUN) mkdocs build --strict

# Every page loaded in Chromium from a local server: bytes per kind of file, plain and gzip;
# elements, time to DOM-interactive, load and first paint, each as a ratio to the 404 page.
# FORMS=1 also measures each page as MathML only, without math, and rendered once parsed.
weight: build browser
	$(RUN) python -m rodrigues_site.page_weight site --repeat $(or $(REPEAT),1) $(if $(FORMS),--forms)

rehearse: env browser
	$(RUN) pytest tests/build/test_mike_rehearsal.py

# The library against scipy; progress on stderr. The full run writes docs/data/bench.json
# (the data behind the site's "Performance and accuracy" page); QUICK=1 writes nothing.
bench: env
	$(RUN) python -m rodrigues_site.bench $(if $(QUICK),--quick,--output docs/data/bench.json)

# Mutation testing with mutmut (configured in pyproject.toml, [tool.mutmut]; the result and
# the survivors' classification are in tests/mutation/REPORT.md). Not part of `make test`:
# every mutant of src/ and scripts/rodrigues_site/figures/ takes hours on one core. MUTANTS selects mutants
# by name pattern, e.g. MUTANTS='rodrigues.error.*' for one module, or 'rodrigues.*0' for
# every tenth. One worker at low priority; hypothesis draws the same examples on every run.
# mutmut resumes where an interrupted run stopped (rm -rf mutants to start afresh).
# rodrigues_site.mutation_run is mutmut with the functions decorated @numpy_defaults mutated
# too (mutmut 3 skips every decorated function).
MUTANTS ?=
mutation: env
	$(UV) sync --locked --group mutation
	set -f; HYPOTHESIS_PROFILE=mutation nice -n 15 $(RUN) python -m rodrigues_site.mutation_run run --max-children 1 $(MUTANTS)
	set -f; $(RUN) python -m rodrigues_site.mutation_summary $(MUTANTS)

clean:
	rm -rf site .cache .pytest_cache .mypy_cache .ruff_cache .hypothesis mutants
