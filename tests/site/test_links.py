"""The built HTML, read without a browser: links, anchors, equation references and numbers.

Every internal link and every ``#anchor`` of every page must land on an existing file and an
existing id; every resource a page loads must come from the site itself; every equation
reference must show the number of the equation it points at; equation numbers run
``chapter.1, chapter.2, ...`` in page order and labels are unique across the site.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

DOCS = Path(__file__).resolve().parents[2] / "docs"
PRINT_PAGE = "print_page.html"
NOT_FOUND = "404.html"

#: (tag, attribute) pairs that make the browser fetch something when the page loads.
RESOURCE_ATTRS = {
    ("img", "src"),
    ("script", "src"),
    ("source", "src"),
    ("iframe", "src"),
    ("embed", "src"),
    ("object", "data"),
    ("video", "src"),
    ("audio", "src"),
    ("video", "poster"),
    ("input", "src"),
}
#: <link rel=...> values that load something; canonical/alternate/next/prev only name URLs.
LOADING_RELS = {"stylesheet", "icon", "shortcut", "preload", "modulepreload", "manifest",
                "prefetch", "apple-touch-icon", "mask-icon"}  # fmt: skip


def listing(items: list[str], limit: int = 20) -> str:
    lines = [f"  {item}" for item in items[:limit]]
    if len(items) > limit:
        lines.append(f"  ... and {len(items) - limit} more")
    return "\n".join(lines)


def test_every_page_was_built(site: Any, expected_pages: list[str]) -> None:
    built = set(site.names())
    missing = sorted(set(expected_pages) - built)
    extra = sorted(built - set(expected_pages))
    assert not missing, f"pages not built: {missing}"
    assert not extra, f"pages built from nothing in docs/ (a plugin?): {extra}"


def references(page: Any) -> list[tuple[str, str, str, bool]]:
    """(tag, attribute, url, loads-on-page-load) for every URL in a page."""
    found = []
    for e in page.root.iter():
        if e.tag == "a" and "href" in e.attrs:
            found.append(("a", "href", e.attrs["href"], False))
        elif e.tag == "link" and "href" in e.attrs:
            rels = set(e.attrs.get("rel", "").lower().split())
            found.append(("link", "href", e.attrs["href"], bool(rels & LOADING_RELS)))
        for tag, attr in RESOURCE_ATTRS:
            if e.tag == tag and attr in e.attrs:
                found.append((tag, attr, e.attrs[attr], True))
        if e.tag in ("img", "source") and "srcset" in e.attrs:
            for candidate in e.attrs["srcset"].split(","):
                if candidate.strip():
                    found.append((e.tag, "srcset", candidate.split()[0], True))
    return found


def test_links_and_anchors_resolve(site: Any, page: str) -> None:
    html_page = site.page(page)
    problems = []
    for tag, attr, url, loads in references(html_page):
        if url.startswith(("mailto:", "tel:", "javascript:", "data:", "blob:")):
            if url.startswith("javascript:"):
                problems.append(f"<{tag} {attr}={url!r}>: javascript: URL")
            continue
        target, fragment = site.resolve(page, url)
        if target is None:
            if loads:
                problems.append(f"<{tag} {attr}={url!r}> loads from outside the site")
            continue
        if page == NOT_FOUND and url.startswith("/"):
            # Material's 404 page is written with root-absolute URLs on purpose.
            target = target.lstrip("/")
        file = site.path / target
        if not file.is_file():
            problems.append(f"<{tag} {attr}={url!r}>: {target} does not exist")
            continue
        if fragment and target.endswith(".html"):
            ids = site.page(target).ids
            if fragment not in ids:
                problems.append(f"<{tag} {attr}={url!r}>: no id {fragment!r} in {target}")
    assert not problems, f"{page}: broken links:\n{listing(problems)}"


def test_ids_are_unique(site: Any, page: str) -> None:
    duplicates = site.page(page).duplicate_ids
    assert not duplicates, f"{page}: ids used more than once: {', '.join(duplicates)}"


def equation_refs(page: Any) -> list[Any]:
    return [e for e in page.root.iter() if e.tag == "a" and "eqref" in e.classes()]


def test_equation_references_show_the_target_number(site: Any, page: str) -> None:
    html_page = site.page(page)
    problems = []
    for missing in html_page.root.find_all(cls="eqref-missing"):
        problems.append(f"line {missing.line}: unresolved equation reference {missing.text()!r}")
    for ref in equation_refs(html_page):
        href = ref.attrs.get("href", "")
        label = ref.attrs.get("data-label", "?")
        shown = ref.text().strip()
        target, fragment = site.resolve(page, href)
        where = f"line {ref.line}: \\eqref{{{label}}} -> {href!r}"
        if target is None or not (site.path / target).is_file() or not fragment:
            problems.append(f"{where}: points at no page of the site")
            continue
        equation = site.page(target).ids.get(fragment)
        if equation is None:
            problems.append(f"{where}: {target} has no element with id {fragment!r}")
            continue
        number = equation.attrs.get("data-number")
        if "equation" not in equation.classes() or number is None:
            problems.append(f"{where}: the target <{equation.tag}> is not a numbered equation")
            continue
        if shown != f"({number})":
            problems.append(f"{where}: shows {shown!r} but the equation is ({number})")
        if equation.attrs.get("data-label") != label:
            problems.append(
                f"{where}: lands on {equation.attrs.get('data-label')!r}, not on {label!r}"
            )
    assert not problems, f"{page}: equation references:\n{listing(problems)}"


def chapter_of(page: Any) -> str | None:
    for h1 in page.article.find_all("h1"):
        for span in h1.find_all("span", "chapter-number"):
            return span.text().strip()
    return None


def numbered_equations(root: Any) -> list[Any]:
    return [e for e in root.iter() if "equation" in e.classes() and "data-number" in e.attrs]


def books() -> dict[str, str]:
    """The solutions books (``solutions_of:`` in the front matter), to their pages, as HTML."""
    found = {}
    for path in DOCS.rglob("*.md"):
        text = path.read_text(encoding="utf-8")
        meta = yaml.safe_load(text[4 : text.index("\n---", 4)]) if text.startswith("---\n") else {}
        if isinstance(meta, dict) and meta.get("solutions_of"):
            name = path.relative_to(DOCS).with_suffix(".html").as_posix()
            found[name] = str(meta["solutions_of"]).removesuffix(".md") + ".html"
    return found


def test_equation_numbers_run_in_order(site: Any) -> None:
    """A solutions book shows the displays of its exercises page's solutions: the two pages
    together number them ``chapter.1, chapter.2, ...``, each page in increasing order."""
    problems = []
    book_of = books()
    by_chapter: dict[str, list[str]] = {}
    for name in site.names():
        if name in (PRINT_PAGE, NOT_FOUND):
            continue
        html_page = site.page(name)
        equations = numbered_equations(html_page.article)
        if not equations:
            continue
        chapter = chapter_of(site.page(book_of[name]) if name in book_of else html_page)
        if chapter is None:
            problems.append(f"{name}: numbered equations on a page without a chapter number")
            continue
        numbers = [e.attrs["data-number"] for e in equations]
        by_chapter.setdefault(chapter, []).extend(numbers)
        order = sorted(numbers, key=lambda n: [int(p) if p.isdigit() else p for p in n.split(".")])
        if numbers != order or any(not n.startswith(f"{chapter}.") for n in numbers):
            problems.append(f"{name} (chapter {chapter}): numbers {numbers} out of order")
        for e in equations:
            anchor = "eq-" + e.attrs.get("data-label", "").removeprefix("eq:").replace(":", "-")
            if e.attrs.get("id") != anchor:
                problems.append(
                    f"{name}: equation ({e.attrs['data-number']}) has id {e.attrs.get('id')!r}, "
                    f"expected {anchor!r} from its label"
                )
    for chapter, numbers in by_chapter.items():
        expected = [f"{chapter}.{i}" for i in range(1, len(numbers) + 1)]
        if sorted(numbers, key=lambda n: int(n.split(".")[-1])) != expected:
            problems.append(f"chapter {chapter}: numbers {numbers}, expected {expected}")
    assert not problems, "\n".join(problems)


def test_equation_labels_unique_across_site(site: Any) -> None:
    seen: dict[str, str] = {}
    duplicates = []
    for name in site.names():
        if name in (PRINT_PAGE, NOT_FOUND):
            continue
        for e in numbered_equations(site.page(name).article):
            label = e.attrs.get("data-label", "")
            if label in seen:
                duplicates.append(f"{label}: in {seen[label]} and {name}")
            seen[label] = name
    assert seen, "the site has no numbered equation at all"
    assert not duplicates, "labels defined twice:\n" + listing(duplicates)


def test_chapter_numbers_follow_nav(site: Any, nav_order: list[str]) -> None:
    """H1 chapter numbers are 1, 2, 3, ... over the numbered pages in nav order, then A, B, ...

    Appendices (front matter ``chapter: A``) come after every numbered chapter, so that adding
    one renumbers no chapter.
    """
    numbers = []
    for name in nav_order:
        chapter = chapter_of(site.page(name))
        if chapter is not None:
            numbers.append((name, chapter))
    assert numbers, "no page carries a chapter number"
    chapters = [n for _, n in numbers if n.isdigit()]
    appendices = len(numbers) - len(chapters)
    expected = [str(i) for i in range(1, len(chapters) + 1)]
    expected += [chr(ord("A") + i) for i in range(appendices)]
    assert [n for _, n in numbers] == expected, f"chapters in nav order: {numbers}"


def heading_text(element: Any) -> str:
    """An element's text without the heading's permalink, spaces squashed."""
    parts = [
        c if isinstance(c, str) else heading_text(c)
        for c in element.children
        if isinstance(c, str) or "headerlink" not in c.classes()
    ]
    return " ".join("".join(parts).split())


def test_sidebar_titles_carry_the_chapter_numbers(site: Any, nav_order: list[str]) -> None:
    """Every numbered page is listed in the sidebar as its H1 reads, number included, on every
    page, and the browser's title says the same; unnumbered pages (the home page aside) come
    after every numbered chapter and appendix."""
    # The numbered pages' H1s, number first ("8 Convergence").
    h1 = {
        name: heading_text(site.page(name).article.find_all("h1")[0])
        for name in nav_order
        if chapter_of(site.page(name)) is not None
    }
    problems = []
    for name in nav_order:
        page = site.page(name)
        sidebar = page.root.find_all("nav", "md-nav--primary")[0]
        for link in sidebar.find_all("a", "md-nav__link"):
            target = link.attrs.get("href", "").split("#")[0]
            shown = " ".join(link.text().split())
            if "#" in link.attrs.get("href", "") or not target:
                continue
            listed = site.resolve(name, target)[0]
            if listed in h1 and shown != h1[listed]:
                problems.append(
                    f"{name}: the sidebar lists {listed} as {shown!r}, not {h1[listed]!r}"
                )
        title = " ".join(page.root.find_all("title")[0].text().split())
        if name in h1 and not title.startswith(h1[name] + " - "):
            problems.append(f"{name}: the browser's title {title!r} is not its H1 {h1[name]!r}")
    assert not problems, "\n".join(problems[:20])
    numbered = [name in h1 for name in nav_order]
    last_numbered = max(i for i, n in enumerate(numbered) if n)
    early = [name for i, name in enumerate(nav_order[1:last_numbered], start=1) if not numbered[i]]
    assert not early, f"unnumbered pages among the numbered chapters: {early}"
