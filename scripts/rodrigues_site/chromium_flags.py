"""The flags every headless Chromium of this project starts with: quiet, offline, single-use.

Shared by :mod:`rodrigues_site.print_pdf`, :mod:`rodrigues_site.page_weight` and the browser
tests, so that the browser the tests check is launched like the tools' browser.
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
