"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.pdfs`.

MkDocs hook: the PDFs published with the site, and the links to them under each title.
"""

from rodrigues_site.hooks.pdfs import on_post_build

__all__ = ["on_post_build"]
