"""Measure what a browser transfers to show each page of a built site, and how fast it opens.

Usage::

    python -m rodrigues_site.page_weight SITE_DIR [--page PAGE ...] [--detail PAGE]
                                         [--repeat N] [--baseline PAGE] [--timeout S]
                                         [--max-mb MB] [--except PAGE ...] [--forms]
                                         [--chromium PATH]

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
responses one by one.

Then a second table: each page's bytes, its number of elements once loaded, and its time to
DOM-interactive, to the load event and to the first paint of content (from the browser's
navigation and paint timing, so the waits above do not count), each also as a ratio to the ``--baseline`` page (the site's 404 page by
default: Material's page with no content to speak of), which is measured in the same run.
Timings on a shared machine are noisy; the ratios are what compares (the load average is
printed with them). A first load of the baseline, not counted, starts the browser's services. With ``--repeat N``
every page is loaded N times, in N rounds over all pages, and the median of each is shown. With ``--max-mb``, the exit status is 1 when a page (other than the
``--except`` ones) transfers more than that many megabytes (10^6 bytes), uncompressed.

With ``--forms``, each page is measured beside the forms it would take under each lighter way
of showing its math (``rodrigues_site.page_forms``: MathML only, no math at all, rendering held
until parsed), written as ``NAME--FORM.html`` into a copy of the site, all in the same run;
a last table sets each page's ratios beside its forms'.

Each load is given ``--timeout`` seconds (120 by default) from navigation to the last response
read: a page that takes longer (its load event never comes, or its scripts keep the network
busy) is reported on the standard error, naming the page and the step it was waiting for, is
left out of the tables, and makes the exit status 1; the other pages are still measured. Each
load is also reported there as it ends, so a run that stalls shows where.

The browser is ``--chromium``, else ``$CHROMIUM``, else ``/usr/bin/chromium``, driven by the
``playwright`` package (no browser download needed).
"""

from __future__ import annotations

import argparse
import functools
import gzip
import http.server
import os
import shutil
import statistics
import sys
import tempfile
import threading
import time
import urllib.parse
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rodrigues_site.chromium_flags import HEADLESS_FLAGS
from rodrigues_site.page_forms import FORMS, form_name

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
BASELINE = "404.html"
#: Seconds one page's load may take, from navigation to the last response read.
TIMEOUT = 120.0
#: Seconds without an open request after which a page's network is idle.
IDLE = 0.5
#: Navigation timing of the document (milliseconds from its start) and its element count.
TIMING_JS = """() => {
  const [nav] = performance.getEntriesByType("navigation");
  return {
    elements: document.getElementsByTagName("*").length,
    interactive: nav.domInteractive - nav.startTime,
    paint: (performance.getEntriesByName("first-contentful-paint")[0] || {startTime: 0})
      .startTime,
    load: nav.loadEventEnd - nav.startTime,
  };
}"""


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
    #: Elements in the loaded document, and seconds from navigation start to
    #: DOM-interactive and to the end of the load event.
    elements: int = 0
    interactive: float = 0.0
    load: float = 0.0
    #: Seconds to the first paint of content (text or image): what a reader first sees.
    paint: float = 0.0
    #: Why the load was given up (the step that outlasted the timeout), or empty.
    error: str = ""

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


def measure(browser: Any, origin: str, page_path: str, timeout: float = TIMEOUT) -> Weight:
    """Load one page with an empty cache and record every response's body size.

    Every step shares one deadline, ``timeout`` seconds from navigation: past it the load is
    given up, and ``error`` names the step that was waiting.
    """
    from playwright.sync_api import Error as PlaywrightError
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    weight = Weight(page_path)
    deadline = time.monotonic() + timeout
    step = "the browser context"

    def left_ms() -> float:
        left = deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError
        return left * 1000

    context = browser.new_context()
    try:
        page = context.new_page()
        seen: list[Any] = []
        in_flight: set[Any] = set()
        last_activity = [time.monotonic()]

        def started(request: Any) -> None:
            in_flight.add(request)
            last_activity[0] = time.monotonic()

        def ended(request: Any) -> None:
            in_flight.discard(request)
            last_activity[0] = time.monotonic()

        page.on("response", seen.append)
        page.on("request", started)
        page.on("requestfinished", ended)
        page.on("requestfailed", ended)
        page.on("requestfailed", lambda request: weight.failed.append(request.url))
        step = "the load event"
        url = f"{origin}/{urllib.parse.quote(page_path)}"
        page.goto(url, wait_until="load", timeout=left_ms())
        # Idle: no request open for 0.5 s, so a script's late fetch (the search index) is
        # counted. Counted here from the requests themselves: Playwright's "networkidle" can
        # be lost for good when requests start and end before DOMContentLoaded (the slide
        # decks, whose fonts load while their scripts run), and a wait on it never returned.
        step = "the network to be idle for 0.5 s (a script keeps fetching)"
        while in_flight or time.monotonic() - last_activity[0] < IDLE:
            page.wait_for_timeout(min(100.0, left_ms()))
        step = "the page's timings"
        page.set_default_timeout(left_ms())
        timing = page.evaluate(TIMING_JS)
        weight.elements = int(timing["elements"])
        weight.interactive = float(timing["interactive"]) / 1000
        weight.load = float(timing["load"]) / 1000
        weight.paint = float(timing["paint"]) / 1000
        for response in seen:
            step = f"the body of {response.url}"
            left_ms()
            try:
                body = response.body()
            except PlaywrightError:  # a redirect or an aborted request has no body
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
    except (TimeoutError, PlaywrightTimeout):
        weight.error = f"{page_path}: gave up after {timeout:g} s waiting for {step}"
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


def median_weight(runs: list[Weight]) -> Weight:
    """One page's runs as one: the first run's responses, the median of each timing."""
    first = runs[0]
    return Weight(
        first.page,
        first.responses,
        sorted({url for run in runs for url in run.failed}),
        first.elements,
        statistics.median(run.interactive for run in runs),
        statistics.median(run.load for run in runs),
        statistics.median(run.paint for run in runs),
    )


def timing_table(weights: list[Weight], baseline: Weight | None, repeat: int) -> str:
    """Bytes, elements, time to DOM-interactive and to load, and their ratios to ``baseline``."""
    width = max(len("page"), *(len(w.page) for w in weights))
    head = (
        f"{'page':<{width}} {'MB':>7} {'elements':>8} {'inter s':>7} {'load s':>7}"
        f" {'paint s':>7} {'xMB':>6} {'xelem':>6} {'xinter':>6} {'xload':>6} {'xpaint':>6}"
    )
    what = "the median of" if repeat > 1 else "one load of"
    against = f"against {baseline.page}, measured in the same run" if baseline else "no baseline"
    lines = [
        f"time to DOM-interactive and to the load event, {what} {repeat} per page; x: ratio "
        + against,
        "",
        head,
        "-" * len(head),
    ]

    def ratio(value: float, base: float) -> str:
        return f"{value / base:>6.2f}" if baseline is not None and base > 0 else f"{'-':>6}"

    for w in sorted(weights, key=lambda w: w.interactive, reverse=True):
        row = f"{w.page:<{width}} {mb(w.total):>7} {w.elements:>8} {w.interactive:>7.2f}"
        row += f" {w.load:>7.2f} {w.paint:>7.2f}"
        if baseline is not None:
            row += f" {ratio(w.total, baseline.total)} {ratio(w.elements, baseline.elements)}"
            row += f" {ratio(w.interactive, baseline.interactive)}"
            row += f" {ratio(w.load, baseline.load)} {ratio(w.paint, baseline.paint)}"
        lines.append(row)
    return "\n".join(lines)


def forms_table(weights: list[Weight], baseline: Weight, pages: list[str]) -> str:
    """Each page's DOM-interactive and first paint against ``baseline``, as built and in each
    of its forms, side by side."""
    by_page = {w.page: w for w in weights}
    columns = ["as built", *FORMS]
    width = max(len("page"), *(len(p) for p in pages))
    head = f"{'page':<{width}} " + " ".join(f"{c:>17}" for c in columns)
    lines = [
        f"forms of each page: DOM-interactive / first paint, as ratios to {baseline.page}",
        "",
        head,
        "-" * len(head),
    ]
    for page in pages:
        cells = []
        for name in [page, *(form_name(page, form) for form in FORMS)]:
            w = by_page.get(name)
            if w is None:
                cells.append(f"{'-':>17}")
                continue
            inter = w.interactive / baseline.interactive
            cells.append(f"{f'{inter:.2f} / {w.paint / baseline.paint:.2f}':>17}")
        lines.append(f"{page:<{width}} " + " ".join(cells))
    return "\n".join(lines)


def write_forms(site: Path, pages: list[str], into: Path) -> list[str]:
    """A copy of ``site`` in ``into`` with each page's forms beside it; their paths."""
    shutil.copytree(site, into, dirs_exist_ok=True)
    written = []
    for page in pages:
        html = (site / page).read_text(encoding="utf-8")
        for form, make in FORMS.items():
            name = form_name(page, form)
            (into / name).write_text(make(html), encoding="utf-8")
            written.append(name)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="a built site (mkdocs build)")
    parser.add_argument("--page", action="append", default=[], help="measure only this page")
    parser.add_argument("--detail", action="append", default=[], help="list PAGE's responses")
    parser.add_argument("--max-mb", type=float, help="fail when a page transfers more")
    parser.add_argument(
        "--except", dest="exempt", action="append", default=[], help="a page --max-mb ignores"
    )
    parser.add_argument(
        "--repeat", type=int, default=1, help="load every page N times, show the medians"
    )
    parser.add_argument(
        "--baseline",
        help=f"the page the timings are compared with (default {BASELINE}, if the site has it)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=TIMEOUT,
        help=f"seconds one load may take before it is given up (default {TIMEOUT:g})",
    )
    parser.add_argument(
        "--forms",
        action="store_true",
        help="also measure each page as MathML only, without math, and rendered once parsed",
    )
    parser.add_argument("--chromium", help="the Chromium binary")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat must be a positive number of loads; got {args.repeat}")
    if not args.timeout > 0:
        parser.error(f"--timeout must be a positive number of seconds; got {args.timeout:g}")

    site: Path = args.site
    if not (site / "index.html").is_file():
        parser.error(f"SITE_DIR must be a built site with an index.html; got {site}")
    pages = args.page or pages_of(site)
    baseline = args.baseline or (BASELINE if (site / BASELINE).is_file() else None)
    missing = [p for p in [*pages, *args.detail, baseline or ""] if p and not (site / p).is_file()]
    if missing:
        parser.error(f"no such page in {site}: {', '.join(missing)}")
    chromium = args.chromium or os.environ.get("CHROMIUM") or "/usr/bin/chromium"
    if not Path(chromium).is_file():
        parser.error(f"--chromium must be a Chromium binary; {chromium} does not exist")

    if args.forms and baseline is None:
        parser.error("--forms compares pages with the baseline: the site has no 404.html")

    with tempfile.TemporaryDirectory(prefix="page-forms-") as copy:
        formed = [p for p in pages if p != baseline] if args.forms else []
        if formed:
            pages = [*pages, *write_forms(site, formed, Path(copy))]
            site = Path(copy)
        status, weights, base = measure_all(site, pages, baseline, chromium, args)
    if formed and base is not None:
        print()
        print(forms_table(weights, base, formed))
    return status


def measure_all(
    site: Path, pages: list[str], baseline: str | None, chromium: str, args: argparse.Namespace
) -> tuple[int, list[Weight], Weight | None]:
    """Load and print ``pages`` as ``main`` was asked; the exit status, every page's
    weight and the baseline's."""
    from playwright.sync_api import sync_playwright

    measured = sorted(set(pages) | set(args.detail) | ({baseline} if baseline else set()))
    runs: dict[str, list[Weight]] = {name: [] for name in measured}
    given_up: dict[str, str] = {}
    with serve(site) as origin, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            # One load not counted: the browser's first page pays for starting its renderer and
            # network service, which would count against whichever page comes first (404.html).
            measure(browser, origin, baseline or measured[0], args.timeout)
            # Rounds over all pages, so that a busy spell of the machine slows every page alike.
            for round_ in range(1, args.repeat + 1):
                for page_path in measured:
                    if page_path in given_up:
                        continue  # one timeout is enough: the page is not measured again
                    start = time.monotonic()
                    weight = measure(browser, origin, page_path, args.timeout)
                    took = time.monotonic() - start
                    if weight.error:
                        given_up[page_path] = weight.error
                        print(weight.error, file=sys.stderr, flush=True)
                    else:
                        runs[page_path].append(weight)
                    print(
                        f"round {round_}/{args.repeat}: {page_path} {took:.1f} s",
                        file=sys.stderr,
                        flush=True,
                    )
        finally:
            browser.close()
    weights = [median_weight(runs[name]) for name in measured if name not in given_up]
    base = next((w for w in weights if w.page == baseline), None)

    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"load average when done: {load} (on {os.cpu_count()} cores)")
    shown = [w for w in weights if w.page in pages]
    if shown:
        print(table(shown))
        print()
        print(timing_table(shown, base, args.repeat))
    for w in weights:
        if w.page in args.detail:
            print()
            print(detail(w))
        if w.failed:
            print(f"\n{w.page}: failed requests: {', '.join(w.failed)}", file=sys.stderr)
    for error in given_up.values():
        print(f"not measured: {error}", file=sys.stderr)
    status = 1 if given_up else 0
    if args.max_mb is not None:
        over = [w for w in weights if w.total > args.max_mb * MB and w.page not in args.exempt]
        for w in over:
            print(f"{w.page}: {mb(w.total)} MB > {args.max_mb} MB", file=sys.stderr)
        status = 1 if over else status
    return status, weights, base


if __name__ == "__main__":
    sys.exit(main())
