"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.teaching`.

MkDocs hook: the lecture plans and the objectives of the teaching page.
"""

from rodrigues_site.hooks.teaching import on_nav, on_page_markdown

__all__ = ["on_nav", "on_page_markdown"]
