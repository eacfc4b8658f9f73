r"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.exercises`.

MkDocs hook: exercises numbered by chapter, with their difficulty, and ``\exref`` links.
"""

from rodrigues_site.hooks.exercises import on_nav, on_page_content

__all__ = ["on_nav", "on_page_content"]
