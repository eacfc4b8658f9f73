"""The lectures' slides as PDFs (``slides/PLAN-lecture-N.pdf``, what ``make pdf`` publishes).

Every deck of the plan is printed by ``rodrigues_site.print_pdf`` (reveal.js's print layout
in Chromium): its pages are 16:9, there is one page per slide of the deck, and the text of
the PDF carries every equation number the deck's slides show, in slide order, and on an
interactive figure's page the caption its page prints for it instead of its controls.

Slow: every deck is printed, each in a Chromium tab of its own, by the background print of
the book when its tests run too (``deck_pdfs`` in tests/site/conftest.py). A site built by
``make pdf`` already holds the PDFs beside the decks; with ``RODRIGUES_SITE_DIR`` pointing at
it, those are read instead of printed anew.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from helpers import PATIENCE, deck_pages

pytestmark = pytest.mark.slow

DECKS = deck_pages()


def pdf_text(path: Path) -> list[str]:
    """The text of each page (poppler's pdftotext)."""
    if shutil.which("pdftotext") is None:
        pytest.fail("pdftotext is missing: `make browser` installs poppler-utils", pytrace=False)
    proc = subprocess.run(
        ["pdftotext", "-layout", "-enc", "UTF-8", str(path), "-"],
        capture_output=True,
        text=True,
        check=False,
        timeout=PATIENCE,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.split("\f")


@pytest.mark.parametrize("deck", DECKS)
def test_a_deck_pdf_is_16_by_9_one_page_a_slide_with_its_numbers(
    deck: str, deck_pdfs: dict[str, Path], site: Any
) -> None:
    import pikepdf

    path = deck_pdfs[deck]
    assert path.is_file(), f"no PDF printed for {deck}"
    slides = site.page(deck).root.find_all("section")
    with pikepdf.open(path) as pdf:
        sizes = {tuple(float(v) for v in page.mediabox) for page in pdf.pages}
        assert len(pdf.pages) == len(slides), (deck, len(pdf.pages), len(slides))
    for x0, y0, x1, y1 in sizes:
        # 16:9 exactly: 1280 x 720 CSS px are 960 x 540 pt.
        assert (x1 - x0) * 9 == pytest.approx((y1 - y0) * 16), (deck, sizes)
    pages = pdf_text(path)
    for index, slide in enumerate(slides):
        numbers = [e.attrs["data-number"] for e in slide.find_all("div", "deck-equation")]
        text = " ".join(pages[index].split())
        missing = [n for n in numbers if f"({n})" not in text]
        assert not missing, f"{deck}, page {index + 1}: no {missing} in {text[:200]!r}"
        # An interactive figure's page is what the page prints for it: its static caption,
        # not its controls.
        for static in slide.find_all("figure", "deck-static"):
            caption = " ".join(static.find_all("figcaption")[0].text().split())
            assert caption[:60] in text, (deck, index + 1, caption[:60])
            assert "Link to this view" not in text, (deck, index + 1)
