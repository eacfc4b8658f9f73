"""The pages' scripts wait for the page: no script holds the parser at the end of a long page,
and the interactive figures' scripts come only to the pages that have an interactive figure.

A script tag without ``defer`` at the end of the body runs before the document is parsed, so
DOM-interactive waits for it; on the longest chapters that was most of the time to
DOM-interactive (``python -m rodrigues_site.page_weight SITE`` prints it against the 404 page).
Material's bundle is deferred by docs/overrides/main.html, the site's own scripts by
mkdocs.yml. The interactive figures' scripts are added by javascripts/interactive/loader.js on
a page that has a figure for them, on its first load and when instant navigation brings it in
(instant navigation runs no script outside the page's content again). Both are checked here:
the built markup, and in Chromium what each page requests and sets up, over http and file://.
"""

from __future__ import annotations

from typing import Any

from helpers import wait_for_instant_navigation

#: The interactive figures' scripts, and the figure each page has (None: no figure).
INTERACTIVE = "javascripts/interactive/"
LOADER = INTERACTIVE + "loader.js"
SHARED = ["numerics.js", "controls.js"]
FIGURES = {
    "convergence.html": ("fig-partial-sum-explorer", "explorer.js"),
    "geometry.html": ("fig-geometry-explorer", "geometry-explorer.js"),
}
WITHOUT = "rodrigues-formula.html"  # a chapter with equations and figures, none interactive


def script_tags(site: Any, name: str) -> list[Any]:
    return site.page(name).root.find_all("script")


def test_no_page_has_a_script_that_holds_the_parser(site: Any) -> None:
    """Every script the body loads from a file is deferred; the bundle is one of them."""
    pages = [n for n in site.names() if not n.startswith("slides/")]
    assert "geometry.html" in pages
    assert "404.html" in pages
    for name in pages:
        tags = script_tags(site, name)
        body = [t for t in tags if any(a.tag == "body" for a in t.ancestors())]
        blocking = [t.attrs["src"] for t in body if "src" in t.attrs and "defer" not in t.attrs]
        assert not blocking, f"{name}: scripts that hold the parser: {blocking}"
        bundles = [t for t in body if "/bundle." in t.attrs.get("src", "")]
        assert len(bundles) == 1, f"{name}: Material's bundle {len(bundles)} times"


def test_interactive_scripts_are_not_in_the_markup(site: Any) -> None:
    """No page names a figure's script: the loader, on every page, brings them."""
    for name in site.names():
        if name.startswith("slides/"):
            continue
        sources = [t.attrs.get("src", "") for t in script_tags(site, name)]
        assert [s for s in sources if s.endswith(LOADER)], f"{name}: no {LOADER}"
        others = [s for s in sources if INTERACTIVE in s and not s.endswith(LOADER)]
        assert not others, f"{name}: {others}"


def requested_scripts(tab: Any) -> list[str]:
    """The interactive scripts the page has, by file name, in document order (over file://
    Chromium keeps no resource timing: the script elements are what is counted)."""
    names: list[str] = tab.evaluate(
        """(folder) => [...document.querySelectorAll("script[src]")]
            .map((s) => new URL(s.src).pathname)
            .filter((path) => path.includes(folder))
            .map((path) => path.split("/").pop())""",
        INTERACTIVE,
    )
    return names


def fetched_scripts(tab: Any) -> list[str]:
    """The interactive scripts fetched over http since the page was first loaded."""
    names: list[str] = tab.evaluate(
        """(folder) => performance.getEntriesByType("resource")
            .map((e) => new URL(e.name).pathname)
            .filter((path) => path.includes(folder))
            .map((path) => path.split("/").pop())""",
        INTERACTIVE,
    )
    return names


def open_tab(context: Any, url: str) -> tuple[Any, list[str]]:
    tab = context.new_page()
    errors: list[str] = []
    tab.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    tab.on("pageerror", lambda e: errors.append(str(e)))
    tab.goto(url, wait_until="load")
    return tab, errors


def test_each_page_fetches_the_scripts_of_its_own_figures(browser: Any, server: Any) -> None:
    """A page without an interactive figure fetches only the loader; a page with one, the
    shared scripts and that figure's, once each, and its figure is set up, over both
    protocols."""
    context = browser.new_context()
    try:
        for url_of in (server.url, server.file_url):
            tab, errors = open_tab(context, url_of(WITHOUT))
            tab.wait_for_function("() => document.readyState === 'complete'")
            assert requested_scripts(tab) == ["loader.js"], url_of(WITHOUT)
            tab.close()
            for page, (figure, own) in FIGURES.items():
                tab, errors = open_tab(context, url_of(page))
                tab.wait_for_selector(f"#{figure}[data-ready] .ix-body", state="attached")
                assert requested_scripts(tab) == ["loader.js", *SHARED, own], url_of(page)
                tab.close()
                assert not errors, (page, errors)
    finally:
        context.close()


def test_instant_navigation_brings_and_keeps_the_figures_scripts(
    browser: Any, server: Any
) -> None:
    """By instant navigation (no reload) from a page without a figure to each figure's page,
    away and back: each figure is set up once on each visit, each script fetched once."""
    context = browser.new_context()
    try:
        tab, errors = open_tab(context, server.url(WITHOUT))
        wait_for_instant_navigation(tab)
        tab.evaluate("() => { window.__stay = true; }")

        def go(page: str) -> None:
            # a click on a link, as a reader's: Material intercepts it
            tab.evaluate(
                """(page) => {
                    const a = document.createElement("a");
                    a.href = new URL(page, location.href).href;
                    a.textContent = "go";
                    document.querySelector("article").appendChild(a);
                    a.click();
                }""",
                page,
            )
            tab.wait_for_function(
                "(page) => location.pathname.endsWith('/' + page)"
                " && document.querySelector('.md-content')",
                arg=page,
            )

        visits = ["geometry.html", WITHOUT, "convergence.html", "geometry.html"]
        for page in visits:
            go(page)
            if page in FIGURES:
                figure = FIGURES[page][0]
                tab.wait_for_selector(f"#{figure}[data-ready] .ix-body", state="attached")
                assert tab.locator(f"#{figure} .ix-body").count() == 1, f"{page}: set up twice"
                # the figure answers its controls: its scripts run on this page
                tab.fill(f"#{figure} input[type=number] >> nth=0", "3")
                tab.dispatch_event(f"#{figure} input[type=number] >> nth=0", "change")
        assert tab.evaluate("() => window.__stay === true"), "a click reloaded the page"
        fetched = fetched_scripts(tab)
        assert requested_scripts(tab) == fetched, "a script element was added twice"
        expected = [
            "loader.js",
            *SHARED,
            FIGURES["geometry.html"][1],
            FIGURES["convergence.html"][1],
        ]
        assert sorted(fetched) == sorted(expected), fetched
        assert not errors, errors
        tab.close()
    finally:
        context.close()
