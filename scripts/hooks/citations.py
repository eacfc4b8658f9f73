"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.citations`.

MkDocs hook: each entry of the references page links back to the pages that cite it.
"""

from rodrigues_site.hooks.citations import on_nav, on_page_markdown

__all__ = ["on_nav", "on_page_markdown"]
