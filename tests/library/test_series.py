"""Tests of rodrigues.series against mathematics: scipy's expm, mpmath, and identities."""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers import examples
from rodrigues import (
    SeriesOverflowError,
    euler_partial_sums,
    euler_series,
    expm_series,
    hat,
    one_minus_cos_series,
    regrouped_series,
    sin_series,
)

EPS = float(np.finfo(np.float64).eps)
RNG = np.random.default_rng(20261213)


def largest_term(phi: float, terms: int) -> float:
    """max_{k<N} phi^k/k!, in exact-enough float arithmetic (for tolerances)."""
    if terms == 0:
        return 0.0
    return max(abs(phi) ** k / math.factorial(k) for k in range(terms))


def mp_partial(phi: float, terms: int, parity: int | None) -> tuple[mpmath.mpf, mpmath.mpf]:
    """sum_{k<N} over k of the given parity (None: all) of (i phi)^k/k! in 50 digits,
    returned as (sum, sum of |terms|)."""
    with mpmath.workdps(50):
        x = mpmath.mpf(phi)
        total = mpmath.mpc(0)
        absum = mpmath.mpf(0)
        for k in range(terms):
            if parity is not None and k % 2 != parity:
                continue
            t = (1j * x) ** k / mpmath.factorial(k)
            total += t
            absum += abs(t)
        return total, absum


# --- expm_series ----------------------------------------------------------------------------


def test_expm_series_zero_and_one_terms() -> None:
    a = RNG.standard_normal((2, 4, 4))
    assert np.array_equal(expm_series(a, 0), np.zeros_like(a))
    assert np.array_equal(expm_series(a, 1), np.broadcast_to(np.eye(4), a.shape))
    assert np.allclose(expm_series(a, 2), np.eye(4) + a, rtol=0, atol=4 * EPS)


def test_expm_series_nilpotent_is_exact() -> None:
    # strictly upper triangular 3x3: A^3 = 0, so S_N = I + A + A^2/2 for every N >= 3
    a = np.array([[0.0, 2.0, -1.0], [0.0, 0.0, 4.0], [0.0, 0.0, 0.0]])
    want = np.eye(3) + a + a @ a / 2
    for n in (3, 4, 10):
        assert np.array_equal(expm_series(a, n), want)


def test_expm_series_low_order_terms_by_hand() -> None:
    a = RNG.standard_normal((3, 3))
    want = np.eye(3) + a + a @ a / 2 + a @ a @ a / 6
    assert np.allclose(expm_series(a, 4), want, rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_expm_series_converges_to_scipy_expm(n: int) -> None:
    rng = np.random.default_rng(n)
    a = rng.standard_normal((5, n, n))
    a /= np.linalg.norm(a, 2, axis=(-2, -1), keepdims=True)  # spectral norm 1 each
    a *= np.array([0.1, 0.5, 1.0, 2.0, 3.0])[:, None, None]
    want = scipy.linalg.expm(a)
    errors = [np.abs(expm_series(a, m) - want).max() for m in (5, 10, 20, 40)]
    # decreasing with the number of terms; at 40 terms the truncation error is below
    # 3^40/40! ~ 1e-29, so what is left is the rounding of both codes
    assert errors[0] > errors[1] > errors[2]
    assert errors[3] < 1e-12 * np.abs(want).max()


@pytest.mark.parametrize("n", [2, 3, 4])
def test_expm_series_rounding_against_mpmath(n: int) -> None:
    rng = np.random.default_rng(100 + n)
    a = rng.standard_normal((4, n, n))
    norms = np.linalg.norm(a, 2, axis=(-2, -1))
    got = expm_series(a, 60)
    for i in range(4):
        with mpmath.workdps(40):
            exact = np.array(mpmath.expm(mpmath.matrix(a[i].tolist())).tolist(), dtype=float)
        # each term A^k/k! is computed with relative error about k n eps in norm, so the
        # sum is off by at most about n eps sum_k k ||A||^k/k! = n eps ||A|| e^||A||
        bound = 4 * n * EPS * max(norms[i], 1.0) * math.exp(norms[i])
        assert np.abs(got[i] - exact).max() <= bound


def test_expm_series_batch_shapes_and_dtype() -> None:
    a = RNG.standard_normal((2, 3, 2, 2))
    out = expm_series(a, 6)
    assert out.shape == (2, 3, 2, 2)
    assert out.dtype == np.float64
    for i in range(2):
        for j in range(3):
            assert np.array_equal(out[i, j], expm_series(a[i, j], 6))
    assert expm_series(np.array([[1, 0], [0, 1]]), 3).dtype == np.float64
    a32 = a.astype(np.float32)
    out32 = expm_series(a32, 20)
    assert out32.dtype == np.float32
    exact = scipy.linalg.expm(a32.astype(np.float64))
    assert np.abs(out32 - exact).max() < 64 * float(np.finfo(np.float32).eps) * np.abs(exact).max()


def test_expm_series_empty_batch_and_sizes() -> None:
    assert expm_series(np.zeros((0, 3, 3)), 5).shape == (0, 3, 3)
    assert np.array_equal(expm_series(np.zeros((0, 0)), 5), np.zeros((0, 0)))
    assert np.array_equal(expm_series([[2.0]], 4), [[1 + 2 + 2 + 8 / 6]])


def test_expm_series_of_hat_is_a_rotation_at_many_terms() -> None:
    omega = RNG.standard_normal((20, 3))
    r = expm_series(hat(omega), 40)
    eye = np.broadcast_to(np.eye(3), r.shape)
    assert np.allclose(np.swapaxes(r, -1, -2) @ r, eye, rtol=0, atol=1e-13)
    assert np.allclose(np.linalg.det(r), 1.0, rtol=0, atol=1e-13)
    # the rotation axis is fixed
    assert np.allclose(np.einsum("...ij,...j->...i", r, omega), omega, rtol=0, atol=1e-13)


# --- regrouped_series ------------------------------------------------------------------------


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4, 5, 7, 10, 16, 25, 40])
def test_regrouped_equals_expm_series_of_hat(n: int) -> None:
    omega = RNG.standard_normal((50, 3)) * RNG.uniform(0.0, 3.0, (50, 1))
    lhs = regrouped_series(omega, n)
    rhs = expm_series(hat(omega), n)
    phi = np.linalg.norm(omega, axis=-1)
    # both are sums of the same terms; rounding of each is a few eps of the largest term
    tol = np.array([16 * EPS * max(largest_term(p, n), 1.0) for p in phi])
    assert (np.abs(lhs - rhs).max(axis=(-2, -1)) <= tol).all()


@settings(max_examples=examples(60), deadline=None)
@given(
    st.lists(st.floats(-12.0, 12.0), min_size=3, max_size=3),
    st.integers(min_value=0, max_value=40),
)
def test_regrouped_equals_expm_series_of_hat_property(w: list[float], n: int) -> None:
    omega = np.array(w)
    phi = float(np.linalg.norm(omega))
    diff = np.abs(regrouped_series(omega, n) - expm_series(hat(omega), n)).max()
    assert diff <= 16 * EPS * max(largest_term(phi, n), 1.0) * max(n, 1)


def test_regrouped_at_zero_is_identity() -> None:
    z = np.zeros((4, 3))
    assert np.array_equal(regrouped_series(z, 0), np.zeros((4, 3, 3)))
    for n in (1, 2, 7):
        assert np.array_equal(regrouped_series(z, n), np.broadcast_to(np.eye(3), (4, 3, 3)))


def test_regrouped_tiny_and_huge_vectors_have_a_good_axis() -> None:
    # phi is computed without underflow / overflow, so the axis (and s_N) is right
    for scale in (1e-200, 1e-170, 1e150):
        omega = np.array([3.0, 0.0, 4.0]) * scale
        r = regrouped_series(omega, 2)  # I + phi [n]x
        want = np.eye(3) + hat(omega)
        assert np.allclose(r, want, rtol=4 * EPS, atol=0)


def test_regrouped_float32() -> None:
    omega = RNG.standard_normal((10, 3)).astype(np.float32)
    out = regrouped_series(omega, 30)
    assert out.dtype == np.float32
    ref = scipy.linalg.expm(hat(omega.astype(np.float64)))
    assert np.abs(out - ref).max() < 64 * float(np.finfo(np.float32).eps)


# --- sin_series, one_minus_cos_series, euler_series --------------------------------------------


PHIS = [0.0, 1e-8, 0.3, 1.0, -1.7, 3.0, np.pi, 7.5, 20.0, -33.0]


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4, 5, 6, 11, 30, 60, 120])
def test_sin_and_one_minus_cos_partial_sums_against_mpmath(n: int) -> None:
    phi = np.array(PHIS)
    s = sin_series(phi, n)
    c = one_minus_cos_series(phi, n)
    for p, got_s, got_c in zip(PHIS, s, c, strict=True):
        odd, abs_odd = mp_partial(p, n, 1)
        even, abs_even = mp_partial(p, n, 0)
        want_s = float(odd.imag)
        # 1 - cos partial sum: minus the even terms from k = 2 (the k = 0 term is 1)
        want_c = float(-(even.real - (1 if n >= 1 else 0)))
        # recursive summation: error at most about (n + 2) eps times the sum of |terms|
        assert abs(got_s - want_s) <= (n + 2) * EPS * float(abs_odd) + 1e-300
        assert abs(got_c - want_c) <= (n + 2) * EPS * float(abs_even) + 1e-300


def test_partial_sums_by_hand() -> None:
    x = 0.7
    assert float(sin_series(x, 2)) == x
    assert float(sin_series(x, 3)) == x
    assert float(sin_series(x, 1)) == 0.0
    assert float(one_minus_cos_series(x, 2)) == 0.0
    assert float(one_minus_cos_series(x, 3)) == pytest.approx(x * x / 2, rel=2 * EPS)
    assert float(one_minus_cos_series(x, 4)) == pytest.approx(x * x / 2, rel=2 * EPS)
    assert float(one_minus_cos_series(x, 6)) == pytest.approx(x**2 / 2 - x**4 / 24, rel=4 * EPS)


def test_partial_sums_converge_to_sin_and_one_minus_cos() -> None:
    phi = np.linspace(-3.0, 3.0, 41)
    assert np.allclose(sin_series(phi, 40), np.sin(phi), rtol=0, atol=8 * EPS)
    assert np.allclose(one_minus_cos_series(phi, 40), 1 - np.cos(phi), rtol=0, atol=8 * EPS)


def test_parity_identities() -> None:
    phi = np.linspace(-5.0, 5.0, 21)
    for n in (0, 1, 4, 9, 20):
        assert np.array_equal(sin_series(-phi, n), -sin_series(phi, n))
        assert np.array_equal(one_minus_cos_series(-phi, n), one_minus_cos_series(phi, n))


@pytest.mark.parametrize("n", [0, 1, 2, 3, 8, 21, 50, 100])
def test_euler_series_against_mpmath(n: int) -> None:
    z = euler_series(np.array(PHIS), n)
    assert z.dtype == np.complex128
    for p, got in zip(PHIS, z, strict=True):
        want, absum = mp_partial(p, n, None)
        assert abs(got - complex(want)) <= (n + 2) * EPS * float(absum) + 1e-300


def test_euler_series_real_and_imaginary_parts_are_the_coefficients() -> None:
    phi = np.linspace(-6.0, 6.0, 25)
    for n in (1, 2, 5, 13, 30):
        z = euler_series(phi, n)
        assert np.allclose(z.imag, sin_series(phi, n), rtol=0, atol=1e-12)
        assert np.allclose(1 - z.real, one_minus_cos_series(phi, n), rtol=0, atol=1e-12)


def test_euler_partial_sums_are_consecutive_sums() -> None:
    phi = np.array([[0.5, 2.0], [-4.0, 9.0]])
    sums = euler_partial_sums(phi, 12)
    assert sums.shape == (2, 2, 13)
    assert np.array_equal(sums[..., 0], np.zeros((2, 2)))
    assert np.array_equal(sums[..., 1], np.ones((2, 2)))
    for m in range(13):
        assert np.array_equal(sums[..., m], euler_series(phi, m))
    # each step is one term (i phi)^k / k!
    steps = np.diff(sums, axis=-1)
    scale = np.abs(sums).max(axis=-1)
    for k in range(12):
        want = (1j * phi) ** k / math.factorial(k)
        assert (np.abs(steps[..., k] - want) <= 4 * EPS * scale).all()


def test_euler_series_float32_is_complex64() -> None:
    z = euler_series(np.float32(1.0), 20)
    assert z.dtype == np.complex64
    assert abs(complex(z) - complex(np.exp(1j))) < 4 * float(np.finfo(np.float32).eps)


def test_scalar_in_zero_d_out() -> None:
    assert sin_series(1.0, 4).shape == ()
    assert one_minus_cos_series(2, 4).dtype == np.float64
    assert euler_series(1.0, 4).shape == ()


# --- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("func", "arg"),
    [
        (expm_series, np.eye(3)),
        (regrouped_series, np.ones(3)),
        (sin_series, 1.0),
        (one_minus_cos_series, 1.0),
        (euler_series, 1.0),
        (euler_partial_sums, 1.0),
    ],
)
def test_bad_terms(func: Callable[..., object], arg: object) -> None:
    with pytest.raises(ValueError, match=r"terms must be a non-negative integer; got -1"):
        func(arg, -1)
    with pytest.raises(TypeError, match="terms must be a non-negative integer"):
        func(arg, 2.0)
    with pytest.raises(TypeError, match="terms must be a non-negative integer; got True"):
        func(arg, True)
    assert func(arg, np.int64(3)) is not None


def test_bad_shapes_and_values() -> None:
    with pytest.raises(
        ValueError, match=r"A must have shape \(\.\.\., n, n\); got shape \(2, 3\)"
    ):
        expm_series(np.ones((2, 3)), 3)
    with pytest.raises(ValueError, match=r"A must have shape"):
        expm_series(np.ones(3), 3)
    with pytest.raises(
        ValueError, match=r"omega must have shape \(\.\.\., 3\); got shape \(4, 2\)"
    ):
        regrouped_series(np.ones((4, 2)), 3)
    with pytest.raises(ValueError, match="A must be finite"):
        expm_series(np.array([[1.0, np.nan], [0.0, 1.0]]), 3)
    with pytest.raises(ValueError, match="phi must be finite"):
        sin_series([1.0, np.inf], 3)
    with pytest.raises(ValueError, match="omega must be finite"):
        regrouped_series([1.0, 2.0, np.inf], 3)
    with pytest.raises(TypeError, match="phi must be real"):
        euler_series(1j, 3)
    with pytest.raises(TypeError, match="A must"):
        expm_series("abc", 3)
    with pytest.raises(TypeError, match="phi must be numeric; got boolean"):
        one_minus_cos_series(True, 3)


# --- overflow ----------------------------------------------------------------------------------

FLOAT64_MAX = float(np.finfo(np.float64).max)


def first_overflowing_k(phi: float, limit: float) -> int | None:
    """The first k at which the recurrence t_k = (t_{k-1} phi) / k leaves [-limit, limit]
    in exact arithmetic (t_{k-1} phi exceeds it; t_k <= t_{k-1} phi from k = 1 on), or None
    if it never does (the terms shrink for good once k > phi)."""
    with mpmath.workdps(40):
        x, t = mpmath.mpf(abs(phi)), mpmath.mpf(1)
        for k in range(1, int(2 * abs(phi)) + 10):
            if t * x > limit:
                return k
            t = t * x / k
        return None


def reported_k(message: str) -> int:
    found = re.search(r"at k = (\d+)", message)
    assert found is not None, message
    return int(found.group(1))


def test_overflow_is_an_overflow_error_and_a_value_error() -> None:
    assert issubclass(SeriesOverflowError, OverflowError)
    assert issubclass(SeriesOverflowError, ValueError)


@pytest.mark.parametrize(
    ("func", "what"),
    [
        (sin_series, r"phi\^k/k!"),
        (one_minus_cos_series, r"phi\^k/k!"),
        (euler_series, r"\(i phi\)\^k/k!"),
        (euler_partial_sums, r"\(i phi\)\^k/k!"),
    ],
)
def test_scalar_series_raise_on_overflow_naming_the_angle(
    func: Callable[..., object], what: str
) -> None:
    # pytest turns numpy's RuntimeWarnings into errors: the call must raise ours instead.
    phis = np.array([[0.5, 1.0], [-800.0, 2.0]])
    with pytest.raises(SeriesOverflowError) as info:
        func(phis, 2000)
    message = str(info.value)
    assert "phi is too large to sum the series in float64" in message
    assert "phi = -800.0 at index (1, 0)" in message
    assert re.search(what, message), message
    # The term at which it happens is where the exact recurrence first exceeds float64.
    exact = first_overflowing_k(800.0, FLOAT64_MAX)
    assert exact is not None
    assert abs(reported_k(message) - exact) <= 2
    # Caught by either clause, as documented.
    with pytest.raises(ValueError, match="phi"):
        func(800.0, 2000)
    with pytest.raises(OverflowError, match=re.escape("phi = 800.0;")):
        func(800.0, 2000)


def test_overflow_threshold_follows_the_size_of_the_terms() -> None:
    # Below the threshold the terms fit, and the float64 sums are what they always were:
    # a finite number near the exact partial sum (with the hump's rounding error).
    for phi in (300.0, 700.0, 707.0):
        assert first_overflowing_k(phi, FLOAT64_MAX) is None  # not in exact arithmetic
        want, absum = mp_partial(phi, 2000, None)
        got = complex(euler_series(phi, 2000))
        assert abs(got - complex(want)) <= 2002 * EPS * float(absum)
        assert np.isfinite(sin_series(phi, 2000))
    # Above it, a term computed by the recurrence does not fit: refused.
    for phi in (708.0, 1e4):
        assert first_overflowing_k(phi, FLOAT64_MAX) is not None
        with pytest.raises(SeriesOverflowError, match=re.escape(f"phi = {phi!r};")):
            sin_series(phi, int(3 * phi))
    # Few terms of a large angle never reach the large ones: no overflow, the exact sum.
    assert float(sin_series(1e6, 2)) == 1e6
    assert float(one_minus_cos_series(1e6, 4)) == pytest.approx(5e11, rel=2 * EPS)


def test_float32_overflows_at_its_own_range() -> None:
    limit = float(np.finfo(np.float32).max)
    assert first_overflowing_k(100.0, limit) is not None
    assert first_overflowing_k(80.0, limit) is None
    with pytest.raises(SeriesOverflowError, match=r"float32: phi = 100\.0;.*3\.403e\+38"):
        one_minus_cos_series(np.float32(100.0), 300)
    z = euler_series(np.float32(80.0), 300)  # its terms stay below 3.4e38
    assert z.dtype == np.complex64
    assert np.isfinite(z)


def test_regrouped_series_names_omega_and_its_angle() -> None:
    omega = np.array([[0.0, 0.0, 1.0], [480.0, 0.0, -640.0]])  # angles 1 and 800
    with pytest.raises(SeriesOverflowError) as info:
        regrouped_series(omega, 2000)
    message = str(info.value)
    assert "omega is too large to sum the series in float64" in message
    assert "angle |omega| = 800.0 at index (1,)" in message


def test_expm_series_of_a_large_rotation_raises() -> None:
    omega = np.array([0.0, 600.0, 500.0]) * (800.0 / math.hypot(600.0, 500.0))
    with pytest.raises(SeriesOverflowError) as info:
        expm_series(hat(omega), 2000)
    message = str(info.value)
    # The spectral norm of [omega]x is the angle.
    assert re.search(r"A is too large .* spectral norm \|\|A\|\|_2 = 800(\.0*)?;", message)
    exact = first_overflowing_k(800.0, FLOAT64_MAX)
    assert exact is not None
    assert abs(reported_k(message) - exact) <= 2
    # The same rotation with fewer terms, or a smaller angle, is summed as before.
    r = expm_series(hat(omega / 4), 800)
    assert np.isfinite(r).all()


def test_expm_series_of_huge_matrices_raises_at_the_first_bad_one() -> None:
    batch = np.zeros((3, 2, 2))
    batch[0] = [[0.0, 1.0], [-1.0, 0.0]]
    batch[1] = [[1e160, 0.0], [0.0, 1e160]]  # A^2 = 1e320 I overflows float64
    batch[2] = [[1e200, 1.0], [0.0, 0.0]]
    with pytest.raises(SeriesOverflowError) as info:
        expm_series(batch, 3)
    message = str(info.value)
    assert "spectral norm ||A||_2 = 1e+160 at index (1,)" in message
    assert "computing the term A^k/k! at k = 2 overflows" in message
    # Two terms only (I + A) are representable, and are summed as before.
    assert np.array_equal(expm_series(batch, 2), np.eye(2) + batch)
    # A single huge matrix: no index in the message.
    with pytest.raises(SeriesOverflowError, match=r"= 1e\+200; computing the term"):
        expm_series(batch[2], 5)


def test_overflow_messages_name_the_input_and_the_growth() -> None:
    # The argument and its size, the batch index, the dtype's limit, how the terms grow and
    # what to use instead.
    tail = (
        r"overflows \(the largest float64 is 1\.798e\+308\)\. The terms grow like "
        r"{growth} before they shrink; for the rotation itself use rodrigues\.exp$"
    )
    with pytest.raises(
        SeriesOverflowError,
        match=r"^A is too large to sum the series in float64: spectral norm \|\|A\|\|_2 = 800 at "
        r"index \(1,\); computing the term A\^k/k! at k = \d+ "
        + tail.format(growth=r"\|\|A\|\|\^k/k! up to k = \|\|A\|\|"),
    ):
        expm_series(np.stack([np.eye(3), hat([0.0, 0.0, 800.0])]), 900)
    with pytest.raises(
        SeriesOverflowError,
        match=r"^phi is too large to sum the series in float64: phi = 800\.0; computing the "
        r"term phi\^k/k! at k = \d+ " + tail.format(growth=r"\|phi\|\^k/k! up to k = \|phi\|"),
    ):
        sin_series(800.0, 900)


@pytest.mark.parametrize("function", [sin_series, one_minus_cos_series, euler_series])
@pytest.mark.parametrize("phi", [[0.0, 1e200], [1e300], [1e155], [-1e170, 2.0]])
def test_overflow_is_refused_without_a_numpy_warning(
    function: Callable[..., Any], phi: Any
) -> None:
    # The terms reach inf and then inf - inf: numpy's warnings are errors in this suite, so
    # only the documented SeriesOverflowError may come out.
    with pytest.raises(SeriesOverflowError, match=r"^phi is too large to sum the series"):
        function(phi, 12)
