"""MkDocs hook: the print page (mkdocs-print-site-plugin) made correct and fast for this site.

One job. The plugin joins every page into ``print_page.html`` and makes each id unique by
prefixing it with the page's key, rewriting links to match. Its id rewriting has two
problems here, both mended by replacing its ``update_anchor_ids`` (looked up at call time
by its ``fix_internal_links``) with the function below:

* It rewrites ids only on headings, ``sup`` and ``li``, but links to every id: a link to an
  equation (``<div class="equation" id="eq-...">``) or a figure (``<figure id="fig-...">``)
  pointed at nothing in the print page. Here ``div`` and ``figure`` ids are rewritten too.
* Its pattern ``<([^\\s]+).*?id="..."`` scans from every tag to the next ``id=`` on the same
  line. KaTeX writes each formula as one long line of nested spans, so that scan is
  quadratic in the length of the line: it took most of a 15-minute build. The pattern here
  stays inside one tag and runs in linear time.

The plugin has no option for either, so the override stays: ``pyproject.toml`` pins the
plugin's versions it was checked on, and ``tests/build/test_upstream.py`` fails when the replaced
function changes.

And after the plugin has written the page, links that it made to names documented nowhere
on this site (``TypeError``, ``bool`` in the API reference's tables, which the API pages
show as plain text) are shown as plain text there too, so no link in the print page is
dead or wrong; and folded solutions and proofs are opened, so that they print.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority

log = logging.getLogger("mkdocs.plugins.rodrigues.print_page")

# Elements whose ids readers link to: headings, footnotes, equations, figures.
ANCHOR_RE = re.compile(r'<(h[1-6]|sup|li|div|figure)\b([^>]*?\sid=")([^"]*)"', re.IGNORECASE)


def update_anchor_ids(page_html: str, page_key: str) -> str:
    """Prefix the ids of linkable elements with the page key, in one linear pass.

    The API reference's headings (``rodrigues.inverse.log``) are unique across the site, so
    they keep their own id too, on an empty element before the heading: print-site resolves
    cross-references to an id that exists as it is, and otherwise by a fuzzy match over a
    set, which picked a chapter (``#inverse``) for ``log`` in some builds and not others.
    """

    def prefix(m: re.Match[str]) -> str:
        alias = f'<span id="{m[3]}"></span>' if m[3].startswith("rodrigues.") else ""
        return f'{alias}<{m[1]}{m[2]}{page_key}-{m[3]}"'

    return ANCHOR_RE.sub(prefix, page_html)


def on_config(config: Any) -> Any:
    try:
        from mkdocs_print_site_plugin import urls
    except ImportError:  # the print page is not built, nothing to mend
        return config
    if not hasattr(urls, "update_anchor_ids"):
        log.warning(
            "mkdocs-print-site-plugin changed: update_anchor_ids is gone; review this hook"
        )
        return config
    urls.update_anchor_ids = update_anchor_ids
    return config


AUTOREF_RE = re.compile(
    r'<a class="autorefs autorefs-internal"[^>]*?href="#([^"]+)"[^>]*>(.*?)</a>'
)
ID_RE = re.compile(r"""\sid=["']([^"']+)["']""")


# After print-site's own on_post_build, which writes print_page.html.
@event_priority(-100)
def on_post_build(config: Any) -> None:
    path = Path(config.site_dir) / "print_page.html"
    if not path.is_file():
        return
    text = path.read_text(encoding="utf-8")
    ids = set(ID_RE.findall(text))

    def unwrap(m: re.Match[str]) -> str:
        # Names not documented here (Python's and numpy's) are plain text on the API pages;
        # print-site links them by a fuzzy match to whatever id contains them ("int" ->
        # "#print-page-toc"), so they are shown as plain text in the print page too.
        name = re.sub(r"<[^>]+>", "", m[2]).strip().removesuffix("()")
        target = m[1].rsplit(".", 1)[-1]
        documented = "rodrigues." in m[1] and (name == target or name.endswith("." + target))
        return m[0] if m[1] in ids and documented else m[2]

    fixed = AUTOREF_RE.sub(unwrap, text)
    # Solutions and proofs fold on screen; on paper they are shown.
    fixed = re.sub(r"<details(?![^>]*\bopen\b)", "<details open", fixed)
    if fixed != text:
        path.write_text(fixed, encoding="utf-8")
