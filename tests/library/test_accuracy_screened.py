"""The worst errors of exp, log and exp(log R) over 20000 samples per regime.

A few dozen samples find only the typical error, not the worst: over 10^5 samples the largest
error of exp is about three times the largest of 300. Every sample's error is estimated here
against an evaluation in long double written independently of the library (the one the bench
screens with, `rodrigues.reference.exp_long_double` and `log_long_double`), and the samples with the largest estimates are
measured against the 60-digit mpmath reference; the bounds asserted are what the documentation
claims, and the measurements also check that the screen agrees with mpmath on them.

The screen needs an 80-bit long double. Where there is none (Windows, macOS on arm64) the same
bounds are checked on a smaller sample measured against mpmath alone, and log on its float64
path (forced here too, so that both run on every machine) against its documented float64
bound.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from rodrigues import _guarantees as guarantees
from rodrigues import exp, log
from rodrigues.reference import exp_long_double, exp_reference, log_long_double, log_reference
from rodrigues_site.bench.accuracy import exp_scale
from rodrigues_site.bench.report import render

EPS = float(np.finfo(np.float64).eps)
N = 20_000
TOP = 20

needs_long_double = pytest.mark.skipif(
    np.finfo(np.longdouble).nmant < 63, reason="the screen needs an 80-bit long double"
)
#: Samples per regime measured against mpmath alone, without the long-double screen.
SMALL = 1000


def samples(regime: str) -> np.ndarray:
    rng = np.random.default_rng(sum(map(ord, regime)))
    d = rng.normal(size=(N, 3))
    u = d / np.linalg.norm(d, axis=1)[:, None]
    if regime == "moderate":
        phi = rng.uniform(1e-3, np.pi, N)
    elif regime == "near-pi":
        phi = np.pi - 10.0 ** rng.uniform(-16, -3, N)
    elif regime == "pi":
        phi = np.full(N, np.pi)
    else:  # beyond pi
        phi = rng.uniform(np.pi, 100.0, N)
    return u * phi[:, None]


def worst_measured(estimate: np.ndarray, exact_of: object) -> tuple[float, float]:
    """(largest mpmath error, largest |estimate - mpmath|) over the TOP largest estimates."""
    top = np.argsort(-estimate, kind="stable")[:TOP]
    exact = exact_of(top)  # type: ignore[operator]
    # The screen may pick the other sign for a matrix whose skew part is below long double's
    # resolution (about 1e-19; mpmath resolves it): such a sample shows up as an error of
    # 2 |omega| in the estimate only, and the agreement is judged on the others.
    sized = estimate[top] < 100
    return float(exact.max()), float(np.abs(exact - estimate[top])[sized].max())


# What the docstrings of exp and log state (rodrigues._guarantees); the measurements over 10^5
# samples per regime are in docs/data/bench.json.
EXP_BOUND = {
    "moderate": guarantees.EXP_EPS_UP_TO_PI,
    "near-pi": guarantees.EXP_EPS_UP_TO_PI,
    "pi": guarantees.EXP_EPS_UP_TO_PI,
    "beyond-pi": guarantees.EXP_EPS_BEYOND_PI,
}


@needs_long_double
@pytest.mark.parametrize("regime", list(EXP_BOUND))
def test_exp_worst_error(regime: str) -> None:
    w = samples(regime)
    r = exp(w)
    scale = exp_scale(w)
    estimate = (
        np.abs(r.astype(np.longdouble) - exp_long_double(w)).max(axis=(-2, -1)).astype(float)
        / scale
        / EPS
    )

    def exact(i: np.ndarray) -> np.ndarray:
        ref = exp_reference(w[i], as_mpmath=True)
        return np.abs(ref - r[i].astype(object)).astype(float).max(axis=(-2, -1)) / scale[i] / EPS

    measured, gap = worst_measured(estimate, exact)
    assert measured <= EXP_BOUND[regime], (regime, measured)
    # The screen is long double: within about 2^-11 eps of mpmath (plus float conversion).
    assert gap <= 0.01, (regime, gap)
    # and it finds errors well above what a few dozen samples show
    assert measured > 0.5, (regime, measured)


@needs_long_double
@pytest.mark.parametrize("regime", ["moderate", "near-pi", "pi"])
def test_log_worst_error(regime: str) -> None:
    rr = exp_long_double(samples(regime)).astype(np.float64)
    got = log(rr)
    ref = log_long_double(rr)
    norm = np.sqrt((ref * ref).sum(axis=-1)).astype(float)
    estimate = np.abs(got.astype(np.longdouble) - ref).max(axis=-1).astype(float) / norm / EPS

    def exact(i: np.ndarray) -> np.ndarray:
        ex = log_reference(rr[i], as_mpmath=True)
        n = np.sqrt((ex * ex).sum(axis=-1).astype(float))
        return np.abs(ex - got[i].astype(object)).astype(float).max(axis=-1) / n / EPS

    measured, gap = worst_measured(estimate, exact)
    assert measured <= guarantees.LOG_EPS, (regime, measured)
    assert gap <= 0.01, (regime, gap)


@pytest.mark.parametrize("regime", ["moderate", "near-pi", "pi"])
def test_exp_of_log_worst_round_trip(regime: str) -> None:
    r = exp(samples(regime))
    err = np.abs(exp(log(r)) - r).max(axis=(-2, -1)) / EPS
    # log's docstring: within ROUND_TRIP_EPS; correctly rounded log and exp give about 2 eps on
    # the bench's matrices (docs/data/bench.json).
    assert err.max() <= guarantees.ROUND_TRIP_EPS, (regime, err.max())


@pytest.mark.parametrize("regime", list(EXP_BOUND))
def test_exp_worst_error_against_mpmath_alone(regime: str) -> None:
    # Every sample of a smaller draw, against the 60-digit reference: needs no long double.
    w = samples(regime)[:SMALL]
    r = exp(w)
    scale = exp_scale(w)  # absolute up to pi, relative to |omega| beyond
    error = np.abs(exp_reference(w, as_mpmath=True) - r.astype(object)).astype(float)
    worst = float((error.max(axis=(-2, -1)) / scale).max() / EPS)
    assert worst <= EXP_BOUND[regime], (regime, worst)
    assert worst > 0.25, (regime, worst)  # the draw does reach errors of the bound's order


@functools.cache
def log_references(regime: str) -> tuple[np.ndarray, np.ndarray]:
    """Correctly rounded rotations of a regime's first SMALL // 2 samples and their 60-digit
    logarithms, computed once for both code paths of log (they do not depend on it)."""
    rr = exp_reference(samples(regime)[: SMALL // 2])
    exact = log_reference(rr, as_mpmath=True)
    rr.flags.writeable = exact.flags.writeable = False  # shared: no test may change them
    return rr, exact


@pytest.mark.parametrize("path", ["native", "float64"])
@pytest.mark.parametrize("regime", ["moderate", "near-pi", "pi"])
def test_log_worst_error_against_mpmath_alone(
    regime: str, path: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rodrigues import inverse

    bound = guarantees.LOG_EPS
    if path == "float64" or np.finfo(np.longdouble).nmant < 63:
        # The code path of a machine whose long double is float64, and its bound.
        monkeypatch.setattr(inverse, "_WIDE", np.float64)
        monkeypatch.setattr(inverse, "_WIDE_IS_WIDER", False)
        bound = guarantees.LOG_EPS_FLOAT64
    rr, exact = log_references(regime)
    got = log(rr)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    error = np.abs(exact - got.astype(object)).astype(float).max(axis=-1) / norm / EPS
    assert error.max() <= bound, (regime, path, error.max())


ROOT = Path(__file__).resolve().parents[2]


def test_the_documents_quote_the_guarantees() -> None:
    # One set of constants: the page, the README and the docstrings state these numbers.
    import rodrigues

    def plain(x: float) -> str:
        return f"{x:g}"

    def words(text: str) -> str:
        return " ".join(text.replace("**", "").split())

    page = words((ROOT / "docs" / "performance.md").read_text())
    readme = words((ROOT / "README.md").read_text())
    exp_doc = words(rodrigues.exp.__doc__ or "")
    log_doc = words(rodrigues.log.__doc__ or "")
    for text in (page, exp_doc):
        assert f"within {plain(guarantees.EXP_EPS_UP_TO_PI)}" in text
        assert f"within {plain(guarantees.EXP_EPS_BEYOND_PI)}" in text
    assert f"up to {guarantees.LOG_EPS_FLOAT64:.1f} machine epsilons" in log_doc
    for text in (page, log_doc):
        assert f"within {plain(guarantees.LOG_EPS)}" in text
        assert f"within {plain(guarantees.ROUND_TRIP_EPS)}" in text
    assert f"exp` within {plain(guarantees.EXP_EPS_UP_TO_PI)}" in readme
    assert f"`log` within {plain(guarantees.LOG_EPS)}" in readme
    for doc in (exp_doc, log_doc, readme):
        assert "performance.md" in doc or "Performance and accuracy" in doc


def test_the_page_shows_the_committed_results() -> None:
    # The tables on the page are rendered from docs/data/bench.json by the bench itself, and
    # every measured worst error there is within its bound.
    import json

    results = json.loads((ROOT / "docs" / "data" / "bench.json").read_text())
    tables = (ROOT / "docs" / "data" / "bench-tables.txt").read_text()
    assert tables == render(results)
    assert {row["n"] for row in results["speed"]} == set(guarantees.BATCH_SIZES)
    for row in results["accuracy"]:
        if row["bound_eps"] is not None:
            assert row["ours_eps"] <= row["bound_eps"], row
