"""MkDocs entry point: the events of :mod:`rodrigues_site.hooks.katex`.

MkDocs hook: math rendered at build time by KaTeX, equations numbered by chapter.
"""

from rodrigues_site.hooks.katex import (
    on_build_error,
    on_config,
    on_env,
    on_files,
    on_nav,
    on_page_content,
    on_page_markdown,
    on_post_build,
)

__all__ = [
    "on_build_error",
    "on_config",
    "on_env",
    "on_files",
    "on_nav",
    "on_page_content",
    "on_page_markdown",
    "on_post_build",
]
