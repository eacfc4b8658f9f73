"""log at and near half turns beside log of ordinary rotations: exact half turns exp(pi n)
(N = 10^4), and the near-half-turn matrices scipy and rounding produce (N = 5000), with how
many per million of those reach the library's exact rational sign test."""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from rodrigues import exp, log
from rodrigues_site.bench.samples import near_half_turns, unit
from rodrigues_site.bench.timing import per_item_ns, progress, scipy_log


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
        o, s = per_item_ns(partial(log, r), partial(scipy_log, r), n, repeats, 1)
        rows.append({"case": case, "n": n, "ours_ns": o, "scipy_ns": s, "ratio": o / s})
    base = rows[0]["ours_ns"]
    for row in rows:
        row["ours_vs_ordinary"] = row["ours_ns"] / base
    return rows


def exact_fallbacks(r: np.ndarray) -> int:
    """How many matrices of r log decides by its exact rational sign test (counted by wrapping
    the library's private function for the length of one call)."""
    from rodrigues import inverse

    count = 0
    exact = inverse._nearest_skew_sign

    def counted(*args: Any) -> Any:
        nonlocal count
        count += 1
        return exact(*args)

    setattr(inverse, "_nearest_skew_sign", counted)  # noqa: B010 (mypy: another signature)
    try:
        log(r)
    finally:
        setattr(inverse, "_nearest_skew_sign", exact)  # noqa: B010
    return count


def near_half_turn_rows(repeats: int, samples: int) -> list[dict[str, Any]]:
    """log at N = 5000 near half turns as scipy makes them beside ordinary rotations, and how
    many per million of such matrices reach the exact fallback (over ``samples`` of them)."""
    n = 5000
    rng = np.random.default_rng(11)
    cases = {"ordinary rotations": exp(rng.normal(size=(n, 3))), **near_half_turns(n)}
    many = near_half_turns(samples, seed=12)
    rows: list[dict[str, Any]] = []
    for case, r in cases.items():
        progress(f"log at {case}, N = {n:,}")
        o, s = per_item_ns(partial(log, r), partial(scipy_log, r), n, repeats, 1)
        row = {"case": case, "n": n, "ours_ns": o, "scipy_ns": s, "ratio": o / s}
        if case != "ordinary rotations":
            row["exact_per_million"] = exact_fallbacks(many[case]) * 1e6 / samples
            row["samples"] = samples
        rows.append(row)
    base = rows[0]["ours_ns"]
    for row in rows:
        row["ours_vs_ordinary"] = row["ours_ns"] / base
    return rows
