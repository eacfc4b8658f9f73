"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.site_address`.

MkDocs hook: what the site says about where it lives, taken from the build's settings.
"""

from rodrigues_site.hooks.site_address import on_files, on_page_markdown

__all__ = ["on_files", "on_page_markdown"]
