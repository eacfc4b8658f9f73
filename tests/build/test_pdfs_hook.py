"""The PDFs hook (scripts/rodrigues_site/hooks/pdfs.py): which PDFs a site publishes, and
where their links go, on a tiny built site written by hand (no browser: printing itself is
tested on the real site by tests/site/test_print.py).

The documents are the book and one handout per numbered chapter, found in the built pages as
the printer finds them; each chapter's title is followed by its notebook's line, then by the
line of its PDFs (its own and the book), whose links resolve from the page to the PDF's path;
a page with no chapter number gets none, and a plain build (``extra.pdf`` false) prints and
links nothing. A lecture's deck (``slides/*.html``, named by its ``rodrigues-deck`` meta) is a
document too, linked on its own title slide and after every link to it on another page (the
lecture plan, the chapters it teaches), and under no chapter's title.
"""

from __future__ import annotations

import posixpath
import re
from pathlib import Path

import pytest

from rodrigues_site import print_pdf
from rodrigues_site.hooks import pdfs

NOTEBOOK = '<p class="chapter-notebook"><a href="notebooks/alpha.ipynb" download>nb</a></p>'
PAGES = {
    "alpha.html": f'<article><h1 id="alpha"><span class="chapter-number">1</span> Alpha</h1>'
    f"{NOTEBOOK}<p>Text.</p></article>",
    "api/beta.html": '<article><h1 id="beta"><span class="chapter-number">2</span> Beta</h1>'
    "<p>Text.</p></article>",
    "cite.html": '<article><h1 id="cite">Cite</h1><p>Text.</p></article>',
    # The book's page (print_pdf.PRINT_PAGE) is written by the printer, not by the build.
}
DECK = (
    '<head><meta name="rodrigues-deck" content="lecture 2 of the module"></head>'
    '<section><h2>Lecture 2</h2><p class="slide-plan">The module</p></section>'
)


def site(tmp_path: Path) -> Path:
    for name, text in PAGES.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text, encoding="utf-8")
    return tmp_path


def test_documents_are_the_book_and_each_chapter(tmp_path: Path) -> None:
    found = print_pdf.documents(site(tmp_path))
    assert [(d.page, d.pdf, d.chapters) for d in found] == [
        ("book.html", "rodrigues.pdf", None),
        ("alpha.html", "alpha.pdf", ("alpha.html",)),
        ("api/beta.html", "api/beta.pdf", ("api/beta.html",)),
    ]


def test_links_go_under_the_title_beside_the_notebook(tmp_path: Path) -> None:
    root = site(tmp_path)
    assert pdfs.link_documents(root, print_pdf.documents(root)) == 2
    alpha = (root / "alpha.html").read_text(encoding="utf-8")
    # Title, notebook line, PDF line, then the chapter's text.
    assert re.search(
        r"</h1>" + re.escape(NOTEBOOK) + r'<p class="chapter-pdf">.*?</p><p>Text', alpha
    )
    beta = (root / "api/beta.html").read_text(encoding="utf-8")
    assert re.search(r'</h1><p class="chapter-pdf">.*?</p><p>Text', beta)
    for page, text in (("alpha.html", alpha), ("api/beta.html", beta)):
        hrefs = re.findall(r'class="chapter-pdf">.*?</p>', text)[0]
        targets = {
            posixpath.normpath(posixpath.join(posixpath.dirname(page), href))
            for href in re.findall(r'href="([^"]+)"', hrefs)
        }
        assert targets == {"rodrigues.pdf", page.replace(".html", ".pdf")}, (page, hrefs)
    assert "chapter-pdf" not in (root / "cite.html").read_text(encoding="utf-8")


def test_a_plain_build_prints_and_links_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    root = site(tmp_path)
    calls: list[Path] = []
    monkeypatch.setattr(print_pdf, "print_all", lambda where: calls.append(where) or [])
    for off in (False, "false", "0", ""):
        pdfs.on_post_build({"extra": {"pdf": off}, "site_dir": str(root)})
    assert calls == []
    assert all("chapter-pdf" not in (root / n).read_text(encoding="utf-8") for n in PAGES)
    pdfs.on_post_build({"extra": {"pdf": "1"}, "site_dir": str(root)})
    assert calls == [root]
    assert "chapter-pdf" in (root / "alpha.html").read_text(encoding="utf-8")


def test_a_deck_is_linked_on_its_title_slide_and_beside_each_link_to_it(tmp_path: Path) -> None:
    root = site(tmp_path)
    (root / "slides").mkdir()
    (root / "slides/module-lecture-2.html").write_text(DECK, encoding="utf-8")
    (root / "slides/notes.html").write_text("<p>Not a deck.</p>", encoding="utf-8")
    plan = (
        "<p><a href='slides/module-lecture-2.html'>the deck</a>; <a href=\"alpha.html\">a</a></p>"
    )
    (root / "teaching.html").write_text(plan, encoding="utf-8")
    (root / "api/gamma.html").write_text(
        '<p><a class="deck-link" href="../slides/module-lecture-2.html">lecture 2</a></p>',
        encoding="utf-8",
    )
    documents = print_pdf.documents(root)
    decks = [d for d in documents if d.deck]
    assert [(d.page, d.pdf, d.chapters) for d in decks] == [
        ("slides/module-lecture-2.html", "slides/module-lecture-2.pdf", ())
    ]
    assert decks[0].link == "the slides of lecture 2 of the module"
    assert pdfs.link_decks(root, documents) == 3
    deck = (root / "slides/module-lecture-2.html").read_text(encoding="utf-8")
    assert re.search(
        r'<p class="slide-plan">The module</p><p class="deck-pdf">'
        r'<a href="module-lecture-2.pdf" download>',
        deck,
    )
    teaching = (root / "teaching.html").read_text(encoding="utf-8")
    assert 'the deck</a> (<a href="slides/module-lecture-2.pdf" download>PDF</a>);' in teaching
    assert teaching.count("PDF") == 1
    gamma = (root / "api/gamma.html").read_text(encoding="utf-8")
    assert '(<a href="../slides/module-lecture-2.pdf" download>PDF</a>)' in gamma
    # Under no chapter's title: the chapter's line of PDFs lists the book and its own only.
    pdfs.link_documents(root, documents)
    alpha = (root / "alpha.html").read_text(encoding="utf-8")
    assert "slides" not in re.findall(r'class="chapter-pdf">.*?</p>', alpha)[0]
