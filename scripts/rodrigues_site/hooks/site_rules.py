"""The rules the hooks share: chapter numbers, page sources, code fences, text outside
code, and download links.

Not a hook itself: the hooks import it as :mod:`rodrigues_site.hooks.site_rules`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.utils import get_relative_url
from mkdocs.utils.meta import get_data

#: A fenced code block of the Markdown source, whose ``$$``, labels and figures are not real.
FENCE_RE = re.compile(r"^([ \t]*)(`{3,}|~{3,}).*?^\1\2[ \t]*$", re.DOTALL | re.MULTILINE)
#: An HTML code element, inside which a ``\eqref``, ``\figref`` or ``\exref`` is literal text.
CODE_RE = re.compile(r"<(pre|code)\b.*?</\1>", re.DOTALL | re.IGNORECASE)


def chapter_numbers(nav: Navigation) -> dict[str, str | None]:
    """The chapter number of each nav page (``None`` for unnumbered ones), by ``src_uri``.

    Nav pages count in order, a front matter ``unnumbered: true`` skips the page, and a front
    matter ``chapter:`` overrides the count.
    """
    numbers: dict[str, str | None] = {}
    chapter = 0
    for page in nav.pages:
        source = page_source(page)
        if source is None:
            continue  # a page made by a plugin (the print page) is not a chapter
        _, meta = get_data(source)
        if meta.get("unnumbered", False):
            numbers[page.file.src_uri] = None
        else:
            chapter += 1
            numbers[page.file.src_uri] = str(meta.get("chapter", chapter))
    return numbers


def sub_outside_code(
    pattern: re.Pattern[str], repl: Callable[[re.Match[str]], str], text: str
) -> str:
    """``pattern.sub(repl, text)`` on the text outside ``<pre>`` and ``<code>`` elements."""
    out: list[str] = []
    last = 0
    for code in CODE_RE.finditer(text):
        out.append(pattern.sub(repl, text[last : code.start()]))
        out.append(code.group(0))
        last = code.end()
    out.append(pattern.sub(repl, text[last:]))
    return "".join(out)


def page_source(page: Page) -> str | None:
    """The Markdown source of a page written in ``docs/``; ``None`` for one a plugin made."""
    path = Path(page.file.abs_src_path or "")
    if page.file.generated_by or not path.is_file():
        return None
    return path.read_text(encoding="utf-8")


def download_link(page: Page, target: str, text: str) -> str:
    """A link on ``page`` that downloads ``target`` (a path from the site's root)."""
    return f'<a href="{get_relative_url(target, page.url)}" download>{text}</a>'
