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
* A marked interactive figure has a slide of its own in each deck that teaches its section,
  loading the scripts its page loads, and, for print, the static figures its page's printed
  caption names with that caption. In Chromium over file://, both palettes, an arrow key on
  its angle slider changes the drawing and not the slide; the ``?print-pdf`` layout hides it
  and shows the static figures, loaded, on one page.
* Turning a phone from upright to landscape and back re-lays the deck out without a reload,
  and the interactive figure still answers its controls after it.
* No slide and no speaker note says where on a page something is ("above", "below", "on the
  left", "this page", "the note"): a slide shows no page around it.
* On a 390 px phone the title slide is a cover: its text is centred in its page, which no
  empty band of more than a third of it crosses (top-aligned, three quarters were empty).
* Every text of every deck, equation numbers and links included, in both palettes, has the
  site's 4.5:1 contrast (3:1 if large) against what is behind it, from the computed colours.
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


def open_deck(context: Any, path: Path) -> tuple[Any, list[str], list[str]]:
    """A deck opened from the file system once reveal.js is ready, with the list of every
    request it makes and of the errors it logs."""
    page = context.new_page()
    requests: list[str] = []
    errors: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(path.as_uri())
    page.wait_for_function("window.Reveal && Reveal.isReady()")
    return page, requests, errors


@pytest.mark.parametrize("palette", ["light", "dark"])
def test_a_deck_runs_offline_from_the_file_system(
    browser: Any, site_dir: Path, palette: str
) -> None:
    deck = "slides/module-lecture-4.html"
    context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=palette)
    try:
        page, requests, errors = open_deck(context, site_dir / deck)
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


def interactive_marks(site: Any) -> dict[str, list[tuple[str, str]]]:
    """For each deck, the interactive figures its lecture's sections mark, in order:
    (page, figure id), read from the pages' Markdown and their built HTML."""
    out: dict[str, list[tuple[str, str]]] = {}
    for plan in PLANS:
        for index, lecture in enumerate(plan["lectures"], start=1):
            found = []
            for part in lecture["parts"]:
                if "page" not in part:
                    continue
                page = part["page"].replace(".md", ".html")
                ids = site.page(page).ids
                for item in marked_by_section(part["page"])[" ".join(part["section"].split())]:
                    if item in ids and "data-interactive" in ids[item].attrs:
                        found.append((page, item))
            out[f"slides/{plan['id']}-lecture-{index}.html"] = found
    return out


def test_interactive_figures_have_slides_with_their_scripts_and_print_counterparts(
    site: Any,
) -> None:
    marks = interactive_marks(site)
    kinds = set()
    for deck, expected in marks.items():
        root = site.page(deck).root
        live = [f for box in root.find_all("div", "deck-live") for f in box.find_all("figure")]
        assert [f.attrs["id"] for f in live] == [anchor for _, anchor in expected], deck
        loaded = [
            site.resolve(deck, s.attrs["src"])[0]
            for s in root.find_all("script")
            if "src" in s.attrs
        ]
        for figure, (page, anchor) in zip(live, expected, strict=True):
            original = site.page(page).ids[anchor]
            kinds.add(original.attrs["data-interactive"])
            assert figure.attrs["data-interactive"] == original.attrs["data-interactive"]
            # The deck loads what the page loads for its interactive figures, in its order.
            wanted = [
                site.resolve(page, s.attrs["src"])[0]
                for s in site.page(page).root.find_all("script")
                if "javascripts/interactive/" in s.attrs.get("src", "")
            ]
            assert wanted, page
            assert [s for s in loaded if s in wanted] == wanted, (deck, loaded)
            # In print: the static figures that the caption the page prints names.
            slide = next(a for a in figure.ancestors() if a.tag == "section")
            static = slide.find_all("figure", "deck-static")[0]
            caption = original.find_all("span", "ix-caption-static")[0]
            named = [site.resolve(page, a.attrs["href"]) for a in caption.find_all("a", "figref")]
            images = []
            for target, fragment in dict.fromkeys(named):
                img = site.page(target).ids[fragment].find_all("img")[0]
                images.append(site.resolve(target, img.attrs["data-src-light"])[0])
            shown = [site.resolve(deck, i.attrs["src"])[0] for i in static.find_all("img")]
            assert shown == images, (deck, anchor)
            assert all(site.path.joinpath(image).is_file() for image in shown)
            words = " ".join(caption.text().split())
            assert words in " ".join(static.find_all("figcaption")[0].text().split())
    assert kinds == {"partial-sums", "geometry"}, kinds
    assert sum(len(found) for found in marks.values()) >= 4


def drawing(page: Any) -> str:
    return str(page.evaluate(
        "[...document.querySelectorAll('.deck-live svg')].map((s) => s.innerHTML).join('')"
    ))  # fmt: skip


def drive_the_angle(page: Any) -> None:
    """Press the right arrow on the figure's angle slider: the drawing changes, and the slide
    does not (the key is the slider's, not reveal.js's)."""
    before = drawing(page)
    where = page.evaluate("JSON.stringify(Reveal.getIndices())")
    angle = page.locator(".deck-live .ix-control", has_text="Angle").first
    angle.locator("input[type=range]").focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(
        "(before) => [...document.querySelectorAll('.deck-live svg')]"
        ".map((s) => s.innerHTML).join('') !== before",
        arg=before,
    )
    assert drawing(page) != before
    assert page.evaluate("JSON.stringify(Reveal.getIndices())") == where


def show_the_interactive_slide(page: Any) -> None:
    page.evaluate(
        "() => { const s = document.querySelector('.deck-live').closest('section');"
        " const i = Reveal.getIndices(s); Reveal.slide(i.h, i.v); }"
    )
    page.wait_for_function(
        "document.querySelector('.deck-live').closest('section').classList.contains('present')"
    )


@pytest.mark.parametrize("palette", ["light", "dark"])
@pytest.mark.parametrize("deck", ["slides/module-lecture-4.html", "slides/module-lecture-5.html"])
def test_an_interactive_slide_is_driven_in_the_deck(
    browser: Any, site_dir: Path, deck: str, palette: str
) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=palette)
    try:
        page, requests, errors = open_deck(context, site_dir / deck)
        page.wait_for_function("document.querySelector('.deck-live figure[data-ready]')")
        show_the_interactive_slide(page)
        assert page.locator(".deck-live .ix-body").is_visible()
        assert not page.locator(".deck-static").is_visible()
        # The figure's colours are its palette's (interactive.css's variables), as on the site.
        ink = page.evaluate(
            "getComputedStyle(document.querySelector('.deck-live figure'))"
            ".getPropertyValue('--ix-ink').trim()"
        )
        assert ink == ("#ababab" if palette == "dark" else "#595959"), ink
        drive_the_angle(page)
        shots = os.environ.get("RODRIGUES_SCREENSHOTS")
        if shots:
            name = f"deck-{Path(deck).stem}-interactive-{palette}.png"
            page.screenshot(path=str(Path(shots) / name))
        assert [r for r in requests if not r.startswith("file:")] == []
        assert errors == []
    finally:
        context.close()


@pytest.mark.parametrize("deck", ["slides/module-lecture-4.html", "slides/module-lecture-5.html"])
def test_the_pdf_layout_prints_the_static_counterpart(
    browser: Any, site_dir: Path, deck: str
) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    try:
        page = context.new_page()
        page.emulate_media(media="print")
        page.goto((site_dir / deck).as_uri() + "?print-pdf")
        page.wait_for_function("document.documentElement.dataset.deckPrint === 'ready'")
        assert page.evaluate(
            "[...document.querySelectorAll('.deck-live')]"
            ".every((e) => getComputedStyle(e).display === 'none')"
        )
        images = page.locator(".deck-static img")
        assert images.count() >= 1
        for i in range(images.count()):
            image = images.nth(i)
            image.scroll_into_view_if_needed()
            assert image.is_visible()
            assert image.evaluate("(e) => e.complete && e.naturalWidth > 0")
        # The static slide keeps to its one 16:9 page.
        assert page.evaluate(
            "(() => { const s = document.querySelector('.deck-static').closest('.pdf-page');"
            " return s.scrollHeight <= s.clientHeight + 1; })()"
        )
    finally:
        context.close()


def test_turning_a_phone_relays_the_deck_out_without_a_reload(
    browser: Any, site_dir: Path
) -> None:
    context = browser.new_context(
        viewport={"width": 390, "height": 844}, is_mobile=True, has_touch=True
    )
    try:
        page = context.new_page()
        page.goto((site_dir / "slides/module-lecture-5.html").as_uri())
        page.wait_for_function("window.Reveal && Reveal.isReady()")
        page.evaluate("window.sameDocument = true")  # gone if the deck reloads
        assert page.evaluate("Reveal.isScrollView()")
        assert page.evaluate("Reveal.getConfig().width") == 480
        page.set_viewport_size({"width": 844, "height": 390})
        page.wait_for_function("!Reveal.isScrollView()")
        assert page.evaluate("Reveal.getConfig().width") == 1280
        assert not page.evaluate("document.documentElement.classList.contains('deck-narrow')")
        # The interactive figure, put back by reveal.js as it was, still answers its controls.
        page.wait_for_function("document.querySelector('.deck-live figure[data-ready]')")
        show_the_interactive_slide(page)
        drive_the_angle(page)
        page.set_viewport_size({"width": 390, "height": 844})
        page.wait_for_function("Reveal.isScrollView()")
        assert page.evaluate("Reveal.getConfig().width") == 480
        assert page.evaluate("document.documentElement.classList.contains('deck-narrow')")
        assert page.evaluate("window.sameDocument === true")
    finally:
        context.close()


#: Words that place something on a page: a slide has no page around it. "above" and "below"
#: before a number or a formula compare values; "on the left" after a formula multiplies.
POSITIONAL_RE = re.compile(
    r"\b(?:above|below)\b(?!\s*(?:MATH|[-\d]))|(?<!MATH )\b(?:on|to|at) the (?:left|right|top|bottom)\b"
    r"|\b(?:left|right):|\bthis page\b|\bthe note\b|\bshown here\b",
    re.IGNORECASE,
)


def slide_text(element: Any) -> str:
    """An element's text as a reader meets it, each formula one word (MATH)."""
    if "katex" in element.classes():
        return " MATH "
    return "".join(c if isinstance(c, str) else slide_text(c) for c in element.children)


def test_no_slide_says_where_on_a_page_something_is(site: Any) -> None:
    found = []
    for deck in DECKS:
        slides = site.page(deck).root.find_all("section")
        assert slides, deck
        for i, slide in enumerate(slides):
            text = " ".join(slide_text(slide).split())
            for match in POSITIONAL_RE.finditer(text):
                where = text[max(0, match.start() - 60) : match.end() + 30]
                found.append(f"{deck} slide {i}: ...{where}...")
    assert not found, "\n".join(found)


#: The cover's text boxes and the scroll view's page that holds it, on the phone.
COVER_JS = """() => {
  const cover = document.querySelector(".reveal .deck-cover")
    || document.querySelector(".reveal .scroll-page section");
  const page = cover.closest(".scroll-page").getBoundingClientRect();
  const boxes = [...cover.children].map((e) => e.getBoundingClientRect());
  return { top: page.top, bottom: page.bottom, first: Math.min(...boxes.map((b) => b.top)),
           last: Math.max(...boxes.map((b) => b.bottom)) };
}"""


@pytest.mark.parametrize("deck", DECKS, ids=[Path(d).stem for d in DECKS])
def test_the_title_slide_is_a_cover_on_a_phone(browser: Any, site_dir: Path, deck: str) -> None:
    context = browser.new_context(viewport={"width": 390, "height": 844}, is_mobile=True)
    try:
        page = context.new_page()
        page.goto((site_dir / deck).as_uri())
        page.wait_for_function("window.Reveal && Reveal.isReady() && Reveal.isScrollView()")
        box = page.evaluate(COVER_JS)
        height = box["bottom"] - box["top"]
        above, below = box["first"] - box["top"], box["bottom"] - box["last"]
        assert max(above, below) <= height / 3, (deck, box)
        assert abs(above - below) <= 0.1 * height, f"{deck}: not centred: {box}"
    finally:
        context.close()


# Every text a deck shows, on every slide in turn, with its contrast against what is behind
# it (WCAG 2's ratio from the computed colours, opacity and backgrounds) and the ratio it
# needs: 4.5, or 3 for large text (24 px, or 18.66 px bold, as shown). Returns the shortfalls.
CONTRAST_JS = """() => {
  const parse = (text) => {
    let m = /^rgba?\\(([\\d.]+),\\s*([\\d.]+),\\s*([\\d.]+)(?:,\\s*([\\d.]+))?\\)$/.exec(text);
    if (m) return [+m[1] / 255, +m[2] / 255, +m[3] / 255, m[4] === undefined ? 1 : +m[4]];
    m = /^color\\(srgb ([-\\d.e]+) ([-\\d.e]+) ([-\\d.e]+)(?: \\/ ([\\d.]+))?\\)$/.exec(text);
    if (m) return [+m[1], +m[2], +m[3], m[4] === undefined ? 1 : +m[4]];
    throw new Error(`a colour this check cannot read: ${text}`);
  };
  const over = (top, bottom) => {
    const a = top[3];
    return [0, 1, 2].map((i) => top[i] * a + bottom[i] * (1 - a)).concat([1]);
  };
  const luminance = (c) => {
    const lin = c.slice(0, 3).map((v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4));
    return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2];
  };
  const ratio = (a, b) => {
    const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x);
    return (hi + 0.05) / (lo + 0.05);
  };
  const viewport = document.querySelector(".reveal-viewport") || document.body;
  const base = over(parse(getComputedStyle(viewport).backgroundColor), [1, 1, 1, 1]);
  const behind = (element) => {
    const layers = [];
    for (let e = element; e && e !== viewport; e = e.parentElement) {
      const c = parse(getComputedStyle(e).backgroundColor);
      if (c[3] > 0) layers.push(c);
      if (c[3] === 1) break;
    }
    return layers.reverse().reduce((bottom, top) => over(top, bottom), base);
  };
  const opacity = (element) => {
    let o = 1;
    for (let e = element; e && e !== viewport; e = e.parentElement) {
      o *= parseFloat(getComputedStyle(e).opacity);
    }
    return o;
  };
  const scale = Reveal.getScale();
  const short = [];
  let checked = 0;
  Reveal.configure({ transition: "none", backgroundTransition: "none" });
  for (let i = 0; i < Reveal.getTotalSlides(); i++) {
    Reveal.slide(i);
    const slide = document.querySelector(".reveal .slides > section.present");
    const walker = document.createTreeWalker(slide, NodeFilter.SHOW_TEXT);
    const seen = new Set();
    for (let node = walker.nextNode(); node; node = walker.nextNode()) {
      // KaTeX's glyphs take the colour of their formula, or of its number (.tag)
      const inMath = node.parentElement.closest(".katex");
      const element = inMath ? node.parentElement.closest(".tag") || inMath : node.parentElement;
      if (!node.data.trim() || seen.has(element)) continue;
      seen.add(element);
      if (element.closest("aside.notes, .katex-mathml, script, style, .deck-static")) continue;
      const box = element.getBoundingClientRect();
      const style = getComputedStyle(element);
      if (box.width === 0 || style.visibility === "hidden") continue;
      const svg = element instanceof SVGElement;
      const colour = parse(svg ? style.fill : style.color);
      const fg = [...colour.slice(0, 3), colour[3] * opacity(element)];
      const bg = behind(element);
      const got = ratio(over(fg, bg), bg);
      const size = parseFloat(style.fontSize) * scale;
      const large = size >= 24 || (size >= 18.66 && parseInt(style.fontWeight, 10) >= 700);
      const need = large ? 3 : 4.5;
      checked += 1;
      if (got < need) {
        short.push({
          slide: i,
          text: node.data.trim().slice(0, 40),
          where: element.tagName.toLowerCase() + "." + (element.getAttribute("class") || ""),
          ratio: Math.round(got * 100) / 100,
          need,
          colour: svg ? style.fill : style.color,
        });
      }
    }
  }
  Reveal.slide(0);
  return { checked, short };
}"""


@pytest.mark.parametrize("palette", ["light", "dark"])
def test_every_deck_s_text_has_the_site_s_contrast(
    browser: Any, site_dir: Path, palette: str
) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=palette)
    short = []
    try:
        for deck in DECKS:
            page, _, errors = open_deck(context, site_dir / deck)
            result = page.evaluate(CONTRAST_JS)
            page.close()
            assert result["checked"] >= 40, (deck, result["checked"])
            assert errors == [], errors
            short += [f"{deck}: {s}" for s in result["short"]]
    finally:
        context.close()
    assert not short, "\n".join(short[:30])
