"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.figures`.

MkDocs hook: build the figures, put them on the site, number them and link references.
"""

from rodrigues_site.hooks.figures import on_files, on_nav, on_page_content, on_serve

# The registry of labels reports the unknown ones once every page is rendered.
from rodrigues_site.labels import on_env

__all__ = ["on_env", "on_files", "on_nav", "on_page_content", "on_serve"]
