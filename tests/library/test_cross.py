"""Tests of rodrigues.cross: hat, vee, axis_angle, power_coefficients."""

from __future__ import annotations

import math
import re

import mpmath
import numpy as np
import pytest
from hypothesis import given

from helpers import float_vectors
from rodrigues import axis_angle, hat, power_coefficients, vee

EPS = float(np.finfo(np.float64).eps)

vectors, batches = float_vectors(1e6, max_dims=3, max_side=4)


def test_hat_is_the_definition() -> None:
    w1, w2, w3 = 1.5, -2.0, 0.25
    expected = np.array([[0.0, -w3, w2], [w3, 0.0, -w1], [-w2, w1, 0.0]])
    assert np.array_equal(hat([w1, w2, w3]), expected)


@given(vectors, vectors)
def test_hat_times_v_is_cross_product(w: np.ndarray, v: np.ndarray) -> None:
    got = hat(w) @ v
    scale = np.abs(w).max() * np.abs(v).max() + 1e-300
    assert np.allclose(got, np.cross(w, v), rtol=0, atol=4 * EPS * scale)


@given(batches)
def test_hat_is_skew_and_vee_inverts_it_exactly(w: np.ndarray) -> None:
    k = hat(w)
    assert k.shape == (*w.shape, 3)
    assert np.array_equal(np.swapaxes(k, -1, -2), -k)
    assert np.array_equal(vee(k), w)


@given(batches)
def test_hat_of_vee_of_a_skew_matrix(w: np.ndarray) -> None:
    k = hat(w)
    assert np.array_equal(hat(vee(k)), k)


def test_vee_averages_the_two_copies_of_nearly_skew_input() -> None:
    k = hat([1.0, 2.0, 3.0])
    k[2, 1] += 1e-16  # within 16 eps of the scale 3
    assert np.allclose(vee(k), [1.0 + 0.5e-16, 2.0, 3.0], rtol=0, atol=1e-30)


def test_vee_keeps_the_largest_floats() -> None:
    big = 1.7e308
    assert np.array_equal(vee(hat([big, -big, 1.0])), [big, -big, 1.0])


def test_vee_tolerance_is_relative_to_the_scale() -> None:
    for scale in (1e-300, 1.0, 1e300):
        k = hat(np.array([1.0, 2.0, 3.0]) * scale)
        k[0, 0] = 5 * EPS * 3 * scale  # |K + K^T| = 10 eps max |K|: inside 16 eps
        vee(k)
        k[0, 0] = 40 * EPS * 3 * scale
        with pytest.raises(ValueError, match=r"K must be skew-symmetric"):
            vee(k)


def test_vee_refuses_non_skew_and_says_how_far() -> None:
    k = np.stack([hat([1.0, 2.0, 3.0]), np.eye(3)])
    with pytest.raises(ValueError, match=r"max \|K \+ K\^T\| = 2 .* at index \(1,\)"):
        vee(k)


def test_vee_explicit_atol() -> None:
    k = hat([1.0, 2.0, 3.0])
    k[0, 1] += 1e-3
    with pytest.raises(ValueError, match=r"exceeds atol = 0.0001"):
        vee(k, atol=1e-4)
    assert np.allclose(vee(k, atol=1e-2), [1.0, 2.0, 3.0 - 0.5e-3], rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"atol must be a finite non-negative number"):
        vee(k, atol=-1.0)
    with pytest.raises(TypeError, match=r"atol must be a non-negative real number"):
        vee(k, atol="1e-3")  # type: ignore[arg-type]


def test_hat_and_vee_dtypes() -> None:
    assert hat(np.ones(3, np.float32)).dtype == np.float32
    assert hat([1, 2, 3]).dtype == np.float64
    assert vee(hat(np.ones(3, np.float32))).dtype == np.float32


@pytest.mark.parametrize(
    ("bad", "error", "text"),
    [
        (np.zeros((4, 2)), ValueError, r"omega must have shape \(\.\.\., 3\); got shape \(4, 2\)"),
        (5.0, ValueError, r"omega must have shape \(\.\.\., 3\); got shape \(\)"),
        ([1.0, np.nan, 0.0], ValueError, r"omega must be finite; got nan at index \(1,\)"),
        ([1.0, np.inf, 0.0], ValueError, r"omega must be finite"),
        (np.ones(3, complex), TypeError, r"omega must be real; got complex"),
        (np.ones(3, bool), TypeError, r"omega must be numeric; got boolean"),
        (np.array([1, "a", 2], dtype=object), TypeError, r"omega must be an array of real"),
        ([[1.0, 2.0, 3.0], [1.0, 2.0]], TypeError, r"omega must be an array of real .* ragged"),
        (["a", "b", "c"], TypeError, r"omega must be an array of real numbers"),
        (np.ones(3, np.float16), TypeError, r"omega must have dtype float64 or float32"),
    ],
)
def test_bad_omega(bad: object, error: type[Exception], text: str) -> None:
    for func in (hat, axis_angle):
        with pytest.raises(error, match=text):
            func(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("bad", "error", "text"),
    [
        (np.zeros((3, 2)), ValueError, r"K must have shape \(\.\.\., 3, 3\); got shape \(3, 2\)"),
        (np.full((3, 3), np.nan), ValueError, r"K must be finite"),
        (np.zeros((3, 3), complex), TypeError, r"K must be real"),
        (np.zeros((3, 3), bool), TypeError, r"K must be numeric"),
    ],
)
def test_bad_k(bad: object, error: type[Exception], text: str) -> None:
    with pytest.raises(error, match=text):
        vee(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize("scale", [1e-310, 1e-300, 1e-160, 1.0, 1e160, 1e300])
def test_axis_angle_tiny_and_huge_norms(scale: float) -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        w = rng.normal(size=3) * scale
        n, phi = axis_angle(w)
        exact = exact_norm(w)
        # Subnormal components carry fewer bits: compare to their own resolution there.
        tol = max(2 * EPS * exact, 5e-324 * 4)
        assert abs(float(phi) - exact) <= tol
        assert abs(math.hypot(*n) - 1.0) <= 2 * EPS
        assert np.allclose(n * float(phi), w, rtol=4 * EPS, atol=5e-324 * 8)


def exact_norm(w: np.ndarray) -> float:
    with mpmath.workdps(50):
        return float(mpmath.sqrt(sum(mpmath.mpf(float(c)) ** 2 for c in w)))


@given(batches)
def test_axis_angle_batched(w: np.ndarray) -> None:
    n, phi = axis_angle(w)
    assert n.shape == w.shape
    assert phi.shape == w.shape[:-1]
    nonzero = np.abs(w).max(axis=-1) > 0
    assert np.allclose(np.linalg.norm(n[nonzero], axis=-1), 1.0, rtol=0, atol=4 * EPS)
    # Componentwise relative accuracy, except where a component of n is subnormal.
    assert (np.abs(n * phi[..., None] - w) <= 4 * EPS * phi[..., None] + 1e-320).all()
    exact = np.array([exact_norm(v) for v in w.reshape(-1, 3)]).reshape(phi.shape)
    assert np.allclose(phi, exact, rtol=2 * EPS, atol=1e-320)


def test_axis_angle_convention_at_zero() -> None:
    n, phi = axis_angle([0.0, 0.0, 0.0])
    assert np.array_equal(n, [0.0, 0.0, 1.0])
    assert float(phi) == 0.0
    n, phi = axis_angle(np.zeros((2, 3)))
    assert np.array_equal(n, [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    assert np.array_equal(phi, [0.0, 0.0])


def test_axis_angle_float32() -> None:
    n, phi = axis_angle(np.array([3.0, 0.0, 4.0], np.float32))
    assert n.dtype == np.float32
    assert phi.dtype == np.float32
    assert float(phi) == 5.0


@pytest.mark.parametrize("k", range(1, 21))
def test_power_coefficients_against_matrix_power(k: int) -> None:
    rng = np.random.default_rng(k)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    a, b = power_coefficients(k)
    nx = hat(n)
    expected = np.linalg.matrix_power(nx, k)
    assert np.allclose(a * nx + b * (nx @ nx), expected, rtol=0, atol=1e-13)


def test_power_coefficients_period_four() -> None:
    for k in range(1, 40):
        assert power_coefficients(k + 4) == power_coefficients(k)
        a, b = power_coefficients(k)
        # multiplying by [n]x maps (a, b) to (-b, a) because [n]x^3 = -[n]x
        assert power_coefficients(k + 1) == (-b, a)
    assert power_coefficients(np.int64(3)) == (-1, 0)


@pytest.mark.parametrize(
    ("k", "error", "text"),
    [
        (0, ValueError, r"k must be an integer >= 1; got 0"),
        (-3, ValueError, r"k must be an integer >= 1; got -3"),
        (2.0, TypeError, r"k must be an integer >= 1; got float 2.0"),
        (True, TypeError, r"k must be an integer >= 1; got True"),
        ("3", TypeError, r"k must be an integer >= 1; got str '3'"),
    ],
)
def test_power_coefficients_refuses(k: object, error: type[Exception], text: str) -> None:
    with pytest.raises(error, match=text):
        power_coefficients(k)  # type: ignore[arg-type]


def test_vee_keeps_each_matrixs_tolerance_when_another_one_overflows() -> None:
    # 16 eps max |K| per matrix (vee's docstring): a matrix twice that far from skew is
    # refused alone, and in a batch where another matrix's K + K^T overflows.
    eps = float(np.finfo(np.float64).eps)
    near = hat([1.0, 2.0, 3.0])
    near[0, 1] += 2 * 16 * eps * 3.0
    off = abs(near[0, 1] + near[1, 0])  # exact: two floats within a factor 2
    assert 16 * eps * 3.0 < off < 3 * 16 * eps * 3.0
    huge = np.array([[0.0, 1e308, 0.0], [1e308, 0.0, 0.0], [0.0, 0.0, 0.0]])

    def message(where: str) -> str:
        return (
            "^"
            + re.escape(
                f"K must be skew-symmetric (K^T = -K): max |K + K^T| = {off:.3g} exceeds the "
                f"tolerance 1.1e-14 (16 eps times max |K| = 3){where}; for a matrix that is skew "
                "only to within rounding, pass its skew part (K - K^T)/2, or a larger atol"
            )
            + "$"
        )

    with pytest.raises(ValueError, match=message("")):
        vee(near)
    with pytest.raises(ValueError, match=message(" at index (0,)")):
        vee(np.stack([near, huge]))


def test_vee_in_its_overflow_fallback() -> None:
    # Entries near the largest float make K + K^T overflow; vee then halves first. The
    # tolerance and the reported value stay those of each matrix of the batch.
    m1 = hat([1.0, 2.0, 3.0])
    m1[0, 1] += 1e-3  # |K + K^T| = 1e-3 in this matrix
    m2 = np.array([[0.0, 1e308, 0.0], [1e308, 0.0, 0.0], [0.0, 0.0, 0.0]])  # sum overflows
    message = (
        r"^K must be skew-symmetric \(K\^T = -K\): max \|K \+ K\^T\| = 0\.001 exceeds the "
        r"tolerance 1\.1e-14 \(16 eps times max \|K\| = 3\) at index \(0,\); for a matrix "
        r"that is skew only to within rounding, pass its skew part \(K - K\^T\)/2, or a "
        r"larger atol$"
    )
    # No overflow warning escapes either (warnings are errors here), even when the caller
    # asks numpy to raise on overflow.
    with np.errstate(over="raise"), pytest.raises(ValueError, match=message):
        vee(np.stack([m1, m2]))
    huge = np.array([[0.0, -1.5e308, 1e308], [1.5e308, 0.0, -1e300], [-1e308, 1e300, 0.0]])
    with np.errstate(over="raise"):
        got = vee(np.stack([hat([1.0, 2.0, 3.0]), huge, -huge]))
    assert np.array_equal(
        got, [[1.0, 2.0, 3.0], [1e300, 1e308, 1.5e308], [-1e300, -1e308, -1.5e308]]
    )
