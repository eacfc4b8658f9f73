r"""Every input class right or refused, bounded work, and the audit's reproducers.

The policy under test is the docstring of ``rodrigues._validation``: ndarray subclasses are
read as plain arrays of their entries, masked arrays with a masked entry are refused, any
byte order is accepted, flags take booleans only, no numpy ``RuntimeWarning`` escapes (the
suite turns warnings into errors), an overflowing intermediate is avoided by exact scaling
where the answer is representable and refused alike by ``exp``, ``rotate`` and
``axis_angle`` where it is not, and every function whose cost grows with an argument stops
early or refuses beyond a documented limit.

Expected values come from mathematics: exact identities (a quarter turn about an axis
permutes coordinates), mpmath at raised precision, plain-array results of the same function
(whose own correctness the other modules check), and naive float loops summing every term.
"""

from __future__ import annotations

import gc
import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import rodrigues as R
from helpers import examples
from rodrigues import error, reference
from rodrigues._validation import MAX_OUTPUT_SIZE

EPS = float(np.finfo(np.float64).eps)
SETTINGS = settings(max_examples=examples(40), deadline=None)


class Tagged(np.ndarray):  # type: ignore[type-arg]
    """A subclass with semantics of its own (it would keep its class through ufuncs)."""

    def __array_finalize__(self, obj: Any) -> None:
        self.tag = getattr(obj, "tag", "tagged")


def fast(call: Callable[[], Any], limit: float = 1.0) -> Any:
    """Run ``call`` and check it returned (or raised) within ``limit`` seconds.

    For the bounded-work tests the issue asks for: a refusal comes before any of the work,
    so it takes microseconds; a second leaves room for a loaded machine.
    """
    start = time.perf_counter()
    try:
        return call()
    finally:
        elapsed = time.perf_counter() - start
        assert elapsed < limit, f"took {elapsed:.2f} s"


def mp_rotate(omega: Any, v: Any) -> np.ndarray[Any, Any]:
    """The exact rotation of v by exp(hat(omega)), from the mpmath reference, rounded once."""
    rot = reference.exp_reference(omega, as_mpmath=True)
    with mpmath.workdps(80):
        vs = [mpmath.mpf(float(c)) for c in np.asarray(v, dtype=np.float64)]
        return np.array([float(sum(rot[i, j] * vs[j] for j in range(3))) for i in range(3)])


# --- numpy subclasses ------------------------------------------------------------------------


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")
def test_matrix_is_read_as_its_entries() -> None:
    # the audit's crash: a matrix passed through as is, rotated wrongly, then a segfault in gc
    v = np.matrix([[1.0, 2.0, 3.0]])
    out = R.rotate([0.0, 0.0, np.pi / 2], v)
    assert type(out) is np.ndarray
    # a quarter turn about z maps (x, y, z) to (-y, x, z), up to the rounding of pi/2
    assert np.allclose(out, [[-2.0, 1.0, 3.0]], rtol=0, atol=4 * EPS * 3)
    gc.collect()
    w = np.matrix([[0.3, -0.2, 0.9]])
    plain = np.asarray(w)
    assert R.regrouped_series(w, 7).shape == (1, 3, 3)
    for function in (R.exp, R.hat, lambda x: R.regrouped_series(x, 7), lambda x: R.rotate(x, x)):
        got = function(w)
        assert type(got) is np.ndarray
        assert np.array_equal(got, function(plain))
    axis, angle = R.axis_angle(w)
    assert np.array_equal(axis, R.axis_angle(plain)[0])
    assert np.array_equal(angle, R.axis_angle(plain)[1])
    rot = np.matrix(R.exp([0.3, -0.2, 0.9]))
    for function in (R.log, R.project_to_rotation, R.vee, lambda m: R.expm_series(m, 9)):
        arg = rot if function is not R.vee else np.matrix(R.hat([0.3, -0.2, 0.9]))
        got = function(arg)
        assert type(got) is np.ndarray
        assert np.array_equal(got, function(np.asarray(arg)))
    assert np.array_equal(R.sin_series(np.matrix([[0.5, 1.0]]), 9), R.sin_series([[0.5, 1.0]], 9))


def test_other_subclasses_are_plain_arrays() -> None:
    w = np.array([[0.3, -0.2, 0.9], [1.0, 2.0, 3.0]]).view(Tagged)
    got = R.exp(w)
    assert type(got) is np.ndarray
    assert np.array_equal(got, R.exp(np.asarray(w)))
    assert type(R.rotate(w, w)) is np.ndarray


# --- masked arrays ---------------------------------------------------------------------------


def test_masked_entries_are_refused() -> None:
    # the audit: a masked 5.0 made hat's result not skew, vee returned 0 for 0.9
    w = np.ma.array([5.0, -0.2, 0.9], mask=[1, 0, 0])
    for function, arg, name in (
        (R.hat, w, "omega"),
        (R.exp, w, "omega"),
        (R.axis_angle, w, "omega"),
        (lambda x: R.sin_series(x, 5), w, "phi"),
        (R.vee, np.ma.array(R.hat([5.0, -0.2, 0.9]), mask=np.eye(3) == 0), "K"),
        (R.log, np.ma.array(np.eye(3), mask=np.eye(3) == 1), "R"),
    ):
        with pytest.raises(
            ValueError, match=rf"^{name} must have a value in every entry; .*masked"
        ):
            function(arg)
    with pytest.raises(ValueError, match=r"2 masked entries \(the first at index \(1, 0\)\)"):
        R.exp(np.ma.array(np.ones((2, 3)), mask=[[0, 0, 0], [1, 1, 0]]))
    # a masked NaN does not slip past the finiteness check either
    with pytest.raises(ValueError, match="masked"):
        R.exp(np.ma.array([np.nan, 0.0, 0.0], mask=[1, 0, 0]))


def test_masked_array_without_masked_entries_is_its_data() -> None:
    data = np.array([0.3, -0.2, 0.9])
    got = R.exp(np.ma.array(data, mask=False))
    assert type(got) is np.ndarray
    assert np.array_equal(got, R.exp(data))
    assert np.array_equal(R.vee(np.ma.array(R.hat(data))), data)


# --- byte order -------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [">f8", "<f8", ">f4", "<f4", ">i4", "<i8"])
def test_any_byte_order_is_accepted(dtype: str) -> None:
    w = np.array([[1.0, 2.0, 3.0], [0.0, -4.0, 0.5]])
    native = w.astype(np.dtype(dtype).newbyteorder("="))
    swapped = w.astype(dtype)
    for function in (R.exp, R.hat, lambda x: R.rotate(x, x), lambda x: R.regrouped_series(x, 9)):
        got = function(swapped)
        assert got.dtype.isnative
        assert np.array_equal(got, function(native))
    assert np.array_equal(R.axis_angle(swapped)[1], R.axis_angle(native)[1])


# --- flags and scalar arguments ---------------------------------------------------------------


@pytest.mark.parametrize("flag", ["no", "yes", 1, 0, None, np.array([True, False]), 1.0])
def test_flags_take_booleans_only(flag: Any) -> None:
    with pytest.raises(TypeError, match=r"^every must be True or False; got "):
        R.truncation_error(1.0, 3, every=flag)
    with pytest.raises(TypeError, match=r"^as_mpmath must be True or False; got "):
        reference.exp_reference([0.0, 0.0, 1.0], as_mpmath=flag)


def test_numpy_booleans_are_flags() -> None:
    got = R.truncation_error(2.0, 3, every=np.True_)
    assert np.array_equal(got, R.truncation_error(2.0, 3, every=True))


# --- overflow: representable answers come back, the rest is refused alike --------------------


def test_rotate_returns_the_representable_rotation_of_a_huge_vector() -> None:
    # the audit: [-inf, 1.2e292, 0] and a RuntimeWarning; the rotation of the float pi is
    # -1e308 along x and sin(pi) 1e308 along y
    got = R.rotate([0.0, 0.0, np.pi], [1e308, 0.0, 0.0])
    want = mp_rotate([0.0, 0.0, np.pi], [1e308, 0.0, 0.0])
    assert got[0] == -1e308
    assert np.allclose(got, want, rtol=0, atol=4 * EPS * 1e308)
    # a quarter turn about z of (1.2e308, 1.2e308, 0): along y, |v'| = 1.7e308 still fits
    w = [0.0, 0.0, np.pi / 4]
    v = [1.2e308, 1.2e308, 0.0]
    got = R.rotate(w, v)
    assert np.allclose(got, mp_rotate(w, v), rtol=0, atol=4 * EPS * 1.7e308)
    # batched beside ordinary vectors, broadcasting one rotation over both
    both = R.rotate(w, np.array([[1.0, 2.0, 3.0], v]))
    assert np.array_equal(both[1], got)
    assert np.array_equal(both[0], R.rotate(w, [1.0, 2.0, 3.0]))


def test_rotate_refuses_an_unrepresentable_rotation() -> None:
    with pytest.raises(ValueError, match=r"^v must be small enough .* float64"):
        R.rotate([0.0, 0.0, np.pi / 4], [1.7e308, 1.7e308, 0.0])
    with pytest.raises(ValueError, match=r"^v must be small enough .* float32"):
        R.rotate(np.float32([0.0, 0.0, np.pi / 4]), np.float32([3e38, 3e38, 0.0]))


@pytest.mark.parametrize(
    "function",
    [R.exp, R.axis_angle, lambda w: R.rotate(w, [1.0, 0.0, 0.0])],
)
def test_an_overflowing_norm_is_refused_alike(function: Callable[[Any], Any]) -> None:
    # the audit: axis_angle returned an infinite angle where exp and rotate refused
    w = np.array([[0.0, 0.0, 1.0], [1.5e308, 1.5e308, 0.0]])
    with pytest.raises(
        ValueError,
        match=r"^omega's norm overflows float64 at index \(1,\) \(\|omega\| > 1\.8e308",
    ):
        function(w)


def test_the_series_refuse_an_overflowing_norm() -> None:
    with pytest.raises(R.SeriesOverflowError, match=r"^omega's norm overflows float64"):
        R.regrouped_series([1.5e308, 1.5e308, 0.0], 3)


def test_axis_angle_float32_angle_beyond_float32() -> None:
    with pytest.raises(ValueError, match=r"^omega must have a norm below the largest float32"):
        R.axis_angle(np.float32([3e38, 3e38, 0.0]))
    # the same vector in float64 has its angle, exactly 3e38 sqrt 2 to rounding
    _, angle = R.axis_angle(np.float32([3e38, 3e38, 0.0]).astype(np.float64))
    assert math.isclose(float(angle), float(np.float32(3e38)) * math.sqrt(2), rel_tol=2 * EPS)


def test_no_warning_from_huge_matrices() -> None:
    # the audit: RuntimeWarnings from vee and log (warnings are errors in this suite)
    with pytest.raises(ValueError, match=r"^K must be skew-symmetric.* = 2 x 1e\+308"):
        R.vee(np.full((3, 3), 1e308))
    with pytest.raises(ValueError, match=r"^R must be a rotation matrix"):
        R.log(1e308 * np.eye(3))
    # a huge exactly skew matrix is fine: vee only moves entries
    w = np.array([1.7e308, -1.7e308, 1e308])
    assert np.array_equal(R.vee(R.hat(w)), w)


@pytest.mark.parametrize("scale", [2.0**1000, 1.7e308 / 1.5, 1e-310, 3e-320])
def test_project_to_rotation_at_any_scale(scale: float) -> None:
    # the nearest rotation of c Q (c > 0) is Q; huge singular values used to overflow
    rot = R.exp(np.array([[0.3, -1.2, 0.4], [0.0, 0.0, np.pi / 4]]))
    got = R.project_to_rotation(rot * scale)
    tol = 8 * EPS if scale > 1e-300 else 1e-3  # subnormal entries carry few digits
    assert np.allclose(got, rot, rtol=0, atol=tol)


def test_log_names_the_remedy_for_a_rounded_rotation() -> None:
    w = np.array([0.3, -1.2, 0.4])
    printed = np.round(R.exp(w), 7)  # a rotation printed to 7 digits
    with pytest.raises(
        ValueError, match=r"call project_to_rotation\(R\) first, or pass a larger atol"
    ):
        R.log(printed)
    # the remedy works: the nearest rotation's logarithm is within the printing error
    assert np.allclose(R.log(R.project_to_rotation(printed)), w, rtol=0, atol=1e-6)
    assert np.allclose(R.log(printed, atol=1e-6), w, rtol=0, atol=1e-6)


def test_sin_series_keeps_the_sign_of_zero() -> None:
    # s_N is odd: s_N(-0.0) is -0.0 (the audit: +0.0)
    for dtype in (np.float64, np.float32):
        for n in (2, 3, 8, 40):
            got = R.sin_series(dtype(-0.0), n)
            assert got == 0, (dtype, n)
            assert np.signbit(got), (dtype, n)
            assert not np.signbit(R.sin_series(dtype(0.0), n))
    # and a sum that is truly negative keeps its sign: s_4(4) = 4 - 64/6 < 0
    assert float(R.sin_series(4.0, 4)) == 4.0 - 64.0 / 6.0


# --- one index style ---------------------------------------------------------------------------


def test_every_message_locates_an_entry_the_same_way() -> None:
    bad_r = np.stack([np.eye(3)] * 3).reshape(3, 1, 3, 3).copy()
    bad_r[2, 0, 0, 1] = 0.1
    cases: list[tuple[Callable[[], Any], str]] = [
        (lambda: R.exp([[0.0, 0.0, 0.0], [0.0, np.nan, 0.0]]), r"at index \(1, 1\)"),
        (lambda: R.log(bad_r), r"at index \(2, 0\)"),
        (lambda: R.vee(np.stack([R.hat([1, 2, 3]), np.eye(3)])), r"at index \(1,\)"),
        (lambda: R.terms_needed([[1.0, 2e4]], 1e-3), r"at index \(0, 1\)"),
        (lambda: R.sin_series([1.0, 800.0], 900), r"at index \(1,\)"),
        (lambda: R.exp([[1.0, 0.0, 0.0], [1.5e308, 1.5e308, 0.0]]), r"at index \(1,\)"),
    ]
    for call, where in cases:
        with pytest.raises(ValueError, match=where):
            call()


# --- bounded work ------------------------------------------------------------------------------


def naive_scalar_sum(
    x: float, n: int, keep: Callable[[int], bool], sign: Callable[[int], int]
) -> float:
    """sum over kept k < n of sign(k) x^k/k!, term after term in float64, every term added."""
    total, term = 0.0, 1.0
    for k in range(1, n):
        term = term * x / k
        if keep(k):
            total = total + term if sign(k) > 0 else total - term
    return total


@pytest.mark.parametrize("x", [0.5, 1.0, -3.0, 30.0, 200.0])
def test_series_with_a_billion_terms_are_their_converged_sums(x: float) -> None:
    # every term past the underflow of x^k/k! is zero: the naive sum of 4000 terms is the
    # sum of a billion, bit for bit
    odd = naive_scalar_sum(x, 4000, lambda k: k % 2 == 1, lambda k: 1 if k % 4 == 1 else -1)
    even = naive_scalar_sum(
        x, 4000, lambda k: k % 2 == 0 and k >= 2, lambda k: 1 if k % 4 == 2 else -1
    )
    assert fast(lambda: float(R.sin_series(x, 10**9))) == odd
    assert fast(lambda: float(R.one_minus_cos_series(x, 10**9))) == even
    z = fast(lambda: complex(R.euler_series(x, 10**9)))
    assert z == complex(R.euler_series(x, 4000))
    if abs(x) <= 30:
        assert math.isclose(z.real, math.cos(x), abs_tol=1e-13 * max(1, math.exp(abs(x)) / 1e3))


def test_matrix_series_with_a_billion_terms() -> None:
    assert np.array_equal(fast(lambda: R.expm_series(np.zeros((3, 3)), 10**9)), np.eye(3))
    w = np.array([0.3, -0.2, 0.9])
    assert np.array_equal(fast(lambda: R.regrouped_series(w, 10**9)), R.regrouped_series(w, 500))
    a = R.hat(w)
    assert np.array_equal(fast(lambda: R.expm_series(a, 10**9)), R.expm_series(a, 500))
    assert np.allclose(R.expm_series(a, 10**9), R.exp(w), rtol=0, atol=8 * EPS)


def test_euler_partial_sums_refuse_beyond_their_size_limit() -> None:
    n = MAX_OUTPUT_SIZE  # one angle: N + 1 entries, one more than the limit
    with pytest.raises(ValueError, match=r"would have 67108865 entries, more than the limit"):
        fast(lambda: R.euler_partial_sums(1.0, n))
    # within the limit, the sums past the underflow are all the last one
    sums = R.euler_partial_sums(1.0, 1000)
    assert np.array_equal(sums[-1], R.euler_series(1.0, 1000))
    assert np.all(sums[200:] == sums[-1])


@pytest.mark.parametrize(
    "call",
    [
        lambda: R.truncation_error(1.0, error.MAX_TERMS + 1),
        lambda: R.truncation_error(1.0, 10**9),
        lambda: R.lagrange_bound(1.0, error.MAX_TERMS + 1),
        lambda: R.truncation_error(np.ones(3000), 30000, every=True),
        lambda: R.terms_needed(1e4 * (1 + EPS), 1e-15),
        lambda: reference.truncation_error_reference(1.0, error.MAX_TERMS + 1),
        lambda: reference.euler_series_reference(1.0, error.MAX_TERMS + 1),
        lambda: reference.expm_series_reference(np.eye(2), error.MAX_TERMS + 1),
        lambda: reference.exp_reference([1.0, 0.0, 0.0], dps=reference.MAX_DPS + 1),
        lambda: reference.euler_series_reference(7000.0, 8000),
        lambda: reference.expm_series_reference(R.hat([0.0, 0.0, 7000.0]), 8000),
    ],
)
def test_each_bounded_function_refuses_just_past_its_limit(call: Callable[[], Any]) -> None:
    with pytest.raises(ValueError, match=r"must be at most|more than the limit|must have \|phi\|"):
        fast(call)


def test_limits_are_not_off_by_one() -> None:
    # at its limit a function still answers: 1/30000! underflows to 0
    assert float(R.lagrange_bound(1.0, error.MAX_TERMS)) == 0.0
    assert R.euler_partial_sums(np.zeros(2**13 - 1), 2**13 - 1).size == (2**13 - 1) * 2**13


def test_terms_needed_memory_does_not_grow_with_repeated_angles() -> None:
    # the audit: 20 GiB for 10^5 copies of 1e4; each distinct angle is evaluated once
    x = np.full(10**5, 30.0)
    got = R.terms_needed(x, 1e-15)
    assert got.shape == x.shape
    n = int(got[0])
    assert np.all(got == n)
    assert float(reference.truncation_error_reference(30.0, n)) <= 1e-15
    assert float(reference.truncation_error_reference(30.0, n - 1)) > 1e-15


# --- the references: correctly rounded where they promise it, in bounded time ----------------


@pytest.mark.parametrize("scale", [1e20, 1e50, 1e60, 1e80, 1e200, 1e300])
def test_exp_reference_is_correctly_rounded_at_huge_angles(scale: float) -> None:
    # the audit: 0.022 off at 1e60 for an off-axis unit vector
    w = scale * np.array([0.36, -0.48, 0.8])
    got = fast(lambda: reference.exp_reference(w), limit=5.0)
    with mpmath.workdps(400):
        v = [mpmath.mpf(float(c)) for c in w]
        phi = mpmath.sqrt(sum(c * c for c in v))
        n = [c / phi for c in v]
        k = mpmath.matrix([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
        rot = mpmath.eye(3) + mpmath.sin(phi) * k + (1 - mpmath.cos(phi)) * (k * k)
    with mpmath.workprec(53):  # round to nearest, once
        want = np.array([[float(+rot[i, j]) for j in range(3)] for i in range(3)])
    assert np.array_equal(got, want)


def test_truncation_error_reference_at_huge_angles() -> None:
    # the audit: RecursionError inside mpmath at 1e300, more than 30 s at 1e16
    for x in (1e16, 1e100, 1e300):
        got = fast(lambda x=x: reference.truncation_error_reference(x, 3, as_mpmath=True), 5.0)
        with mpmath.workdps(700):
            xm = mpmath.mpf(x)
            want = abs(mpmath.expj(xm) - 1 - 1j * xm + xm**2 / 2)
            assert abs(got[()] - want) <= want * mpmath.mpf(10) ** -55
    assert float(reference.truncation_error_reference(1e300, 3)) == math.inf
    assert float(reference.truncation_error_reference(1e16, 3)) == 5e31


def test_truncation_error_reference_tail_where_the_difference_is_too_costly() -> None:
    # phi^N/N! far below the terms: summed as the tail; against mpmath's incomplete gamma,
    # r_N(z) = e^z P(N, z) with P the regularised lower incomplete gamma function
    for x, n in ((1e-20, 180), (1.0, 1500), (50.0, 1200)):
        got = reference.truncation_error_reference(x, n, as_mpmath=True)[()]
        with mpmath.workdps(80):
            z = mpmath.mpc(0, x)
            want = abs(mpmath.exp(z) * mpmath.gammainc(n, 0, z, regularized=True))
            assert abs(got - want) <= want * mpmath.mpf(10) ** -50, (x, n)


def test_log_reference_of_a_tiny_determinant() -> None:
    # the audit: refused as det(R) = 0; the polar factor of diag(1, d, d), d > 0, is I
    assert np.array_equal(reference.log_reference(np.diag([1.0, 1e-300, 1e-300])), np.zeros(3))
    w = np.array([0.1, 0.2, -0.3])
    got = reference.log_reference(1e-300 * reference.exp_reference(w))
    assert np.allclose(got, w, rtol=0, atol=8 * EPS)


# --- hypothesis: the input classes at every function -------------------------------------------

VECTOR_FUNCTIONS: list[tuple[str, Callable[[Any], Any]]] = [
    ("hat", R.hat),
    ("exp", R.exp),
    ("axis_angle", lambda w: R.axis_angle(w)[1]),
    ("rotate", lambda w: R.rotate(w, [1.0, -2.0, 0.5])),
    ("rotate_v", lambda v: R.rotate([0.3, 0.1, -0.2], v)),
    ("regrouped_series", lambda w: R.regrouped_series(w, 12)),
]
MATRIX_FUNCTIONS: list[tuple[str, Callable[[Any], Any]]] = [
    ("log", R.log),
    ("project_to_rotation", R.project_to_rotation),
    ("expm_series", lambda m: R.expm_series(m, 6)),
]
SCALAR_FUNCTIONS: list[tuple[str, Callable[[Any], Any]]] = [
    ("sin_series", lambda p: R.sin_series(p, 9)),
    ("one_minus_cos_series", lambda p: R.one_minus_cos_series(p, 9)),
    ("euler_series", lambda p: R.euler_series(p, 9)),
    ("euler_partial_sums", lambda p: R.euler_partial_sums(p, 5)),
    ("truncation_error", lambda p: R.truncation_error(p, 5)),
    ("lagrange_bound", lambda p: R.lagrange_bound(p, 5)),
    ("terms_needed", lambda p: R.terms_needed(p, 1e-6)),
    ("rounding_error_model", lambda p: R.rounding_error_model(p, 9)),
]

CLASSES = st.sampled_from(["plain", "swapped", "subclass", "masked_none", "masked_some"])


def as_class(arr: np.ndarray[Any, Any], kind: str, mask_at: int) -> Any:
    if kind == "swapped":
        return arr.astype(arr.dtype.newbyteorder("S"))
    if kind == "subclass":
        return arr.view(Tagged)
    if kind == "masked_none":
        return np.ma.array(arr, mask=np.zeros(arr.shape, dtype=bool))
    if kind == "masked_some":
        mask = np.zeros(arr.size, dtype=bool)
        mask[mask_at % arr.size] = True
        return np.ma.array(arr, mask=mask.reshape(arr.shape))
    return arr


def same_result(got: Any, want: Any) -> bool:
    got_a, want_a = np.asarray(got), np.asarray(want)
    return (
        type(got) is type(want)
        and got_a.dtype == want_a.dtype
        and got_a.shape == want_a.shape
        and bool(np.array_equal(got_a, want_a, equal_nan=True))
    )


def check_class(
    function: Callable[[Any], Any], arr: np.ndarray[Any, Any], kind: str, at: int
) -> None:
    """The function on another class of the same values: the plain result, or a refusal."""
    arg = as_class(arr, kind, at)
    if kind == "masked_some":
        with pytest.raises(ValueError, match=r"must have a value in every entry; got a masked"):
            function(arg)
        return
    try:
        want = function(arr)
    except (TypeError, ValueError) as exc:
        kind_of_error, message = type(exc), str(exc)
    else:
        assert same_result(function(arg), want)
        return
    with pytest.raises(kind_of_error, match=f"^{re.escape(message)}$"):
        function(arg)


def moderate(dtype: Any) -> st.SearchStrategy[float]:
    bound = 1e3 if dtype == np.float64 else 1e2
    return st.floats(-bound, bound, allow_nan=False, width=64 if dtype == np.float64 else 32)


@dataclass(frozen=True)
class Family:
    """Functions taking arrays of one kind, and what their inputs are drawn from."""

    functions: list[tuple[str, Callable[[Any], Any]]]
    dtypes: list[Any]
    shapes: st.SearchStrategy[tuple[int, ...]]
    integer_bound: int
    floats: Callable[[Any], st.SearchStrategy[float]]

    def draw(self, data: st.DataObject) -> tuple[Callable[[Any], Any], np.ndarray[Any, Any]]:
        """One of the functions, and an input for it of one of the dtypes and shapes."""
        function = data.draw(st.sampled_from(self.functions))[1]
        dtype = data.draw(st.sampled_from(self.dtypes))
        if np.dtype(dtype).kind == "i":
            elements = st.integers(-self.integer_bound, self.integer_bound)
        else:
            elements = self.floats(dtype)
        return function, data.draw(hnp.arrays(dtype, data.draw(self.shapes), elements=elements))


ARRAY_FAMILIES = {
    "vector": Family(
        VECTOR_FUNCTIONS,
        [np.float64, np.float32, np.int32],
        hnp.array_shapes(min_dims=0, max_dims=2, max_side=3).map(lambda s: (*s, 3)),
        50,
        moderate,
    ),
    "scalar": Family(
        SCALAR_FUNCTIONS,
        [np.float64, np.float32, np.int64],
        hnp.array_shapes(min_dims=0, max_dims=2, min_side=1, max_side=3),
        20,
        lambda dtype: st.floats(-20, 20, width=32),
    ),
}


@pytest.mark.parametrize("family", list(ARRAY_FAMILIES))
@SETTINGS
@given(CLASSES, st.integers(0, 100), st.data())
def test_array_functions_take_every_input_class(
    family: str, kind: str, at: int, data: st.DataObject
) -> None:
    function, arr = ARRAY_FAMILIES[family].draw(data)
    check_class(function, arr, kind, at)


@SETTINGS
@given(
    st.sampled_from(MATRIX_FUNCTIONS),
    st.sampled_from([np.float64, np.float32]),
    st.integers(0, 3),
    CLASSES,
    st.integers(0, 100),
    st.lists(st.floats(-3, 3, allow_nan=False), min_size=3, max_size=3),
)
def test_matrix_functions_take_every_input_class(  # noqa: PLR0917
    named: tuple[str, Callable[[Any], Any]], dtype: Any, count: int, kind: str, at: int,
    w: list[float],
) -> None:  # fmt: skip
    arr = R.exp(np.array([w] * max(count, 1))).astype(dtype)
    if count == 0:
        arr = arr[0]
    check_class(named[1], arr, kind, at)


HUGE = st.one_of(
    st.floats(1e300, 1.7976931348623157e308),
    st.floats(-1.7976931348623157e308, -1e300),
    st.sampled_from([1.7976931348623157e308, -1.7976931348623157e308, 1e154, 1.5e308, 5e-324]),
    st.floats(-10, 10),
)


def refused_or(function: Callable[..., Any], *args: Any) -> Any:
    """The result, or None for a ValueError (warnings are errors: none may escape)."""
    try:
        return function(*args)
    except ValueError:
        return None


@SETTINGS
@given(st.lists(HUGE, min_size=3, max_size=3))
# a subnormal beside an entry whose double overflows: the overflow fix-up must not touch it
@example([1e300, 8.98846567431158e307, 5e-324])
def test_huge_magnitudes_at_every_function(w_list: list[float]) -> None:
    w = np.array(w_list)
    # hat and vee move entries: exact at any size
    assert np.array_equal(R.vee(R.hat(w)), w)
    norm = float(mpmath.sqrt(sum(mpmath.mpf(c) ** 2 for c in w_list)))
    representable = math.isfinite(norm)
    # exp, rotate and axis_angle refuse exactly the vectors whose norm overflows
    for function in (R.exp, R.axis_angle, lambda x: R.rotate(x, [1.0, 0.0, 0.0])):
        got = refused_or(function, w)
        assert (got is not None) == representable
    if representable:
        _, angle = R.axis_angle(w)
        assert math.isclose(float(angle), norm, rel_tol=2 * EPS)
        rot = R.exp(w)
        assert np.allclose(rot.T @ rot, np.eye(3), rtol=0, atol=8 * EPS)


@SETTINGS
@given(
    st.lists(st.floats(-10, 10), min_size=3, max_size=3), st.lists(HUGE, min_size=3, max_size=3)
)
def test_rotate_of_huge_vectors(w_list: list[float], v_list: list[float]) -> None:
    # the rotation of v is returned whenever it is representable, and refused otherwise
    w, v = np.array(w_list), np.array(v_list)
    want = mp_rotate(w, v)
    got = refused_or(R.rotate, w, v)
    if got is None:
        assert not (np.abs(want) < 1.79e308).all(), f"refused a representable {want}"
    else:
        # the rotation's own error: a few eps, plus eps phi from the rounding of the angle,
        # plus a few units of the subnormal spacing (an underflowing product rounds absolutely)
        size = float(np.abs(v).max())
        phi = float(np.linalg.norm(w))
        tiny = 4 * 2.0**-1074
        assert np.allclose(got, want, rtol=0, atol=4 * EPS * (2 + phi) * size + tiny)


@SETTINGS
@given(
    st.lists(HUGE, min_size=3, max_size=3),
    st.lists(HUGE, min_size=3, max_size=3),
    st.sampled_from([np.float64, np.float32]),
)
def test_no_warning_at_huge_magnitudes(
    w_list: list[float], v_list: list[float], dtype: Any
) -> None:
    big = float(np.finfo(dtype).max)
    # the test's own products may overflow: clip them to the dtype's range first
    with np.errstate(over="ignore", invalid="ignore"):
        w = np.clip(np.array(w_list), -big, big).astype(dtype)
        v = np.clip(np.array(v_list), -big, big).astype(dtype)
        outer = np.clip(np.outer(w_list, v_list), -big, big).astype(dtype)
        near = np.clip(outer.astype(np.float64) + np.diag(w_list), -big, big).astype(dtype)
    # every function: a result or a refusal (ValueError), never a warning (an error here)
    for function in (
        lambda: R.hat(w),
        lambda: R.exp(w),
        lambda: R.axis_angle(w),
        lambda: R.rotate(w, v),
        lambda: R.regrouped_series(w, 5),
        lambda: R.expm_series(R.hat(w), 5),
        lambda: R.sin_series(w, 5),
        lambda: R.one_minus_cos_series(w, 5),
        lambda: R.euler_series(w, 5),
        lambda: R.euler_partial_sums(w, 5),
        lambda: R.truncation_error(w, 5),
        lambda: R.truncation_error(w, 5, every=True),
        lambda: R.lagrange_bound(w, 5),
        lambda: R.terms_needed(w, 1e-6),
        lambda: R.rounding_error_model(w, 5),
        lambda: R.log(np.diag(w)),
        lambda: R.log(near),
        lambda: R.project_to_rotation(near),
        lambda: R.vee(outer),
        lambda: R.vee(R.hat(w)),
    ):
        refused_or(function)


def test_truncation_error_every_counts_its_entries_exactly(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # every=True gives N + 1 errors per angle (N = 0, 1, ..., terms): a result of exactly the
    # limit is made, one entry more is refused (the limit lowered, so no 2^26 array is made).
    from rodrigues import _validation

    monkeypatch.setattr(_validation, "MAX_OUTPUT_SIZE", 12)
    phi = np.array([0.5, 1.0, 2.0])
    assert R.truncation_error(phi, 3, every=True).size == 12
    with pytest.raises(ValueError, match=r"would have 13 entries, more than the limit of 12"):
        R.truncation_error(1.0, 12, every=True)
