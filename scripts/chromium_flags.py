"""The flags every headless Chromium of this project starts with: quiet, offline, single-use.

Shared by ``print_pdf.py`` and ``page_weight.py`` (imported as a top-level module: a script's
own directory is first on ``sys.path``) and by the tests (``scripts/`` is on pytest's
``pythonpath``), so that the browser the tests check is launched like the tools' browser.
"""

HEADLESS_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)
