"""Tests of rodrigues.reference: exact rational arithmetic, scipy, identities, mpmath itself."""

from __future__ import annotations

import builtins
import math
import sys
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.linalg

from rodrigues.cross import hat
from rodrigues.reference import (
    _to_float,
    euler_series_reference,
    exp_reference,
    expm_series_reference,
    log_reference,
    truncation_error_reference,
)

EPS = float(np.finfo(np.float64).eps)


# --- rounding to float64 ----------------------------------------------------------------------


def test_to_float_rounds_correctly_including_subnormals() -> None:
    # Python's float(Fraction) is correctly rounded (subnormals included): compare
    cases = [
        Fraction(1, 3),
        Fraction(-2, 7) * Fraction(1, 2**1070),  # subnormal
        Fraction(3, 2**1075),  # exactly half of the smallest subnormal, times 3: a tie
        Fraction(5, 2**1076),  # 1.25 of the smallest subnormal
        Fraction(2**53 + 1, 2**53),  # a tie in the normal range: to even
        Fraction(10**400),  # overflow
        Fraction(1, 10**400),  # underflow to 0
        Fraction(1, 2**1022) - Fraction(1, 2**1080),  # just below the normal range
    ]
    with mpmath.workdps(500):
        for q in cases:
            x = mpmath.mpf(q.numerator) / q.denominator
            want = float(q) if abs(q) < 2**1024 else (math.inf if q > 0 else -math.inf)
            assert _to_float(mpmath, x) == want, q


# --- exp_reference ------------------------------------------------------------------------------


def test_exp_reference_against_scipy_and_orthogonality() -> None:
    rng = np.random.default_rng(5)
    omega = rng.standard_normal((4, 3)) * np.array([[0.1], [1.0], [3.0], [10.0]])
    r = exp_reference(omega)
    assert r.shape == (4, 3, 3)
    assert r.dtype == np.float64
    # scipy's expm (scaling and squaring, float64) agrees to its own accuracy
    assert np.allclose(r, scipy.linalg.expm(hat(omega)), rtol=0, atol=1e-13)
    # mpmath's expm (a different algorithm) of the exact matrix, rounded: equal to the last
    # bit up to the rare value within 1e-50 of a rounding boundary
    for w, ri in zip(omega, r, strict=True):
        with mpmath.workdps(60):
            e = mpmath.expm(mpmath.matrix(hat(w).tolist()))
            want = np.array([[float(e[i, j]) for j in range(3)] for i in range(3)])
        assert np.array_equal(ri, want)
    rm = exp_reference(omega[1], as_mpmath=True)
    assert rm.dtype == object
    with mpmath.workdps(60):
        m = mpmath.matrix(rm.tolist())
        assert mpmath.mnorm(m.T * m - mpmath.eye(3), 1) < mpmath.mpf(10) ** -55
        assert abs(mpmath.det(m) - 1) < mpmath.mpf(10) ** -55


def test_exp_reference_is_correctly_rounded_for_a_quarter_turn_about_z() -> None:
    # e^{phi [z]x}: cos phi and sin phi in the corner, exactly rounded
    phi = 0.7
    r = exp_reference([0.0, 0.0, phi])
    with mpmath.workdps(40):
        c, s = float(mpmath.cos(phi)), float(mpmath.sin(phi))
    assert r[0, 0] == c
    assert r[1, 0] == s
    assert r[0, 1] == -s
    assert r[2, 2] == 1.0


def test_exp_reference_tiny_and_zero() -> None:
    assert np.array_equal(exp_reference(np.zeros(3)), np.eye(3))
    w = np.array([1e-200, -2e-200, 3e-200])
    # I + [w]x + [w]x^2/2 with the last term far below the subnormals
    assert np.array_equal(exp_reference(w), np.eye(3) + hat(w))


# --- log_reference ------------------------------------------------------------------------------


def test_log_reference_inverts_exp_reference() -> None:
    rng = np.random.default_rng(6)
    axes = rng.standard_normal((12, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    phi = np.array([1e-9, 1e-3, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.1, 3.14, 3.1415, 3.14159])
    omega = axes * phi[:, None]
    back = log_reference(exp_reference(omega))
    # the float64 rounding of R (half an ulp per entry) moves the angle by about eps and,
    # near pi, the axis by about eps / (pi - phi)
    for w, b, p in zip(omega, back, phi, strict=True):
        tol = 8 * EPS * max(1.0, 1.0 / max(math.pi - p, 1e-3)) * max(p, 1e-300)
        assert np.abs(w - b).max() <= max(tol, 4 * EPS * p), (p, w, b)


def test_log_reference_half_turns_and_identity() -> None:
    assert np.array_equal(log_reference(np.eye(3)), np.zeros(3))
    got = log_reference(np.diag([-1.0, -1.0, 1.0]))
    assert np.allclose(got, [0.0, 0.0, math.pi], rtol=EPS, atol=0)
    # half turn about (1, 1, 0)/sqrt 2: R = 2 n n^T - I; largest component made positive
    n = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)
    got = log_reference(2 * np.outer(n, n) - np.eye(3))
    assert np.allclose(got, math.pi * n, rtol=0, atol=4 * EPS)
    assert (got[:2] > 0).all()
    got = log_reference(2 * np.outer([0, -1.0, 0], [0, -1.0, 0]) - np.eye(3))
    assert np.allclose(got, [0, math.pi, 0], rtol=0, atol=4 * EPS)


def test_log_reference_near_pi_has_the_right_sign() -> None:
    # phi = pi - 1e-9: the skew part is tiny but decides the sign of the axis
    n = np.array([2.0, -3.0, 6.0]) / 7.0
    for sign in (1.0, -1.0):
        w = sign * (math.pi - 1e-9) * n
        back = log_reference(exp_reference(w))
        assert np.dot(back, w) > 0
        assert np.allclose(back, w, rtol=0, atol=1e-6)


def test_log_reference_of_a_perturbed_rotation_is_the_log_of_its_polar_factor() -> None:
    # R = Q H with H symmetric positive definite: the nearest rotation is Q exactly
    w = np.array([0.4, -1.1, 0.8])
    with mpmath.workdps(60):
        q = mpmath.matrix(exp_reference(w, as_mpmath=True).tolist())
        h = mpmath.matrix([[1.001, 0.0004, -0.0002], [0.0004, 0.998, 0.0003],
                           [-0.0002, 0.0003, 1.0005]])  # fmt: skip
        r = np.array((q * h).tolist(), dtype=float)
    assert np.abs(r.T @ r - np.eye(3)).max() > 1e-3  # visibly not orthogonal
    # rounding R to float64 moves its polar factor by about eps
    assert np.allclose(log_reference(r), w, rtol=0, atol=8 * EPS)


def test_log_reference_ignores_scale_and_symmetric_stretch() -> None:
    # the polar factor of c R (c > 0) is R: a scaled rotation has the same logarithm
    w = np.array([-0.9, 0.2, 1.7])
    r = exp_reference(w)
    assert np.allclose(log_reference(3.0 * r), log_reference(r), rtol=0, atol=4 * EPS)
    assert np.allclose(log_reference(0.25 * r), w, rtol=0, atol=8 * EPS)


def test_log_reference_refuses_reflections() -> None:
    with pytest.raises(ValueError, match=r"positive determinant\); got det\(R\) = -1"):
        log_reference(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"at index \(1,\)"):
        log_reference(np.stack([np.eye(3), np.zeros((3, 3))]))
    with pytest.raises(ValueError, match=r"R must have shape \(\.\.\., 3, 3\)"):
        log_reference(np.eye(2))


# --- the series references ----------------------------------------------------------------------


def fraction_series(a: np.ndarray, terms: int) -> list[list[Fraction]]:
    """S_N(A) in exact rational arithmetic."""
    n = a.shape[0]
    af = [[Fraction(float(a[i, j])) for j in range(n)] for i in range(n)]
    term = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    total = [[Fraction(0)] * n for _ in range(n)]
    for k in range(terms):
        if k > 0:
            term = [
                [sum((term[i][m] * af[m][j] for m in range(n)), Fraction(0)) / k
                 for j in range(n)]
                for i in range(n)
            ]  # fmt: skip
        total = [[total[i][j] + term[i][j] for j in range(n)] for i in range(n)]
    return total


@pytest.mark.parametrize("terms", [0, 1, 2, 5, 12])
def test_expm_series_reference_is_the_correctly_rounded_exact_sum(terms: int) -> None:
    rng = np.random.default_rng(terms)
    a = rng.standard_normal((3, 3)) * 2.5
    got = expm_series_reference(a, terms)
    want = np.array([[float(v) for v in row] for row in fraction_series(a, terms)])
    assert np.array_equal(got, want)


def test_expm_series_reference_batch_and_mp() -> None:
    a = np.stack([hat([0.0, 0.0, 1.0]), hat([0.3, 0.2, 0.1])])
    got = expm_series_reference(a, 40)
    assert got.shape == (2, 3, 3)
    assert np.allclose(got, scipy.linalg.expm(a), rtol=0, atol=4 * EPS)
    mp_vals = expm_series_reference(a[0], 3, as_mpmath=True)
    assert mp_vals.dtype == object
    assert mp_vals[0, 0] == mpmath.mpf(1) - mpmath.mpf(1) / 2


@pytest.mark.parametrize("terms", [0, 1, 3, 10, 25])
def test_euler_series_reference_exact_parts(terms: int) -> None:
    phi = np.array([0.3, -2.0, 17.5])
    got = euler_series_reference(phi, terms)
    assert got.dtype == np.complex128
    for x, g in zip(phi, got, strict=True):
        xf = Fraction(float(x))
        re = sum((Fraction((-1) ** (k // 2)) * xf**k / math.factorial(k)
                  for k in range(0, terms, 2)), Fraction(0))  # fmt: skip
        im = sum((Fraction((-1) ** (k // 2)) * xf**k / math.factorial(k)
                  for k in range(1, terms, 2)), Fraction(0))  # fmt: skip
        assert g.real == float(re)
        assert g.imag == float(im)


def test_truncation_error_reference_against_gammainc() -> None:
    for x in (1e-30, 0.5, 4.0, 25.0):
        for n in (1, 2, 9, 40):
            got = truncation_error_reference(x, n, as_mpmath=True)
            with mpmath.workdps(60):
                want = abs(mpmath.gammainc(n, 0, mpmath.mpc(0, x), regularized=True))
                assert abs(got - want) <= mpmath.mpf(10) ** -55 * want
    assert float(truncation_error_reference(2.0, 0)) == 1.0
    assert float(truncation_error_reference(2.0, 0, norm="fro")) == math.sqrt(3)
    assert float(truncation_error_reference(0.0, 3)) == 0.0
    with pytest.raises(ValueError, match="norm must be one of 'spectral', 'fro'"):
        truncation_error_reference(1.0, 3, norm="max")  # type: ignore[arg-type]


# --- validation and the optional import ----------------------------------------------------------


def test_bad_dps() -> None:
    with pytest.raises(ValueError, match="dps must be an integer >= 20"):
        exp_reference(np.zeros(3), dps=10)
    with pytest.raises(TypeError, match="dps must be"):
        exp_reference(np.zeros(3), dps=60.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="dps must be an integer >= 20; got True"):
        euler_series_reference(1.0, 3, dps=True)  # type: ignore[arg-type]


def test_bad_arrays() -> None:
    with pytest.raises(ValueError, match=r"omega must have shape \(\.\.\., 3\)"):
        exp_reference(np.zeros(4))
    with pytest.raises(ValueError, match="A must have shape"):
        expm_series_reference(np.zeros((2, 3)), 3)
    with pytest.raises(ValueError, match="terms must be a non-negative integer; got -1"):
        expm_series_reference(np.eye(2), -1)
    with pytest.raises(ValueError, match="phi must be finite"):
        truncation_error_reference(math.nan, 3)
    with pytest.raises(ValueError, match=r"^phi must be finite; got nan at index \(1,\)$"):
        euler_series_reference([1.0, math.nan], 3)


def test_missing_mpmath_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    real_import = builtins.__import__

    def fake_import(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "mpmath":
            raise ImportError("No module named 'mpmath'")
        return real_import(name, *args, **kwargs)

    monkeypatch.delitem(sys.modules, "mpmath", raising=False)
    monkeypatch.setattr(builtins, "__import__", fake_import)
    with pytest.raises(ImportError, match=r"install the 'reference' extra"):
        exp_reference(np.zeros(3))


# --- the references where they are used: the largest sizes, against a second evaluation ----------
# The tests and figures feed expm_series_reference norms up to about 40 with 120 terms and
# euler_series_reference angles up to 17.5; the float64 series itself overflows beyond a norm
# of about 707. Here: norm 200 with 700 terms and 250 terms, angle 150 with 600 terms, each
# against an evaluation that does not share the reference's code.


def mp_series(a: np.ndarray, terms: int, dps: int) -> Any:
    """S_N(A) summed in mpmath at a fixed, generous precision (no precision rule of its own)."""
    with mpmath.workdps(dps):
        am = mpmath.matrix([[mpmath.mpf(float(c)) for c in row] for row in a])
        total, term = mpmath.zeros(3, 3), mpmath.eye(3)
        for k in range(terms):
            if k > 0:
                term = term * am / k
            total += term
        return total


def test_expm_series_reference_at_norm_200_is_the_exponential() -> None:
    # 700 terms: the remainder 200^700/700! < 1e-78, so S_N is e^A, given in closed form by
    # exp_reference (Rodrigues' formula in mpmath, no series). The terms reach 1e85 before
    # they cancel to entries below 1: without its extra digits the sum is garbage.
    w = np.array([120.0, -150.0, 40.0])
    w *= 200.0 / np.linalg.norm(w)
    got = expm_series_reference(hat(w), 700)
    assert np.array_equal(got, exp_reference(w))


def test_expm_series_reference_at_norm_200_far_from_converged() -> None:
    w = np.array([120.0, -150.0, 40.0])
    w *= 200.0 / np.linalg.norm(w)
    got = expm_series_reference(hat(w), 250, as_mpmath=True)
    want = mp_series(hat(w), 250, dps=400)
    with mpmath.workdps(400):
        scale = max(abs(want[i, j]) for i in range(3) for j in range(3))
        for i in range(3):
            for j in range(3):
                assert abs(got[i, j] - want[i, j]) <= mpmath.mpf(10) ** -58 * scale


def test_euler_series_reference_at_angle_150() -> None:
    # 600 terms: the remainder 150^600/600! < 1e-100, so the sum is e^{150 i}; the terms
    # reach 1e64 on the way.
    got = complex(euler_series_reference(150.0, 600))
    with mpmath.workdps(80):
        assert got.real == float(mpmath.cos(150))
        assert got.imag == float(mpmath.sin(150))
    # Far from converged (40 terms: about 1e41 in size), against the exact rational sum.
    x = Fraction(150)
    re = sum(Fraction((-1) ** (k // 2)) * x**k / math.factorial(k) for k in range(0, 40, 2))
    im = sum(Fraction((-1) ** (k // 2)) * x**k / math.factorial(k) for k in range(1, 40, 2))
    partial = complex(euler_series_reference(-150.0, 40))
    assert (partial.real, partial.imag) == (float(re), -float(im))


@pytest.mark.parametrize("phi", [100.0, 1e4, 1e8, 1e15])
def test_exp_reference_at_large_angles_against_more_digits(phi: float) -> None:
    # The figures feed it angles up to 100, the tests up to 1e8 and beyond: the rotation
    # depends on phi modulo 2 pi, which 60 digits hold while phi is far below 1e40.
    w = np.array([2.0, 3.0, 6.0]) / 7.0 * phi
    assert np.array_equal(exp_reference(w), exp_reference(w, dps=200))


def test_truncation_error_reference_at_the_largest_sizes_used() -> None:
    # test_error.py asks for phi up to 100 and N up to 200: against the incomplete gamma
    # function at 90 digits, an evaluation that shares nothing with the reference.
    for x, n in ((100.0, 200), (100.0, 101), (99.9, 37), (88.0, 180)):
        got = truncation_error_reference(x, n, as_mpmath=True)
        with mpmath.workdps(90):
            want = abs(mpmath.gammainc(n, 0, mpmath.mpc(0, x), regularized=True))
            assert abs(got - want) <= mpmath.mpf(10) ** -55 * want, (x, n)


def test_truncation_error_reference_keeps_its_digits_through_accidental_cancellation() -> None:
    # At phi = fl(2 pi) with one term the remainder |e^{i phi} - 1| = 2 |sin(phi / 2)| is
    # 2.4e-16 while the terms are 1: sixteen digits cancel that the a-priori precision does
    # not foresee (its estimate phi^N/N! is 6.3); the reference must still give its dps digits.
    x = 2 * math.pi
    got = truncation_error_reference(x, 1, as_mpmath=True)
    with mpmath.workdps(120):
        want = 2 * abs(mpmath.sin(mpmath.mpf(x) / 2))
        assert abs(got - want) <= mpmath.mpf(10) ** -59 * want


def test_dps_20_is_accepted() -> None:
    # "at least 20" digits: 20 itself is taken, and still gives the correctly rounded rotation.
    w = np.array([0.3, 0.2, 0.1])
    assert np.array_equal(exp_reference(w, dps=20), exp_reference(w))
    with pytest.raises(ValueError, match=r"^dps must be an integer >= 20; got 19$"):
        exp_reference(w, dps=19)
