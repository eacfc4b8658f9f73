"""Print the site's print page (all chapters in one page) to a PDF with headless Chromium.

Usage::

    python scripts/print_pdf.py SITE_DIR [--output FILE] [--chromium PATH]

``SITE_DIR`` is a built site (``mkdocs build``); its ``print_page.html`` (made by the
print-site plugin) is opened over ``file://`` and printed to ``SITE_DIR/rodrigues.pdf`` unless
``--output`` says otherwise. The math is already typeset at build time, so nothing has to be
waited for but the page's own load. Headers and footers (date, file URL) are left out, so two
prints of the same site differ only in the PDF's creation date.

The browser is ``--chromium``, else ``$CHROMIUM``, else ``chromium`` on ``PATH``
(``make browser`` installs Debian's). Exit status 0 on success; otherwise a message on stderr
saying what is missing or what Chromium printed.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from chromium_flags import HEADLESS_FLAGS

PRINT_PAGE = "print_page.html"
DEFAULT_NAME = "rodrigues.pdf"
#: The project's headless flags, and quiet printing.
CHROMIUM_FLAGS = (
    *HEADLESS_FLAGS,
    "--no-default-browser-check",
    "--hide-scrollbars",
    "--mute-audio",
)


class PrintError(RuntimeError):
    """Printing could not be done; the message says why."""


def find_chromium(explicit: str | None = None) -> str:
    """The Chromium executable: ``explicit``, else ``$CHROMIUM``, else ``chromium`` on PATH."""
    for candidate in (explicit, os.environ.get("CHROMIUM"), "chromium", "chromium-browser"):
        if not candidate:
            continue
        found = shutil.which(candidate)
        if found:
            return found
        if explicit is not None and candidate == explicit:
            msg = f"--chromium {explicit!r} is not an executable"
            raise PrintError(msg)
    msg = "no Chromium found: install it (`make browser`) or pass --chromium / set $CHROMIUM"
    raise PrintError(msg)


def print_pdf(
    site: Path, output: Path | None = None, chromium: str | None = None, timeout: float = 180
) -> Path:
    """Print ``site/print_page.html`` to ``output`` (default ``site/rodrigues.pdf``).

    Returns the PDF's path. Raises :class:`PrintError` when the print page is missing, Chromium
    is missing or fails, or no non-empty PDF came out.
    """
    page = site / PRINT_PAGE
    if not page.is_file():
        msg = (
            f"{page} does not exist: build the site first (`mkdocs build`), with the "
            "print-site plugin enabled in mkdocs.yml"
        )
        raise PrintError(msg)
    output = (output or site / DEFAULT_NAME).resolve()
    output.parent.mkdir(parents=True, exist_ok=True)
    output.unlink(missing_ok=True)
    browser = find_chromium(chromium)
    with tempfile.TemporaryDirectory(prefix="print-pdf-profile-") as profile:
        command = [
            browser,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={profile}",
            "--no-pdf-header-footer",
            f"--print-to-pdf={output}",
            page.resolve().as_uri(),
        ]
        try:
            proc = subprocess.run(
                command, capture_output=True, text=True, timeout=timeout, check=False
            )
        except subprocess.TimeoutExpired as exc:
            msg = f"Chromium did not finish printing {page} within {timeout:.0f} s"
            raise PrintError(msg) from exc
    if proc.returncode != 0 or not output.is_file() or output.stat().st_size == 0:
        msg = (
            f"Chromium failed to print {page} to {output} (exit {proc.returncode}):\n"
            f"{(proc.stdout + proc.stderr).strip()}"
        )
        raise PrintError(msg)
    if not output.read_bytes().startswith(b"%PDF-"):
        msg = f"{output} is not a PDF"
        raise PrintError(msg)
    return output


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="the built site directory (holds print_page.html)")
    parser.add_argument(
        "--output", "-o", type=Path, help=f"the PDF to write (default SITE/{DEFAULT_NAME})"
    )
    parser.add_argument("--chromium", help="the Chromium executable (default: $CHROMIUM or PATH)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        pdf = print_pdf(args.site, args.output, args.chromium)
    except PrintError as error:
        print(f"print_pdf: {error}", file=sys.stderr)
        return 1
    size = pdf.stat().st_size / 1e6
    print(f"wrote {pdf} ({size:.1f} MB) in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
