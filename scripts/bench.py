"""Benchmark rodrigues.exp / rodrigues.log against scipy.spatial.transform.Rotation.

Prints one table, measured in one run on this machine:

* throughput of batched exp and log at N = 10^6 (median of interleaved repeats, ns/vector),
* single-call latency for one vector / one matrix (best of several timeit rounds, us),

  both in CPU time of this process (time.process_time), so that other processes on a shared
  machine inflate them less than wall-clock time would; ours and scipy's alternate, so both
  see the same conditions,
* peak extra memory of a batched call (tracemalloc peak minus the output, as a multiple of the
  output's size),
* the largest error per angle regime, in units of float64 eps, for ours and scipy, against a
  60-digit mpmath reference (rodrigues.reference): exp entrywise, relative to max(1, |omega|);
  log componentwise, relative to |omega| (the reference inverts the float64 matrix given to
  both, via the nearest rotation); and the exp(log R) round trip, entrywise, with beside it
  the same round trip through the correctly rounded log and exp (``rodrigues.reference``
  rounded to float64), which is what the best float64 functions give on the same samples:
  near pi the components of omega lie in [2, 4), where float64's spacing is 2 eps, so even
  that round trip is not exact.

Run: ``uv run python scripts/bench.py`` (add ``--quick`` for fewer samples and repeats).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
import timeit
import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from rodrigues import exp, log
from rodrigues.reference import exp_reference, log_reference

EPS = float(np.finfo(np.float64).eps)


def interleaved(funcs: dict[str, Callable[[], object]], repeats: int) -> dict[str, list[float]]:
    """Run each function `repeats` times, alternating between them (fair under shared load)."""
    times: dict[str, list[float]] = {k: [] for k in funcs}
    for _ in range(repeats):
        for name, f in funcs.items():
            t0 = time.process_time()
            f()
            times[name].append(time.process_time() - t0)
    return times


def latency(f: Callable[[], object]) -> float:
    """Best-of-7 mean CPU time of one call, in microseconds."""
    number = 2000
    return min(timeit.repeat(f, number=number, repeat=7, timer=time.process_time)) / number * 1e6


def peak_extra(f: Callable[[], Any]) -> float:
    """tracemalloc peak during f() minus the size of its result, over the result's size.

    NaN when the result itself was not traced (memory allocated outside Python's and numpy's
    allocators, which tracemalloc cannot see).
    """
    tracemalloc.start()
    tracemalloc.reset_peak()
    base, _ = tracemalloc.get_traced_memory()
    out = f()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    size = out.nbytes
    if peak - base < size:
        return float("nan")
    return (peak - base - size) / size


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1)[:, None]


def regimes(n: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(2026)
    u = unit(rng, n)
    nearest_pi = np.pi  # the float nearest pi
    return {
        "0": np.zeros((4, 3)),
        "1e-300..1e-12": u * 10.0 ** rng.uniform(-300, -12, n)[:, None],
        "1e-12..1e-3": u * 10.0 ** rng.uniform(-12, -3, n)[:, None],
        "1e-3..3 (moderate)": u * rng.uniform(1e-3, 3.0, n)[:, None],
        "pi - 1e-12..pi": u * (nearest_pi - 10.0 ** rng.uniform(-16, -12, n))[:, None],
        "float nearest pi": u * nearest_pi,
        "pi..10 (beyond pi)": u * rng.uniform(np.pi, 10.0, n)[:, None],
        "10..1e6": u * 10.0 ** rng.uniform(1, 6, n)[:, None],
    }


def exp_error(r: np.ndarray, w: np.ndarray) -> float:
    exact = exp_reference(w, as_mpmath=True)
    diff = np.abs(exact - r.astype(object)).astype(float).max(axis=(-2, -1))
    return float((diff / np.maximum(1.0, np.linalg.norm(w, axis=-1))).max() / EPS)


def log_error(w: np.ndarray, exact: np.ndarray) -> float:
    diff = np.abs(exact - w.astype(object)).astype(float).max(axis=-1)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    return float((diff / np.maximum(norm, 1e-300)).max() / EPS)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer samples and repeats")
    args = parser.parse_args()
    n_big = 10**6
    repeats = 3 if args.quick else 7
    samples = 60 if args.quick else 300

    rng = np.random.default_rng(1)
    w = rng.normal(size=(n_big, 3))
    r = exp(w)
    w1 = w[0].copy()
    r1 = r[0].copy()

    rows: list[tuple[str, str, str, str]] = []

    def add(what: str, ours: float, theirs: float, unit_: str, fmt: str = "{:.1f}") -> None:
        ratio = ours / theirs if theirs else float("nan")
        cells = [("n/a" if math.isnan(v) else fmt.format(v) + unit_) for v in (ours, theirs)]
        rows.append((what, *cells, "n/a" if math.isnan(ratio) else f"{ratio:.2f}"))

    t = interleaved(
        {
            "ours": lambda: exp(w),
            "scipy": lambda: Rotation.from_rotvec(w).as_matrix(),
        },
        repeats,
    )
    add(
        "exp, batched N=1e6 (ns/vector)",
        statistics.median(t["ours"]) / n_big * 1e9,
        statistics.median(t["scipy"]) / n_big * 1e9,
        "",
    )
    t = interleaved(
        {
            "ours": lambda: log(r),
            "scipy": lambda: Rotation.from_matrix(r).as_rotvec(),
        },
        repeats,
    )
    add(
        "log, batched N=1e6 (ns/matrix)",
        statistics.median(t["ours"]) / n_big * 1e9,
        statistics.median(t["scipy"]) / n_big * 1e9,
        "",
    )
    add(
        "exp, one (3,) vector (us)",
        latency(lambda: exp(w1)),
        latency(lambda: Rotation.from_rotvec(w1).as_matrix()),
        "",
        "{:.2f}",
    )
    add(
        "log, one (3, 3) matrix (us)",
        latency(lambda: log(r1)),
        latency(lambda: Rotation.from_matrix(r1).as_rotvec()),
        "",
        "{:.2f}",
    )
    wm = w[:100_000]
    rm = r[:100_000]
    add(
        "exp, peak extra memory / output",
        peak_extra(lambda: exp(wm)),
        peak_extra(lambda: Rotation.from_rotvec(wm).as_matrix()),
        "",
        "{:.2f}",
    )
    add(
        "log, peak extra memory / output",
        peak_extra(lambda: log(rm)),
        peak_extra(lambda: Rotation.from_matrix(rm).as_rotvec()),
        "",
        "{:.2f}",
    )

    for name, wr in regimes(samples).items():
        add(
            f"exp max error, {name} (eps)",
            exp_error(exp(wr), wr),
            exp_error(Rotation.from_rotvec(wr).as_matrix(), wr),
            "",
            "{:.3f}",
        )
    for name, wr in regimes(samples).items():
        if name in ("pi..10 (beyond pi)", "10..1e6"):
            continue
        rr = exp_reference(wr)  # the correctly rounded rotation is what both logs are given
        exact = log_reference(rr, as_mpmath=True)
        add(
            f"log max error, {name} (eps)",
            log_error(log(rr), exact),
            log_error(Rotation.from_matrix(rr).as_rotvec(), exact),
            "",
            "{:.3f}",
        )
    for name, wr in regimes(samples).items():
        if name in ("pi..10 (beyond pi)", "10..1e6"):
            continue
        rr = exp(wr)
        ours = float(np.abs(exp(log(rr)) - rr).max() / EPS)
        rs = Rotation.from_rotvec(wr).as_matrix()
        theirs = float(
            np.abs(
                Rotation.from_rotvec(Rotation.from_matrix(rs).as_rotvec()).as_matrix() - rs
            ).max()
            / EPS
        )
        add(f"exp(log R) - R, {name} (eps)", ours, theirs, "", "{:.3f}")
        floor = float(np.abs(exp_reference(log_reference(rr)) - rr).max() / EPS)
        add(f"  same, correctly rounded log and exp, {name} (eps)", floor, math.nan, "", "{:.3f}")

    import scipy

    print(
        f"# numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}; "
        f"{os.cpu_count()} cpus, load average {os.getloadavg()[0]:.1f}; "
        f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}; "
        f"{samples} samples per regime, {repeats} repeats"
    )
    widths = [
        max(len(row[i]) for row in [("quantity", "ours", "scipy", "ours/scipy"), *rows])
        for i in range(4)
    ]
    header = ("quantity", "ours", "scipy", "ours/scipy")
    print("| " + " | ".join(h.ljust(wd) for h, wd in zip(header, widths, strict=True)) + " |")
    print("|" + "|".join("-" * (wd + 2) for wd in widths) + "|")
    for row in rows:
        print(
            "| "
            + row[0].ljust(widths[0])
            + " | "
            + " | ".join(c.rjust(wd) for c, wd in zip(row[1:], widths[1:], strict=True))
            + " |"
        )


if __name__ == "__main__":
    main()
