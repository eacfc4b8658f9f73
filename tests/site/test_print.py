"""The print version: the book document (scripts/rodrigues_site/book.py) and the PDFs.

The book must hold every page of the nav in nav order, each with its math rendered, its
equations numbered as on the page itself, its figures, and equation references that resolve
inside the book (links ``page.html#id`` become ``#page-id``).
The PDFs are printed by ``scripts/rodrigues_site/print_pdf.py`` (what ``make pdf`` runs), once per module:
the book (title page, contents with page numbers, bookmarks, metadata, tags), one handout
per chapter (its equation numbers beside their formulas, its address on every page), each
chapter's problem sheet (its exercises and hints, no solution) and the solutions book.
"""

from __future__ import annotations

import html
import importlib
import re
import shutil
import subprocess
import types
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml

from exercise_texts import BOOK, PAGE, distinctive
from helpers import PATIENCE, shingles

ROOT = Path(__file__).resolve().parents[2]
PRINT_PAGE = "the book"
#: The book's page count must lie in this range. Measured: 141 A4 pages on 2026-12-17 for the
#: twelve chapters, the API reference, cite and changelog, with the title page and contents. A range this wide still catches a
#: print page that lost its chapters (a few pages) or that repeats them (hundreds more).
PDF_PAGES = (60, 400)


def page_key(name: str) -> str:
    """The id the book gives a page's section: its URL without .html, / as -."""
    key = name.lower().removesuffix(".html").replace("/", "-").strip("-")
    return key or "index"


@pytest.fixture(scope="module")
def book_page(site: Any, site_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Any:
    """The book document made from the built site, parsed like the site's pages."""
    folder = tmp_path_factory.mktemp("book")
    book = importlib.import_module("rodrigues_site.book")
    (folder / book.BOOK).write_text(book.book_html(site_dir), encoding="utf-8")
    return type(site)(folder).page(book.BOOK)


def sections(book_page: Any) -> dict[str, Any]:
    """The book's per-page <section class="print-page" id=KEY>, by KEY, in document order."""
    root = book_page.root
    return {
        s.attrs["id"]: s
        for s in root.iter()
        if s.tag == "section" and "print-page" in s.classes() and "id" in s.attrs
    }


def content_pages(site: Any, nav_order: list[str]) -> list[str]:
    return list(nav_order)


def test_print_page_has_every_page_in_nav_order(
    site: Any, book_page: Any, nav_order: list[str]
) -> None:
    found = [key for key in sections(book_page) if not key.startswith("section-")]
    expected = [page_key(name) for name in content_pages(site, nav_order)]
    missing = [k for k in expected if k not in found]
    assert not missing, f"{PRINT_PAGE} lacks the pages {missing}"
    order = [k for k in found if k in expected]
    assert order == expected, f"{PRINT_PAGE} has the pages in the order {order}, not {expected}"


def test_print_page_math_and_numbers_match_the_pages(
    site: Any, book_page: Any, nav_order: list[str]
) -> None:
    by_key = sections(book_page)
    problems = []
    for name in content_pages(site, nav_order):
        section = by_key.get(page_key(name))
        if section is None:
            continue  # reported by the test above
        article = site.page(name).article
        left = [e for e in section.iter() if "arithmatex" in e.classes()]
        if left:
            problems.append(
                f"{name}: {len(left)} math elements are raw TeX in the print page, e.g. "
                f"{left[0].text().strip()[:60]!r}"
            )
            continue
        want = len(article.find_all(cls="katex"))
        got = len(section.find_all(cls="katex"))
        if got != want:
            problems.append(
                f"{name}: {got} rendered formulas in the print page, {want} on the page"
            )
        numbers = [e.attrs["data-number"] for e in article.iter() if "data-number" in e.attrs]
        printed = [e.attrs["data-number"] for e in section.iter() if "data-number" in e.attrs]
        if printed != numbers:
            problems.append(f"{name}: equation numbers {printed} in print, {numbers} on the page")
        images = [i.attrs.get("src", "").rsplit("/", 1)[-1] for i in article.find_all("img")]
        printed_images = [
            i.attrs.get("src", "").rsplit("/", 1)[-1] for i in section.find_all("img")
        ]
        if printed_images != images:
            problems.append(f"{name}: images {printed_images} in print, {images} on the page")
        h1 = article.find_all("h1")
        chapter = [s.text() for s in h1[0].find_all("span", "chapter-number")] if h1 else []
        printed_h1 = section.find_all("h1")
        if chapter and not (printed_h1 and printed_h1[0].find_all("span", "chapter-number")):
            problems.append(f"{name}: the chapter number {chapter[0]} is missing in print")
    assert not problems, f"{PRINT_PAGE}:\n" + "\n".join(problems)


def test_print_page_equation_links_resolve_inside_it(book_page: Any) -> None:
    page = book_page
    refs = [e for e in page.root.iter() if e.tag == "a" and "eqref" in e.classes()]
    if not refs:
        pytest.fail(f"{PRINT_PAGE} holds no equation reference link at all")
    broken = []
    for ref in refs:
        href = ref.attrs.get("href", "")
        if not href.startswith("#"):
            broken.append(f"line {ref.line}: {href!r} leaves the print page")
            continue
        target = page.ids.get(href[1:])
        if target is None:
            label = ref.attrs.get("data-label", "")
            plain = "eq-" + label.removeprefix("eq:")
            hint = (
                f" (the equation is there as id {plain!r}, unprefixed)"
                if plain in page.ids
                else ""
            )
            broken.append(f"line {ref.line}: {href!r} has no target{hint}")
        elif target.attrs.get("data-number") and ref.text().strip() != (
            f"({target.attrs['data-number']})"
        ):
            broken.append(
                f"line {ref.line}: shows {ref.text().strip()!r}, target is "
                f"({target.attrs['data-number']})"
            )
    assert not broken, (
        f"{len(broken)} of {len(refs)} equation links in {PRINT_PAGE} are broken:\n"
        + "\n".join(broken[:15])
        + (f"\n... and {len(broken) - 15} more" if len(broken) > 15 else "")
    )


# ---------------------------------------------------------------------------------------
# The PDFs: the book and one handout per chapter, as `make pdf` prints them. Every
# expectation comes from the built pages (titles, chapter numbers, sections, equation
# numbers, addresses) or from mkdocs.yml and _version.py, and is looked for in the PDF by
# pikepdf (outline, metadata, structure) and poppler's pdftotext (what is printed where).


def load_print_pdf() -> Any:
    return importlib.import_module("rodrigues_site.print_pdf")


def site_config() -> dict[str, Any]:
    """mkdocs.yml's plain settings (its tagged values, such as !ENV, read as None)."""

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("!", lambda loader, suffix, node: None)
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    config: dict[str, Any] = yaml.load(text, Loader=Loader)
    return config


CONFIG = site_config()


def package_version() -> str:
    text = (ROOT / "src" / "rodrigues" / "_version.py").read_text(encoding="utf-8")
    match = re.search(r"__version__ = \"([^\"]+)\"", text)
    assert match, "src/rodrigues/_version.py has no __version__"
    return match[1]


def poppler(tool: str, *args: str) -> str:
    if shutil.which(tool) is None:
        pytest.fail(f"{tool} is missing: `make browser` installs poppler-utils", pytrace=False)
    proc = subprocess.run(
        [tool, *args], capture_output=True, text=True, check=False, timeout=PATIENCE
    )
    assert proc.returncode == 0, f"{tool} failed: {proc.stderr}"
    return proc.stdout


@dataclass
class Chapter:
    name: str  # convergence.html
    number: str
    title: str
    sections: list[str]
    equations: list[str]
    address: str


def heading_text(heading: Any) -> str:
    return " ".join(
        "".join(
            c
            if isinstance(c, str)
            else ("" if {"headerlink", "chapter-number"} & set(c.classes()) else c.text())
            for c in heading.children
        ).split()
    )


@pytest.fixture(scope="module")
def chapters(site: Any, nav_order: list[str]) -> list[Chapter]:
    found = []
    for name in content_pages(site, nav_order):
        page = site.page(name)
        h1 = page.article.find_all("h1")
        number = h1[0].find_all("span", "chapter-number") if h1 else []
        if not number:
            continue
        canonical = [
            e.attrs["href"]
            for e in page.root.iter()
            if e.tag == "link" and e.attrs.get("rel") == "canonical"
        ]
        found.append(
            Chapter(
                name,
                number[0].text().strip(),
                heading_text(h1[0]),
                [heading_text(h) for h in page.article.find_all("h2") if "id" in h.attrs],
                # The displayed equations' numbers (exercise headings carry data-number too).
                [
                    e.attrs["data-number"]
                    for e in page.article.iter()
                    if "data-number" in e.attrs and "equation" in e.classes()
                ],
                canonical[0] if canonical else "",
            )
        )
    assert len(found) >= 10, f"only {len(found)} numbered chapters found in the site"
    return found


@dataclass
class Pdf:
    path: Path
    pages: list[str]  # pdftotext -layout, page by page
    outline: list[Any]  # (title, page index, children) trees
    docinfo: dict[str, str]
    xmp: dict[str, Any]
    tagged: bool
    lang: str


def read_pdf(path: Path) -> Pdf:
    import pikepdf

    text = poppler("pdftotext", "-layout", "-enc", "UTF-8", str(path), "-")
    with pikepdf.open(path) as pdf:
        index = {page.obj.objgen: i for i, page in enumerate(pdf.pages)}

        def tree(items: Any) -> list[Any]:
            out = []
            for item in items:
                dest = item.destination
                if isinstance(dest, (pikepdf.Name, pikepdf.String)):
                    dest = pdf.Root.Dests[dest] if isinstance(dest, pikepdf.Name) else None
                page = index.get(dest[0].objgen) if isinstance(dest, pikepdf.Array) else None
                out.append((item.title, page, tree(item.children)))
            return out

        with pdf.open_outline() as outline:
            items = tree(outline.root)
        meta = pdf.open_metadata()
        xmp = {k: meta.get(k) for k in ("dc:title", "dc:creator", "dc:description", "dc:rights")}
        return Pdf(
            path,
            text.split("\f")[: len(pdf.pages)],
            items,
            {str(k): str(v) for k, v in pdf.docinfo.items()},
            xmp,
            "/StructTreeRoot" in pdf.Root and bool(pdf.Root.MarkInfo.get("/Marked", False)),
            str(pdf.Root.get("/Lang", "")),
        )


@pytest.fixture(scope="module")
def printed(printed_paths: list[Path]) -> Any:
    """Everything `make pdf` prints, once: the book and the handouts (the decks' PDFs are
    tested by tests/site/test_slides_pdf.py), printed in the background from the site's
    build on (tests/site/conftest.py)."""
    assert printed_paths, "print_pdf wrote no PDF"
    return [types.SimpleNamespace(path=path) for path in printed_paths]


@pytest.fixture(scope="module")
def book(printed: Any) -> Pdf:
    return read_pdf(printed[0].path)


@pytest.fixture(scope="module")
def handouts(printed: Any, chapters: list[Chapter]) -> dict[str, Pdf]:
    folder = printed[0].path.parent
    missing = [c.name for c in chapters if not (folder / c.name).with_suffix(".pdf").is_file()]
    assert not missing, f"no handout printed for {missing}"
    return {c.name: read_pdf((folder / c.name).with_suffix(".pdf")) for c in chapters}


def flat(text: str) -> str:
    return " ".join(text.split())


def footer_number(page_text: str) -> str:
    """The number printed at the right of the page's last line (the footer)."""
    lines = [line for line in page_text.splitlines() if line.strip()]
    match = re.search(r"(\d+)\s*$", lines[-1]) if lines else None
    return match[1] if match else ""


def test_pdf_page_count(book: Pdf) -> None:
    low, high = PDF_PAGES
    assert low <= len(book.pages) <= high, (
        f"{book.path.name} has {len(book.pages)} pages, expected {low} to {high}"
    )


def test_pdf_title_page(book: Pdf) -> None:
    cover = flat(book.pages[0])
    wanted = {
        "the title": str(CONFIG["site_name"]),
        "the version": package_version(),
        "how to cite": "How to cite",
        "the text's licence": "CC BY 4.0",
        "the code's licence": "MIT",
    }
    missing = [f"{what} ({text!r})" for what, text in wanted.items() if text not in cover]
    assert not missing, f"the title page lacks {', '.join(missing)}:\n{cover}"
    assert re.search(r"\b20\d\d-\d\d-\d\d\b", cover), f"the title page has no date:\n{cover}"
    assert not footer_number(book.pages[0]), "the title page carries a page number"


def test_pdf_metadata_and_tags(
    book: Pdf, handouts: dict[str, Pdf], chapters: list[Chapter]
) -> None:
    problems = []
    version = package_version()
    for pdf, title in [(book, str(CONFIG["site_name"]))] + [
        (handouts[c.name], f"{c.number} {c.title}") for c in chapters
    ]:
        info = pdf.docinfo
        where = pdf.path.name
        if title not in info.get("/Title", ""):
            problems.append(f"{where}: title {info.get('/Title')!r}, expected {title!r} in it")
        if info.get("/Author") != CONFIG["site_author"]:
            problems.append(f"{where}: author {info.get('/Author')!r}")
        if version not in info.get("/Subject", ""):
            problems.append(f"{where}: the subject {info.get('/Subject')!r} lacks {version}")
        if pdf.xmp["dc:title"] != info.get("/Title"):
            problems.append(f"{where}: XMP title {pdf.xmp['dc:title']!r} differs from the info")
        if not pdf.tagged or pdf.lang != "en":
            problems.append(f"{where}: tagged {pdf.tagged}, language {pdf.lang!r}")
    assert not problems, "\n".join(problems)


def test_pdf_outline_has_chapters_and_sections(book: Pdf, chapters: list[Chapter]) -> None:
    def walk(items: list[Any]) -> Any:
        for item in items:
            yield item
            yield from walk(item[2])

    by_title = {title: (page, children) for title, page, children in walk(book.outline)}
    problems = []
    for chapter in chapters:
        label = f"{chapter.number} {chapter.title}"
        if label not in by_title:
            problems.append(f"no bookmark {label!r}")
            continue
        page, children = by_title[label]
        if page is None or chapter.title not in flat(book.pages[page]):
            problems.append(f"bookmark {label!r} leads to page {page}, not to its heading")
        titles = [c[0] for c in children]
        if titles != chapter.sections:
            problems.append(f"{label!r}: section bookmarks {titles}, expected {chapter.sections}")
        for title, sub_page, _ in children:
            if sub_page is None or flat(title) not in flat(book.pages[sub_page]):
                problems.append(f"bookmark {title!r} of {label!r} leads to page {sub_page}")
    assert not problems, "book outline:\n" + "\n".join(problems)


def test_pdf_contents_give_chapter_and_page_numbers(book: Pdf, chapters: list[Chapter]) -> None:
    """Each chapter is in the contents as NUMBER TITLE ... PAGE, and is printed on PAGE."""
    contents = "\n".join(book.pages[1:6])
    problems = []
    for chapter in chapters:
        line = re.search(
            rf"^\s*{re.escape(chapter.number)}\s+{re.escape(chapter.title)}\s+(\d+)\s*$",
            contents,
            re.MULTILINE,
        )
        if line is None:
            problems.append(f"no contents line '{chapter.number} {chapter.title} ... PAGE'")
            continue
        page = int(line[1])
        text = book.pages[page - 1] if page <= len(book.pages) else ""
        if chapter.title not in flat(text):
            problems.append(f"{chapter.title!r}: contents say page {page}, not printed there")
        if footer_number(text) != str(page):
            problems.append(f"page {page} is numbered {footer_number(text)!r} at its foot")
    assert not problems, "contents:\n" + "\n".join(problems)


def test_pdf_has_chapter_titles_and_equation_numbers(book: Pdf, book_page: Any) -> None:
    text = "".join(book.pages)
    numbers = [
        e.attrs["data-number"]
        for e in book_page.root.iter()
        if "equation" in e.classes() and "data-number" in e.attrs
    ]
    assert numbers, f"{PRINT_PAGE} has no numbered equation"
    squashed = re.sub(r"\s+", "", text)
    missing = [n for n in numbers if f"({n})" not in squashed]
    assert not missing, f"equation numbers missing from the book: {missing}"
    _, alone = numbers_beside_formulas(book.path)
    assert not alone, f"equation numbers on a line of their own in the book: {alone}"
    leftovers = re.findall(r"\\(?:label|eqref|restate|cross|begin)\{[^}]*\}", text)
    assert not leftovers, f"TeX source printed in the PDF: {sorted(set(leftovers))[:10]}"


WORD_RE = re.compile(
    r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">([^<]*)</word>'
)
PAGE_RE = re.compile(r'<page width="([\d.]+)"')


def numbers_beside_formulas(pdf: Path) -> tuple[set[str], list[str]]:
    """Equation numbers at the right of a page, and those of them alone on their line.

    A number in the right part of the column with nothing printed to its left within a
    line's height is set on a line of its own (the phone layout); in print it must stand
    beside its formula. Tolerance: three quarters of the number's height above and below,
    as KaTeX centres a tag on a formula of two rows, between them.
    """
    out = poppler("pdftotext", "-bbox", str(pdf), "-")
    seen: set[str] = set()
    alone = []
    for page in out.split("<page ")[1:]:
        width_match = PAGE_RE.search("<page " + page)
        width = float(width_match[1]) if width_match else 595.0
        words = [
            (float(a), float(b), float(c), float(d), html.unescape(w))
            for a, b, c, d, w in WORD_RE.findall(page)
        ]
        for x0, y0, _, y1, word in words:
            # Chapters are numbered 1, 2, ..., appendices A, B, ...
            if not re.fullmatch(r"\((?:\d+|[A-Z])\.\d+\)", word) or x0 < 0.6 * width:
                continue
            seen.add(word[1:-1])
            reach = 0.75 * (y1 - y0)
            middle = (y0 + y1) / 2
            if not any(
                other[2] < x0 - 20 and other[1] - reach <= middle <= other[3] + reach
                for other in words
            ):
                alone.append(word)
    return seen, alone


def test_handouts(handouts: dict[str, Pdf], chapters: list[Chapter]) -> None:
    """Each chapter alone: its equation numbers, its address, its contents and bookmarks."""
    problems = []
    for chapter in chapters:
        pdf = handouts[chapter.name]
        where = pdf.path.name
        text = "".join(pdf.pages)
        squashed = re.sub(r"\s+", "", text)
        missing = [n for n in chapter.equations if f"({n})" not in squashed]
        if missing:
            problems.append(f"{where}: equation numbers {missing} not in its text")
        seen, alone = numbers_beside_formulas(pdf.path)
        if alone or not set(chapter.equations) <= seen:
            problems.append(
                f"{where}: equation numbers on a line of their own {alone}, not at the right "
                f"of the column {sorted(set(chapter.equations) - seen)}"
            )
        if chapter.address and not all(chapter.address in page for page in pdf.pages):
            problems.append(f"{where}: its address {chapter.address!r} is not on every page")
        if not chapter.address and not all(
            f"version {package_version()} · chapter {chapter.number}" in flat(page)
            for page in pdf.pages[1:]
        ):
            # A site built without an address: the footer names the work instead.
            problems.append(f"{where}: the work and chapter are not in every page's footer")
        if [o[0] for o in pdf.outline] != [f"{chapter.number} {chapter.title}"] or [
            c[0] for c in pdf.outline[0][2]
        ] != chapter.sections:
            problems.append(f"{where}: outline {pdf.outline!r}")
        for title, page, _ in pdf.outline[0][2] if pdf.outline else []:
            line = re.search(rf"^\s*{re.escape(title)}\s+(\d+)\s*$", pdf.pages[0], re.MULTILINE)
            if line is None or page is None or int(line[1]) != page + 1:
                problems.append(f"{where}: {title!r} on page {page}, contents say {line}")
    assert not problems, "handouts:\n" + "\n".join(problems)


def test_problem_sheets_hold_no_solution_and_the_book_every_one(printed: Any, site: Any) -> None:
    """A sheet per chapter with exercises: its exercises by number, each with a hint, and no
    solution's text (recognised by its distinctive runs of words); nor has the handout of the
    whole exercises page. The solutions book's PDF holds every solution."""
    runs = distinctive(site)
    numbers = {
        h.attrs["id"]: h.attrs["data-number"]
        for h in site.page(PAGE).article.find_all("h3")
        if "exercise" in h.classes()
    }
    pdfs = {item.path.name: read_pdf(item.path) for item in printed}
    sheets = {name: pdf for name, pdf in pdfs.items() if name.endswith("-exercises.pdf")}
    chapters = {number.split(".")[0] for number in numbers.values()}
    assert len(sheets) == len(chapters), sorted(sheets)
    problems = []
    for name, pdf in [
        *sheets.items(),
        (Path(PAGE).with_suffix(".pdf").name, pdfs.get(Path(PAGE).with_suffix(".pdf").name)),
    ]:
        assert pdf is not None, name
        leaked = [label for label, found in runs.items() if found & shingles("".join(pdf.pages))]
        if leaked:
            problems.append(f"{name}: the solutions of {leaked}")
    for name, pdf in sheets.items():
        text = flat("".join(pdf.pages))
        title = re.match(r"Problem sheet (\S+): ", pdf.outline[0][0] if pdf.outline else "")
        if title is None:
            problems.append(f"{name}: outline {pdf.outline!r}")
            continue
        own = [n for n in numbers.values() if n.split(".")[0] == title[1]]
        missing = [n for n in own if f"Exercise {n} (" not in text]
        others = [n for n in numbers.values() if n not in own and f"Exercise {n} (" in text]
        if not own or missing or others or text.count("Hint") < len(own):
            problems.append(f"{name}: exercises {own}, missing {missing}, others {others}")
    book = pdfs.get(Path(BOOK).with_suffix(".pdf").name)
    assert book is not None, sorted(pdfs)
    unseen = [label for label, found in runs.items() if not found & shingles("".join(book.pages))]
    if unseen:
        problems.append(f"{book.path.name} lacks the solutions of {unseen}")
    assert not problems, "\n".join(problems)


def link_targets(path: Path) -> list[str]:
    """The URI of every link annotation of a PDF."""
    import pikepdf

    found = []
    with pikepdf.open(path) as pdf:
        for page in pdf.pages:
            for annot in page.obj.get("/Annots", []):
                action = annot.get("/A")
                if action is not None and "/URI" in action:
                    found.append(str(action.URI))
    return found


def test_pdfs_link_only_to_public_addresses(book: Pdf, handouts: dict[str, Pdf]) -> None:
    """No link leads to the printing machine (file:) or a local server: a site built
    without an address prints its links to its own files as plain text."""
    problems = []
    links = 0
    for pdf in [book, *handouts.values()]:
        uris = link_targets(pdf.path)
        links += len(uris)
        problems += [
            f"{pdf.path.name}: {uri}"
            for uri in uris
            if re.search(r"^file:|127\.0\.0\.1|localhost", uri, re.IGNORECASE)
        ]
        text = "".join(pdf.pages)
        if re.search(r"127\.0\.0\.1|localhost", text, re.IGNORECASE):
            problems.append(f"{pdf.path.name}: a local address in its text")
    # The references' DOIs and the licence stay links: an empty list means a broken reader.
    assert links > 0, "no link annotation read in any PDF"
    assert not problems, "\n".join(problems[:20])


def test_interactive_figures_print_their_static_caption(
    site: Any, handouts: dict[str, Pdf], chapters: list[Chapter]
) -> None:
    """An interactive figure prints its note and the caption that describes it, not the
    caption of the drawing that only a browser with JavaScript shows."""

    def opening(span: Any) -> str:
        # The caption's words up to its first formula or link (pdftotext spaces math apart).
        words = "".join(c for c in span.children[:1] if isinstance(c, str))
        return flat(words)

    seen = 0
    problems = []
    for chapter in chapters:
        for figure in site.page(chapter.name).article.find_all("figure"):
            if "interactive-figure" not in figure.classes():
                continue
            seen += 1
            static = figure.find_all("span", "ix-caption-static")
            live = figure.find_all("span", "ix-caption-live")
            if not static or not live:
                problems.append(f"{chapter.name}#{figure.attrs.get('id')}: not two captions")
                continue
            printed = flat("".join(handouts[chapter.name].pages))
            if opening(static[0]) not in printed:
                problems.append(f"{chapter.name}: {opening(static[0])!r} is not printed")
            if opening(live[0]) in printed:
                problems.append(f"{chapter.name}: the on-screen caption is printed")
    assert seen >= 2, "no interactive figure found"
    assert not problems, "\n".join(problems)
