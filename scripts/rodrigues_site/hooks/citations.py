"""MkDocs hook: each entry of the references page links back to the pages that cite it.

A chapter cites a work by a link to ``references.md#ref-KEY``; this hook reads those links
from the Markdown of every page of ``nav`` and adds to the entry ``{#ref-KEY}`` of
``references.md`` a line "Cited in" with a link to each citing page, in the order of
``nav``. The list is made at build time from the pages, so it cannot go stale.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

REFERENCES = "references.md"
CITATION = re.compile(r"\]\((?:\.\./)?references\.md#ref-([A-Za-z0-9_-]+)\)")
ENTRY = re.compile(r"^(?P<indent>[ \t]+)\{#ref-(?P<key>[A-Za-z0-9_-]+)\}[ \t]*$", re.MULTILINE)
TITLE = re.compile(r"^#\s+(.+?)\s*(?:\{[^{}]*\})?\s*$", re.MULTILINE)

_pages: list[tuple[str, str]] = []  # (path relative to docs/, Markdown), in nav order


def cited_by(pages: Iterable[tuple[str, str]]) -> dict[str, list[tuple[str, str]]]:
    """key -> [(page, title)] of the pages (other than the references page) that cite it."""
    found: dict[str, list[tuple[str, str]]] = {}
    for path, markdown in pages:
        if path == REFERENCES:
            continue
        title = TITLE.search(markdown)
        name = title.group(1) if title else path
        for key in dict.fromkeys(CITATION.findall(markdown)):
            found.setdefault(key, []).append((path, name))
    return found


def with_backlinks(markdown: str, pages: Iterable[tuple[str, str]]) -> str:
    """The references page with a "Cited in" line before each cited entry's ``{#ref-KEY}``."""
    citing = cited_by(pages)

    def entry(match: re.Match[str]) -> str:
        where = citing.get(match.group("key"))
        if not where:
            return match.group(0)
        links = ", ".join(f"[{title}]({path})" for path, title in where)
        return f"{match.group('indent')}Cited in {links}.\n{match.group(0)}"

    return ENTRY.sub(entry, markdown)


def on_nav(nav: Any, config: Any, files: Any) -> Any:
    _pages.clear()
    for page in nav.pages:
        source = page.file.abs_src_path
        if source and Path(source).is_file():  # plugins' generated pages cite nothing
            _pages.append((page.file.src_uri, Path(source).read_text(encoding="utf-8")))
    return nav


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    if page.file.src_uri != REFERENCES:
        return markdown
    return with_backlinks(markdown, _pages)
