"""The timing harness: the peer's calls, interleaved repeats in CPU time, and progress lines."""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation


def scipy_exp(w: np.ndarray) -> np.ndarray:
    """The peer's exp: ``Rotation.from_rotvec(w).as_matrix()``."""
    matrix: np.ndarray = Rotation.from_rotvec(w).as_matrix()
    return matrix


def scipy_log(r: np.ndarray) -> np.ndarray:
    """The peer's log: ``Rotation.from_matrix(r).as_rotvec()``."""
    vector: np.ndarray = Rotation.from_matrix(r).as_rotvec()
    return vector


def interleaved(funcs: dict[str, Callable[[], object]], repeats: int) -> dict[str, list[float]]:
    """Run each function `repeats` times, alternating between them (fair under shared load)."""
    times: dict[str, list[float]] = {k: [] for k in funcs}
    for _ in range(repeats):
        for name, f in funcs.items():
            t0 = time.process_time()
            f()
            times[name].append(time.process_time() - t0)
    return times


def per_item_times(
    funcs: dict[str, Callable[[], object]], items: int, repeats: int, calls: int
) -> dict[str, float]:
    """Median CPU time per item (vector or matrix) of each function, interleaved, in ns."""
    t = interleaved({k: calls_of(f, calls) for k, f in funcs.items()}, repeats)
    scale = 1e9 / (items * calls)
    return {k: statistics.median(v) * scale for k, v in t.items()}


def per_item_ns(
    ours: Callable[[], object], theirs: Callable[[], object], items: int, repeats: int, calls: int
) -> tuple[float, float]:
    """Median CPU time per item of ours and scipy's, interleaved, in ns."""
    times = per_item_times({"ours": ours, "scipy": theirs}, items, repeats, calls)
    return times["ours"], times["scipy"]


def calls_of(f: Callable[[], object], calls: int) -> Callable[[], object]:
    """calls calls of f."""
    return lambda: [f() for _ in range(calls)]


def each(f: Callable[[Any], object], items: list[Any]) -> Callable[[], object]:
    """A call of f on each of the items in turn."""
    return lambda: [f(item) for item in items]


START = time.perf_counter()


def progress(message: str) -> None:
    """One line per step on stderr, with the time since the start."""
    print(f"[bench {time.perf_counter() - START:6.1f} s] {message}", file=sys.stderr, flush=True)
