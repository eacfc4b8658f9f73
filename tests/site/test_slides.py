"""The lectures' slide decks (``slides/PLAN-lecture-N.html``, written by the slides hook).

* There is a deck for every lecture of every plan of ``docs/data/teaching.yml``, and the
  teaching page links each lecture's deck.
* Every equation on a slide shows the number it has on its page and links to its anchor
  there; every section title links to its heading; every figure shows the SVG of each
  palette and links to the page's figure of the same number.
* One deck, opened from the file system in Chromium at 1280 x 720 in both palettes: reveal.js
  starts, every slide is counted, no request leaves the machine and no error is logged.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

from helpers import deck_pages

DECKS = deck_pages()


def test_every_lecture_has_a_deck_linked_from_the_teaching_page(site: Any) -> None:
    assert len(DECKS) >= 9
    links = {
        site.resolve("teaching.html", a.attrs["href"])[0]
        for a in site.page("teaching.html").article.find_all("a")
        if "slides/" in a.attrs.get("href", "")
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
