r"""MkDocs hook: the search index holds each formula once, as the TeX it was written in.

One job. KaTeX writes every formula twice, as MathML (for screen readers, with the TeX as an
annotation) and as HTML (for the eye). Material's search plugin indexes the text of a page's
HTML, so each formula reached the index three times over: the MathML's characters, the TeX
and the characters of the HTML, run together ("ϕ[n]×…\phi\cross{\mathbf n}…ϕ[n]×"). That
was a quarter of ``search_index.json``, which every page downloads as it loads, and parsing
the formulas' nested spans for the index was a third of a rebuild's time.

Here the index is made from the page with each KaTeX formula (``<span class="katex">`` and
everything in it) replaced by its TeX annotation: a search for ``\cross`` or ``sin`` still
finds the formula, and a result shows the formula as its TeX. The page itself is unchanged:
MkDocs runs the ``page_context`` event, in which the search plugin indexes
``page.content``, before it renders the page, so one handler of that event, ahead of every
plugin, hands them the lighter text, and another, after them all, puts the page's own back.

Material's supported way to keep an element out of the index, ``data-search-exclude``, does
not hold here: its parser stops skipping at the first nested element of the same tag that
closes (``tests/build/test_upstream.py`` shows it), and KaTeX's output is spans inside spans.
"""

from __future__ import annotations

import re
from typing import Any

from mkdocs.plugins import CombinedEvent, event_priority
from mkdocs.structure.pages import Page

KATEX_OPEN = '<span class="katex">'
SPAN_TAG_RE = re.compile(r"<span\b|</span>")
ANNOTATION_RE = re.compile(
    r'<annotation encoding="application/x-tex">(.*?)</annotation>', re.DOTALL
)


def katex_as_tex(page_html: str) -> str:
    """``page_html`` with every KaTeX formula replaced by its TeX (still HTML-escaped).

    A formula is the ``<span class="katex">`` element and everything up to its matching
    ``</span>``; KaTeX's output has no other tags that could hold a span. A formula without
    an annotation (KaTeX always writes one) is dropped; an unclosed one ends the scan there.
    """
    out: list[str] = []
    pos = 0
    while (start := page_html.find(KATEX_OPEN, pos)) >= 0:
        depth = 0
        end = -1
        for tag in SPAN_TAG_RE.finditer(page_html, start):
            depth += 1 if tag.group(0) == "<span" else -1
            if depth == 0:
                end = tag.end()
                break
        if end < 0:
            break
        annotation = ANNOTATION_RE.search(page_html, start, end)
        out.append(page_html[pos:start])
        if annotation is not None:
            out.append(annotation.group(1).strip())
        pos = end
    out.append(page_html[pos:])
    return "".join(out)


#: The pages' own content while the search plugin reads their formulas as TeX, by page.
_CONTENT: dict[str, str] = {}


# Before every plugin's on_page_context: the search plugin indexes page.content there.
@event_priority(100)
def _index_formulas_as_tex(context: Any, page: Page, config: Any, nav: Any) -> Any:
    if page.content is not None:
        _CONTENT[page.file.src_uri] = page.content
        page.content = katex_as_tex(page.content)
    return context


# After them, before the page is rendered: the page shows its own content.
@event_priority(-100)
def _restore_content(context: Any, page: Page, config: Any, nav: Any) -> Any:
    content = _CONTENT.pop(page.file.src_uri, None)
    if content is not None:
        page.content = content
    return context


on_page_context = CombinedEvent(_index_formulas_as_tex, _restore_content)
