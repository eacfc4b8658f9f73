"""The whole site as one HTML document, the source of the book PDF (``make pdf``).

Every page of ``nav`` (``mkdocs.yml``), in order, as its built ``<article>``, inside the
shell of the built home page (its stylesheets, head and footer): the parts of ``nav``
(Derivation, Numerics, ...) are sections with a title of their own, each page a section
whose id is its key (``api/inverse.html`` is ``api-inverse``). Every id of a page is
prefixed with the page's key, and every link is rewritten to match: a link to a page of the
book (``inverse.html#eq-log``) goes to its place in the book (``#inverse-eq-log``), a link to
any other file of the site (a figure, a CSV, a notebook) keeps pointing at that file, and a
link that leaves the site stays as it is. So every equation, figure and section reference
of the site resolves inside the book.

The document is made on demand from a built site and is not part of it: as a page of the
site (what a print plugin made before) it was 6 MB and 150,000 elements, which took a
browser over 20 s to open. :mod:`rodrigues_site.print_pdf` writes it into the site folder
(so that the pages' relative addresses hold), prints it and removes it. Its structure is
what ``print_pdf.js`` reads: ``#print-site-page`` holds a front section with the
``#print-page-toc`` placeholder for the cover and contents, then ``section.print-page``
elements, parts with the class ``md-section``.
"""

from __future__ import annotations

import html
import posixpath
import re
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from rodrigues_site.paths import ROOT

#: The file the book is written to, in the site folder, while it is printed.
BOOK = "book.html"
ARTICLE_RE = re.compile(r"(<article\b[^>]*>)(.*?)(</article>)", re.DOTALL)
ID_RE = re.compile(r'(<[a-zA-Z][^>]*?\sid=")([^"]*)"')
URL_RE = re.compile(r'(\s(?:href|src)=")([^"]*)"')
TITLE_RE = re.compile(r"<title>.*?</title>", re.DOTALL)
CANONICAL_RE = re.compile(r'(<link rel="canonical" href=")([^"]*)"')
#: Each page and each part starts a sheet; a part's title stands alone on its own.
STYLE = """<style>
@media print {
  #print-site-page section.print-page { break-before: page; }
  #print-site-page > section.print-page:first-of-type { break-before: avoid; }
  #print-site-page section.md-section > h1 {
    padding: 30vh 0 0; font-size: 2.5em; text-align: center; break-after: page;
  }
}
</style>"""


class BookError(RuntimeError):
    """The book could not be made from the site; the message says why."""


@dataclass
class Part:
    """A section of ``nav``: its title and what it holds (pages and parts)."""

    title: str
    children: list[Part | str] = field(default_factory=list)


def _nav_config(config: Path) -> list[Any]:
    # A safe loader of its own, for which tags (!ENV, !!python/name) read as nothing.
    loader: Any = type("NavLoader", (yaml.SafeLoader,), {})
    loader.add_multi_constructor("", lambda loader, suffix, node: None)
    loader.add_multi_constructor("!", lambda loader, suffix, node: None)
    data = yaml.load(config.read_text(encoding="utf-8"), Loader=loader)
    nav = data.get("nav") if isinstance(data, dict) else None
    if not isinstance(nav, list):
        msg = f"{config} has no nav list"
        raise BookError(msg)
    return nav


def nav_tree(config: Path = ROOT / "mkdocs.yml") -> list[Part | str]:
    """``nav`` as parts and built page names (``convergence.html``), in order."""

    def walk(items: list[Any]) -> list[Part | str]:
        out: list[Part | str] = []
        for item in items:
            if isinstance(item, str):
                out.append(item.removesuffix(".md") + ".html")
            elif isinstance(item, dict):
                for title, value in item.items():
                    if isinstance(value, list):
                        out.append(Part(str(title), walk(value)))
                    elif isinstance(value, str) and value.endswith(".md"):
                        out.append(value.removesuffix(".md") + ".html")
        return out

    return walk(_nav_config(config))


def pages_of(tree: list[Part | str]) -> list[str]:
    """The page names of a nav tree, in order."""
    out: list[str] = []
    for item in tree:
        out.extend(pages_of(item.children) if isinstance(item, Part) else [item])
    return out


def page_key(name: str) -> str:
    """A page's section id in the book: its name without ``.html``, ``/`` as ``-``."""
    return name.removesuffix(".html").replace("/", "-").strip("-") or "index"


def _part_key(title: str) -> str:
    return "section-" + (re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-") or "part")


def rewrite(article: str, name: str, pages: set[str]) -> str:
    """``article`` of page ``name`` with its ids prefixed and its links pointed into the book."""
    key = page_key(name)
    text = ID_RE.sub(lambda m: f'{m[1]}{key}-{m[2]}"', article)

    def url(m: re.Match[str]) -> str:
        value = html.unescape(m[2])
        parts = urllib.parse.urlsplit(value)
        if parts.scheme or parts.netloc:
            return m[0]
        if not parts.path:
            return f'{m[1]}#{key}-{html.escape(parts.fragment)}"' if parts.fragment else m[0]
        target = posixpath.normpath(posixpath.join(posixpath.dirname(name), parts.path))
        if target in pages:
            anchor = page_key(target) + (f"-{parts.fragment}" if parts.fragment else "")
            return f'{m[1]}#{html.escape(anchor)}"'
        rest = urllib.parse.urlunsplit(("", "", target, parts.query, parts.fragment))
        return f'{m[1]}{html.escape(rest)}"'

    return URL_RE.sub(url, text)


def book_html(site: Path, config: Path = ROOT / "mkdocs.yml") -> str:
    """The book of the built ``site``: every page of ``config``'s nav, in one document."""
    tree = nav_tree(config)
    pages = pages_of(tree)
    missing = [name for name in pages if not (site / name).is_file()]
    if missing:
        msg = f"{site} lacks the pages {missing} of the nav: build the site first (`mkdocs build`)"
        raise BookError(msg)
    names = set(pages)

    def section(item: Part | str) -> str:
        if isinstance(item, Part):
            key = _part_key(item.title)
            inner = "".join(section(child) for child in item.children)
            title = html.escape(item.title)
            return (
                f'<section class="print-page md-section" id="{key}">'
                f'<h1 id="{key}-title">{title}</h1>{inner}</section>'
            )
        found = ARTICLE_RE.search((site / item).read_text(encoding="utf-8"))
        if found is None:
            msg = f"{site / item} has no <article>: is it a page of this site?"
            raise BookError(msg)
        body = rewrite(found[2], item, names)
        return f'<section class="print-page" id="{page_key(item)}">{body}</section>'

    shell = (site / pages[0]).read_text(encoding="utf-8")
    found = ARTICLE_RE.search(shell)
    if found is None:
        msg = f"{site / pages[0]} has no <article>"
        raise BookError(msg)
    body = (
        '<div id="print-site-page">'
        '<section class="print-page" id="print-front"><div id="print-page-toc"></div></section>'
        + "".join(section(item) for item in tree)
        + "</div>"
    )
    text = shell[: found.start(2)] + body + shell[found.end(2) :]
    # The shell's own links (header, footer) are the home page's: at the site's root too.
    canonical = CANONICAL_RE.search(text)
    if canonical is not None:
        base = canonical[2].rsplit("/", 1)[0] + "/"
        text = CANONICAL_RE.sub(lambda m: f'{m[1]}{html.escape(base + BOOK)}"', text, count=1)
    return text.replace("</head>", STYLE + "</head>", 1)


def write_book(site: Path, config: Path = ROOT / "mkdocs.yml") -> Path:
    """Write the book into ``site`` (as :data:`BOOK`); returns its path."""
    path = site / BOOK
    path.write_text(book_html(site, config), encoding="utf-8")
    return path
