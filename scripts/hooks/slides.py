"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.slides`.

MkDocs hook: a reveal.js slide deck for every lecture of the teaching plan, from the pages.
"""

from rodrigues_site.hooks.slides import (
    on_files,
    on_page_content,
    on_page_markdown,
    on_post_build,
    on_post_page,
)

__all__ = ["on_files", "on_page_content", "on_page_markdown", "on_post_build", "on_post_page"]
