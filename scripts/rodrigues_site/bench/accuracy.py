"""The largest error per angle regime, in units of float64 eps, for ours and scipy's.

Every sample's error is first estimated against a long double evaluation
(`rodrigues.reference.exp_long_double`, `log_long_double`: written independently of the
library, within a small multiple of 2^-64 of the exact value); the samples with the largest
estimates are then measured against the 60-digit mpmath reference, and the largest of those
measurements is reported. Thousands of samples per regime are needed to find the worst cases
(300 missed half of the error), and mpmath takes about a millisecond a sample. exp is
measured entrywise, absolute up to pi and relative to |omega| beyond it; log componentwise,
relative to |omega| (the reference inverts the float64 matrix given to both, via the nearest
rotation); and the exp(log R) round trip entrywise, with beside it the same round trip
through the correctly rounded log and exp (near pi the components of omega lie in [2, 4),
where float64's spacing is 2 eps, so even that round trip is not exact).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from rodrigues import _guarantees as guarantees
from rodrigues import exp, log
from rodrigues.reference import exp_long_double, exp_reference, log_long_double, log_reference
from rodrigues_site.bench.samples import BEYOND_PI, regimes
from rodrigues_site.bench.timing import progress, scipy_exp, scipy_log

EPS = float(np.finfo(np.float64).eps)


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


#: The largest gap between the screen and mpmath seen on each quantity in this run.
SCREEN_GAP: dict[str, float] = {}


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


def exp_worst(r: np.ndarray, w: np.ndarray, k: int) -> float:
    diff = np.abs(r.astype(np.longdouble) - exp_long_double(w)).max(axis=(-2, -1)).astype(float)
    estimate = diff / exp_scale(w) / EPS
    return worst(estimate, lambda i: exp_error(r[i], w[i]), k, "exp")


def log_worst(w: np.ndarray, rr: np.ndarray, k: int) -> float:
    ref = log_long_double(rr)
    diff = np.abs(w.astype(np.longdouble) - ref).max(axis=-1).astype(float)
    estimate = diff / np.maximum(np.sqrt((ref * ref).sum(axis=-1)).astype(float), 1e-300) / EPS
    return worst(
        estimate, lambda i: log_error(w[i], log_reference(rr[i], as_mpmath=True)), k, "log"
    )


def accuracy_rows(samples: int, k: int) -> list[dict[str, Any]]:
    """exp, log and exp(log R) per regime over ``samples`` each, the worst k re-measured."""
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

    for name, wr in regimes(samples).items():
        progress(f"accuracy: exp, {name}")
        bound = guarantees.EXP_EPS_BEYOND_PI if name in BEYOND_PI else guarantees.EXP_EPS_UP_TO_PI
        add(
            "exp",
            name,
            exp_worst(exp(wr), wr, k),
            exp_worst(scipy_exp(wr), wr, k),
            bound,
        )
    for name, wr in regimes(samples).items():
        if name in BEYOND_PI:
            continue
        progress(f"accuracy: log, {name}")
        # Both logs are given the rotations rounded once from long double: within 0.5 ulp
        # plus ~2^-64 of the exact ones (exp_reference's correctly rounded matrices but for
        # about one entry in 300, which differs by one ulp), 10^5 in seconds instead of minutes.
        rr: np.ndarray = exp_long_double(wr).astype(np.float64)
        add(
            "log",
            name,
            log_worst(log(rr), rr, k),
            log_worst(scipy_log(rr), rr, k),
            guarantees.LOG_EPS,
        )
    for name, wr in regimes(samples).items():
        if name in BEYOND_PI:
            continue
        progress(f"accuracy: exp(log R), {name}")
        rr = exp(wr)
        ours = float(np.abs(exp(log(rr)) - rr).max() / EPS)
        rs = scipy_exp(wr)
        theirs = float(np.abs(scipy_exp(scipy_log(rs)) - rs).max() / EPS)
        add("exp(log R) - R", name, ours, theirs, guarantees.ROUND_TRIP_EPS)
        # The same round trip through the correctly rounded log and exp: screened in long
        # double, the worst k measured through the mpmath reference.
        estimate = (
            np.abs(
                exp_long_double(log_long_double(rr).astype(np.float64)).astype(np.float64) - rr
            ).max(axis=(-2, -1))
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
