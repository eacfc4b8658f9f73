"""MkDocs hook: keep the compiled Jinja templates between builds.

One job. Every build compiles the templates it renders from source: the theme's (once for
the pages, and once more for the print page, for which print-site asks the theme for a fresh
environment) and mkdocstrings' (about a hundred small templates for the API reference). That
compilation was about 0.8 s of a 6 s rebuild. Jinja can keep compiled templates in a bytecode
cache; this hook gives each of those environments one, in ``.cache/jinja/``
(``RODRIGUES_JINJA_CACHE`` moves it).

Jinja checks each cached template against a hash of its source and compiles it again when the
source changed; the output of a template does not depend on whether it was compiled now or
loaded. What else the compiled code depends on (the Jinja and Python versions, the
environment's syntax settings and extensions) names the cache's subfolder, so environments
that compile differently never share one.
"""

from __future__ import annotations

import hashlib
import logging
import os
import sys
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import Any

import jinja2
from mkdocs.plugins import event_priority

log = logging.getLogger("mkdocs.plugins.rodrigues.jinja_cache")

ROOT = Path(__file__).resolve().parents[2]
CACHE = Path(os.environ.get("RODRIGUES_JINJA_CACHE") or ROOT / ".cache" / "jinja")
#: Settings of an environment that change the code its templates compile to.
SYNTAX = (
    "block_start_string",
    "block_end_string",
    "variable_start_string",
    "variable_end_string",
    "comment_start_string",
    "comment_end_string",
    "line_statement_prefix",
    "line_comment_prefix",
    "trim_blocks",
    "lstrip_blocks",
    "newline_sequence",
    "keep_trailing_newline",
    "optimized",
)


def fingerprint(env: jinja2.Environment) -> str:
    """A name for what the compiled code of ``env``'s templates depends on, besides them."""
    autoescape = env.autoescape
    parts = [
        f"jinja2 {metadata.version('jinja2')}",
        f"python {sys.version_info[:3]}",
        f"autoescape {autoescape if isinstance(autoescape, bool) else autoescape.__qualname__}",
        "extensions " + " ".join(sorted(env.extensions)),
        *(f"{name} {getattr(env, name)!r}" for name in SYNTAX),
    ]
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]


def with_cache(env: jinja2.Environment, cache: Path = CACHE) -> jinja2.Environment:
    """Give ``env`` a bytecode cache in a subfolder of ``cache`` named by its fingerprint."""
    if env.bytecode_cache is None:
        folder = cache / fingerprint(env)
        folder.mkdir(parents=True, exist_ok=True)
        env.bytecode_cache = jinja2.FileSystemBytecodeCache(str(folder))
    return env


# After the plugins' own on_config, which set up mkdocstrings' handlers.
@event_priority(-100)
def on_config(config: Any) -> Any:
    theme = config.theme
    get_env: Callable[[], jinja2.Environment] = theme.get_env

    def cached_get_env() -> jinja2.Environment:
        return with_cache(get_env())

    # The build and print-site both call the theme's get_env for their environment.
    theme.get_env = cached_get_env

    plugin = config.plugins.get("mkdocstrings")
    if plugin is not None:
        handlers = plugin.handlers
        get_handler = handlers.get_handler

        def cached_get_handler(name: str, *args: Any, **kwargs: Any) -> Any:
            handler = get_handler(name, *args, **kwargs)
            env = getattr(handler, "env", None)
            if isinstance(env, jinja2.Environment):
                with_cache(env)
            return handler

        handlers.get_handler = cached_get_handler
    return config
