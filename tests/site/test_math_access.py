"""Every formula reaches a screen reader, every display shows its number, on the whole page.

KaTeX writes each formula twice: HTML for the eye (``aria-hidden``) and MathML for assistive
technology. A lighter page must keep both promises for the formulas far down a long chapter
too: ``content-visibility: auto`` on the article's blocks, tried for page weight (issue 22),
roughly halved the chapters' time to DOM-interactive in Chromium 156 but left every block off
screen out of the accessibility tree (its MathML "notRendered", its paragraphs ignored), so
it was not adopted; this test fails on it.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from helpers import open_tab

PAGE = "convergence.html"
#: The chapter's first and last displays; the last about 6000 px down at 1280 px.
DISPLAYS = ["eq-convergence-remainder", "eq-convergence-excess"]


@pytest.fixture(params=[1280, 390], ids=["1280px", "390px"])
def tab(browser: Any, server: Any, request: pytest.FixtureRequest) -> Iterator[Any]:
    context = browser.new_context(viewport={"width": request.param, "height": 900})
    tab, errors = open_tab(context, server.url(PAGE))
    yield tab
    assert not errors, errors
    context.close()


def ax_node(tab: Any, selector: str) -> dict[str, Any]:
    """Chromium's accessibility node of the first element matching ``selector``."""
    cdp = tab.context.new_cdp_session(tab)
    root = cdp.send("DOM.getDocument", {"depth": 0})["root"]["nodeId"]
    found = cdp.send("DOM.querySelector", {"nodeId": root, "selector": selector})["nodeId"]
    assert found, f"{PAGE}: nothing matches {selector}"
    tree = cdp.send("Accessibility.getPartialAXTree", {"nodeId": found, "fetchRelatives": False})
    node: dict[str, Any] = tree["nodes"][0]
    return node


@pytest.mark.parametrize("display", DISPLAYS)
def test_each_display_has_its_anchor_number_and_an_accessible_formula(
    tab: Any, display: str
) -> None:
    shown = tab.evaluate(
        """(id) => {
            const el = document.getElementById(id);
            const visible = (node) => node.getClientRects().length > 0
                && getComputedStyle(node).visibility !== "hidden";
            const tags = [...el.querySelectorAll(".katex-tag, .equation-number-narrow")];
            const math = el.querySelector("math");
            return {
                number: el.dataset.number,
                tags: tags.filter(visible).map((t) => t.textContent),
                annotation: math && math.querySelector("annotation").textContent,
                hidden: [...el.querySelectorAll(".katex-html")]
                    .every((h) => h.getAttribute("aria-hidden") === "true"),
            };
        }""",
        display,
    )
    assert shown["number"], f"#{display} has no number"
    assert any(f"({shown['number']})" in t for t in shown["tags"]), shown
    assert shown["annotation"], f"#{display} has no MathML with its TeX"
    assert shown["hidden"], f"#{display}: the HTML for the eye is not hidden from readers"
    node = ax_node(tab, f"#{display} math")
    assert not node.get("ignored"), (display, node.get("ignoredReasons"))
    assert node["role"]["value"] in ("math", "MathMLMath"), node["role"]


def test_prose_far_down_is_in_the_accessibility_tree(tab: Any) -> None:
    node = ax_node(tab, ".md-content__inner > p:nth-last-of-type(3)")
    assert not node.get("ignored"), node.get("ignoredReasons")
    assert node["role"]["value"] == "paragraph", node["role"]
