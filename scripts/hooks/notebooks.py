"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.notebooks`.

MkDocs hook: a Jupyter notebook for each chapter with code, and a link to it on the page.
"""

from rodrigues_site.hooks.notebooks import on_page_content, on_post_build, on_pre_build

__all__ = ["on_page_content", "on_post_build", "on_pre_build"]
