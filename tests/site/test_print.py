"""The print version: print_page.html (print-site plugin) and the PDF printed from it.

The print page must hold every page of the nav in nav order, each with its math rendered,
its equations numbered as on the page itself, its figures, and equation references that
resolve inside the print page (print-site rewrites links ``page.html#id`` to ``#page-id``).
The PDF is printed by ``scripts/print_pdf.py`` (what ``make pdf`` runs); its text must carry
the chapter titles and the equation numbers.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from helpers import load_script

ROOT = Path(__file__).resolve().parents[2]
PRINT_PAGE = "print_page.html"
#: The PDF's page count must lie in this range. Measured: 125 A4 pages on 2026-12-14 for the
#: twelve chapters, the API reference, cite and changelog. A range this wide still catches a
#: print page that lost its chapters (a few pages) or that repeats them (hundreds more).
PDF_PAGES = (60, 400)


def page_key(name: str) -> str:
    """The id print-site gives a page's section: its URL without .html, / as -."""
    key = name.lower().removesuffix(".html").replace("/", "-").strip("-")
    return key or "index"


def sections(site: Any) -> dict[str, Any]:
    """print-site's per-page <section class="print-page" id=KEY>, by KEY, in document order."""
    root = site.page(PRINT_PAGE).root
    return {
        s.attrs["id"]: s
        for s in root.iter()
        if s.tag == "section" and "print-page" in s.classes() and "id" in s.attrs
    }


def content_pages(site: Any, nav_order: list[str]) -> list[str]:
    return [name for name in nav_order if name != PRINT_PAGE]


def test_print_page_has_every_page_in_nav_order(site: Any, nav_order: list[str]) -> None:
    found = [key for key in sections(site) if not key.startswith("section-")]
    expected = [page_key(name) for name in content_pages(site, nav_order)]
    missing = [k for k in expected if k not in found]
    assert not missing, f"{PRINT_PAGE} lacks the pages {missing}"
    order = [k for k in found if k in expected]
    assert order == expected, f"{PRINT_PAGE} has the pages in the order {order}, not {expected}"


def test_print_page_math_and_numbers_match_the_pages(site: Any, nav_order: list[str]) -> None:
    by_key = sections(site)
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
                f"{left[0].text().strip()[:60]!r}; the math hook's on_page_content must run "
                "before print-site's (give it @event_priority(50) in scripts/hooks/katex.py)"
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


def test_print_page_equation_links_resolve_inside_it(site: Any) -> None:
    page = site.page(PRINT_PAGE)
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
                f" (the equation is there as id {plain!r}: print-site prefixes only h1-h6/li/sup "
                "ids, not the equation's <div>)"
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
# The PDF


def load_print_pdf() -> Any:
    return load_script(ROOT / "scripts" / "print_pdf.py", "print_pdf")


@pytest.fixture(scope="module")
def pdf(site_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    output = tmp_path_factory.mktemp("pdf") / "rodrigues.pdf"
    module = load_print_pdf()
    try:
        return Path(module.print_pdf(site_dir, output))
    except module.PrintError as error:
        pytest.fail(f"scripts/print_pdf.py failed: {error}", pytrace=False)


def poppler(tool: str, *args: str) -> str:
    if shutil.which(tool) is None:
        pytest.fail(f"{tool} is missing: `make browser` installs poppler-utils", pytrace=False)
    proc = subprocess.run([tool, *args], capture_output=True, text=True, check=False, timeout=120)
    assert proc.returncode == 0, f"{tool} failed: {proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def pdf_text(pdf: Path) -> str:
    return poppler("pdftotext", "-enc", "UTF-8", str(pdf), "-")


def test_pdf_page_count(pdf: Path) -> None:
    info = poppler("pdfinfo", str(pdf))
    match = re.search(r"^Pages:\s+(\d+)", info, re.MULTILINE)
    assert match, f"pdfinfo printed no page count:\n{info}"
    pages = int(match.group(1))
    low, high = PDF_PAGES
    assert low <= pages <= high, f"{pdf.name} has {pages} pages, expected {low} to {high}"


def test_pdf_has_chapter_titles(pdf_text: str, site: Any, nav_order: list[str]) -> None:
    flat = " ".join(pdf_text.split())
    missing = []
    for name in content_pages(site, nav_order):
        h1 = site.page(name).article.find_all("h1")
        if not h1:
            continue
        title = " ".join(
            "".join(
                c if isinstance(c, str) else ("" if "headerlink" in c.classes() else c.text())
                for c in h1[0].children
            ).split()
        )
        if title not in flat:
            missing.append(f"{name}: {title!r}")
    assert not missing, "chapter titles missing from the PDF text:\n" + "\n".join(missing)


def test_pdf_has_equation_numbers_and_no_tex(pdf_text: str, site: Any) -> None:
    numbers = [
        e.attrs["data-number"]
        for e in site.page(PRINT_PAGE).root.iter()
        if "equation" in e.classes() and "data-number" in e.attrs
    ]
    assert numbers, f"{PRINT_PAGE} has no numbered equation"
    flat = re.sub(r"\s+", "", pdf_text)
    missing = [n for n in numbers if f"({n})" not in flat]
    assert not missing, f"equation numbers missing from the PDF text: {missing}"
    leftovers = re.findall(r"\\(?:label|eqref|restate|cross|begin)\{[^}]*\}", pdf_text)
    assert not leftovers, f"TeX source printed in the PDF: {sorted(set(leftovers))[:10]}"
