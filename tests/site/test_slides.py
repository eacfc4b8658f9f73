"""The lectures' slide decks (``slides/PLAN-lecture-N.html``, written by the slides hook).

* There is a deck for every lecture of every plan of ``docs/data/teaching.yml``, and the
  teaching page links each lecture's deck.
* Every equation on a slide shows the number it has on its page and links to its anchor
  there; every section title links to its heading; every figure shows the SVG of each
  palette and links to the page's figure of the same number.
* A deck shows what the pages mark for slides (``<!-- slide -->`` before an equation or a
  figure, read here from ``docs/*.md`` on its own) in the sections its lecture teaches, in
  the lecture's order, and nothing else; every chapter a lecture teaches links that
  lecture's deck under its title.
* One deck, opened from the file system in Chromium at 1280 x 720 in both palettes: reveal.js
  starts, every slide is counted, no request leaves the machine and no error is logged.
* Several decks on a 390 px phone, both palettes: the scroll view, with text and equations
  at a size a phone can read (the 16:9 slide scaled to the phone's width was a third of it).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from helpers import deck_pages

DECKS = deck_pages()
ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
PLANS = yaml.safe_load((DOCS / "data" / "teaching.yml").read_text(encoding="utf-8"))["plans"]
MARKED_RE = re.compile(
    r"^[ \t]*<!-- slide -->\n\s*(?:\$\$(?:(?!\$\$).)*?\\label\{(eq:[^}]+)\}|<figure[^>]*id=\"(fig-[^\"]+)\")",
    re.MULTILINE | re.DOTALL,
)


def marked_by_section(page: str) -> dict[str, list[str]]:
    """What a page marks for slides, by the text of its section heading (``## ...``)."""
    text = (DOCS / page).read_text(encoding="utf-8")
    text = re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
    out: dict[str, list[str]] = {}
    heads = list(re.finditer(r"^## (.*?)(?:[ \t]*\{[^}]*\})?[ \t]*$", text, re.MULTILINE))
    for i, head in enumerate(heads):
        body = text[head.end() : heads[i + 1].start() if i + 1 < len(heads) else None]
        found = [eq or fig for eq, fig in MARKED_RE.findall(body)]
        out[" ".join(head.group(1).split())] = found
    return out


def test_every_lecture_has_a_deck_linked_from_the_teaching_page(site: Any) -> None:
    assert len(DECKS) >= 9
    links = {
        site.resolve("teaching.html", a.attrs["href"])[0]
        for a in site.page("teaching.html").article.find_all("a")
        if "slides/" in a.attrs.get("href", "") and a.attrs["href"].endswith(".html")
    }
    assert links == set(DECKS)


def test_slide_equations_show_and_link_the_page_numbers(site: Any) -> None:
    checked = 0
    for deck in DECKS:
        root = site.page(deck).root
        for box in root.find_all("div", "slide-equation"):
            math = box.find_all("div", "deck-equation")[0]
            anchor, number = math.attrs["data-source"], math.attrs["data-number"]
            assert f"({number})" in " ".join(math.text().split()), (deck, anchor)
            link = box.find_all("a", "slide-eqref")[0]
            target, fragment = site.resolve(deck, link.attrs["href"])
            assert fragment == anchor, (deck, link.attrs["href"])
            original = site.page(target).ids.get(anchor)
            assert original is not None, (deck, target, anchor)
            assert original.attrs.get("data-number") == number, (deck, anchor)
            assert link.text().startswith(f"({number})")
            checked += 1
        for link in root.find_all("a", "slide-source"):
            target, fragment = site.resolve(deck, link.attrs["href"])
            heading = site.page(target).ids[fragment]
            assert heading.tag == "h2", (deck, fragment)
            assert " ".join(heading.text().split()).startswith(link.text().strip())
    assert checked >= 100, checked


def test_slide_figures_show_both_palettes_and_link_the_page(site: Any) -> None:
    checked = 0
    for deck in DECKS:
        for figure in site.page(deck).root.find_all("figure", "deck-figure"):
            link = figure.find_all("a", "slide-figref")[0]
            target, fragment = site.resolve(deck, link.attrs["href"])
            original = site.page(target).ids[fragment]
            number = figure.attrs["data-number"]
            assert f"Figure {number}:" in " ".join(original.text().split()), (deck, fragment)
            sources = [s.attrs["srcset"] for s in figure.find_all("source")]
            image = figure.find_all("img")[0]
            assert sources == [image.attrs["src"].replace(".svg", "-dark.svg")], (deck, sources)
            assert image.attrs.get("alt"), (deck, fragment)
            checked += 1
    assert checked >= 5, checked


def test_decks_show_what_the_pages_mark_and_nothing_else(site: Any) -> None:
    total = 0
    for plan in PLANS:
        for index, lecture in enumerate(plan["lectures"], start=1):
            deck = f"slides/{plan['id']}-lecture-{index}.html"
            expected = [
                item
                for part in lecture["parts"]
                if "page" in part
                for item in marked_by_section(part["page"])[" ".join(part["section"].split())]
            ]
            shown = []
            for section in site.page(deck).root.find_all("section"):
                for math in section.find_all("div", "deck-equation"):
                    shown.append("eq:" + math.attrs["data-source"].removeprefix("eq-"))
                for link in section.find_all("a", "slide-figref"):
                    shown.append(site.resolve(deck, link.attrs["href"])[1])
            assert shown == expected, deck
            total += len(shown)
    assert total >= 60, total


def test_each_chapter_taught_links_its_lectures_decks(site: Any) -> None:
    chapters: dict[str, list[str]] = {}
    for plan in PLANS:
        for index, lecture in enumerate(plan["lectures"], start=1):
            for part in lecture["parts"]:
                if "page" in part:
                    decks = chapters.setdefault(part["page"].replace(".md", ".html"), [])
                    deck = f"slides/{plan['id']}-lecture-{index}.html"
                    if deck not in decks:
                        decks.append(deck)
    assert len(chapters) >= 10
    for page, decks in chapters.items():
        article = site.page(page).article
        lines = article.find_all("p", "chapter-slides")
        assert len(lines) == 1, page
        links = [
            site.resolve(page, a.attrs["href"])[0] for a in lines[0].find_all("a", "deck-link")
        ]
        assert links == decks, page
        # Under the title, after the chapter's other lines (its notebook, its PDFs).
        h1 = article.find_all("h1")[0]
        siblings = [c for c in h1.parent.children if not isinstance(c, str)]
        between = siblings[siblings.index(h1) + 1 : siblings.index(lines[0])]
        kinds = [e.classes() for e in between]
        assert all({"chapter-notebook", "chapter-pdf"} & set(k) for k in kinds), (page, kinds)
    # A page no lecture teaches has no such line.
    assert site.page("cite.html").article.find_all("p", "chapter-slides") == []


@pytest.mark.parametrize("palette", ["light", "dark"])
def test_a_deck_runs_offline_from_the_file_system(
    browser: Any, site_dir: Path, palette: str
) -> None:
    deck = "slides/module-lecture-4.html"
    context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=palette)
    try:
        page = context.new_page()
        requests: list[str] = []
        errors: list[str] = []
        page.on("request", lambda r: requests.append(r.url))
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto((site_dir / deck).as_uri())
        page.wait_for_function("window.Reveal && Reveal.isReady()")
        sections = len(site_dir.joinpath(deck).read_text("utf-8").split("<section>")) - 1
        assert page.evaluate("Reveal.getTotalSlides()") == sections
        background = page.evaluate(
            "getComputedStyle(document.querySelector('.reveal-viewport') || document.body)"
            ".backgroundColor"
        )
        dark = background not in ("rgb(255, 255, 255)", "rgba(0, 0, 0, 0)")
        assert dark == (palette == "dark"), background
        page.evaluate("Reveal.slide(3)")
        page.wait_for_function("Reveal.getIndices().h === 3")
        shots = os.environ.get("RODRIGUES_SCREENSHOTS")
        if shots:
            page.screenshot(path=str(Path(shots) / f"deck-module-4-{palette}.png"))
        assert [r for r in requests if not r.startswith("file:")] == []
        assert errors == []
    finally:
        context.close()


@pytest.mark.parametrize("palette", ["light", "dark"])
@pytest.mark.parametrize(
    "deck", ["slides/module-lecture-3.html", "slides/numerics-lecture-1.html"]
)
def test_a_deck_reads_on_a_390_px_phone(
    browser: Any, site_dir: Path, deck: str, palette: str
) -> None:
    context = browser.new_context(
        viewport={"width": 390, "height": 844},
        color_scheme=palette,
        is_mobile=True,
        has_touch=True,
        device_scale_factor=2,
    )
    try:
        page = context.new_page()
        page.goto((site_dir / deck).as_uri())
        page.wait_for_function("window.Reveal && Reveal.isReady()")
        assert page.evaluate("Reveal.isScrollView()")
        # The size text is shown at: its CSS size times reveal.js's scale. 16 px is the
        # size of the site's own body text on a phone.
        sizes = page.evaluate(
            """() => [...document.querySelectorAll('.reveal .slides section p, '
                + '.reveal .slides section li')].filter((e) => !e.closest('.deck-live'))
                .map((e) => parseFloat(getComputedStyle(e).fontSize) * Reveal.getScale())"""
        )
        assert sizes
        assert min(sizes) >= 16, sizes
        # An interactive figure's text is the body text's size, as on the page, and its
        # stylesheet's smaller parts (the notes, 0.85 of it; the key, 0.9) in proportion.
        live = page.evaluate(
            """() => [...document.querySelectorAll('.reveal .deck-live')].map((f) =>
                [f, ...f.querySelectorAll('p, li, label, dd')].map((e) =>
                    parseFloat(getComputedStyle(e).fontSize) * Reveal.getScale()))"""
        )
        for figure in live:
            assert figure[0] >= 16, figure
            assert min(figure) >= 0.85 * 16, figure
        # Every equation fits the slide's width; only one that would be shrunk below half
        # its size scrolls sideways inside it instead.
        overflow = page.evaluate(
            """() => [...document.querySelectorAll('.reveal .katex-display')]
                .filter((d) => d.scrollWidth > d.clientWidth + 1
                    && !(getComputedStyle(d).overflowX === 'auto'
                         && parseFloat(d.style.fontSize) <= 0.5))
                .map((d) => d.closest('.slide-equation').textContent.slice(0, 40))"""
        )
        assert overflow == []
        shots = os.environ.get("RODRIGUES_SCREENSHOTS")
        if shots:
            name = Path(deck).stem
            page.screenshot(path=str(Path(shots) / f"deck-{name}-390-{palette}.png"))
    finally:
        context.close()
