"""Benchmark rodrigues.exp / rodrigues.log against scipy.spatial.transform.Rotation.

Measures, in one process, on this machine:

* the cost per vector of exp and per matrix of log at every batch size N = 1 (one (3,) vector
  or (3, 3) matrix), 10, 100, ... 10^6, ours and scipy's
  (``Rotation.from_rotvec(w).as_matrix()``, ``Rotation.from_matrix(R).as_rotvec()``) in turns,
  the median of several repeats, in CPU time of this process (``time.process_time``), so that
  other processes on a shared machine inflate it less than wall-clock time would; only the
  ratios ours / scipy are comparable between runs;
* the floor numpy sets, two ways: the number of numpy calls (ufuncs, numpy functions, array
  methods) one call of exp and of log makes at each N, and the cost of that many of numpy's
  cheapest calls (a float64 add with ``out=`` on one element) plus, on all N items, the one
  transcendental function the formula cannot do without (``tan`` for exp, the long double
  ``arctan2`` for log); and the least kernel, timed in turns with ours and scipy's: the work
  every numpy exp (log) does whatever its formula, the norm, one ``tan`` and one pass writing
  each entry of the result (the skew part, the trace, one ``float64`` ``arctan2`` and one pass
  writing each component), with no arithmetic for the entries and no checks;
* log at exact half turns (the rotations exp(pi n) rounded to float64, whose sign needs the
  careful branch) beside log of ordinary rotations, N = 10^4;
* the peak extra memory of a batched call (tracemalloc peak minus the output, as a multiple of
  the output's size);
* the largest error per angle regime, in units of float64 eps, for ours and scipy, over 10^5
  samples per regime, screened in long double and the worst re-measured against a 60-digit
  mpmath reference (rodrigues.reference): exp entrywise, absolute up to pi and relative to
  |omega| beyond it; log componentwise, relative to |omega| (the reference inverts the
  float64 matrix given to both, via the nearest rotation); and the exp(log R) round trip,
  entrywise, with beside it the same round trip through the correctly rounded log and exp
  (near pi the components of omega lie in [2, 4), where float64's spacing is 2 eps, so even
  that round trip is not exact).

Progress goes to stderr, one line a step; the tables to stdout; ``--output FILE`` also writes
everything (machine, date, versions, settings, the tables) as JSON: ``make bench`` writes
``docs/data/bench.json``, from which the site's "Performance and accuracy" page and its figure
are drawn. ``--quick`` (``make bench QUICK=1``) takes fewer samples and repeats and writes no
file unless ``--output`` is given. A full run takes several minutes, most of it the long
double screens and mpmath.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import sys
import threading
import time
import tracemalloc
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

import rodrigues
from rodrigues import _guarantees as guarantees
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


def peak_extra(f: Callable[[], Any]) -> float:
    """tracemalloc peak during f() minus the size of its result, over the result's size.

    f runs in a new thread, whose first call keeps no scratch from earlier calls (the library
    keeps small scratch per thread): the peak is that of a first call. NaN when the result
    itself was not traced (memory allocated outside Python's and numpy's allocators, which
    tracemalloc cannot see).
    """
    result: list[Any] = []
    worker = threading.Thread(target=lambda: result.append(f()))
    tracemalloc.start()
    tracemalloc.reset_peak()
    base, _ = tracemalloc.get_traced_memory()
    worker.start()
    worker.join()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    size: int = result[0].nbytes
    if peak - base < size:
        return float("nan")
    return (peak - base - size) / size


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    norm: np.ndarray = np.linalg.norm(d, axis=1)
    units: np.ndarray = d / norm[:, None]
    return units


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
    diff: np.ndarray = np.abs(exact - r.astype(object)).astype(float).max(axis=(-2, -1))
    error: np.ndarray = diff / exp_scale(w) / EPS
    return error


def log_error(w: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """Per sample: max_i |omega_i - exact_i| / max(|exact|, tiny) in eps."""
    diff: np.ndarray = np.abs(exact - w.astype(object)).astype(float).max(axis=-1)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    error: np.ndarray = diff / np.maximum(norm, 1e-300) / EPS
    return error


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
    r: np.ndarray = np.eye(3, dtype=WIDE) + a[..., None, None] * k + b[..., None, None] * (k @ k)
    return r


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


def progress(message: str) -> None:
    """One line per step on stderr, with the time since the start."""
    print(f"[bench {time.perf_counter() - START:6.1f} s] {message}", file=sys.stderr, flush=True)


START = time.perf_counter()


def per_item_ns(
    ours: Callable[[], object], theirs: Callable[[], object], items: int, repeats: int, calls: int
) -> tuple[float, float]:
    """Median CPU time per item (vector or matrix) of ours and scipy's, interleaved, in ns."""
    times = per_item_times({"ours": ours, "scipy": theirs}, items, repeats, calls)
    return times["ours"], times["scipy"]


def per_item_times(
    funcs: dict[str, Callable[[], object]], items: int, repeats: int, calls: int
) -> dict[str, float]:
    """Median CPU time per item of each function, interleaved, in ns."""
    t = interleaved({k: _calls(f, calls) for k, f in funcs.items()}, repeats)
    scale = 1e9 / (items * calls)
    return {k: statistics.median(v) * scale for k, v in t.items()}


#: Rows per block of the comparison kernels below, as in the library: the scratch stays in the
#: cache however large the batch.
BLOCK = 4096


def blocked(
    kernel: Callable[[np.ndarray, np.ndarray, np.ndarray], object],
    x: np.ndarray,
    width: int,
    rows: int,
    shape: tuple[int, ...],
) -> np.ndarray:
    """Run ``kernel(block, out, scratch)`` on blocks of the (m, width) rows of ``x``, into
    (k, len(shape)) rows of a result of trailing shape ``shape``, with (rows, k) scratch."""
    flat = x.reshape(-1, width)
    m = flat.shape[0]
    out = np.empty((m, math.prod(shape)))
    scratch = np.empty((rows, min(m, BLOCK)))
    for start in range(0, m, BLOCK):
        block = flat[start : start + BLOCK]
        kernel(block, out[start : start + BLOCK], scratch[:, : block.shape[0]])
    return out.reshape((*x.shape[: x.ndim - (2 if width == 9 else 1)], *shape))


def floor_exp(w: np.ndarray) -> np.ndarray:
    """The least work any numpy exp does: the norm, one tangent of the half angle and one
    pass writing each of the nine entries into the (..., 3, 3) result; no arithmetic for the
    entries themselves, so the result is not a rotation."""
    return blocked(_floor_exp, w, 3, 13, (3, 3))


def _floor_exp(rows: np.ndarray, out: np.ndarray, buf: np.ndarray) -> None:
    wt = rows.T
    phi = _norm(wt, buf[0:3], buf[3])
    np.multiply(phi, 0.5, out=phi)
    np.tan(phi, out=phi)
    _write_rows(
        out, buf[4:13], lambda res: np.multiply(phi, wt[:, None], out=res.reshape(3, 3, -1))
    )


def plain_exp(w: np.ndarray) -> np.ndarray:
    r"""Rodrigues' formula in the fewest numpy calls found (22 a block), for comparison only:
    with $\mathbf g = \tan(\phi/2)\,\mathbf n$ and $f = 2/(1 + \mathbf g\cdot\mathbf g)$,
    $R_{ii} = 1 - f(g_j^2 + g_k^2)$ and $R_{ij} = f(g_i g_j \mp g_k)$, without the careful
    diagonal of `rodrigues.exp`, its guard at $\phi = 0$ or its check for overflow."""
    return blocked(_plain_exp, w, 3, 33, (3, 3))


def _plain_exp(rows: np.ndarray, out: np.ndarray, b: np.ndarray) -> None:
    wt = rows.T
    sq, phi, t, g, s, x, f, lin = b[0:3], b[3], b[4], b[5:10], b[10:15], b[15:18], b[18], b[19:24]
    _norm(wt, sq, phi)
    np.multiply(phi, 0.5, out=t)
    np.tan(t, out=t)
    np.divide(t, phi, out=t)
    np.multiply(t, wt, out=g[0:3])  # g_0, g_1, g_2, g_0, g_1: cyclic pairs are slices
    np.multiply(t, wt[0:2], out=g[3:5])
    np.multiply(g, g, out=s)
    np.add(s[1:4], s[2:5], out=x)
    np.add(x[0], s[0], out=f)
    np.add(f, 1.0, out=f)
    np.divide(2.0, f, out=f)

    def entries(o: np.ndarray) -> None:
        np.multiply(f, x, out=x)
        np.subtract(1.0, x, out=o[0::4])
        np.multiply(f, g, out=lin)
        np.multiply(lin[0:3], g[1:4], out=x)
        np.subtract(x[0:2], lin[2:4], out=o[1:6:4])
        np.subtract(x[2], lin[4], out=o[6])
        np.add(x[0:2], lin[2:4], out=o[3:8:4])
        np.add(x[2], lin[4], out=o[2])

    _write_rows(out, b[24:33], entries)


def floor_log(r: np.ndarray) -> np.ndarray:
    """The least work any numpy log does: the skew part, the trace, the angle by one
    ``float64`` arctan2 and one pass writing each of the three components; no check that the
    matrix is a rotation, no care at small angles or half turns."""
    return blocked(_floor_log, r, 9, 11, (3,))


def _floor_log(flat: np.ndarray, out: np.ndarray, buf: np.ndarray) -> None:
    rt = flat.T
    a, sq, c, s = buf[0:3], buf[3:6], buf[6], buf[7]
    np.subtract(rt[7], rt[5], out=a[0])
    np.subtract(rt[2], rt[6], out=a[1])
    np.subtract(rt[3], rt[1], out=a[2])
    _norm(a, sq, s)
    np.add(rt[0], rt[4], out=c)
    np.add(c, rt[8], out=c)
    np.subtract(c, 1.0, out=c)
    np.arctan2(s, c, out=c)
    np.divide(c, s, out=c)
    _write_rows(out, buf[8:11], lambda res: np.multiply(c, a, out=res))


def _norm(x: np.ndarray, sq: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out = sqrt((x_0^2 + x_1^2) + x_2^2) for (3, m) rows x, through the (3, m) scratch sq."""
    np.multiply(x, x, out=sq)
    np.add(sq[0], sq[1], out=out)
    np.add(out, sq[2], out=out)
    np.sqrt(out, out=out)
    return out


#: Rows below which the comparison kernels write their result straight into the transposed
#: output (see _write_rows).
_STRAIGHT = 1000


def _write_rows(
    out: np.ndarray, scratch: np.ndarray, last: Callable[[np.ndarray], object]
) -> None:
    """Write the (k, m) rows the call ``last(res)`` fills into the (m, k) ``out``, in the
    cheaper of two ways (measured): straight into the transposed view for small m, where
    each ufunc call costs more than its elements, and into contiguous ``scratch`` copied over
    in one pass for large m, where numpy's loop over a transposed output runs along its
    short axis."""
    if out.shape[0] < _STRAIGHT:
        last(out.T)
    else:
        last(scratch)
        np.copyto(out, scratch.T)


def check_comparators() -> None:
    """The plain formula computes the same rotations as exp, and the least log kernel the same
    rotation vectors as log away from 0 and pi, to a few rounding errors (else its timing
    would compare different work)."""
    w = np.random.default_rng(9).normal(size=(1000, 3))
    r = exp(w)
    moderate = exp(unit(np.random.default_rng(10), 1000) * 1.5)
    for what, got, want in (
        ("plain_exp", plain_exp(w), r),
        ("floor_log", floor_log(moderate), log(moderate)),
    ):
        gap = float(np.abs(got - want).max()) / EPS
        if not gap < 16:
            raise RuntimeError(f"{what} is {gap:.1f} eps from the library: not the same work")


def speed_rows(quick: bool, repeats: int) -> list[dict[str, Any]]:
    """exp and log against scipy at every batch size of guarantees.BATCH_SIZES."""
    check_comparators()
    rng = np.random.default_rng(1)
    rows: list[dict[str, Any]] = []
    budget = 10**3 if quick else 10**4  # items per timed call group
    for n in guarantees.BATCH_SIZES:
        w = rng.normal(size=(max(n, 100), 3))
        r = exp(w)
        calls = max(1, budget // max(n, 100))
        if n == 1:
            # One vector (one matrix) a call, 100 different ones in turn: log takes one of
            # three branches by angle, and a single input would time one branch only.
            ws, rs = [v.copy() for v in w[:100]], [m.copy() for m in r[:100]]
            cases = {
                "exp": {
                    "ours": _each(exp, ws),
                    "scipy": _each(_scipy_exp, ws),
                    "least": _each(floor_exp, ws),
                    "plain": _each(plain_exp, ws),
                },
                "log": {
                    "ours": _each(log, rs),
                    "scipy": _each(_scipy_log, rs),
                    "least": _each(floor_log, rs),
                },
            }
            items = 100
        else:
            wn, rn = w[:n], r[:n]
            cases = {
                "exp": {
                    "ours": partial(exp, wn),
                    "scipy": partial(_scipy_exp, wn),
                    "least": partial(floor_exp, wn),
                    "plain": partial(plain_exp, wn),
                },
                "log": {
                    "ours": partial(log, rn),
                    "scipy": partial(_scipy_log, rn),
                    "least": partial(floor_log, rn),
                },
            }
            items = n
        for function, funcs in cases.items():
            progress(f"speed: {function}, N = {n:,}")
            t = per_item_times(funcs, items, repeats, calls)
            row = {"function": function, "n": n}
            row.update({f"{who}_ns": ns for who, ns in t.items()})
            row["ratio"] = t["ours"] / t["scipy"]
            row["scipy_vs_least"] = t["scipy"] / t["least"]
            if "plain" in t:
                row["plain_vs_scipy"] = t["plain"] / t["scipy"]
            rows.append(row)
    return rows


class _Counted:
    """A ufunc (or one of its methods) whose calls are counted."""

    def __init__(self, item: Any, counter: list[int]) -> None:
        self._item, self._counter = item, counter

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        self._counter[0] += 1
        return self._item(*args, **kwargs)

    def __getattr__(self, name: str) -> Any:
        return _Counted(getattr(self._item, name), self._counter)


class _CountingNumpy:
    """numpy, with every ufunc call counted (the rest passed through)."""

    def __init__(self, counter: list[int]) -> None:
        self._counter = counter

    def __getattr__(self, name: str) -> Any:
        item = getattr(np, name)
        return _Counted(item, self._counter) if isinstance(item, np.ufunc) else item


def numpy_calls(f: Callable[[], object]) -> int:
    """The numpy calls one call of f makes inside the library: ufunc calls (through a
    counting stand-in for the library modules' ``np``) and calls of numpy's C functions and
    array methods (seen by a profile hook)."""
    from rodrigues import closed_form, inverse

    counter = [0]

    def hook(_frame: Any, event: str, arg: Any) -> None:
        if event == "c_call" and (
            isinstance(getattr(arg, "__self__", None), np.ndarray)
            or (getattr(arg, "__module__", None) or "").startswith("numpy")
        ):
            counter[0] += 1

    modules = (closed_form, inverse)
    saved = [getattr(m, "np") for m in modules]  # noqa: B009
    try:
        for m in modules:
            setattr(m, "np", _CountingNumpy(counter))  # noqa: B010 (mypy: np is not exported)
        sys.setprofile(hook)
        f()
    finally:
        sys.setprofile(None)
        for m, real in zip(modules, saved, strict=True):
            setattr(m, "np", real)  # noqa: B010
    return counter[0]


def floor_rows(speed: list[dict[str, Any]], repeats: int) -> list[dict[str, Any]]:
    """At each N: numpy calls per call of exp and log, and the floor they set (see the module
    docstring), against ours and scipy's measured times."""
    rng = np.random.default_rng(5)
    measured = {(r["function"], r["n"]): r for r in speed}
    rows = []
    for n in guarantees.BATCH_SIZES:
        progress(f"numpy floor, N = {n:,}")
        w = rng.normal(size=(n, 3)) if n > 1 else rng.normal(size=3)
        r = exp(w)
        one, out = np.ones(1), np.empty(1)
        a, c = np.ones(n), np.empty(n)
        wide = np.ones(n, dtype=np.longdouble)
        calls = max(1, 10**5 // n)
        t = interleaved(
            {
                "call": _calls(partial(np.add, one, one, out=out), 10**4),
                "tan": _calls(partial(np.tan, a, out=c), calls),
                "atan2": _calls(partial(np.arctan2, wide, wide, out=wide), calls),
            },
            repeats,
        )
        each = {k: statistics.median(v) / (10**4 if k == "call" else calls) for k, v in t.items()}
        for function, call, transcendental in (
            ("exp", partial(exp, w), "tan"),
            ("log", partial(log, r), "atan2"),
        ):
            count = numpy_calls(call)
            floor_ns = (count * each["call"] + each[transcendental]) / n * 1e9
            row = measured[(function, n)]
            rows.append(
                {
                    "function": function,
                    "n": n,
                    "numpy_calls": count,
                    "floor_ns": floor_ns,
                    "ours_vs_floor": row["ours_ns"] / floor_ns,
                    "scipy_vs_floor": row["scipy_ns"] / floor_ns,
                    "least_ns": row["least_ns"],
                    "ours_vs_least": row["ours_ns"] / row["least_ns"],
                    "scipy_vs_least": row["scipy_vs_least"],
                    "plain_vs_scipy": row.get("plain_vs_scipy", math.nan),
                }
            )
    return rows


def _calls(f: Callable[[], object], calls: int) -> Callable[[], object]:
    """calls calls of f."""
    return lambda: [f() for _ in range(calls)]


def _each(f: Callable[[Any], object], items: list[Any]) -> Callable[[], object]:
    """A call of f on each of the items in turn."""
    return lambda: [f(item) for item in items]


def _scipy_exp(w: np.ndarray) -> np.ndarray:
    matrix: np.ndarray = Rotation.from_rotvec(w).as_matrix()
    return matrix


def _scipy_log(r: np.ndarray) -> np.ndarray:
    vector: np.ndarray = Rotation.from_matrix(r).as_rotvec()
    return vector


def half_turn_rows(repeats: int) -> list[dict[str, Any]]:
    """log at exact half turns (exp(pi n) in float64) beside log of ordinary rotations."""
    rng = np.random.default_rng(7)
    n = 10_000
    cases = {
        "ordinary rotations": exp(rng.normal(size=(n, 3))),
        "half turns exp(pi n)": exp(unit(rng, n) * np.pi),
        "near half turns exp((pi - 1e-9) n)": exp(unit(rng, n) * (np.pi - 1e-9)),
    }
    rows: list[dict[str, Any]] = []
    for case, r in cases.items():
        progress(f"log at {case}, N = {n:,}")
        o, s = per_item_ns(partial(log, r), partial(_scipy_log, r), n, repeats, 1)
        rows.append({"case": case, "n": n, "ours_ns": o, "scipy_ns": s, "ratio": o / s})
    base = rows[0]["ours_ns"]
    for row in rows:
        row["ours_vs_ordinary"] = row["ours_ns"] / base
    return rows


def memory_rows() -> list[dict[str, Any]]:
    rng = np.random.default_rng(3)
    rows = []
    for n in (10_000, 100_000):
        w = rng.normal(size=(n, 3))
        r = exp(w)
        progress(f"peak memory, N = {n:,}")
        for function, ours, theirs in (
            ("exp", partial(exp, w), partial(_scipy_exp, w)),
            ("log", partial(log, r), partial(_scipy_log, r)),
        ):
            rows.append(
                {
                    "function": function,
                    "n": n,
                    "ours": peak_extra(ours),
                    "scipy": peak_extra(theirs),
                }
            )
    return rows


def accuracy_rows(samples: int, k: int) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []

    def add(quantity: str, regime: str, ours: float, theirs: float, bound: float) -> None:
        rows.append(
            {
                "quantity": quantity,
                "regime": regime,
                "ours_eps": ours,
                "scipy_eps": theirs,
                "bound_eps": bound,
            }
        )

    beyond = ("pi..10 (beyond pi)", "10..1e6")
    for name, wr in regimes(samples).items():
        progress(f"accuracy: exp, {name}")
        bound = guarantees.EXP_EPS_BEYOND_PI if name in beyond else guarantees.EXP_EPS_UP_TO_PI
        add(
            "exp",
            name,
            exp_worst(exp(wr), wr, k),
            exp_worst(_scipy_exp(wr), wr, k),
            bound,
        )
    for name, wr in regimes(samples).items():
        if name in beyond:
            continue
        progress(f"accuracy: log, {name}")
        # Both logs are given the rotations rounded once from long double: within 0.5 ulp
        # plus ~2^-64 of the exact ones (exp_reference's correctly rounded matrices but for
        # about one entry in 300, which differs by one ulp), 10^5 in seconds instead of minutes.
        rr: np.ndarray = exp_wide(wr).astype(np.float64)
        add(
            "log",
            name,
            log_worst(log(rr), rr, k),
            log_worst(_scipy_log(rr), rr, k),
            guarantees.LOG_EPS,
        )
    for name, wr in regimes(samples).items():
        if name in beyond:
            continue
        progress(f"accuracy: exp(log R), {name}")
        rr = exp(wr)
        ours = float(np.abs(exp(log(rr)) - rr).max() / EPS)
        rs = _scipy_exp(wr)
        theirs = float(np.abs(_scipy_exp(_scipy_log(rs)) - rs).max() / EPS)
        add("exp(log R) - R", name, ours, theirs, guarantees.ROUND_TRIP_EPS)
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
            gap: np.ndarray = np.abs(back - rr[i]).max(axis=(-2, -1))
            return gap / EPS

        add(
            "same, correctly rounded log and exp",
            name,
            worst(estimate, floor_of, k, "round trip"),
            math.nan,
            math.nan,
        )
    return rows


def _cell(value: float | None, fmt: str) -> str:
    # None is a NaN read back from the JSON file: a quantity not measured.
    if value is None or math.isnan(value):
        return "n/a"
    # An error of 2|omega| (the axis with the wrong sign) is some 10^16 eps: in e-notation.
    return f"{value:.2g}" if abs(value) >= 1e6 else fmt.format(value)


def markdown_table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["| " + " | ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)) + " |"]
    # The first column left-aligned, the numbers right-aligned.
    rules = ["-" * (widths[0] + 2)] + ["-" * (w + 1) + ":" for w in widths[1:]]
    lines.append("|" + "|".join(rules) + "|")
    for r in rows:
        cells = [r[0].ljust(widths[0])] + [
            c.rjust(w) for c, w in zip(r[1:], widths[1:], strict=True)
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render(results: dict[str, Any]) -> str:
    """The results as Markdown: a line on the run, then the speed, half-turn, memory and
    accuracy tables (what the bench prints, and the snippet the site's page includes)."""
    out: list[str] = []
    m = results["machine"]
    out.append(
        f"Measured {results['date']}; rodrigues {results['versions']['rodrigues']}, numpy "
        f"{results['versions']['numpy']}, scipy {results['versions']['scipy']}, python "
        f"{results['versions']['python']}; {m['cpus']} cpus, load average "
        f"{m['load_average_start']:.1f} -> {m['load_average_end']:.1f}; "
        f"{results['settings']['repeats']} repeats, "
        f"{results['settings']['samples_per_regime']} samples per regime"
    )
    out.append("")
    speed = {(r["function"], r["n"]): r for r in results["speed"]}
    rows = []
    for n in guarantees.BATCH_SIZES:
        e, g = speed[("exp", n)], speed[("log", n)]
        rows.append(
            [
                "1 (one vector)" if n == 1 else f"{n:,}",
                f"{e['ours_ns']:,.0f}",
                f"{e['scipy_ns']:,.0f}",
                f"{e['ratio']:.2f}",
                f"{g['ours_ns']:,.0f}",
                f"{g['scipy_ns']:,.0f}",
                f"{g['ratio']:.2f}",
            ]
        )
    out.append("CPU time per vector (exp) or matrix (log), ns; ratio ours / scipy")
    out.append("")
    out.append(
        markdown_table(
            ["N", "exp ours", "exp scipy", "ratio", "log ours", "log scipy", "ratio"], rows
        )
    )
    out.append("")
    rows = [
        [
            f"{r['function']}, N = {r['n']:,}",
            f"{r['numpy_calls']:,}",
            f"{r['floor_ns']:,.0f}",
            f"{r['scipy_vs_floor']:.2f}",
            f"{r['least_ns']:,.0f}",
            f"{r['scipy_vs_least']:.2f}",
            f"{r['ours_vs_least']:.2f}",
            _cell(r["plain_vs_scipy"], "{:.2f}"),
        ]
        for r in results["floor"]
    ]
    out.append(
        "the numpy floor, ns per item: the calls' floor (as many one-element float64 adds as "
        "the numpy calls one call makes, plus one tan (exp) or long double arctan2 (log) of each "
        "item) and the least kernel (the norm, one tan and one pass per entry for exp; the skew "
        "part, the trace, one float64 arctan2 and one pass per component for log), timed in "
        "turns with ours and scipy; plain/scipy: Rodrigues' formula in 22 numpy calls, "
        "without exp's careful diagonal and guards, against scipy"
    )
    out.append("")
    out.append(
        markdown_table(
            [
                "call",
                "numpy calls",
                "calls' floor",
                "scipy/calls' floor",
                "least kernel",
                "scipy/least",
                "ours/least",
                "plain/scipy",
            ],
            rows,
        )
    )
    out.append("")
    rows = [
        [
            f"{r['case']}, N = {r['n']:,}",
            f"{r['ours_ns']:,.0f}",
            f"{r['scipy_ns']:,.0f}",
            f"{r['ratio']:.2f}",
            f"{r['ours_vs_ordinary']:.2f}",
        ]
        for r in results["half_turn"]
    ]
    out.append("log at half turns, ns per matrix")
    out.append("")
    out.append(markdown_table(["case", "ours", "scipy", "ours/scipy", "ours/ordinary"], rows))
    out.append("")
    rows = [
        [
            f"{r['function']}, N = {r['n']:,}",
            _cell(r["ours"], "{:.2f}"),
            _cell(r["scipy"], "{:.2f}"),
        ]
        for r in results["memory"]
    ]
    out.append("peak extra memory of a batched call / its output")
    out.append("")
    out.append(markdown_table(["call", "ours", "scipy"], rows))
    out.append("")
    rows = [
        [
            f"{r['quantity']}, {r['regime']}",
            _cell(r["ours_eps"], "{:.3f}"),
            _cell(r["scipy_eps"], "{:.3f}"),
            _cell(r["bound_eps"], "{:.1f}"),
        ]
        for r in results["accuracy"]
    ]
    out.append("largest error, eps")
    out.append("")
    out.append(markdown_table(["quantity, regime", "ours", "scipy", "bound"], rows))
    out.append("")
    out.append(
        "The long double screens were within "
        + ", ".join(f"{v:.3f} eps ({k})" for k, v in results["settings"]["screen_gap"].items())
        + " of mpmath on the samples re-measured"
    )
    return "\n".join(out) + "\n"


def _no_nan(value: Any) -> Any:
    """NaN (a quantity not measured) as JSON null, everywhere in nested dicts and lists."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _no_nan(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_no_nan(v) for v in value]
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer samples and repeats")
    parser.add_argument("--output", type=Path, help="also write the results as JSON here")
    args = parser.parse_args()
    repeats = 3 if args.quick else 7
    samples = 3000 if args.quick else 100_000
    k = 12 if args.quick else 40
    import mpmath
    import scipy

    load_start = os.getloadavg()[0]
    results: dict[str, Any] = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "versions": {
            "rodrigues": rodrigues.__version__,
            "python": sys.version.split()[0],
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "mpmath": mpmath.__version__,
        },
    }
    results["speed"] = speed_rows(args.quick, repeats)
    results["floor"] = floor_rows(results["speed"], repeats)
    results["half_turn"] = half_turn_rows(repeats)
    results["memory"] = memory_rows()
    results["accuracy"] = accuracy_rows(samples, k)
    results["machine"] = {
        "cpus": os.cpu_count(),
        "platform": platform.platform(),
        "processor": platform.machine(),
        "longdouble_mantissa_bits": int(np.finfo(np.longdouble).nmant) + 1,
        "load_average_start": load_start,
        "load_average_end": os.getloadavg()[0],
    }
    results["settings"] = {
        "quick": args.quick,
        "repeats": repeats,
        "samples_per_regime": samples,
        "worst_remeasured_in_mpmath": k,
        "timer": "time.process_time, median of interleaved repeats",
        "screen_gap": SCREEN_GAP,
    }
    print(render(results))
    if args.output is not None:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(json.dumps(_no_nan(results), indent=1, allow_nan=False) + "\n")
        tables = args.output.with_name(args.output.stem + "-tables.txt")
        tables.write_text(render(results))
        progress(f"wrote {args.output} and {tables}")


if __name__ == "__main__":
    main()
