r"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.exercises`.

MkDocs hook: exercises numbered by chapter, with their difficulty, and ``\exref`` links.
"""

from rodrigues_site.hooks.exercises import on_nav, on_page_content, on_page_markdown

# The registry of labels reports the unknown ones once every page is rendered.
from rodrigues_site.labels import on_env

__all__ = ["on_env", "on_nav", "on_page_content", "on_page_markdown"]
