"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.sitemap_root`.

MkDocs hook: list the site's root in sitemap.xml, so that Material's version selector
"""

from rodrigues_site.hooks.sitemap_root import on_post_build

__all__ = ["on_post_build"]
