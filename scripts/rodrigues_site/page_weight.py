"""Measure what a browser transfers to show each page of a built site.

Usage::

    python scripts/rodrigues_site/page_weight.py SITE_DIR [--page PAGE ...] [--detail PAGE]
                                           [--max-mb MB] [--except PAGE ...] [--chromium PATH]

Nothing is built: ``SITE_DIR`` is a site made by ``mkdocs build``. It is served over http from
a loopback server (no compression, as ``mkdocs serve``, ``file://`` and many static hosts do),
and every page (each ``*.html`` in it, or the ``--page`` ones) is loaded in headless Chromium
in a fresh browser context, so with an empty cache. Every response the page receives until the
network has been idle for half a second is counted, with the size of its body: the HTML, its
stylesheets and scripts, the fonts the stylesheets make Chromium fetch (only those the page's
text uses), images and SVG figures, and whatever the scripts fetch at load (the search index,
for one). This is the ground truth of "page weight", not an estimate from the markup.

Printed: one row per page, heaviest first, with the bytes per kind of resource, the total and
the total gzip-compressed (level 6, what servers commonly use: what the page would cost from a
server that compresses; woff2 fonts do not shrink). ``--detail PAGE`` lists that page's
responses one by one. With ``--max-mb``, the exit status is 1 when a page (other than the
``--except`` ones) transfers more than that many megabytes (10^6 bytes), uncompressed.

The browser is ``--chromium``, else ``$CHROMIUM``, else ``/usr/bin/chromium``, driven by the
``playwright`` package (no browser download needed).
"""

from __future__ import annotations

import argparse
import functools
import gzip
import http.server
import os
import sys
import threading
import urllib.parse
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rodrigues_site.chromium_flags import HEADLESS_FLAGS

CHROMIUM_ARGS = list(HEADLESS_FLAGS)
#: Columns of the table: Playwright's resource types, grouped.
KINDS = {
    "document": "html",
    "stylesheet": "css",
    "script": "js",
    "font": "font",
    "image": "image",
}
COLUMNS = ["html", "css", "js", "font", "image", "other"]
MB = 1_000_000


@dataclass
class Response:
    url: str
    kind: str
    size: int
    gzip_size: int


@dataclass
class Weight:
    page: str
    responses: list[Response] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)

    @property
    def total(self) -> int:
        return sum(r.size for r in self.responses)

    @property
    def total_gzip(self) -> int:
        return sum(r.gzip_size for r in self.responses)

    def by_kind(self, kind: str) -> int:
        return sum(r.size for r in self.responses if r.kind == kind)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:
        pass


@contextmanager
def serve(site: Path) -> Iterator[str]:
    """Serve ``site`` on a free loopback port; yields the origin, ``http://127.0.0.1:PORT``."""
    handler = functools.partial(QuietHandler, directory=str(site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, name="page-weight", daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()
        httpd.server_close()


def measure(browser: Any, origin: str, page_path: str) -> Weight:
    """Load one page with an empty cache and record every response's body size."""
    weight = Weight(page_path)
    context = browser.new_context()
    try:
        page = context.new_page()
        seen: list[Any] = []
        page.on("response", seen.append)
        page.on("requestfailed", lambda request: weight.failed.append(request.url))
        page.goto(f"{origin}/{urllib.parse.quote(page_path)}", wait_until="load")
        page.wait_for_load_state("networkidle")
        page.wait_for_timeout(500)  # a script's late fetch (the search index) is counted too
        for response in seen:
            try:
                body = response.body()
            except Exception:  # noqa: BLE001 (a redirect or an aborted request has no body)
                body = b""
            kind = KINDS.get(response.request.resource_type, "other")
            weight.responses.append(
                Response(
                    response.url.removeprefix(origin + "/"),
                    kind,
                    len(body),
                    len(gzip.compress(body, compresslevel=6, mtime=0)),
                )
            )
    finally:
        context.close()
    return weight


def pages_of(site: Path) -> list[str]:
    return sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html"))


def mb(n: int) -> str:
    return f"{n / MB:.3f}"


def table(weights: list[Weight]) -> str:
    width = max(len("page"), *(len(w.page) for w in weights))
    head = f"{'page':<{width}} {'req':>4} " + " ".join(f"{c:>6}" for c in COLUMNS)
    head += f" {'total':>7} {'gzip':>6}"
    lines = [
        "sizes in MB (10^6 bytes) of response bodies, as transferred uncompressed;",
        "gzip: the same bodies compressed (level 6)",
        "",
        head,
        "-" * len(head),
    ]
    for w in sorted(weights, key=lambda w: w.total, reverse=True):
        cells = " ".join(f"{mb(w.by_kind(c)):>6}" for c in COLUMNS)
        lines.append(
            f"{w.page:<{width}} {len(w.responses):>4} {cells} {mb(w.total):>7} "
            f"{mb(w.total_gzip):>6}"
        )
    return "\n".join(lines)


def detail(weight: Weight) -> str:
    lines = [f"{weight.page}: {len(weight.responses)} responses"]
    width = max(len(r.url) for r in weight.responses)
    for r in sorted(weight.responses, key=lambda r: r.size, reverse=True):
        lines.append(f"  {r.url:<{width}} {r.kind:>6} {r.size:>9} {r.gzip_size:>9}")
    lines.append(f"  {'total':<{width}} {'':>6} {weight.total:>9} {weight.total_gzip:>9}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="a built site (mkdocs build)")
    parser.add_argument("--page", action="append", default=[], help="measure only this page")
    parser.add_argument("--detail", action="append", default=[], help="list PAGE's responses")
    parser.add_argument("--max-mb", type=float, help="fail when a page transfers more")
    parser.add_argument(
        "--except", dest="exempt", action="append", default=[], help="a page --max-mb ignores"
    )
    parser.add_argument("--chromium", help="the Chromium binary")
    args = parser.parse_args(argv)

    site: Path = args.site
    if not (site / "index.html").is_file():
        parser.error(f"SITE_DIR must be a built site with an index.html; got {site}")
    pages = args.page or pages_of(site)
    missing = [p for p in [*pages, *args.detail] if not (site / p).is_file()]
    if missing:
        parser.error(f"no such page in {site}: {', '.join(missing)}")
    chromium = args.chromium or os.environ.get("CHROMIUM") or "/usr/bin/chromium"
    if not Path(chromium).is_file():
        parser.error(f"--chromium must be a Chromium binary; {chromium} does not exist")

    from playwright.sync_api import sync_playwright

    weights: list[Weight] = []
    with serve(site) as origin, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            for page_path in sorted(set(pages) | set(args.detail)):
                weights.append(measure(browser, origin, page_path))
        finally:
            browser.close()

    print(table([w for w in weights if w.page in pages]))
    for w in weights:
        if w.page in args.detail:
            print()
            print(detail(w))
        if w.failed:
            print(f"\n{w.page}: failed requests: {', '.join(w.failed)}", file=sys.stderr)
    if args.max_mb is not None:
        over = [w for w in weights if w.total > args.max_mb * MB and w.page not in args.exempt]
        for w in over:
            print(f"{w.page}: {mb(w.total)} MB > {args.max_mb} MB", file=sys.stderr)
        return 1 if over else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
