"""terms_needed at large angles: the scan down from the end of the search gives what the table of
every error gives, and the answers satisfy their definition against mpmath."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rodrigues.error as error_module
from rodrigues.error import TERMS_NEEDED_MAX_ANGLE, terms_needed
from rodrigues.reference import truncation_error_reference

TOLERANCES = [5e-324, 1e-300, 1e-30, 2.0**-52, 1e-8, 0.5, 2.0, 1e40]


@pytest.mark.parametrize("norm", ["spectral", "fro"])
def test_scan_agrees_with_the_table(norm: error_module.Norm) -> None:
    # the table tabulates every M up to the end of the search (an independent route)
    rng = np.random.default_rng(12)
    values = np.unique(
        np.concatenate([[error_module._SCAN_FROM, 128.0], rng.uniform(100, 260, 8)])
    )
    for tol in TOLERANCES:
        spec = tol / math.sqrt(2.0) if norm == "fro" else tol
        ends = error_module._first_bound_below(values, math.log(spec) - 1e-6)
        table = error_module._terms_needed_by_table(values, ends, tol, norm)
        for x, end, want in zip(values, ends, table, strict=True):
            found = error_module._last_excess_near_end(float(x), int(end), tol, norm)
            assert found is not None, f"scan gave up at phi = {x}, tol = {tol}"
            assert found + 1 == want, f"phi = {x}, tol = {tol}: scan {found + 1}, table {want}"


def test_an_angle_the_scan_hands_over_to_the_table(monkeypatch: pytest.MonkeyPatch) -> None:
    x, tol = 150.0, 1e-15
    want = int(terms_needed(x, tol))
    # with no window below the end the scan finds no excess and must leave the angle to the table
    monkeypatch.setattr(error_module, "_SCAN_WINDOW", 0)
    assert int(terms_needed(x, tol)) == want


@pytest.mark.parametrize(
    ("phi", "tol", "norm"),
    [
        (1000.0, 1e-15, "spectral"),
        (3000.0, 2.0**-52, "fro"),
        (TERMS_NEEDED_MAX_ANGLE, 1e-15, "spectral"),
        (TERMS_NEEDED_MAX_ANGLE, 1e-300, "fro"),
        (-TERMS_NEEDED_MAX_ANGLE, 0.5, "spectral"),
        (7777.7, 1e40, "spectral"),
    ],
)
def test_large_angles_against_mpmath(phi: float, tol: float, norm: error_module.Norm) -> None:
    n = int(terms_needed(phi, tol, norm))
    errs = [float(truncation_error_reference(phi, m, norm=norm)) for m in range(n - 1, n + 4)]
    assert errs[0] > tol, f"terms_needed({phi}, {tol}) = {n} is not the least"
    # and N is where the series stays within tol, not an isolated hit
    assert all(e <= tol for e in errs[1:]), errs
    # near e |phi| for large angles (where |phi|^N/N! passes 1), as the convergence chapter states
    assert abs(n - math.e * abs(phi)) < 800


def test_a_batch_of_one_large_angle() -> None:
    tol = 1e-15
    n = terms_needed(np.full((4, 25_000), TERMS_NEEDED_MAX_ANGLE), tol)
    assert n.shape == (4, 25_000)
    single = int(n[0, 0])
    assert (n == single).all()
    assert float(truncation_error_reference(TERMS_NEEDED_MAX_ANGLE, single - 1)) > tol
    assert float(truncation_error_reference(TERMS_NEEDED_MAX_ANGLE, single)) <= tol


def test_frobenius_error_past_the_float64_range_is_inf_without_a_warning() -> None:
    # sqrt 2 |r_N(i phi)| passes the largest float64 while |r_N(i phi)| does not
    phi, n = 714.0, 715
    exact = truncation_error_reference(phi, n, norm="fro", as_mpmath=True)
    spectral = float(truncation_error_reference(phi, n))
    assert float(np.finfo(np.float64).max) < exact
    assert math.isfinite(spectral)
    assert float(error_module.truncation_error(phi, n, norm="fro")) == math.inf
    assert float(error_module.truncation_error(phi, n)) == spectral
