"""The floor numpy sets under exp and log: how many numpy calls one call makes at each N, and
what that many of numpy's cheapest calls plus the one transcendental function of each formula
cost, beside the measured times of ours, scipy's and the least kernels."""

from __future__ import annotations

import math
import statistics
import sys
from collections.abc import Callable
from functools import partial
from types import ModuleType
from typing import Any

import numpy as np

from rodrigues import _guarantees as guarantees
from rodrigues import exp, log
from rodrigues_site.bench.timing import calls_of, interleaved, progress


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


def library_modules() -> list[ModuleType]:
    """The library's modules that call numpy through a module-level ``np`` (whatever their
    number and names: the engine may move between them)."""
    modules = [
        m
        for name, m in sorted(sys.modules.items())
        if name.startswith("rodrigues.") and getattr(m, "np", None) is np
    ]
    return [m for m in modules if m.__name__ != "rodrigues.reference"]


def numpy_calls(f: Callable[[], object]) -> int:
    """The numpy calls one call of f makes inside the library: ufunc calls (through a
    counting stand-in for the library modules' ``np``) and calls of numpy's C functions and
    array methods (seen by a profile hook)."""
    counter = [0]

    def hook(_frame: Any, event: str, arg: Any) -> None:
        if event == "c_call" and (
            isinstance(getattr(arg, "__self__", None), np.ndarray)
            or (getattr(arg, "__module__", None) or "").startswith("numpy")
        ):
            counter[0] += 1

    modules = library_modules()
    try:
        for m in modules:
            setattr(m, "np", _CountingNumpy(counter))  # noqa: B010 (mypy: np is not exported)
        sys.setprofile(hook)
        f()
    finally:
        sys.setprofile(None)
        for m in modules:
            setattr(m, "np", np)  # noqa: B010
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
                "call": calls_of(partial(np.add, one, one, out=out), 10**4),
                "tan": calls_of(partial(np.tan, a, out=c), calls),
                "atan2": calls_of(partial(np.arctan2, wide, wide, out=wide), calls),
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
