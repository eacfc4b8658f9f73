r"""The registry of labels and numbers (scripts/rodrigues_site/labels.py) on a throwaway project.

The math hook and the exercise hook fill it at ``on_nav`` and read it for every reference.
A label renamed where it is defined, and still used under its old name on several pages, in
prose, in math and in a restated display, fails ``mkdocs build --strict`` with exactly one
warning per old label, naming every page that uses it; the new label's references work.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from types import SimpleNamespace

import pytest

from helpers import Build, assert_build_fails, build_site, mkdocs_config

ROOT = Path(__file__).resolve().parents[2]
HOOKS = [ROOT / "scripts" / "hooks" / f"{name}.py" for name in ("katex", "exercises")]

pytestmark = pytest.mark.skipif(
    not (ROOT / "node_modules" / "katex").is_dir(), reason="node_modules/katex missing: npm ci"
)

CONFIG = mkdocs_config(
    HOOKS,
    ["attr_list", {"pymdownx.arithmatex": {"generic": True}}, "pymdownx.superfences"],
    extra={"polyfills": ["assets/javascripts/iframe-worker-shim.js"]},
)

#: ``eq:old`` and ``ex-old`` were renamed ``eq:new`` and ``ex-new`` where they are defined;
#: the other pages still use the old names.
PAGES = {
    "a.md": r"""
        # A

        $$
        e^{x} = \sum_k x^k / k! \label{eq:new}
        $$

        ### Exercise (renamed) {#ex-new data-difficulty="1"}

        Show \eqref{eq:new}.
        """,
    "b.md": r"""
        # B

        By \eqref{eq:old}, and again \eqref{eq:old}; inline $y = \eqref{eq:old}$.
        Try \exref{ex-old}, and \exref{ex-new} after \eqref{eq:new}.
        """,
    "c.md": r"""
        # C

        $$
        \restate{eq:old}
        $$

        As in \eqref{eq:old}; see \exref{ex-old}.
        """,
}


def build(tmp_path: Path) -> Build:
    env = {"RODRIGUES_KATEX_CACHE": str(tmp_path / "katex-cache")}
    return build_site(tmp_path / "project", CONFIG, PAGES, env=env)


def test_a_renamed_label_fails_the_build_once_with_one_message(tmp_path: Path) -> None:
    result = build(tmp_path)
    warnings = [line for line in result.log.splitlines() if "WARNING" in line]
    for old, kind, uses in (("eq:old", "equation", 5), ("ex-old", "exercise", 2)):
        assert_build_fails(result, "b.md, c.md", f"{{{old}}}: no such {kind} ({uses} uses)")
        naming = [line for line in warnings if re.search(rf"\{{{old}\}}", line)]
        assert len(naming) == 1, naming
    # Nothing else is wrong with the project: the two old labels are its only warnings.
    assert len(warnings) == 2, warnings
    b = result.page("b.html")
    # The new labels' references resolve to their numbers, across pages.
    assert '<a class="eqref" href="a.html#eq-new" data-label="eq:new">(1.1)</a>' in b
    assert '<a class="exref" href="a.html#ex-new" data-label="ex-new">Exercise 1.1</a>' in b
    assert b.count('<span class="eqref eqref-missing">(??)</span>') == 2


def test_registry_is_filled_once_per_build_and_reports_each_unknown_label_once(
    caplog: pytest.LogCaptureFixture,
) -> None:
    from rodrigues_site.labels import Registry, Target

    registry = Registry()
    build = SimpleNamespace(pages=[])  # a nav: its pages give the chapter numbers
    registry.start(build)
    registry.targets["figure"]["fig-a"] = Target("fig-a", "1.1", "a.html", "a.md")
    registry.start(build)  # the next hook of the same build keeps what the first filled in
    assert registry.numbers("figure") == {"fig-a": ("1.1", "a.html")}
    assert registry.get("figure", "fig-b", "b.md") is None
    assert registry.get("figure", "fig-b", "c.md") is None
    assert registry.get("figure", "fig-a", "c.md") is not None
    with caplog.at_level(logging.WARNING, logger="mkdocs.plugins.rodrigues.labels"):
        registry.report()
        registry.report()  # each hook's on_env: the second has nothing left to say
    messages = [record.getMessage() for record in caplog.records]
    assert messages == ["b.md, c.md: \\figref{fig-b}: no such figure (2 uses)"]
    registry.start(SimpleNamespace(pages=[]))  # the next build (`mkdocs serve`) starts empty
    assert registry.numbers("figure") == {}
