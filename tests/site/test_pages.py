"""Every page as readers meet it: headless Chromium, over http and file://, light and dark.

Each page is loaded once in each palette, light over http and dark over file:// (see
``visits`` and ``visited_as`` in conftest.py); the tests
below each check one thing about that visit, so a failure names the page, the transport, the
palette and what went wrong.
"""

from __future__ import annotations

from typing import Any

import pytest

#: axe-core rules that fire on Material's own chrome or styling, not on what our pages say.
#: Each would be allowed only on nodes inside the theme regions named with it (conftest's
#: THEME_REGIONS), so the same rule firing anywhere else still fails. None is needed now:
#: docs/stylesheets/extra.css gives code highlighting, links set in code and the footer at
#: least 4.5:1 contrast in both palettes and underlines links in running text, and
#: docs/javascripts/equations.js names the search dialog and makes a table wrapper that
#: scrolls focusable (aria-dialog-name, color-contrast, link-in-text-block and
#: scrollable-region-focusable were allowed here before). Add an entry only with its reason.
THEME_RULES: dict[str, tuple[str, tuple[str, ...]]] = {}
SERIOUS = {"serious", "critical"}


def listing(items: list[Any], limit: int = 15) -> str:
    lines = [f"  {item}" for item in items[:limit]]
    if len(items) > limit:
        lines.append(f"  ... and {len(items) - limit} more")
    return "\n".join(lines)


def test_no_request_leaves_the_machine(
    visits: Any, page: str, transport: str, scheme: str
) -> None:
    visit = visits.get(page, transport, scheme)
    external = visit.external_requests()
    assert not external, f"{visit.label}: requests leaving the machine:\n{listing(external)}"


def test_every_request_succeeds(visits: Any, page: str, transport: str, scheme: str) -> None:
    visit = visits.get(page, transport, scheme)
    assert not visit.failed, f"{visit.label}: failed requests:\n{listing(visit.failed)}"


def test_no_console_or_page_error(visits: Any, page: str, transport: str, scheme: str) -> None:
    visit = visits.get(page, transport, scheme)
    errors = [f"console: {e}" for e in visit.console_errors]
    errors += [f"page error: {e}" for e in visit.page_errors]
    assert not errors, f"{visit.label}:\n{listing(errors)}"


def test_palette_is_applied(visits: Any, page: str, transport: str, scheme: str) -> None:
    visit = visits.get(page, transport, scheme)
    if page == "404.html" and visit.dom.get("scheme") is None:
        pytest.fail(f"{visit.label}: no data-md-color-scheme on <body>")
    expected = "slate" if scheme == "dark" else "default"
    assert visit.dom["scheme"] == expected, (
        f"{visit.label}: body has data-md-color-scheme={visit.dom['scheme']!r}, "
        f"expected {expected!r} (prefers-color-scheme: {scheme})"
    )


def test_math_is_rendered(visits: Any, page: str, transport: str, scheme: str) -> None:
    visit = visits.get(page, transport, scheme)
    dom = visit.dom
    problems = [
        f"{t['kind']} left as text in <{t['where']}>: ...{t['text']}..." for t in dom["tex"]
    ]
    problems += [f"KaTeX error: {e}" for e in dom["katexErrors"]]
    problems += [f"math not rendered (.arithmatex): {e}" for e in dom["arithmatex"]]
    if dom["katex"]:
        if "KaTeX_Main" not in (dom["katexFont"] or ""):
            problems.append(f"KaTeX stylesheet not applied (font-family {dom['katexFont']!r})")
        problems += [
            f"font {f['family']} failed to load" for f in dom["fonts"] if f["status"] == "error"
        ]
    assert not problems, f"{visit.label}:\n{listing(problems)}"


def test_images_load(visits: Any, page: str, transport: str, scheme: str) -> None:
    visit = visits.get(page, transport, scheme)
    problems = []
    for img in visit.dom["images"]:
        where = f"<img src={img['src']!r}>" + (
            f" in figure {img['figure']}" if img["figure"] else ""
        )
        if not img["complete"] or img["width"] == 0 or img["height"] == 0:
            problems.append(f"{where} did not load ({img['width']}x{img['height']})")
        if img["figure"] is not None and not (img["alt"] or "").strip():
            problems.append(f"{where} has no alt text")
    for obj in visit.dom["objects"]:
        if obj["width"] == 0:
            problems.append(f"<{obj['tag']}> {obj['url']} has zero width")
    assert not problems, f"{visit.label}:\n{listing(problems)}"


def test_no_horizontal_page_scroll(visits: Any, page: str, transport: str, scheme: str) -> None:
    """Wide math and tables scroll inside their own box, never the whole page."""
    visit = visits.get(page, transport, scheme)
    assert visit.dom["overflow"] <= 1, (
        f"{visit.label}: the page is {visit.dom['overflow']} px wider than the window"
    )


def theme_only(violation: dict[str, Any]) -> bool:
    """True when every node of the violation lies in a theme region its rule is allowed in."""
    rule = THEME_RULES.get(violation["id"])
    if rule is None:
        return False
    _, allowed = rule
    return all(set(node.get("regions", [])) & set(allowed) for node in violation["nodes"])


def test_accessibility(visits: Any, audited_page: str, scheme: str) -> None:
    visit = visits.in_palette(audited_page, scheme)
    assert visit.axe is not None
    bad = [v for v in visit.axe if v.get("impact") in SERIOUS and not theme_only(v)]
    report = []
    for v in bad:
        nodes = [
            " ".join(map(str, n.get("target", [])))
            for n in v["nodes"]
            if not set(n.get("regions", [])) & set(THEME_RULES.get(v["id"], ("", ()))[1])
        ]
        report.append(f"{v['id']} ({v['impact']}): {v['help']}; on {listing(nodes, 6).strip()}")
    assert not bad, f"{visit.label}: axe violations:\n" + "\n".join(report)


def test_equation_tools_clear_the_formula(visits: Any, site: Any) -> None:
    """At 1280 px the tools shown over a display's top left on hover (code links, #, TeX)
    cover no part of its formula, however far left a wide formula reaches ((8.9) was).
    Read from the pages' visits (the same load the page tests check)."""
    pages = [
        name
        for name in site.names()
        if name.endswith(".html") and site.page(name).root.find_all(cls="equation-tools")
    ]
    assert pages
    checked, covered = 0, []
    for name in pages:
        tools = visits.get(name, "http", "light").equation_tools
        checked += tools["count"]
        covered += [f"{name}#{eq}" for eq in dict.fromkeys(tools["covered"])]
    assert checked > 50, f"only {checked} equations with tools found"
    assert not covered, "tools over the formula of " + ", ".join(covered)
