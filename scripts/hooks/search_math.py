"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.search_math`.

MkDocs hook: the search index reads like the page, and gives no solution away.
"""

from rodrigues_site.hooks.search_math import on_page_context

__all__ = ["on_page_context"]
