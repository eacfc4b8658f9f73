"""What the site's hooks rely on in other packages, checked so an upgrade fails here, loudly.

Each hook that works around another package says why in its docstring; each test below
checks the fact the workaround rests on, and its message says what to re-check when it
fails (the hook may then be simpler, or need a change).
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

from material.plugins.search.plugin import Parser, SearchPlugin

ROOT = Path(__file__).resolve().parents[2]


def source_hash(function: Callable[..., Any]) -> str:
    """The first 16 hex digits of the SHA-256 of ``function``'s source."""
    return hashlib.sha256(inspect.getsource(function).encode()).hexdigest()[:16]


def search_text(page_html: str) -> str:
    """The text Material's search parser keeps of ``page_html`` (all sections joined)."""
    parser = Parser()
    parser.feed(page_html)
    parser.close()
    return " ".join("".join(section.text) for section in parser.data)


def test_search_plugin_indexes_in_page_context() -> None:
    # scripts/rodrigues_site/hooks/search_math.py hands the search plugin each page's text to
    # index (formulas as plain text, no solutions) for the length of the page_context event.
    source = inspect.getsource(SearchPlugin.on_page_context)
    assert "add_entry_from_context(page)" in source, (
        "Material's search plugin no longer indexes pages in on_page_context: move the "
        "handlers of scripts/rodrigues_site/hooks/search_math.py to the event in which it does"
    )


def test_search_exclude_still_stops_at_a_nested_element_of_the_same_tag() -> None:
    # Why scripts/rodrigues_site/hooks/search_math.py removes data-search-exclude elements itself.
    page = (
        '<h1 id="t">T</h1><p>kept <span data-search-exclude>hidden '
        "<span>inner</span> after-inner</span> end</p>"
    )
    text = search_text(page)
    assert "kept" in text
    assert "end" in text
    assert "hidden" not in text
    assert "after-inner" in text, (
        "Material's search parser now skips the whole of an element marked "
        "data-search-exclude, nested spans included: scripts/rodrigues_site/hooks/search_math.py can mark "
        "each KaTeX formula's MathML and HTML that way instead of swapping page.content"
    )
