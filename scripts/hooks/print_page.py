"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.print_page`.

MkDocs hook: the print page (mkdocs-print-site-plugin) made correct and fast for this site.
"""

from rodrigues_site.hooks.print_page import on_config, on_post_build

__all__ = ["on_config", "on_post_build"]
