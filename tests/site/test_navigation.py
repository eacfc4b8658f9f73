"""Clicking around the site: instant navigation, equation links across pages, the palette.

Over http, Material's instant navigation swaps the page content without a reload: a marker
set on ``window`` before the click survives only that. Over ``file://`` every click is a
full load. Either way, a click on an equation reference to another page must land with the
math rendered and the equation on screen, below the sticky header.
"""

from __future__ import annotations

import itertools
from typing import Any

import pytest

from helpers import open_tab, wait_for_instant_navigation

MARKER = "__rodriguesNoReload"


def cross_page_eqref(site: Any, nav_order: list[str]) -> tuple[str, str, str]:
    """(page, href, target id) of the first equation link in nav order that leaves its page."""
    for name in nav_order:
        for ref in site.page(name).root.find_all("a", "eqref"):
            href = ref.attrs.get("href", "")
            if href and not href.startswith("#"):
                target, fragment = site.resolve(name, href)
                if target and target != name and fragment:
                    return name, href, fragment
    pytest.fail("no page links an equation on another page")


def open_page(context: Any, url: str) -> tuple[Any, list[str]]:
    tab, errors = open_tab(context, url)
    wait_for_instant_navigation(tab)
    tab.evaluate(f"() => {{ window.{MARKER} = true; }}")
    return tab, errors


def link_to(tab: Any, selector: str, href: str, where: str) -> Any:
    """The first link matching ``selector`` that leads to ``href`` (relative to the page).

    Material rewrites every href to an absolute URL at load time, so links are matched by
    the URL they resolve to, not by their attribute as built.
    """
    found = tab.evaluate(
        """([selector, href]) => {
            const url = new URL(href, location.href).href;
            const link = [...document.querySelectorAll(selector)].find((a) => a.href === url);
            if (link) { link.setAttribute("data-test-click", ""); }
            return link !== undefined;
        }""",
        [selector, href],
    )
    assert found, f"{where}: no link {selector} to {href}"
    return tab.locator("[data-test-click]").first


def kept_document(tab: Any) -> bool:
    return bool(tab.evaluate(f"() => window.{MARKER} === true"))


def assert_equation_on_screen(tab: Any, target: str, where: str) -> None:
    tab.wait_for_selector(f"[id='{target}']", state="attached")
    try:
        tab.wait_for_function(
            """(id) => {
                const r = document.getElementById(id).getBoundingClientRect();
                return r.top >= 0 && r.bottom <= window.innerHeight;
            }""",
            arg=target,
        )
    except Exception:  # noqa: BLE001 (report the geometry instead of the timeout)
        box = tab.evaluate(
            "(id) => { const r = document.getElementById(id).getBoundingClientRect();"
            " return [r.top, r.bottom, window.innerHeight, window.scrollY]; }",
            target,
        )
        pytest.fail(
            f"{where}: #{target} is not within the window after the click "
            f"(top {box[0]:.0f}, bottom {box[1]:.0f}, window height {box[2]}, scrollY {box[3]})",
            pytrace=False,
        )
    info = tab.evaluate(
        """(id) => {
            const el = document.getElementById(id);
            const header = document.querySelector(".md-header");
            return {
                katex: el.querySelectorAll(".katex").length,
                top: el.getBoundingClientRect().top,
                header: header ? header.getBoundingClientRect().bottom : 0,
            };
        }""",
        target,
    )
    assert info["katex"] > 0, f"{where}: #{target} shows no rendered math"
    assert info["top"] >= info["header"] - 1, (
        f"{where}: #{target} is hidden under the sticky header "
        f"(equation top {info['top']:.0f} px, header bottom {info['header']:.0f} px)"
    )


@pytest.fixture
def light(browser: Any) -> Any:
    context = browser.new_context(color_scheme="light", viewport={"width": 1280, "height": 900})
    yield context
    context.close()


def test_instant_navigation_between_chapters(
    light: Any, server: Any, site: Any, nav_order: list[str]
) -> None:
    first, second = nav_order[1], nav_order[2]
    tab, errors = open_page(light, server.url(first))
    link_to(tab, ".md-footer__link--next", second, first).click()
    tab.wait_for_function("(name) => location.pathname.endsWith('/' + name)", arg=second)
    tab.wait_for_function("(name) => document.querySelector('article h1') !== null", arg=second)
    how = "rewritten sitemap" if server.rewrites_sitemap else "site_url origin"
    assert kept_document(tab), (
        f"clicking 'next' from {first} to {second} over {server.origin} ({how}) reloaded the "
        "page: instant navigation is not working"
    )
    expected_h1 = site.page(second).article.find_all("h1")[0].text().strip().rstrip("¶")
    shown = tab.inner_text("article h1").strip().rstrip("¶").strip()
    assert shown == expected_h1.strip(), f"after the click the page shows {shown!r}"
    assert tab.locator("article .katex").count() > 0 or not site.page(second).root.find_all(
        cls="katex"
    ), f"{second}: no rendered math after instant navigation"
    assert not errors, f"console errors while navigating {first} -> {second}: {errors}"
    tab.close()


@pytest.mark.parametrize("transport", ["http", "file"])
def test_equation_link_to_another_page(
    light: Any, server: Any, site: Any, nav_order: list[str], transport: str
) -> None:
    page, href, target = cross_page_eqref(site, nav_order)
    url = server.url(page) if transport == "http" else server.file_url(page)
    tab, errors = open_page(light, url)
    link = link_to(tab, "a.eqref", href, page)
    link.scroll_into_view_if_needed()
    link.click()
    destination, _ = site.resolve(page, href)
    # Not the hash: navigation.tracking rewrites it to the heading in view once scrolled.
    tab.wait_for_function("(name) => location.pathname.endsWith('/' + name)", arg=destination)
    where = f"{page} over {transport}: click on {href}"
    assert_equation_on_screen(tab, target, where)
    if transport == "http":
        assert kept_document(tab), f"{where}: the page was reloaded (no instant navigation)"
    assert not errors, f"{where}: console errors {errors}"
    tab.close()


def test_equation_permalink_on_load(
    light: Any, server: Any, site: Any, nav_order: list[str]
) -> None:
    """Opening page.html#eq-label (a citation) shows that equation below the header."""
    page, href, target = cross_page_eqref(site, nav_order)
    destination, _ = site.resolve(page, href)
    tab = light.new_page()
    tab.goto(server.url(f"{destination}#{target}"), wait_until="load")
    assert_equation_on_screen(tab, target, f"opening {destination}#{target}")
    tab.close()


def same_page_eqrefs(site: Any, nav_order: list[str]) -> tuple[str, list[str]]:
    """The first page in nav order with links to two of its own equations, and their ids."""
    for name in nav_order:
        targets: list[str] = []
        for ref in site.page(name).root.find_all("a", "eqref"):
            href = ref.attrs.get("href", "")
            if href.startswith("#eq-") and href[1:] not in targets:
                targets.append(href[1:])
        if len(targets) >= 2:
            return name, targets[:2]
    pytest.fail("no page links two of its own equations")


EMPTY_SITEMAP = (
    '<?xml version="1.0" encoding="UTF-8"?>'
    '<urlset xmlns="http://www.sitemaps.org/schemas/sitemap/0.9"></urlset>'
)
BACKGROUND = "(id) => getComputedStyle(document.getElementById(id)).backgroundColor"


ON_SCREEN = """(id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    const header = document.querySelector(".md-header").getBoundingClientRect().bottom;
    return r.top >= header - 1 && r.bottom <= window.innerHeight;
}"""


@pytest.mark.parametrize("transport", ["http", "http-elsewhere", "file"])
def test_equation_link_on_the_same_page_marks_its_target(
    browser: Any, server: Any, site: Any, nav_order: list[str], transport: str
) -> None:
    """A click on (6.2) on chapter 6 highlights (6.2) as a link from another page does; a
    second click moves the highlight (over http Material reaches the anchor by pushState,
    which the browser's :target does not follow). "http-elsewhere" is the site served from
    an address its sitemap does not name (site_url unset or another host): instant navigation
    is then off, and there the link used to scroll without any highlight."""
    page, targets = same_page_eqrefs(site, nav_order)
    url = server.file_url(page) if transport == "file" else server.url(page)
    context = browser.new_context(color_scheme="light", viewport={"width": 1280, "height": 900})
    # a ceiling for conditions on a machine whose cores are busy, not a delay
    context.set_default_timeout(120_000)
    if transport == "http-elsewhere":
        # a sitemap naming none of the pages served: Material leaves every click to the browser
        context.route("**/sitemap.xml", lambda route: route.fulfill(body=EMPTY_SITEMAP))
    tab, errors = open_page(context, url)
    plain = tab.evaluate(BACKGROUND, targets[0])
    for target in targets:
        tab.evaluate("() => document.querySelectorAll('[data-test-click]')"
                     ".forEach((a) => a.removeAttribute('data-test-click'))")  # fmt: skip
        link = link_to(tab, "a.eqref", f"#{target}", page)
        link.scroll_into_view_if_needed()
        link.click()
        tab.wait_for_function(ON_SCREEN, arg=target)
        tab.wait_for_function(
            f"([id, plain]) => ({BACKGROUND})(id) !== plain", arg=[target, plain]
        )
    assert tab.evaluate(BACKGROUND, targets[0]) == plain, "the first equation is still marked"
    marked = tab.evaluate(BACKGROUND, targets[1])
    if transport == "http":
        assert kept_document(tab), f"{page}: the page was reloaded (no instant navigation)"
    # the same highlight as the equation of an address opened from elsewhere
    tab.goto(server.url(f"{page}#{targets[0]}"), wait_until="load")
    tab.wait_for_function(
        f"([id, plain]) => ({BACKGROUND})(id) !== plain", arg=[targets[0], plain]
    )
    assert tab.evaluate(BACKGROUND, targets[0]) == marked
    assert not errors, f"{page}: console errors {errors}"
    context.close()


def test_palette_toggle_persists(light: Any, server: Any, nav_order: list[str]) -> None:
    first, second = nav_order[1], nav_order[2]
    tab, errors = open_page(light, server.url(first))
    scheme = "() => document.body.getAttribute('data-md-color-scheme')"
    assert tab.evaluate(scheme) == "default"
    tab.locator("label[title='Switch to the dark palette']").first.click()
    tab.wait_for_function(f"() => ({scheme})() === 'slate'")
    link_to(tab, ".md-footer__link--next", second, first).click()
    tab.wait_for_function("(name) => location.pathname.endsWith('/' + name)", arg=second)
    assert tab.evaluate(scheme) == "slate", "the dark palette was lost on navigation"
    tab.reload(wait_until="load")
    assert tab.evaluate(scheme) == "slate", "the dark palette was not remembered on reload"
    assert not errors, f"console errors: {errors}"
    tab.close()


DRAWINGS = """() => [...document.querySelectorAll('article img[data-src-dark]')].map((img) => ({
    src: img.currentSrc, complete: img.complete, width: img.naturalWidth,
    light: new URL(img.dataset.srcLight, location.href).href,
    dark: new URL(img.dataset.srcDark, location.href).href }))"""


def wait_for_drawings(tab: Any, which: str, where: str) -> None:
    """Every figure of the page shows its ``which`` ("light" or "dark") drawing, loaded."""
    try:
        tab.wait_for_function(
            f"""() => {{ const d = ({DRAWINGS})();
                return d.length > 0 && d.every((i) => i.src === i.{which} && i.complete
                                                      && i.width > 0); }}""",
        )
    except Exception:  # noqa: BLE001 (report what is shown instead of the timeout)
        pytest.fail(f"{where}: figures not in their {which} drawing: {tab.evaluate(DRAWINGS)}")


@pytest.mark.parametrize("transport", ["http", "file"])
def test_figures_follow_the_palette(
    light: Any, server: Any, site: Any, nav_order: list[str], transport: str
) -> None:
    """The dark palette shows each figure's dark drawing, across navigation (instant over
    http, a full load over file://), on reload and back; the light palette never fetches a
    dark drawing."""

    def has_figure(name: str) -> bool:
        return any("data-src-dark" in img.attrs for img in site.page(name).root.find_all("img"))

    first, second = next(
        (a, b) for a, b in itertools.pairwise(nav_order) if has_figure(a) and has_figure(b)
    )
    url = server.url if transport == "http" else server.file_url
    tab, errors = open_page(light, url(first))
    fetched: list[str] = []
    tab.on("request", lambda r: fetched.append(r.url))
    wait_for_drawings(tab, "light", first)
    tab.locator("label[title='Switch to the dark palette']").first.click()
    wait_for_drawings(tab, "dark", f"{first} after switching to the dark palette")
    link_to(tab, ".md-footer__link--next", second, first).click()
    tab.wait_for_function("(name) => location.pathname.endsWith('/' + name)", arg=second)
    tab.wait_for_function(
        "(name) => document.querySelector('article img[data-src-dark]') !== null",
        arg=second,
    )
    wait_for_drawings(tab, "dark", f"{second} after navigation over {transport}")
    if transport == "http":
        assert kept_document(tab), f"{first} -> {second} reloaded the page"
    tab.reload(wait_until="load")
    wait_for_drawings(tab, "dark", f"{second} after reload")
    tab.locator("label[title='Switch to the light palette']").first.click()
    wait_for_drawings(tab, "light", f"{second} after switching back")
    assert any(u.endswith("-dark.svg") for u in fetched)
    assert not errors, f"console errors: {errors}"
    tab.close()

    # A reader of the light palette fetches no dark drawing.
    tab, errors = open_page(light, url(second))
    fetched = []
    tab.on("request", lambda r: fetched.append(r.url))
    tab.reload(wait_until="load")
    wait_for_drawings(tab, "light", second)
    # Loaded, its figures shown: every drawing the page asks for has been asked for by now.
    tab.wait_for_function("() => document.readyState === 'complete'")
    assert not [u for u in fetched if u.endswith("-dark.svg")], fetched
    assert not errors, f"console errors: {errors}"
    tab.close()


def test_figure_captions_fit_a_phone(browser: Any, server: Any, site: Any) -> None:
    """At 390 px every figure's download links stay inside the figure (they wrap)."""
    pages = [
        name
        for name in site.names()
        if name.endswith(".html")
        and name != "print_page.html"
        and site.page(name).root.find_all(cls="figure-downloads")
    ]
    assert pages
    context = browser.new_context(viewport={"width": 390, "height": 844})
    problems = []
    for name in pages:
        tab = context.new_page()
        tab.goto(server.file_url(name), wait_until="load")
        overflow = tab.evaluate(
            """() => [...document.querySelectorAll('.figure-downloads')].map((links) => {
                const figure = links.closest('figure').getBoundingClientRect();
                const box = links.getBoundingClientRect();
                return Math.max(box.right - figure.right, figure.left - box.left);
            })"""
        )
        problems += [f"{name}: links {px:.0f} px outside the figure" for px in overflow if px > 1]
        tab.close()
    context.close()
    assert not problems, "\n".join(problems)
