"""Benchmark rodrigues.exp / rodrigues.log against scipy.spatial.transform.Rotation.

Prints one table, measured in one run on this machine:

* throughput of batched exp and log at N = 10^6 (median of interleaved repeats, ns/vector),
* single-call latency for one vector / one matrix (mean over 100 of them from the batch,
  best of several timeit rounds, us),

  both in CPU time of this process (time.process_time), so that other processes on a shared
  machine inflate them less than wall-clock time would; ours and scipy's alternate, so both
  see the same conditions,
* peak extra memory of a batched call (tracemalloc peak minus the output, as a multiple of the
  output's size),
* the largest error per angle regime, in units of float64 eps, for ours and scipy, over 10^5
  samples per regime, screened in long double and the worst re-measured against a 60-digit
  mpmath reference (rodrigues.reference): exp entrywise, absolute up to pi and relative to
  |omega| beyond it; log componentwise, relative to |omega| (the reference inverts the
  float64 matrix given to both, via the nearest rotation); and the exp(log R) round trip,
  entrywise, with beside it the same round trip through the correctly rounded log and exp
  (``rodrigues.reference`` rounded to float64), which is what the best float64 functions
  give on the same samples: near pi the components of omega lie in [2, 4), where float64's
  spacing is 2 eps, so even that round trip is not exact.

A full run takes about 3 minutes, most of it the long double screens and mpmath.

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


def latency(f: Callable[[Any], object], items: list[Any]) -> float:
    """Best-of-7 mean CPU time of one call f(item), over a mix of items, in microseconds.

    A mix, because the cost depends on the input: log takes one of three branches by angle.
    """
    rounds = max(1, 2000 // len(items))

    def run() -> None:
        for item in items:
            f(item)

    best = min(timeit.repeat(run, number=rounds, repeat=7, timer=time.process_time))
    return best / (rounds * len(items)) * 1e6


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


def exp_scale(w: np.ndarray) -> np.ndarray:
    """What exp's error is measured relative to: 1 up to pi (absolute), |omega| beyond it."""
    phi = np.linalg.norm(w, axis=-1)
    return np.where(phi > np.pi, phi, 1.0)


def exp_error(r: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Per sample: max_ij |R_ij - exact_ij| (relative to |omega| beyond pi) in eps, by mpmath."""
    exact = exp_reference(w, as_mpmath=True)
    diff = np.abs(exact - r.astype(object)).astype(float).max(axis=(-2, -1))
    return diff / exp_scale(w) / EPS


def log_error(w: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """Per sample: max_i |omega_i - exact_i| / max(|exact|, tiny) in eps."""
    diff = np.abs(exact - w.astype(object)).astype(float).max(axis=-1)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    return diff / np.maximum(norm, 1e-300) / EPS


# The screen: every sample's error is first estimated against a long double evaluation (64-bit
# significand: its own errors are about 2^-11 of a float64 rounding), written here
# independently of the library; the samples with the largest estimates are then measured
# against the 60-digit mpmath reference, and the largest of those measurements is reported.
# Thousands of samples per regime are needed to find the worst cases (300 missed half of the
# error), and mpmath takes about a millisecond a sample.
WIDE = np.longdouble


def _hat_wide(w: np.ndarray) -> np.ndarray:
    k = np.zeros((*w.shape[:-1], 3, 3), dtype=WIDE)
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return k


def exp_wide(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula in long double (half-angle form), unrounded."""
    v = w.astype(WIDE)
    phi = np.sqrt((v * v).sum(axis=-1))
    safe = np.where(phi > 0, phi, 1)
    a = np.where(phi > 0, np.sin(phi) / safe, 1)
    b = np.where(phi > 0, 2 * (np.sin(phi / 2) / safe) ** 2, 0.5)
    k = _hat_wide(v)
    return np.eye(3, dtype=WIDE) + a[..., None, None] * k + b[..., None, None] * (k @ k)


def log_wide(r: np.ndarray) -> np.ndarray:
    """log of the rotation nearest to R in long double (Newton-Schulz, then a quaternion)."""
    q = r.astype(WIDE)
    eye = np.eye(3, dtype=WIDE)
    for _ in range(3):
        q = q @ (1.5 * eye - 0.5 * (np.swapaxes(q, -1, -2) @ q))
    tr = q[:, 0, 0] + q[:, 1, 1] + q[:, 2, 2]
    quat = np.empty((q.shape[0], 4), dtype=WIDE)
    case = np.stack([tr, q[:, 0, 0], q[:, 1, 1], q[:, 2, 2]], axis=-1).argmax(axis=-1)
    for c in range(4):
        m = case == c
        a = q[m]
        if c == 0:
            q0 = np.sqrt(1 + tr[m]) / 2
            quat[m, 0] = q0
            quat[m, 1] = (a[:, 2, 1] - a[:, 1, 2]) / (4 * q0)
            quat[m, 2] = (a[:, 0, 2] - a[:, 2, 0]) / (4 * q0)
            quat[m, 3] = (a[:, 1, 0] - a[:, 0, 1]) / (4 * q0)
        else:
            i, j, k = c - 1, c % 3, (c + 1) % 3
            qi = np.sqrt(1 + 2 * a[:, i, i] - tr[m]) / 2
            quat[m, 1 + i] = qi
            quat[m, 0] = (a[:, k, j] - a[:, j, k]) / (4 * qi)
            quat[m, 1 + j] = (a[:, j, i] + a[:, i, j]) / (4 * qi)
            quat[m, 1 + k] = (a[:, k, i] + a[:, i, k]) / (4 * qi)
    quat[quat[:, 0] < 0] *= -1
    # A symmetric matrix (a half turn): +-pi n are both logarithms; rodrigues.log and
    # log_reference return the one whose largest-magnitude component is positive.
    half = np.flatnonzero((r == np.swapaxes(r, -1, -2)).all(axis=(-2, -1)) & (tr < 0))
    big = np.abs(quat[half, 1:]).argmax(axis=-1)
    quat[half[quat[half, 1 + big] < 0]] *= -1
    vec = quat[:, 1:]
    norm = np.sqrt((vec * vec).sum(axis=-1))
    angle = 2 * np.arctan2(norm, quat[:, 0])
    factor = np.where(norm > 0, angle / np.where(norm > 0, norm, 1), 2)
    return factor[:, None] * vec


def worst(
    estimate: np.ndarray, measure: Callable[[np.ndarray], np.ndarray], k: int, kind: str
) -> float:
    """The largest mpmath-measured error among the k samples with the largest estimates."""
    top = np.argsort(-estimate, kind="stable")[:k]
    exact = measure(top)
    # How far the screen was from mpmath, on rounding-sized errors (not on a flipped sign).
    sized = (exact < 100) & (estimate[top] < 100)
    if sized.any():
        gap = float(np.abs(exact - estimate[top])[sized].max())
        SCREEN_GAP[kind] = max(SCREEN_GAP.get(kind, 0.0), gap)
    return float(exact.max())


SCREEN_GAP: dict[str, float] = {}


def exp_worst(r: np.ndarray, w: np.ndarray, k: int) -> float:
    diff = np.abs(r.astype(WIDE) - exp_wide(w)).max(axis=(-2, -1)).astype(float)
    estimate = diff / exp_scale(w) / EPS
    return worst(estimate, lambda i: exp_error(r[i], w[i]), k, "exp")


def log_worst(w: np.ndarray, rr: np.ndarray, k: int) -> float:
    ref = log_wide(rr)
    diff = np.abs(w.astype(WIDE) - ref).max(axis=-1).astype(float)
    estimate = diff / np.maximum(np.sqrt((ref * ref).sum(axis=-1)).astype(float), 1e-300) / EPS
    return worst(
        estimate, lambda i: log_error(w[i], log_reference(rr[i], as_mpmath=True)), k, "log"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer samples and repeats")
    args = parser.parse_args()
    n_big = 10**6
    repeats = 3 if args.quick else 7
    samples = 3000 if args.quick else 100_000

    rng = np.random.default_rng(1)
    w = rng.normal(size=(n_big, 3))
    r = exp(w)
    # 100 single vectors and matrices from the batch: small, moderate and near-pi angles in
    # the proportions of a normal sample (log's single path has one branch for each).
    w1 = [v.copy() for v in w[:100]]
    r1 = [m.copy() for m in r[:100]]

    rows: list[tuple[str, str, str, str]] = []

    def add(what: str, ours: float, theirs: float, unit_: str, fmt: str = "{:.1f}") -> None:
        ratio = ours / theirs if theirs else float("nan")
        # An error of 2|omega| (the axis with the wrong sign) is some 10^16 eps: in e-notation.
        cells = [
            "n/a" if math.isnan(v) else (f"{v:.2g}" if v >= 1e6 else fmt.format(v)) + unit_
            for v in (ours, theirs)
        ]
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
        "exp, one (3,) vector, mean of 100 (us)",
        latency(exp, w1),
        latency(lambda v: Rotation.from_rotvec(v).as_matrix(), w1),
        "",
        "{:.2f}",
    )
    add(
        "log, one (3, 3) matrix, mean of 100 (us)",
        latency(log, r1),
        latency(lambda m: Rotation.from_matrix(m).as_rotvec(), r1),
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

    k = 12 if args.quick else 40
    for name, wr in regimes(samples).items():
        add(
            f"exp max error, {name} (eps)",
            exp_worst(exp(wr), wr, k),
            exp_worst(Rotation.from_rotvec(wr).as_matrix(), wr, k),
            "",
            "{:.3f}",
        )
    for name, wr in regimes(samples).items():
        if name in ("pi..10 (beyond pi)", "10..1e6"):
            continue
        # Both logs are given the rotations rounded once from long double: within 0.5 ulp
        # plus ~2^-64 of the exact ones (exp_reference's correctly rounded matrices but for
        # about one entry in 300, which differs by one ulp), 10^5 in seconds instead of minutes.
        rr = exp_wide(wr).astype(np.float64)
        add(
            f"log max error, {name} (eps)",
            log_worst(log(rr), rr, k),
            log_worst(Rotation.from_matrix(rr).as_rotvec(), rr, k),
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
        # The same round trip through the correctly rounded log and exp: screened in long
        # double, the worst k measured through the mpmath reference.
        estimate = (
            np.abs(exp_wide(log_wide(rr).astype(np.float64)).astype(np.float64) - rr).max(
                axis=(-2, -1)
            )
            / EPS
        )

        def floor_of(i: np.ndarray, rr: np.ndarray = rr) -> np.ndarray:
            back = exp_reference(log_reference(rr[i]))
            return np.abs(back - rr[i]).max(axis=(-2, -1)) / EPS

        add(
            f"  same, correctly rounded log and exp, {name} (eps)",
            worst(estimate, floor_of, k, "round trip"),
            math.nan,
            "",
            "{:.3f}",
        )

    import scipy

    print(
        f"# numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}; "
        f"{os.cpu_count()} cpus, load average {os.getloadavg()[0]:.1f}; "
        f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}; "
        f"{samples} samples per regime (the worst {k} of each screened in long double, then "
        "measured against mpmath; the screens were within "
        + ", ".join(f"{v:.3f} eps ({name})" for name, v in SCREEN_GAP.items())
        + " of it there), "
        f"{repeats} repeats"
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
