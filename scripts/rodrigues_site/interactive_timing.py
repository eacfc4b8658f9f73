"""Measure how long the interactive figures take to update after a control moves.

Usage::

    python scripts/rodrigues_site/interactive_timing.py SITE_DIR [--moves 100] [--chromium PATH]

Nothing is built: ``SITE_DIR`` is a site made by ``mkdocs build``. Each figure page is served
from a loopback server and opened in headless Chromium at 1280 px; for each control, the
script moves it ``--moves`` times (the range input's value stepped and an ``input`` event
dispatched, as a drag or an arrow key does) and times, in the page, each move from the event to
the end of the layout it causes (``update``: the figure's computation, its SVG and its
numbers, then a forced layout), and to the next animation frame (``frame``: what a reader waits
for before the screen can change). The peer, measured in the same run and interleaved move by
move, is the same move of a range input that nothing listens to, with the same forced
layout: what the browser and this harness cost without the figure. Printed: one row per
(figure, control, state) with the median, 95th percentile and maximum of the update, the
median frame, the peer's median, the ratio of the medians, and the ratio of the median update
to the frame budget of a 60 Hz screen (16.7 ms). The machine's load average is printed too:
on a shared machine the tails (p95, max) are mostly time the page waited for a core.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import os
import statistics
import sys
import threading
from pathlib import Path
from typing import Any

from rodrigues_site.chromium_flags import HEADLESS_FLAGS

FRAME_MS = 1000.0 / 60.0
#: (page, figure id, query that sets the starting state, control suffix, values to step over)
CASES = [
    ("convergence.html", "fig-partial-sum-explorer", "?phi=2&N=5", "phi-range", (0.0, 40.0)),
    ("convergence.html", "fig-partial-sum-explorer", "?phi=30&N=150&float64=1", "phi-range", (0.0, 40.0)),
    ("convergence.html", "fig-partial-sum-explorer", "?phi=40&N=0&float64=1", "terms-range", (0, 150)),
    ("geometry.html", "fig-geometry-explorer", "", "angle-range", (-360, 360)),
    ("geometry.html", "fig-geometry-explorer", "", "view-az-range", (-180, 180)),
    ("geometry.html", "fig-geometry-explorer", "", "axis-el-range", (-90, 90)),
]  # fmt: skip

MOVES_JS = """
async ([id, control, lo, hi, moves]) => {
  const input = document.getElementById(`${id}-${control}`);
  const figure = document.getElementById(id);
  const peer = document.createElement("input");
  peer.type = "range";
  peer.min = String(lo);
  peer.max = String(hi);
  document.body.appendChild(peer);
  const update = [];
  const frame = [];
  const idle = [];
  for (let i = 0; i < moves; i++) {
    const value = lo + ((hi - lo) * ((i * 37) % moves)) / (moves - 1);
    const before = performance.now();
    peer.value = String(value);
    peer.dispatchEvent(new Event("input", { bubbles: true }));
    figure.getBoundingClientRect();
    idle.push(performance.now() - before);
    const start = performance.now();
    input.value = String(value);
    input.dispatchEvent(new Event("input", { bubbles: true }));
    figure.getBoundingClientRect();
    update.push(performance.now() - start);
    await new Promise((done) => requestAnimationFrame(() => done()));
    frame.push(performance.now() - start);
  }
  peer.remove();
  return { update, frame, idle };
}
"""


class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:
        pass


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("site", type=Path)
    parser.add_argument("--moves", type=int, default=100)
    parser.add_argument("--chromium", default=os.environ.get("CHROMIUM", "/usr/bin/chromium"))
    args = parser.parse_args()
    if not (args.site / "convergence.html").is_file():
        parser.error(f"{args.site} holds no built site (no convergence.html)")
    if args.moves < 2:
        parser.error(f"--moves must be at least 2; got {args.moves}")
    from playwright.sync_api import Error, sync_playwright

    handler = functools.partial(Quiet, directory=str(args.site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    origin = f"http://127.0.0.1:{httpd.server_address[1]}/"
    header = (
        f"{'figure':<25} {'control':<14} {'start':<25} "
        f"{'update ms: median':>17} {'p95':>6} {'max':>6} {'frame':>6} "
        f"{'peer':>6} {'update/peer':>11} {'update/16.7 ms':>14}"
    )
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{args.moves} moves per row, headless Chromium, 1280 x 900; load average {load}")
    print(header)
    print("-" * len(header))
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=args.chromium, args=list(HEADLESS_FLAGS))
            context = browser.new_context(viewport={"width": 1280, "height": 900})
            for page, figure, query, control, (lo, hi) in CASES:
                tab = context.new_page()
                errors: list[str] = []

                def record(error: Error, out: list[str] = errors) -> None:
                    out.append(str(error))

                tab.on("pageerror", record)
                tab.goto(origin + page + query, wait_until="load")
                tab.wait_for_selector(f"#{figure}[data-ready] .ix-body", state="attached")
                got = tab.evaluate(MOVES_JS, [figure, control, lo, hi, args.moves])
                tab.close()
                if errors:
                    print(f"page errors on {page}: {errors}", file=sys.stderr)
                    return 1
                up, fr, idle = got["update"], got["frame"], got["idle"]
                median, peer = statistics.median(up), statistics.median(idle)
                print(
                    f"{figure:<25} {control:<14} {query or '(defaults)':<25} "
                    f"{median:>17.2f} {percentile(up, 0.95):>6.2f} {max(up):>6.2f} "
                    f"{statistics.median(fr):>6.1f} {peer:>6.2f} "
                    f"{median / max(peer, 1e-3):>11.1f} {median / FRAME_MS:>14.3f}"
                )
            browser.close()
    finally:
        httpd.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
