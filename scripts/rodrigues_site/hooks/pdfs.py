"""MkDocs hook: the PDFs published with the site, and the links to them under each title.

One job. When the build is asked for PDFs (``extra.pdf`` in ``mkdocs.yml``, set by
``RODRIGUES_PDF=1``: ``make pdf`` and the release workflow do), ``on_post_build`` prints
every document of :func:`rodrigues_site.print_pdf.documents` (the book, each chapter's
handout, and any PDF added there) into the site, in headless Chromium, once everything else
has been written, the print page included; then links each one under the title of the
chapters it names, beside the chapter's notebook, and each lecture's slides (a PDF of 16:9
pages) from its deck's title slide and beside every link to the deck (the lecture plan, the
chapters it teaches). A plain build prints nothing and links nothing, so no page links a PDF
that is not there.

A failed print is a warning, so that ``mkdocs build --strict`` fails on it.
"""

from __future__ import annotations

import logging
import posixpath
import re
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority

from rodrigues_site import print_pdf

log = logging.getLogger("mkdocs.plugins.rodrigues.pdfs")

#: Where the links go: after the notebook's line under the title, else after the title.
NOTEBOOK_LINE_RE = re.compile(r'<p class="chapter-notebook">.*?</p>', re.DOTALL)
H1_END_RE = re.compile(r"</h1>")
#: A link to a page (a deck, when the page is one of the decks); the end of a deck's plan line.
LINK_RE = re.compile(r"""<a\b[^>]*?\bhref=(["'])([^"'#]+\.html)\1[^>]*>.*?</a>""", re.DOTALL)
DECK_PLAN_RE = re.compile(r'<p class="slide-plan">.*?</p>', re.DOTALL)


def links_line(page: str, documents: list[print_pdf.Document]) -> str:
    """The line of links to ``documents`` on ``page`` (a path in the site), the page's own
    first and those of every chapter (the book) last."""
    links = [
        f'<a href="{posixpath.relpath(d.pdf, posixpath.dirname(page) or ".")}" download>'
        f"{d.link} (PDF)</a>"
        for d in sorted(documents, key=lambda d: d.chapters is None)
    ]
    return f'<p class="chapter-pdf">Print: {" · ".join(links)}</p>'


def link_documents(site: Path, documents: list[print_pdf.Document]) -> int:
    """Put the links under the title of every chapter page; returns how many pages got them."""
    pages = [name for _, name in print_pdf.chapters(site)]
    count = 0
    for page in pages:
        mine = [d for d in documents if d.chapters is None or page in d.chapters]
        if not mine:
            continue
        path = site / page
        text = path.read_text(encoding="utf-8")
        found = NOTEBOOK_LINE_RE.search(text) or H1_END_RE.search(text)
        if found is None:
            log.warning("%s: no <h1> to put the PDFs' links under", page)
            continue
        text = text[: found.end()] + links_line(page, mine) + text[found.end() :]
        path.write_text(text, encoding="utf-8")
        count += 1
    return count


def _after_deck_links(text: str, page: str, pdfs: dict[str, str]) -> tuple[str, int]:
    """The page ``text`` (a path in the site) with a PDF link after each link to a deck."""
    here = posixpath.dirname(page) or "."
    count = 0

    def add(match: re.Match[str]) -> str:
        nonlocal count
        target = posixpath.normpath(posixpath.join(here, match.group(2)))
        if target not in pdfs:
            return match.group(0)
        count += 1
        return f'{match.group(0)} (<a href="{posixpath.relpath(pdfs[target], here)}" download>PDF</a>)'

    return LINK_RE.sub(add, text), count


def link_decks(site: Path, documents: list[print_pdf.Document]) -> int:
    """Link each deck's PDF on the deck's title slide and after every link to the deck on
    another page of the site; returns how many links were written."""
    pdfs = {d.page: d.pdf for d in documents if d.deck}
    count = 0
    for deck, pdf in pdfs.items():
        path = site / deck
        own = posixpath.relpath(pdf, posixpath.dirname(deck))
        line = f'<p class="deck-pdf"><a href="{own}" download>These slides as a PDF</a></p>'
        text = path.read_text(encoding="utf-8")
        found = DECK_PLAN_RE.search(text)
        if found is None:
            log.warning("%s: no title slide to put the PDF's link on", deck)
            continue
        path.write_text(text[: found.end()] + line + text[found.end() :], encoding="utf-8")
        count += 1
    for path in sorted(site.rglob("*.html")):
        page = path.relative_to(site).as_posix()
        if page in pdfs:
            continue
        text, added = _after_deck_links(path.read_text(encoding="utf-8"), page, pdfs)
        if added:
            path.write_text(text, encoding="utf-8")
            count += added
    return count


# After every other post-build step: the pages it prints are final.
@event_priority(-200)
def on_post_build(config: Any) -> None:
    if str(config["extra"].get("pdf")).lower() in ("", "0", "false", "no", "none"):
        return
    site = Path(config["site_dir"])
    try:
        printed = print_pdf.print_all(site)
    except print_pdf.PrintError as error:
        log.warning("the PDFs were not printed: %s", error)
        return
    documents = print_pdf.documents(site)
    pages = link_documents(site, documents)
    decks = link_decks(site, documents)
    seconds = sum(p.seconds for p in printed)
    log.info(
        "pdfs: %d printed in %.0f s, linked from %d pages; %d links to slides' PDFs",
        len(printed),
        seconds,
        pages,
        decks,
    )
