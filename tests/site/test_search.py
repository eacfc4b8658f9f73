"""What the search index holds, and so what a search result's preview shows.

Material's search shows a preview of the indexed text of each section found. It must read
like the page: formulas as plain text (not TeX macros), and no exercise's solution (the
index holds none of a solution's text: a preview would give the answer away).
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path
from typing import Any

import pytest

#: A TeX control word, as a reader would see it in a preview.
TEX_MACRO_RE = re.compile(r"\\[A-Za-z]{2,}")
#: Code shows TeX on purpose (the cite page's LaTeX, the changelog's macros).
CODE_RE = re.compile(r"<(code|pre)\b.*?</\1>", re.DOTALL)


@pytest.fixture(scope="module")
def index(site_dir: Path) -> list[dict[str, Any]]:
    data = json.loads((site_dir / "search" / "search_index.json").read_text("utf-8"))
    docs: list[dict[str, Any]] = data["docs"]
    assert len(docs) > 50, f"the search index holds {len(docs)} sections only"
    return docs


def plain(text: str) -> str:
    """Indexed HTML as words: tags dropped, entities read, spaces squashed."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).split())


def test_previews_show_no_tex_macro(index: list[dict[str, Any]]) -> None:
    found = []
    for doc in index:
        for field in ("title", "text"):
            prose = CODE_RE.sub("", doc[field])
            match = TEX_MACRO_RE.search(prose)
            if match:
                start = max(0, match.start() - 40)
                found.append(f"{doc['location']} ({field}): {prose[start : match.end() + 40]!r}")
    assert not found, "TeX in search previews:\n" + "\n".join(found[:20])


def test_previews_show_formulas_as_text(index: list[dict[str, Any]]) -> None:
    """The formulas are in the index, once each, as the symbols the page shows."""
    text = " ".join(doc["text"] for doc in index)
    assert "[n]_×" in text
    assert "ϕ" in text
    assert "katex" not in text


def is_hidden(element: Any) -> bool:
    """A folded solution (``??? success "Solution"``) or a block marked for search to skip."""
    if "data-search-exclude" in element.attrs:
        return True
    summary = [c for c in element.children if not isinstance(c, str) and c.tag == "summary"]
    return element.tag == "details" and bool(summary) and summary[0].text().strip() == "Solution"


def texts(element: Any, hidden: bool, out: dict[bool, list[str]]) -> None:
    """The prose of ``element`` (code and formulas apart), sorted by hidden or shown."""
    if (
        element.tag in ("summary", "code", "pre", "script", "style")
        or "katex" in element.classes()
    ):
        return
    hidden = hidden or is_hidden(element)
    for child in element.children:
        if isinstance(child, str):
            out[hidden].append(" ".join(child.split()))
        else:
            texts(child, hidden, out)


def solution_passages(site: Any) -> list[str]:
    """The distinctive prose of every folded solution and excluded block on the site: runs
    of text of at least 30 characters that no shown part of any page also has."""
    out: dict[bool, list[str]] = {True: [], False: []}
    for name in site.names():
        texts(site.page(name).root, False, out)
    shown = " ".join(out[False])
    return [p for p in out[True] if len(p) >= 30 and p not in shown]


def test_index_holds_no_solution(site: Any, index: list[dict[str, Any]]) -> None:
    passages = solution_passages(site)
    assert len(passages) > 20, f"only {len(passages)} passages of solutions found on the site"
    text = " ".join(plain(doc["text"]) for doc in index)
    leaked = [p for p in passages if p in text]
    assert not leaked, f"{len(leaked)} passages of solutions in the search index: {leaked[:5]}"
