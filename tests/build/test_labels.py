r"""The published labels (``labels.yml``) and the pages hold the same labels, page by page.

An equation label (``\label{eq:NAME}``), a figure id (``id="fig-NAME"``) or an exercise label
(``{#ex-NAME}``) is a citation anchor: instructors link ``page.html#eq-NAME`` from course
notes, so once published it is never renamed, removed or moved to another page. The labels of
each page are read from its Markdown source with the hooks' own patterns and compared with
``labels.yml``; its list of built figures is compared with the pages here and with the
figure registry in ``tests/build/test_figures.py``.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
LABELS = ROOT / "labels.yml"
KINDS = ("equations", "figures", "exercises")


@pytest.fixture(scope="module")
def hooks() -> dict[str, ModuleType]:
    return {
        name: importlib.import_module(f"rodrigues_site.hooks.{name}")
        for name in ("katex", "figures", "exercises")
    }


def labels_of(text: str, hooks: dict[str, ModuleType]) -> dict[str, list[str]]:
    """The equation labels, figure ids and exercise labels of a page's Markdown source."""
    katex, figures, exercises = hooks["katex"], hooks["figures"], hooks["exercises"]
    body = katex.FENCE_RE.sub("", text)
    equations = [
        label
        for display in katex.SOURCE_DISPLAY_RE.finditer(body)
        for label in katex.LABEL_RE.findall(display.group(1))
    ]
    found = [
        ident
        for heading in exercises.HEADING_RE.finditer(body)
        for ident in exercises.ID_ATTR_RE.findall(heading.group(3) or "")
    ]
    return {
        "equations": equations,
        "figures": figures.figure_ids(text),
        "exercises": [ident for ident in found if ident.startswith("ex-")],
    }


def pages_labels(hooks: dict[str, ModuleType]) -> dict[str, dict[str, list[str]]]:
    pages = {}
    for path in sorted(DOCS.rglob("*.md")):
        labels = labels_of(path.read_text(encoding="utf-8"), hooks)
        kept = {kind: labels[kind] for kind in KINDS if labels[kind]}
        if kept:
            pages[path.relative_to(DOCS).as_posix()] = kept
    return pages


def published() -> dict[str, object]:
    data: dict[str, object] = yaml.safe_load(LABELS.read_text(encoding="utf-8"))
    return data


def test_every_page_has_exactly_its_published_labels(hooks: dict[str, ModuleType]) -> None:
    listed = published()["pages"]
    assert isinstance(listed, dict)
    on_pages = pages_labels(hooks)
    problems = []
    for page in sorted(set(listed) | set(on_pages)):
        for kind in KINDS:
            want = set((listed.get(page) or {}).get(kind) or [])
            have = set(on_pages.get(page, {}).get(kind, []))
            if want - have:
                problems.append(f"{page}: {kind} published but gone: {sorted(want - have)}")
            if have - want:
                problems.append(f"{page}: {kind} not in labels.yml: {sorted(have - want)}")
    assert not problems, (
        "labels.yml and the pages disagree (a new label goes into labels.yml; a published "
        "one is never renamed, removed or moved):\n" + "\n".join(problems)
    )


def test_each_label_is_listed_once() -> None:
    listed = published()["pages"]
    assert isinstance(listed, dict)
    seen: dict[str, str] = {}
    twice = []
    for page, kinds in listed.items():
        for kind in ("equations", "exercises"):
            for label in kinds.get(kind) or []:
                if label in seen:
                    twice.append(f"{label} on {seen[label]} and {page}")
                seen.setdefault(label, page)
    assert not twice, twice


def test_every_built_figure_is_on_a_page_under_its_id() -> None:
    data = published()
    figures, pages = data["figures"], data["pages"]
    assert isinstance(figures, list)
    assert isinstance(pages, dict)
    assert figures == sorted(set(figures)), "list the figures once each, in sorted order"
    ids = {ident for kinds in pages.values() for ident in kinds.get("figures") or []}
    missing = [name for name in figures if f"fig-{name}" not in ids]
    assert not missing, f"built figures shown on no page as fig-NAME: {missing}"
    for name in figures:
        module = ROOT / "scripts" / "rodrigues_site" / "figures" / f"{name.replace('-', '_')}.py"
        assert module.is_file(), f"figure {name}: no module {module.relative_to(ROOT)}"
