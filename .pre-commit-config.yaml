# The linters of the test suite (tests/build/test_quality.py, tests/build/test_release.py),
# run on commit.
# Every hook is local and runs the tool from the project's environment, so a commit is checked
# by exactly the versions in uv.lock, offline: run `make env` once, then `pre-commit install`.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --fix
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format
        language: system
        types_or: [python, pyi, markdown]
      - id: mypy
        name: mypy (strict on src/ and scripts/, one run)
        entry: .venv/bin/mypy
        language: system
        pass_filenames: false
        types_or: [python, pyi]
      - id: codespell
        name: codespell
        entry: .venv/bin/codespell
        language: system
        types_or: [python, markdown]
      - id: actionlint
        name: actionlint
        entry: .venv/bin/actionlint -no-color
        language: system
        files: ^\.github/workflows/
      - id: zizmor
        name: zizmor (offline)
        entry: .venv/bin/zizmor --offline --no-ignores
        language: system
        files: ^\.github/
