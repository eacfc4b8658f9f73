"""Tests of rodrigues.error against mathematics: mpmath in high precision, matrix norms of
high-precision matrices, the Lagrange bound and the measured float64 rounding error."""

from __future__ import annotations

import math
import re
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rodrigues.error as error_module
from helpers import examples
from rodrigues.closed_form import exp
from rodrigues.cross import hat
from rodrigues.error import (
    lagrange_bound,
    rounding_error_model,
    terms_needed,
    truncation_error,
)
from rodrigues.reference import expm_series_reference, truncation_error_reference
from rodrigues.series import expm_series

EPS = float(np.finfo(np.float64).eps)
TINY = float(np.finfo(np.float64).smallest_subnormal)


def remainder_gammainc(x: float, n: int) -> mpmath.mpf:
    """|r_n(ix)| = |P(n, ix)| (regularized lower incomplete gamma), |e^{ix}| = 1: an evaluation
    independent of both rodrigues.error and rodrigues.reference."""
    if n == 0:
        return mpmath.mpf(1)
    with mpmath.workdps(50):
        return abs(mpmath.gammainc(n, 0, mpmath.mpc(0, x), regularized=True))


def close(got: float, want: mpmath.mpf, ulps: float = 1.0) -> bool:
    """Relative error at most `ulps` eps; below the normal range, at most one subnormal step."""
    if want < 2.2250738585072014e-308:
        return abs(got - float(want)) <= TINY
    return rel_err(got, want) <= ulps * EPS


def rel_err(got: float, want: mpmath.mpf) -> float:
    if want == 0:
        return 0.0 if got == 0 else math.inf
    with mpmath.workdps(50):
        return float(abs(mpmath.mpf(got) - want) / want)


# --- truncation_error: accuracy ----------------------------------------------------------------

ANGLES = [0.0, 1e-300, 1e-100, 1e-8, 0.25, 1.0, 2.0, math.pi, 2 * math.pi, 7.3, 19.0, 36.6,
          50.5, 99.9, 100.0]  # fmt: skip


@pytest.mark.parametrize("n", [0, 1, 2, 3, 5, 8, 19, 20, 37, 60, 101, 150, 200])
def test_truncation_error_against_gammainc(n: int) -> None:
    got = truncation_error(np.array(ANGLES), n)
    for x, g in zip(ANGLES, got, strict=True):
        assert close(float(g), remainder_gammainc(x, n)), (x, n)


@settings(max_examples=examples(30), deadline=None)
@given(st.floats(0.0, 100.0), st.integers(0, 200))
def test_truncation_error_relative_accuracy_property(x: float, n: int) -> None:
    assert close(float(truncation_error(x, n)), remainder_gammainc(x, n))


def test_truncation_error_against_reference_direct_difference() -> None:
    # truncation_error_reference subtracts in raised precision: a second, independent route
    phi = np.array([1e-20, 0.3, 3.0, 12.0, 44.0, 88.0])
    for n in (2, 7, 30, 90, 180):
        got = truncation_error(phi, n)
        want = truncation_error_reference(phi, n, as_mpmath=True)
        for g, w in zip(got, want, strict=True):
            assert close(float(g), w)


def test_truncation_error_known_values() -> None:
    assert float(truncation_error(1.3, 0)) == 1.0
    # N = 1: |e^{i phi} - 1| = 2 |sin(phi/2)|, 2 at phi = pi
    assert float(truncation_error(math.pi, 1)) == 2.0
    # at phi = 2 pi (rounded), I is "exact" to the rounding of phi: 2 sin(pi - d/2) ~ d
    assert close(float(truncation_error(2 * math.pi, 1)), remainder_gammainc(2 * math.pi, 1))
    # the sign of phi does not matter (conjugate symmetry of r_N)
    assert np.array_equal(truncation_error([-2.5, 2.5], 6)[0], truncation_error(2.5, 6))
    # phi = 0: S_N(0) = I is exact for N >= 1
    assert float(truncation_error(0.0, 1)) == 0.0
    assert float(truncation_error(0.0, 7)) == 0.0


def test_truncation_error_tiny_huge_and_underflow() -> None:
    # phi^2/2 (|T| = 1 to 1e-600 relative) underflows to exactly 0 for phi = 1e-300
    assert float(truncation_error(1e-300, 2)) == 0.0
    # 1e-160^2 / 2 = 5e-321 is subnormal: one rounding to the subnormal grid
    want = float(remainder_gammainc(1e-160, 2))
    assert float(truncation_error(1e-160, 2)) == want
    assert want > 0
    assert float(truncation_error(1e-300, 1)) == 1e-300
    # huge angles: the error is the size of the last terms; beyond float64 it is inf, silently
    assert rel_err(float(truncation_error(1e6, 3)), remainder_gammainc(1e6, 3)) <= EPS
    assert float(truncation_error(1e200, 3)) == math.inf
    assert float(truncation_error(1e300, 1)) <= 2.0
    # a result near the top of the range is still finite and right
    got = float(truncation_error(1e150, 3))
    assert rel_err(got, remainder_gammainc(1e150, 3)) <= EPS


def test_truncation_error_every_matches_single_calls() -> None:
    phi = np.array([[0.0, 1e-250, 0.7], [5.0, 33.3, 95.0]])
    allv = truncation_error(phi, 160, every=True)
    assert allv.shape == (2, 3, 161)
    for n in (0, 1, 2, 3, 4, 5, 6, 7, 33, 34, 95, 96, 120, 159, 160):
        one = truncation_error(phi, n)
        both = (allv[..., n] == one) | (np.abs(allv[..., n] - one) <= EPS * one)
        assert both.all(), n
    frob = truncation_error(phi, 160, "fro", every=True)
    assert np.array_equal(frob[..., 0], np.full((2, 3), math.sqrt(3)))


def test_truncation_error_dtypes_and_shapes() -> None:
    phi = np.linspace(0.0, 10.0, 12).reshape(3, 4)
    out = truncation_error(phi, 9)
    assert out.shape == (3, 4)
    assert out.dtype == np.float64
    out32 = truncation_error(phi.astype(np.float32), 9)
    assert out32.dtype == np.float32
    # float32 input: the exact error of the float32 angle, rounded once to float32
    exact32 = truncation_error(phi.astype(np.float32).astype(np.float64), 9)
    assert np.array_equal(out32, exact32.astype(np.float32))
    assert truncation_error(3, 4).dtype == np.float64
    assert truncation_error(np.zeros((0, 2)), 3).shape == (0, 2)


# --- the theorem: matrix norms computed in high precision ----------------------------------------


def mp_matrix_error(omega: np.ndarray, n: int, dps: int = 90) -> tuple[mpmath.mpf, mpmath.mpf]:
    """Spectral and Frobenius norms of e^{[omega]x} - S_N([omega]x), all in mpmath: the
    exponential by mpmath's own expm, the partial sum term by term, the 2-norm from the SVD."""
    with mpmath.workdps(dps):
        k = mpmath.matrix(hat(omega).tolist())
        e = mpmath.expm(k)
        s = mpmath.zeros(3, 3)
        t = mpmath.eye(3)
        for j in range(n):
            if j > 0:
                t = t * k / j
            s += t
        d = e - s
        sv = mpmath.svd_r(d, compute_uv=False)
        return max(sv), mpmath.mnorm(d, "f")


# direction vectors with integer entries and integer norms: t (a, b, c) has norm exactly
# t m in float64 when t has few significant bits, so phi is known exactly
QUADRUPLES = [((1, 2, 2), 3), ((2, 3, 6), 7), ((1, 4, 8), 9), ((-4, 4, 7), 9), ((2, -6, 9), 11)]


@pytest.mark.parametrize("n", [1, 2, 3, 6, 11, 20, 35])
def test_spectral_and_frobenius_norms_of_the_matrix_error(n: int) -> None:
    for (a, b, c), m in QUADRUPLES:
        for t in (0.0625, 0.375, 1.25):
            omega = t * np.array([a, b, c], dtype=float)
            phi = t * m
            assert float(np.linalg.norm(omega)) == phi  # exact by construction
            spec, frob = mp_matrix_error(omega, n)
            if spec < mpmath.mpf(10) ** -60:
                continue  # below what 90 digits can resolve after cancellation
            assert rel_err(float(truncation_error(phi, n)), spec) <= 4 * EPS
            assert rel_err(float(truncation_error(phi, n, norm="fro")), frob) <= 4 * EPS


def test_matrix_error_at_zero_terms() -> None:
    omega = np.array([0.25, -0.5, 0.5])
    spec, frob = mp_matrix_error(omega, 0)
    assert float(truncation_error(0.75, 0)) == pytest.approx(float(spec), rel=1e-15)
    assert float(truncation_error(0.75, 0, "fro")) == pytest.approx(float(frob), rel=1e-15)


def test_matrix_error_matches_float64_series_where_truncation_dominates() -> None:
    # a check with numpy's own 2-norm: where the truncation error is far above rounding,
    # the float64 partial sum has the predicted error
    rng = np.random.default_rng(3)
    omega = rng.standard_normal((6, 3))
    phi = np.linalg.norm(omega, axis=-1)
    exact = expm_series_reference(hat(omega), 70, dps=30)  # truncation of 70 terms < 1e-60
    for n in (2, 4, 6):
        diff = exact - expm_series(hat(omega), n)
        got = np.linalg.norm(diff, 2, axis=(-2, -1))
        assert np.allclose(got, truncation_error(phi, n), rtol=1e-12, atol=0)


# --- lagrange_bound --------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [0, 1, 2, 5, 17, 64, 200])
def test_lagrange_bound_is_phi_to_n_over_n_factorial(n: int) -> None:
    phi = [0.0, 1e-300, 1e-5, 0.9, 4.0, 60.0, 100.0]
    got = lagrange_bound(phi, n)
    for x, g in zip(phi, got, strict=True):
        with mpmath.workdps(50):
            want = mpmath.mpf(x) ** n / mpmath.factorial(n)
        assert close(float(g), want)


def test_truncation_error_below_lagrange_bound() -> None:
    phi = np.concatenate([np.geomspace(1e-6, 100.0, 80), [0.0, 2 * math.pi]])
    for n in (1, 2, 3, 7, 15, 40, 120, 200):
        err = truncation_error(phi, n)
        bound = lagrange_bound(phi, n)
        assert (err <= bound * (1 + 2 * EPS)).all()
    # sharp for N >> phi: the ratio tends to 1 (|T| = 1 - O(phi^2 / N^2))
    ratio = truncation_error(0.01, 50) / lagrange_bound(0.01, 50)
    assert 1 - 1e-6 < float(ratio) <= 1


def test_lagrange_bound_extremes() -> None:
    assert float(lagrange_bound(1e200, 2)) == math.inf
    assert float(lagrange_bound(1e-200, 2)) == 0.0
    assert float(lagrange_bound(-3.0, 2)) == 4.5
    assert lagrange_bound(np.float32(2.0), 3).dtype == np.float32


# --- terms_needed ----------------------------------------------------------------------------------


@pytest.mark.parametrize("tol", [0.5, 1e-3, 1e-15, 1e-300])
def test_terms_needed_is_minimal(tol: float) -> None:
    phi = np.array([1e-9, 0.5, 2.0, math.pi, 12.5, 30.0, 70.0])
    n = terms_needed(phi, tol)
    assert n.dtype == np.int64
    for x, m_ in zip(phi, n, strict=True):
        m = int(m_)
        # independent evaluations (mpmath) of the errors at N and N - 1
        assert truncation_error_reference(x, m) <= tol
        assert m >= 1
        assert truncation_error_reference(x, m - 1) > tol
        # and it stays within tol afterwards
        later = truncation_error(x, m + 40, every=True)[m:]
        assert (later <= tol).all()


@settings(max_examples=examples(25), deadline=None)
@given(st.floats(0.0, 60.0), st.floats(-250.0, -0.5))
def test_terms_needed_property(x: float, log10_tol: float) -> None:
    tol = 10.0**log10_tol
    m = int(terms_needed(x, tol))
    errs = truncation_error(x, m + 30, every=True)
    assert (errs[m:] <= tol).all()
    assert m == 0 or errs[m - 1] > tol


def test_terms_needed_frobenius() -> None:
    phi = np.array([0.3, 3.0, 30.0])
    tol = 1e-12
    n = terms_needed(phi, tol, norm="fro")
    for x, m in zip(phi, n, strict=True):
        assert truncation_error_reference(x, int(m), norm="fro") <= tol
        assert truncation_error_reference(x, int(m) - 1, norm="fro") > tol
    assert (n >= terms_needed(phi, tol)).all()


def test_terms_needed_skips_early_accidental_hits() -> None:
    # at phi = 2 pi the one-term sum I is within 3e-16, but N = 2 is off by 2 pi: the
    # answer is where the series converges, far later
    n = int(terms_needed(2 * math.pi, 1e-15))
    assert n > 20
    assert float(truncation_error_reference(2 * math.pi, 1)) < 1e-15
    assert truncation_error_reference(2 * math.pi, n) <= 1e-15
    assert truncation_error_reference(2 * math.pi, n - 1) > 1e-15
    # a large tolerance: N = 0 (error 1) counts for small angles
    assert int(terms_needed(0.5, 2.0)) == 0
    assert int(terms_needed(0.5, 0.9)) == 1  # error(1) = 2 sin(1/4) = 0.49
    # for phi = 3 the errors rise above 1 before they fall
    m = int(terms_needed(3.0, 1.5))
    assert truncation_error_reference(3.0, m) <= 1.5 < truncation_error_reference(3.0, m - 1)
    assert any(truncation_error_reference(3.0, k) > 1.5 for k in range(1, m - 1))


def test_terms_needed_shapes_and_zero() -> None:
    assert terms_needed(np.zeros((2, 2)), 1e-16).shape == (2, 2)
    assert (terms_needed(np.zeros(3), 1e-16) == 1).all()  # S_1(0) = I exactly
    assert terms_needed(np.zeros((0,)), 1e-3).shape == (0,)


@pytest.mark.parametrize("tol", [0.0, -1e-3, math.nan, math.inf])
def test_terms_needed_bad_tol_value(tol: float) -> None:
    with pytest.raises(ValueError, match="tol must be"):
        terms_needed(1.0, tol)


def test_terms_needed_refuses_angles_beyond_its_limit() -> None:
    # Beyond 1e4 rad (about e * 1e4 terms) it refuses, naming the angle and where it is,
    # instead of evaluating for minutes.
    with pytest.raises(
        ValueError,
        match=r"phi must have \|phi\| <= 10000 .*got -1000000\.0 at index \(1,\); reduce the angle",
    ):
        terms_needed([1.0, -1e6], 1e-10)


def test_terms_needed_bad_tol_kind() -> None:
    with pytest.raises(TypeError, match="tol must"):
        terms_needed(1.0, "1e-3")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="tol must be a scalar"):
        terms_needed(1.0, [1e-3, 1e-4])  # type: ignore[arg-type]


# --- rounding_error_model vs measurement ------------------------------------------------------------


def measured_rounding_error(phi: float, n: int, axis: np.ndarray) -> float:
    a = hat(phi * axis)
    diff = expm_series(a, n) - expm_series_reference(a, n, dps=30)
    return float(np.linalg.norm(diff, 2))


def test_rounding_model_against_measured_float64_error() -> None:
    rng = np.random.default_rng(11)
    phis = np.geomspace(0.1, 40.0, 24)
    ratios = []
    for p in phis:
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        n = int(2.5 * p) + 20  # truncation far below rounding; irrelevant anyway (same N)
        ratios.append(measured_rounding_error(p, n, axis) / float(rounding_error_model(p, n)))
    r = np.array(ratios)
    assert (r >= 1 / 20).all()
    assert (r <= 4).all()
    big = phis >= 5
    assert (r[big] >= 1 / 4).all()
    assert (r[big] <= 2).all()


def test_rounding_model_float32_uses_float32_eps() -> None:
    rng = np.random.default_rng(9)
    for p in (0.5, 3.0, 8.0, 15.0):
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        a = hat((p * axis).astype(np.float32))
        n = int(2.5 * p) + 12
        got = expm_series(a, n).astype(np.float64)
        diff = got - expm_series_reference(a.astype(np.float64), n, dps=30)
        ratio = float(np.linalg.norm(diff, 2)) / float(rounding_error_model(np.float32(p), n))
        assert 1 / 20 <= ratio <= 4


def test_rounding_model_largest_term() -> None:
    eps = EPS
    assert float(rounding_error_model(0.5, 0)) == 0.0
    assert float(rounding_error_model(0.5, 30)) == eps
    # N - 1 < phi: largest kept term is the last, phi^(N-1)/(N-1)!
    assert float(rounding_error_model(10.0, 4)) == pytest.approx(eps * 1000 / 6, rel=1e-13)
    # N > phi: the largest term is at k = floor(phi)
    assert float(rounding_error_model(10.5, 60)) == pytest.approx(
        eps * 10.5**10 / math.factorial(10), rel=1e-13
    )
    assert float(rounding_error_model(1.0, 10, eps=1e-3)) == pytest.approx(1e-3)
    assert rounding_error_model(np.float32(2.0), 5).dtype == np.float32
    assert float(rounding_error_model(np.float32(0.5), 5)) == pytest.approx(
        float(np.finfo(np.float32).eps)
    )
    assert float(rounding_error_model(800.0, 900)) == math.inf


def test_rounding_model_bad_eps() -> None:
    with pytest.raises(ValueError, match="eps must be > 0"):
        rounding_error_model(1.0, 5, eps=0.0)
    with pytest.raises(ValueError, match="eps must be finite"):
        rounding_error_model(1.0, 5, eps=math.inf)
    with pytest.raises(ValueError, match=r"^eps must be a scalar; got a list of shape \(2,\)$"):
        rounding_error_model(1.0, 5, eps=[1e-16, 1e-8])  # type: ignore[arg-type]


# --- bad input ----------------------------------------------------------------------------------


def test_bad_terms_and_phi() -> None:
    for func in (truncation_error, lagrange_bound, rounding_error_model):
        with pytest.raises(ValueError, match="terms must be a non-negative integer; got -2"):
            func(1.0, -2)
        with pytest.raises(TypeError, match="terms must be a non-negative integer"):
            func(1.0, 3.0)  # type: ignore[arg-type]
        with pytest.raises(TypeError, match="terms must be a non-negative integer; got True"):
            func(1.0, True)
        with pytest.raises(ValueError, match="phi must be finite"):
            func([1.0, math.nan], 3)
        with pytest.raises(TypeError, match="phi must be real"):
            func(1j, 3)
    with pytest.raises(ValueError, match="phi must be finite"):
        terms_needed(math.inf, 1e-3)


def test_bad_norm_name() -> None:
    with pytest.raises(ValueError, match=r"norm must be one of 'spectral', 'fro'; got str 'l2'"):
        truncation_error(1.0, 3, norm="l2")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="norm must be one of 'spectral', 'fro'"):
        terms_needed(1.0, 1e-3, norm=2)  # type: ignore[arg-type]


# The whole message, not a fragment: the argument, what was expected and what came.
MESSAGES = [
    (lambda: terms_needed(1.0, 0.0), "tol must be > 0; got 0.0"),
    (lambda: terms_needed(1.0, -1e-3), "tol must be > 0; got -0.001"),
    (lambda: terms_needed(1.0, [1e-3, 1e-4]), "tol must be a scalar; got a list of shape (2,)"),
    (
        lambda: terms_needed([1.0, 1e6], 1e-3),
        (
            "phi must have |phi| <= 10000 for terms_needed (about 27183 terms); got 1000000.0"
            " at index (1,); reduce the angle modulo 2 pi first"
        ),
    ),
    (lambda: rounding_error_model(1.0, 5, eps=-1.0), "eps must be > 0; got -1.0"),
    (
        lambda: truncation_error(1.0, 3, norm="l2"),
        "norm must be one of 'spectral', 'fro'; got str 'l2'",
    ),
]


@pytest.mark.parametrize(("call", "message"), MESSAGES)
def test_error_messages_in_full(call: Any, message: str) -> None:
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        call()


def test_rounding_model_when_the_terms_stop_before_the_largest() -> None:
    # N <= phi: the largest term kept is the last, k = N - 1 (eq:rounding-model, c = 1).
    for phi, n in ((10.0, 3), (10.0, 1), (25.5, 20), (7.0, 7)):
        with mpmath.workdps(40):
            largest = max(mpmath.mpf(phi) ** k / mpmath.factorial(k) for k in range(n))
        # evaluated as exp(log T): the rounding of log T, relative eps |log T|, is amplified
        ulps = 4 * (1 + abs(math.log(float(largest))))
        assert close(float(rounding_error_model(phi, n)), EPS * largest, ulps=ulps)


def test_terms_needed_accepts_the_largest_documented_angle(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Refused only beyond TERMS_NEEDED_MAX_ANGLE (its docstring: "exceeds ... in absolute
    # value"): the limit itself is taken. At the real limit, 1e4, a call costs seconds, so
    # the rule is checked at a limit of 30 (the constant is read at each call).
    from rodrigues import error

    monkeypatch.setattr(error, "TERMS_NEEDED_MAX_ANGLE", 30.0)
    for phi in (30.0, -30.0):
        n = int(terms_needed(phi, 1e-3))
        assert truncation_error_reference(phi, n) <= 1e-3 < truncation_error_reference(phi, n - 1)
    with pytest.raises(ValueError, match=r"phi must have \|phi\| <= 30 for terms_needed"):
        terms_needed(np.nextafter(30.0, 31.0), 1e-3)


@pytest.mark.parametrize("norm", ["spectral", "fro"])
def test_terms_needed_with_the_tolerance_just_above_an_error(norm: str) -> None:
    # tol 1.2 times the error at N = 10: N = 10 is enough in that norm, and 10 is the answer
    # (the error at 9 is far larger); in the other norm the errors differ by sqrt 2.
    for phi in (2.0, 0.7, 4.0):
        want = truncation_error_reference(phi, 10, norm=norm)  # type: ignore[arg-type]
        assert truncation_error_reference(phi, 9, norm=norm) > 1.2 * want  # type: ignore[arg-type]
        assert int(terms_needed(phi, 1.2 * float(want), norm=norm)) == 10  # type: ignore[arg-type]


@pytest.mark.parametrize(("norm", "want"), [("spectral", 1.0), ("fro", math.sqrt(3.0))])
def test_every_error_with_no_term_is_the_norm_of_a_rotation(norm: str, want: float) -> None:
    # S_0 = 0, so Delta_0 = e^{phi [n]x} is a rotation: all its singular values are 1, its
    # spectral norm 1 and its Frobenius norm sqrt 3, at every angle.
    phi = np.array([0.0, 1e-300, 0.3, np.pi, 40.0])
    got = truncation_error(phi, 0, norm, every=True)  # type: ignore[arg-type]
    assert got.shape == (5, 1)
    singular = np.linalg.svd(exp(phi[:, None] * np.array([0.0, 0.6, 0.8])), compute_uv=False)
    measured = singular.max(axis=-1) if norm == "spectral" else np.sqrt((singular**2).sum(-1))
    np.testing.assert_allclose(got[:, 0], measured, rtol=4 * EPS, atol=0)
    assert (got[:, 0] == want).all()


def test_terms_needed_in_several_tables_meets_its_definition(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Angles below 100 are tabulated in chunks of neighbours; with a small chunk the angles
    # spread over many tables. Each answer N must still be the definition's: error(N - 1) >
    # tol >= error(M) for M = N ... N + 3, by the gamma-function remainder (independent of
    # rodrigues.error).
    phi = np.linspace(0.5, 60.0, 9)
    tol = 1e-12
    monkeypatch.setattr(error_module, "_CHUNK", 300)
    n = terms_needed(phi, tol)
    for x, m in zip(phi.tolist(), n.tolist(), strict=True):
        assert remainder_gammainc(x, m - 1) > tol, (x, m)
        assert all(remainder_gammainc(x, k) <= tol for k in range(m, m + 4)), (x, m)
