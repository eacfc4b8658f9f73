"""Print the site as a book (every page in one PDF) and each chapter as a PDF handout.

Usage::

    python scripts/rodrigues_site/print_pdf.py SITE_DIR [--output FILE] [--handouts DIR] [--no-handouts]
                                         [--chromium PATH]

``SITE_DIR`` is a built site (``mkdocs build``). The book is printed from every page of its
nav joined into one document (:mod:`rodrigues_site.book`, written into the site as
``book.html`` while it prints, then removed) to ``SITE_DIR/rodrigues.pdf`` unless
``--output`` says otherwise; each numbered chapter ``NAME.html`` is printed to ``NAME.pdf`` in
``--handouts`` (default: beside the page, so the PDF's address is the page's with ``.pdf``).
With the handouts come each chapter's problem sheet, its section of the exercises page alone
(exercises and hints, no solution), as ``NAME-exercises.pdf``, and the solutions book; and
each lecture's slide deck ``slides/PLAN-lecture-N.html`` as ``slides/PLAN-lecture-N.pdf``,
16:9 pages of 1280 x 720 px, one a slide, as reveal.js lays them out for print
(``?print-pdf``), with the page's scripts on.

Each document gets, in headless Chromium driven by Playwright (over ``file://``, offline, with
the pages' own scripts off):

* a cover: title, version (``src/rodrigues/_version.py``), date, the address, how to cite
  (from ``CITATION.cff``) and the licences (the site's footer);
* contents with chapter and page numbers. Chromium cannot compute page numbers in CSS, so the
  page is printed twice: the first print says on which page each contents link landed (the
  named destinations that Chromium writes for link targets), the numbers are filled in, and
  the second print is checked to have put every heading on the same page;
* page numbers in the footer, and the page's address there on a handout;
* links to other pages of the site pointing at the site's address, not at a local file.

The address is the site's public one, read from the pages' canonical links: a site built
without one (``site_url`` unset) prints no address, on the cover or in the footers, and
its links to other pages become plain text (a link to the printing machine's files, or a
relative one, would be dead in a PDF that left the site).

Chromium tags the PDF (a structure tree, for screen readers; ``/Lang`` from the page). Then
pikepdf writes the outline (bookmarks: parts, chapters and their sections, each to its
heading), the document information and XMP metadata (title, authors, subject with the
version, keywords, licence), and asks viewers to open with the bookmarks shown.

The browser is ``--chromium``, else ``$CHROMIUM``, else ``chromium`` on ``PATH``
(``make browser`` installs Debian's). Exit status 0 on success; otherwise a message on stderr
saying what is missing or what went wrong.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import datetime as dt
import html
import io
import os
import re
import shutil
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from rodrigues_site.book import BOOK, BookError, write_book
from rodrigues_site.chromium_flags import HEADLESS_FLAGS
from rodrigues_site.paths import ROOT

PRINT_PAGE = BOOK
DEFAULT_NAME = "rodrigues.pdf"
SCRIPT = Path(__file__).with_suffix(".js")
VERSION_FILE = ROOT / "src" / "rodrigues" / "_version.py"
CITATION_FILE = ROOT / "CITATION.cff"
#: The project's headless flags, and quiet printing.
CHROMIUM_FLAGS = (*HEADLESS_FLAGS, "--no-default-browser-check", "--hide-scrollbars")
#: A chapter page: its H1 starts with the chapter number that the math hook gives it.
CHAPTER_RE = re.compile(r'<h1\b[^>]*>\s*<span class="chapter-number">([^<]+)</span>')
#: A chapter's section of the exercises page (the exercises hook numbers it).
SECTION_RE = re.compile(
    r'<h2\s[^>]*?\bid="(?P<id>[^"]+)" data-chapter-number="(?P<chapter>[^"]+)" '
    r'data-chapter-page="(?P<page>[^"]+)">'
    r'<span class="chapter-number">[^<]*</span>(?P<title>.*?)</h2>',
    re.DOTALL,
)
#: The folder of the lectures' decks (the slides hook writes them) and a deck's name for links.
DECKS = "slides"
DECK_NAME_RE = re.compile(r'<meta name="rodrigues-deck" content="([^"]*)">')
#: A deck's page: 16:9, the size of the slide (the deck's reveal.js config, margin 0 in print).
DECK_PAGE = {"width": 1280, "height": 720}
#: Prints until every heading stays on the page the contents give it (two suffice: the
#: contents' page column has a fixed width); a third is allowed for safety.
MAX_PRINTS = 3


class PrintError(RuntimeError):
    """Printing could not be done; the message says why."""


@dataclass
class Entry:
    """A line of the contents and a bookmark: a part, a page (chapter) or a section."""

    id: str
    title: str
    number: str
    depth: int
    kind: str
    page: int = 0

    @property
    def label(self) -> str:
        return f"{self.number} {self.title}" if self.number else self.title


@dataclass
class Printed:
    """One PDF written: where, how many pages, what its contents and metadata say."""

    path: Path
    pages: int
    seconds: float
    entries: list[Entry] = field(default_factory=list)
    title: str = ""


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


def version() -> str:
    """The package version, read from ``_version.py`` without importing the package."""
    tree = ast.parse(VERSION_FILE.read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__version__" for t in node.targets
        ):
            return str(ast.literal_eval(node.value))
    msg = f"{VERSION_FILE} defines no __version__"
    raise PrintError(msg)


def print_date() -> dt.date:
    """Today (UTC), or the day of ``$SOURCE_DATE_EPOCH`` for a reproducible print."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch:
        return dt.datetime.fromtimestamp(int(epoch), tz=dt.timezone.utc).date()
    return dt.datetime.now(tz=dt.timezone.utc).date()


def citation() -> dict[str, Any]:
    data = yaml.safe_load(CITATION_FILE.read_text(encoding="utf-8"))
    if not isinstance(data, dict) or "title" not in data:
        msg = f"{CITATION_FILE} has no title"
        raise PrintError(msg)
    return data


@dataclass(frozen=True)
class Sheet:
    """A chapter's problem sheet: a section of the exercises page, printed on its own."""

    page: str  # exercises.html
    section: str  # the section's id: convergence
    chapter: str  # its chapter number: 8
    title: str  # Problem sheet 8: Convergence
    #: The sheet's PDF, beside the chapter's page and handout: convergence-exercises.pdf.
    pdf: str


def sheets(site: Path) -> list[Sheet]:
    """The problem sheets of a built site: each chapter section of a page of exercises whose
    solutions are in a solutions book (so that the sheet holds none)."""
    found = []
    for path in sorted(site.rglob("*.html")):
        if path.name in (PRINT_PAGE, "404.html"):
            continue
        text = path.read_text(encoding="utf-8")
        if 'class="exercise-solution-link"' not in text:
            continue
        for section in SECTION_RE.finditer(text):
            title = html.unescape(re.sub(r"<[^>]+>", "", section["title"])).replace("¶", "")
            page = path.relative_to(site)
            chapter_page = (page.parent / section["page"]).with_suffix("")
            found.append(
                Sheet(
                    page.as_posix(),
                    section["id"],
                    section["chapter"],
                    f"Problem sheet {section['chapter']}: {' '.join(title.split())}",
                    f"{chapter_page.as_posix()}-exercises.pdf",
                )
            )
    return found


def solutions_books(site: Path) -> list[str]:
    """The pages of a built site that hold the exercises' solutions."""
    return sorted(
        path.relative_to(site).as_posix()
        for path in site.rglob("*.html")
        if path.name != PRINT_PAGE and 'class="exercise-solution"' in path.read_text("utf-8")
    )


def chapters(site: Path) -> list[tuple[str, str]]:
    """(chapter number, page path) of every numbered chapter of a built site, in order."""
    found = []
    for path in site.rglob("*.html"):
        if path.name in (PRINT_PAGE, "404.html"):
            continue
        match = CHAPTER_RE.search(path.read_text(encoding="utf-8"))
        if match:
            found.append((match[1].strip(), path.relative_to(site).as_posix()))
    # Numbered chapters first, then the lettered appendices (A, B, ...).
    return sorted(
        found,
        key=lambda item: [
            (0, int(p), "") if p.isdigit() else (1, 0, p) for p in item[0].split(".")
        ],
    )


@dataclass(frozen=True)
class Document:
    """A PDF published with the site: the built page it is printed from, and where it goes."""

    page: str  # print_page.html, convergence.html
    pdf: str  # rodrigues.pdf, convergence.pdf: a path in the site
    link: str  # the link's text under a chapter's title
    #: the chapter pages (paths in the site) under whose titles it is linked; None: all.
    chapters: tuple[str, ...] | None
    #: the problem sheet it prints, a section of ``page``; None: the whole page.
    sheet: Sheet | None = None
    #: a lecture's slides, printed by reveal.js one slide a page, not as a chapter is.
    deck: bool = False


def decks(site: Path) -> list[Document]:
    """The lectures' slide decks of a built site, each to a PDF beside it, linked from the
    pages that link the deck (the chapters it teaches, the lecture plan) and from the deck."""
    found = []
    for path in sorted((site / DECKS).glob("*.html")):
        named = DECK_NAME_RE.search(path.read_text(encoding="utf-8"))
        if named is None:
            continue
        page = path.relative_to(site).as_posix()
        link = f"the slides of {html.unescape(named[1])}"
        found.append(Document(page, page.removesuffix(".html") + ".pdf", link, (), deck=True))
    return found


def documents(site: Path) -> list[Document]:
    """Every PDF published with the site, in printing order: the book, then each chapter's
    handout beside its page (``NAME.pdf`` for ``NAME.html``).

    This is the one list: ``make pdf`` and the release print what it holds, and the site links
    each under the titles of the chapters it names. A PDF of another page (a problem sheet, a
    book of solutions) joins by name, as a ``Document`` added here.
    """
    found = [Document(PRINT_PAGE, DEFAULT_NAME, "the whole book", None)]
    for _, name in chapters(site):
        found.append(Document(name, Path(name).with_suffix(".pdf").as_posix(), "this chapter",
                              (name,)))  # fmt: skip
    # Each chapter's problem sheet, linked under its chapter, and the solutions on their own.
    for sheet in sheets(site):
        chapter_page = sheet.pdf.removesuffix("-exercises.pdf") + ".html"
        found.append(Document(sheet.page, sheet.pdf, "its problem sheet", (chapter_page,), sheet))
    for name in solutions_books(site):
        found.append(Document(name, Path(name).with_suffix(".pdf").as_posix(), "the solutions",
                              (name,)))  # fmt: skip
    return found + decks(site)


# ---------------------------------------------------------------------------------------
# The cover


@dataclass
class Context:
    """What every cover says, gathered once: the site as built, the version, the date."""

    site_name: str
    description: str
    author: str
    copyright: str
    address: str | None  # the site's public address; None when the build has none
    version: str
    date: dt.date
    cff: dict[str, Any]

    def authors(self) -> str:
        names = [
            a.get("name") or " ".join(str(a[k]) for k in ("given-names", "family-names") if k in a)
            for a in self.cff.get("authors", [])
        ]
        return ", ".join(n for n in names if n) or self.author

    def cite(self, chapter: Entry | None, address: str | None) -> str:
        """How to cite the book or one chapter of it, as the cite page writes it."""
        work = f"<em>{html.escape(self.cff['title'])}</em>, version {html.escape(self.version)}"
        part = ""
        if chapter is not None and chapter.number:
            part = f"“{html.escape(chapter.title)}”, chapter {html.escape(chapter.number)} of "
        elif chapter is not None:
            part = f"“{html.escape(chapter.title)}”, from "
        link = f' <a href="{html.escape(address)}">{html.escape(address)}</a>' if address else ""
        return f"{html.escape(self.authors())}, {part}{work}, {self.date.year}.{link}"


def cover_html(context: Context, chapter: Entry | None, address: str | None) -> str:
    rows = [
        ("Version", html.escape(context.version)),
        ("Printed", context.date.isoformat()),
        ("How to cite", context.cite(chapter, address)),
        ("Licences", html.escape(context.copyright)),
    ]
    if address:
        rows.insert(2, ("Address", f'<a href="{html.escape(address)}">{html.escape(address)}</a>'))
    details = "".join(f"<dt>{k}</dt><dd>{v}</dd>" for k, v in rows)
    if chapter is not None:
        # A handout's title is the chapter's own heading, just above this.
        part = "A chapter of" if chapter.number else "From"
        subtitle = f"{part} <em>{html.escape(context.site_name)}</em>"
        return f'<p class="print-cover__subtitle">{subtitle}</p><dl>{details}</dl>'
    # The book's title is a paragraph styled as one: the document's headings are its
    # chapters, and the contents and bookmarks list those.
    return (
        f'<p class="print-cover__kicker">{html.escape(context.authors())}</p>'
        f'<p class="print-cover__title" role="heading" aria-level="1">'
        f"{html.escape(context.site_name)}</p>"
        f'<p class="print-cover__subtitle">{html.escape(context.description)}</p>'
        f"<dl>{details}</dl>"
    )


# ---------------------------------------------------------------------------------------
# Chromium and pikepdf


def destinations(pdf: Any) -> dict[str, Any]:
    """The named destinations of a PDF (Chromium writes one for each link target)."""
    import pikepdf

    found: dict[str, Any] = {}
    if "/Dests" in pdf.Root:
        for name, dest in pdf.Root.Dests.items():
            found[str(name)[1:]] = dest
    names = pdf.Root.get("/Names")
    if names is not None and "/Dests" in names:
        for name, dest in pikepdf.NameTree(names.Dests).items():
            found[str(name)] = dest
    return found


def heading_pages(data: bytes, entries: list[Entry]) -> dict[str, int]:
    """On which page (1-based) each entry's heading landed in a printed PDF."""
    import pikepdf

    with pikepdf.open(io.BytesIO(data)) as pdf:
        index = {page.obj.objgen: i for i, page in enumerate(pdf.pages)}
        dests = destinations(pdf)
        pages = {}
        for entry in entries:
            dest = dests.get(entry.id)
            if isinstance(dest, pikepdf.Dictionary):
                dest = dest.get("/D")
            if dest is None or not isinstance(dest, pikepdf.Array) or len(dest) == 0:
                msg = f"the PDF has no destination for #{entry.id} ({entry.label!r})"
                raise PrintError(msg)
            pages[entry.id] = index[dest[0].objgen] + 1
        return pages


def finish(data: bytes, output: Path, entries: list[Entry], meta: dict[str, str]) -> int:
    """Write the PDF with its outline and metadata; returns its page count."""
    import pikepdf

    with pikepdf.open(io.BytesIO(data)) as pdf:
        dests = destinations(pdf)
        with pdf.open_outline() as outline:
            outline.root.clear()
            stack: list[tuple[int, Any]] = []
            for entry in entries:
                item = pikepdf.OutlineItem(entry.label, destination=dests[entry.id])
                # Parts and the handout's chapter open; a book's chapters show their
                # sections when opened.
                item.is_closed = entry.kind == "page" and meta["kind"] == "book"
                while stack and stack[-1][0] >= entry.depth:
                    stack.pop()
                (stack[-1][1].children if stack else outline.root).append(item)
                stack.append((entry.depth, item))
        with pdf.open_metadata(set_pikepdf_as_editor=False) as xmp:
            xmp["dc:title"] = meta["title"]
            xmp["dc:creator"] = [meta["author"]]
            xmp["dc:description"] = meta["subject"]
            xmp["dc:rights"] = meta["rights"]
            xmp["dc:language"] = ["en"]
            xmp["pdf:Keywords"] = meta["keywords"]
            xmp["xmp:CreatorTool"] = meta["creator"]
        pdf.docinfo["/Version"] = meta["version"]
        pdf.Root.PageMode = pikepdf.Name.UseOutlines
        if "/ViewerPreferences" not in pdf.Root:
            pdf.Root.ViewerPreferences = pikepdf.Dictionary()
        pdf.Root.ViewerPreferences.DisplayDocTitle = True
        pdf.save(output)
        return len(pdf.pages)


@contextlib.contextmanager
def launch(chromium: str | None = None) -> Iterator[Any]:
    """A headless Chromium driven by Playwright, closed on exit."""
    executable = find_chromium(chromium)
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:  # pragma: no cover - the locked environment has it
        msg = "the playwright package is missing: run `make env`"
        raise PrintError(msg) from exc
    with sync_playwright() as pw:
        try:
            browser = pw.chromium.launch(executable_path=executable, args=list(CHROMIUM_FLAGS))
        except Exception as exc:
            msg = f"Chromium ({executable}) did not start: {exc}"
            raise PrintError(msg) from exc
        try:
            yield browser
        finally:
            browser.close()


class Printer:
    """Prints pages of one built site in a running Playwright Chromium."""

    def __init__(self, site: Path, browser: Any) -> None:
        self.site = site.resolve()
        self.browser = browser
        self.context: Context | None = None
        # The pages' own scripts change nothing on paper (figures and equations are static
        # HTML; the contents are made here) and take most of
        # the time a page needs to load: they stay off.
        self.tabs = browser.new_context(java_script_enabled=False)
        # A deck is laid out for print by reveal.js itself, in a window of the slide's size.
        self.scripted: Any = None

    def close(self) -> None:
        self.tabs.close()
        if self.scripted is not None:
            self.scripted.close()

    def _open(self, name: str) -> Any:
        path = self.site / name
        if not path.is_file():
            msg = f"{path} does not exist: build the site first (`mkdocs build`)"
            raise PrintError(msg)
        tab = self.tabs.new_page()
        tab.goto(path.as_uri(), wait_until="load", timeout=300_000)
        # Evaluated, not added as a <script>: the page's scripts are off, Playwright's run.
        tab.evaluate(SCRIPT.read_text(encoding="utf-8"))
        return tab

    def _context(self, described: dict[str, str], name: str) -> Context:
        if self.context is None:
            canonical = described["canonical"]
            if canonical and not canonical.endswith(name):
                msg = f"{name}: its canonical address {canonical!r} does not end with its name"
                raise PrintError(msg)
            self.context = Context(
                site_name=described["siteName"],
                description=described["description"],
                author=described["author"],
                copyright=described["copyright"],
                address=canonical[: -len(name)] or None,
                version=version(),
                date=print_date(),
                cff=citation(),
            )
        return self.context

    def _site_context(self) -> Context:
        """The context of every cover, read from the first chapter when no page gave it yet."""
        if self.context is not None:
            return self.context
        found = chapters(self.site)
        if not found:
            msg = f"{self.site} has no numbered chapter to read the site's description from"
            raise PrintError(msg)
        name = found[0][1]
        tab = self._open(name)
        try:
            return self._context(tab.evaluate("() => window.rodriguesPrint.describe()"), name)
        finally:
            tab.close()

    def print_deck(self, name: str, output: Path) -> Printed:
        """Print the deck ``name`` (``slides/PLAN-lecture-N.html``) to ``output``: one 16:9
        page a slide, its links to the site's pages made absolute (or plain text)."""
        start = time.perf_counter()
        context = self._site_context()
        path = self.site / name
        if not path.is_file():
            msg = f"{path} does not exist: build the site first (`mkdocs build`)"
            raise PrintError(msg)
        if self.scripted is None:
            self.scripted = self.browser.new_context(viewport=DECK_PAGE)
        tab = self.scripted.new_page()
        try:
            tab.goto(path.as_uri() + "?print-pdf", wait_until="load", timeout=300_000)
            # The deck marks its print layout done (slides on pages, equations fitted).
            tab.wait_for_function(
                "document.documentElement.dataset.deckPrint === 'ready'", timeout=300_000
            )
            tab.evaluate("document.fonts.ready.then(() => true)")
            tab.evaluate(SCRIPT.read_text(encoding="utf-8"))
            tab.evaluate(
                "(o) => window.rodriguesPrint.absoluteLinks(document.body, o.root, o.address)",
                {"root": self.site.as_uri() + "/", "address": context.address},
            )
            title = f"{tab.title()} · {context.site_name}"
            data: bytes = tab.pdf(prefer_css_page_size=True, print_background=True, tagged=True)
        finally:
            tab.close()
        address = None if context.address is None else context.address + name
        meta = {
            "kind": "deck",
            "title": title,
            "author": context.authors(),
            "subject": f"Lecture slides from {context.site_name}, version {context.version}"
            + (f": printed from {address}." if address else "."),
            "rights": context.copyright,
            "keywords": ", ".join(str(k) for k in context.cff.get("keywords", [])),
            "creator": "scripts/rodrigues_site/print_pdf.py with reveal.js and Chromium "
            + self.browser.version,
            "version": context.version,
        }
        output.parent.mkdir(parents=True, exist_ok=True)
        pages = finish(data, output, [], meta)
        return Printed(output, pages, time.perf_counter() - start, [], title)

    def print(self, name: str, output: Path, sheet: Sheet | None = None) -> Printed:
        """Print the book (:data:`PRINT_PAGE`, once written), one page, or one problem sheet
        of the exercises page ``name`` to ``output``."""
        start = time.perf_counter()
        book = name == PRINT_PAGE
        tab = self._open(name)
        try:
            described = tab.evaluate("() => window.rodriguesPrint.describe()")
            context = self._context(described, name)
            address = None if context.address is None else context.address + ("" if book else name)
            if sheet is not None:
                if address is not None:
                    address += f"#{sheet.section}"
                described["chapterTitle"], described["chapterNumber"] = sheet.title, ""
            chapter = (
                None
                if book
                else Entry("", described["chapterTitle"], described["chapterNumber"], 0, "page")
            )
            title = (
                context.site_name if chapter is None else f"{chapter.label} · {context.site_name}"
            )
            footer = (
                address
                if address and not book
                else f"{context.site_name} · version {context.version}"
                + ("" if book or chapter is None else f" · chapter {chapter.number}")
            )
            options = {
                "kind": "book" if book else "chapter",
                "cover": cover_html(context, chapter, address),
                "contentsTitle": "In this chapter" if chapter and chapter.number else "Contents",
                "siteRoot": self.site.as_uri() + "/",
                "address": context.address,
                "documentTitle": title,
                "footer": footer,
            }
            if sheet is not None:
                options |= {
                    "kind": "sheet",
                    "contentsTitle": "On this sheet",
                    "section": sheet.section,
                    "sheetTitle": sheet.title,
                }
            entries = [
                Entry(**e)
                for e in tab.evaluate("(o) => window.rodriguesPrint.prepare(o)", options)
            ]
            data = self._print_until_stable(tab, entries)
        finally:
            tab.close()
        if chapter is None:
            subject = f"{context.description} Version {context.version}."
        elif sheet is not None or not chapter.number:
            subject = (
                f"{chapter.title}, from {context.site_name}, version {context.version}: "
                f"printed from {address}."
            )
        else:
            subject = (
                f"Chapter {chapter.number} of {context.site_name}, version {context.version}: "
                + (f"a handout printed from {address}." if address else "a handout.")
            )
        meta = {
            "kind": "book" if book else "chapter",
            "title": title,
            "author": context.authors(),
            "subject": subject,
            "rights": context.copyright,
            "keywords": ", ".join(str(k) for k in context.cff.get("keywords", [])),
            "creator": "scripts/rodrigues_site/print_pdf.py with Chromium " + self.browser.version,
            "version": context.version,
        }
        output.parent.mkdir(parents=True, exist_ok=True)
        pages = finish(data, output, entries, meta)
        return Printed(output, pages, time.perf_counter() - start, entries, title)

    def _print_until_stable(self, tab: Any, entries: list[Entry]) -> bytes:
        shown: dict[str, int] = {}
        for _ in range(MAX_PRINTS):
            data: bytes = tab.pdf(
                prefer_css_page_size=True, print_background=True, tagged=True, outline=False
            )
            landed = heading_pages(data, entries)
            if landed == shown:
                for entry in entries:
                    entry.page = landed[entry.id]
                return data
            tab.evaluate("(p) => window.rodriguesPrint.fillPages(p)", landed)
            shown = landed
        moved = [e.label for e in entries if landed[e.id] != shown.get(e.id)]
        msg = f"the contents' page numbers did not settle after {MAX_PRINTS} prints: {moved}"
        raise PrintError(msg)


def print_all(
    site: Path,
    output: Path | None = None,
    handouts: Path | None = None,
    chromium: str | None = None,
    *,
    with_handouts: bool = True,
    with_decks: bool = True,
    browser: Any = None,
) -> list[Printed]:
    """Print the book to ``output`` and every other document of :func:`documents` to
    ``handouts/PDF`` (each chapter to ``handouts/NAME.pdf``; the decks unless not
    ``with_decks``).

    ``output`` defaults to ``site/rodrigues.pdf`` and ``handouts`` to ``site``; ``browser``
    is a running Playwright Chromium to use instead of starting one. Raises
    :class:`PrintError` when a page is missing, Chromium is missing or fails, or the
    contents' page numbers do not settle.
    """
    output = (output or site / DEFAULT_NAME).resolve()
    handouts = (handouts or site).resolve()
    if not (site / "index.html").is_file():
        msg = f"{site} holds no index.html: build the site first (`mkdocs build`)"
        raise PrintError(msg)
    if browser is None:
        with launch(chromium) as own:
            return print_all(
                site,
                output,
                handouts,
                with_handouts=with_handouts,
                with_decks=with_decks,
                browser=own,
            )
    printer = Printer(site, browser)
    try:
        done = []
        for document in documents(site):
            if document.page == PRINT_PAGE:
                # The book's page exists only while it prints (rodrigues_site.book).
                try:
                    written = write_book(site)
                except BookError as error:
                    raise PrintError(str(error)) from error
                try:
                    done.append(printer.print(PRINT_PAGE, output))
                finally:
                    written.unlink()
            elif document.deck:
                if with_handouts and with_decks:
                    done.append(printer.print_deck(document.page, handouts / document.pdf))
            elif with_handouts:
                done.append(printer.print(document.page, handouts / document.pdf, document.sheet))
    finally:
        printer.close()
    return done


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="the built site directory (mkdocs build)")
    parser.add_argument(
        "--output", "-o", type=Path, help=f"the book's PDF (default SITE/{DEFAULT_NAME})"
    )
    parser.add_argument(
        "--handouts",
        type=Path,
        help="folder for the chapter PDFs (default: SITE, beside each page)",
    )
    parser.add_argument("--no-handouts", action="store_true", help="print the book only")
    parser.add_argument("--no-decks", action="store_true", help="print no lecture's slides")
    parser.add_argument("--chromium", help="the Chromium executable (default: $CHROMIUM or PATH)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        printed = print_all(
            args.site,
            args.output,
            args.handouts,
            args.chromium,
            with_handouts=not args.no_handouts,
            with_decks=not args.no_decks,
        )
    except PrintError as error:
        print(f"print_pdf: {error}", file=sys.stderr)
        return 1
    for item in printed:
        size = item.path.stat().st_size / 1e6
        print(f"wrote {item.path} ({item.pages} pages, {size:.1f} MB) in {item.seconds:.1f} s")
    print(f"{len(printed)} PDFs in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
