r"""Bad input never gives a silent wrong answer.

Hypothesis throws arbitrary shapes, dtypes and values at every public function: wrong
trailing shapes, empty batches, integers, booleans, complex, float16, strings, objects,
ragged lists, NaN, infinities, huge and subnormal numbers, non-orthogonal, reflected and
nearly singular matrices. Each call must either raise the documented ``TypeError`` /
``ValueError`` with a message that names the argument, or return a result that is checked
here against mathematics (never against the library itself): orthogonality and
determinant, scipy's ``expm`` and polar decomposition, cross products, exact entry moves,
partial sums summed independently. A refusal is checked too: it must be one the contract
allows for that input (bad data, a bad argument, an overflow the documentation names), so a
function that refuses valid input fails here.
"""

from __future__ import annotations

import inspect
import math
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.linalg
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.spatial.transform import Rotation

import rodrigues
from helpers import examples

SETTINGS = settings(
    max_examples=examples(30), deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
EPS64 = float(np.finfo(np.float64).eps)
EPS32 = float(np.finfo(np.float32).eps)

# ---------------------------------------------------------------------------------------
# Strategies: anything a caller might pass.

FLOAT_EDGES = [0.0, -0.0, 1e-310, -5e-324, 1e-300, 1e-8, 1.0, np.pi, -np.pi, 1e8, 1e300, -1e308]
NON_FINITE = [np.nan, np.inf, -np.inf]


def floats_with_edges(allow_nonfinite: bool) -> st.SearchStrategy[float]:
    base = st.one_of(
        st.floats(-10, 10, allow_nan=False),
        st.sampled_from(FLOAT_EDGES),
        st.floats(allow_nan=False, allow_infinity=False, width=64),
    )
    return st.one_of(base, st.sampled_from(NON_FINITE)) if allow_nonfinite else base


def shapes(trailing: tuple[int, ...]) -> st.SearchStrategy[tuple[int, ...]]:
    """Mostly the right trailing shape with a small batch; sometimes any shape at all."""
    good = hnp.array_shapes(min_dims=0, max_dims=2, min_side=0, max_side=3).map(
        lambda batch: (*batch, *trailing)
    )
    anything = hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=4)
    return st.one_of(good, good, anything)


DTYPES = st.sampled_from(
    [np.float64, np.float64, np.float32, np.int64, np.int32, np.uint8, np.float16,
     np.longdouble, np.bool_, np.complex128]
)  # fmt: skip


@st.composite
def arrays(draw: st.DrawFn, trailing: tuple[int, ...]) -> Any:
    shape = draw(shapes(trailing))
    dtype = np.dtype(draw(DTYPES))
    if dtype.kind == "f":
        values = floats_with_edges(draw(st.booleans()) and draw(st.booleans()))
        with np.errstate(over="ignore"):
            arr = draw(hnp.arrays(np.float64, shape, elements=values)).astype(dtype)
    elif dtype.kind == "c":
        arr = draw(hnp.arrays(dtype, shape, elements=st.complex_numbers(max_magnitude=10)))
    else:
        arr = draw(hnp.arrays(dtype, shape))
    # Sometimes the caller passes nested lists rather than an array.
    return arr.tolist() if draw(st.integers(0, 4)) == 0 and arr.ndim > 0 else arr


ODD_OBJECTS = st.sampled_from(
    [None, "abc", b"xyz", object(), [1, [2, 3]], [[1, 2, 3], [4, 5]], {"a": 1}, 1 + 2j,
     [1, 2, "3"], [[0, 0, 0]] * 2 + [[0, 0]]]
)  # fmt: skip


def anything(trailing: tuple[int, ...]) -> st.SearchStrategy[Any]:
    return st.one_of(arrays(trailing), arrays(trailing), arrays(trailing), ODD_OBJECTS)


TERMS = st.one_of(
    st.integers(0, 40),
    st.integers(0, 40).map(np.int64),
    st.sampled_from([-1, -5, True, False, 2.0, 3.5, "4", None, np.float64(3), np.uint8(3)]),
)

# ---------------------------------------------------------------------------------------
# Helpers


@pytest.fixture(autouse=True)
def quiet_references() -> Any:
    """The tests' own reference arithmetic may overflow on purpose (huge inputs); only the
    library's warnings matter, and call() records those with numpy's warnings switched on."""
    with np.errstate(all="ignore"):
        yield


@dataclass(frozen=True)
class Refused:
    """A refusal worded properly; the test then judges whether the input deserved it."""

    error: Exception


def call(function: Callable[..., Any], *args: Any, names: tuple[str, ...], **kwargs: Any) -> Any:
    """Call; on TypeError/ValueError check the message names one of the arguments.

    Returns the result, or a `Refused` when the call was refused with such a message. Any
    other exception (IndexError, ZeroDivisionError, numpy's own errors leaking out) fails the
    test.
    """
    try:
        with warnings.catch_warnings(record=True) as caught, np.errstate(all="warn"):
            warnings.simplefilter("always", RuntimeWarning)
            result = function(*args, **kwargs)
    except (TypeError, ValueError) as error:
        message = str(error)
        named = any(re.search(rf"\b{re.escape(n)}\b", message) for n in names)
        if not named:
            pytest.fail(
                f"{function.__name__} refused the input with a message that names none of "
                f"{names}: {type(error).__name__}: {message}"
            )
        return Refused(error)
    # Overflow of an intermediate is reported by numpy; then the affected values must be
    # visibly non-finite or still correct (checked by each test), never quietly finite.
    numeric = ("overflow", "invalid value", "divide by zero", "underflow")
    other = [w for w in caught if not any(k in str(w.message) for k in numeric)]
    assert not other, f"{function.__name__} warned: {[str(w.message) for w in other]}"
    return result


def as_array(x: Any) -> np.ndarray[Any, Any] | None:
    """What the library should see: None for data it must refuse (not real, not numeric)."""
    try:
        arr = np.asarray(x)
    except (ValueError, TypeError):
        return None
    if arr.dtype.kind in "iu":
        return arr.astype(np.float64)
    if arr.dtype.kind == "f" and arr.dtype in (np.float32, np.float64):
        return arr
    return None


def expected_dtype(arr: np.ndarray[Any, Any]) -> np.dtype[Any]:
    return np.dtype(np.float32) if arr.dtype == np.float32 else np.dtype(np.float64)


def must_refuse(x: Any, trailing: tuple[int, ...]) -> bool:
    """True when the documented contract leaves no room for a result."""
    arr = as_array(x)
    if arr is None:
        return True
    if arr.ndim < len(trailing) or arr.shape[arr.ndim - len(trailing) :] != trailing:
        return True
    return not bool(np.isfinite(arr).all())


def norm_overflows(w: np.ndarray[Any, Any]) -> bool:
    """Some vector of w has an exact Euclidean norm at the largest float64 or beyond (to within
    the rounding of a norm computed in float64): exp, rotate and axis_angle refuse those."""
    limit = float(np.finfo(np.float64).max) * (1 - 4 * EPS64)
    rows = np.asarray(w, dtype=np.float64).reshape(-1, 3)
    return any(mpmath.sqrt(sum(mpmath.mpf(float(x)) ** 2 for x in row)) >= limit for row in rows)


def assert_rotations(R: np.ndarray[Any, Any], tol: float, what: str) -> None:
    assert np.isfinite(R).all(), f"{what}: non-finite entries"
    eye = np.broadcast_to(np.eye(3), R.shape)
    RtR = np.swapaxes(R, -1, -2).astype(np.float64) @ R.astype(np.float64)
    err = float(np.max(np.abs(RtR - eye), initial=0.0))
    assert err <= tol, f"{what}: not orthogonal, max |R^T R - I| = {err:.3g} > {tol:.3g}"
    if R.size:
        det = np.linalg.det(R.astype(np.float64))
        assert np.all(np.abs(det - 1) <= tol), f"{what}: det R = {det.ravel()[:4]} != 1"


def valid_terms(terms: Any) -> bool:
    """The documented ``terms``: a Python or numpy integer >= 0, not a boolean."""
    integer = isinstance(terms, (int, np.integer)) and not isinstance(terms, (bool, np.bool_))
    return integer and int(terms) >= 0


def valid_positive(x: Any) -> bool:
    """A documented ``tol`` or ``eps``: a finite real number > 0 (a float here)."""
    return isinstance(x, float) and math.isfinite(x) and x > 0


def log_largest_term(phi: float, terms: int) -> float:
    """log max_{k<N} |phi|^k/k! (the largest term a series of N terms sums), without overflow."""
    x = abs(phi)
    if terms == 0 or x == 0:
        return 0.0
    # phi^k/k! grows while k < |phi|: the largest term is at k = min(N - 1, floor |phi|).
    k = min(terms - 1, int(x))
    return max(k * math.log(x) - math.lgamma(k + 1), 0.0)


def overflow_allowed(result: Refused, log_peak: float, dtype: Any, terms: int) -> bool:
    """A SeriesOverflowError is right only where a summed term, the product it comes from or
    the partial sum (at most N times the largest term) can exceed the dtype."""
    limit = math.log(float(np.finfo(dtype).max)) - math.log(64.0 * (terms + 1))
    return isinstance(result.error, rodrigues.SeriesOverflowError) and log_peak >= limit


def exact_remainder(x: float, terms: int) -> float:
    """|r_N(i x)| = |P(N, i x)|, the regularized lower incomplete gamma function at 50 digits:
    an evaluation that shares nothing with rodrigues.error."""
    if terms == 0:
        return 1.0
    with mpmath.workdps(50):
        return float(abs(mpmath.gammainc(terms, 0, mpmath.mpc(0, x), regularized=True)))


def within_ulps(got: float, want: float, ulps: float, dtype: Any) -> bool:
    """|got - want| <= ulps * eps * |want|, or one step of the dtype's subnormals."""
    info = np.finfo(dtype)
    tiny = float(info.smallest_subnormal)
    return abs(got - want) <= ulps * float(info.eps) * abs(want) + tiny


def hat_ref(w: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    z = np.zeros(w.shape[:-1], dtype=w.dtype)
    x, y, t = w[..., 0], w[..., 1], w[..., 2]
    return np.stack(
        [np.stack([z, -t, y], -1), np.stack([t, z, -x], -1), np.stack([-y, x, z], -1)], -2
    )


# ---------------------------------------------------------------------------------------
# The cross-product matrix


@SETTINGS
@given(anything((3,)))
def test_hat(omega: Any) -> None:
    result = call(rodrigues.hat, omega, names=("omega",))
    if isinstance(result, Refused):
        assert must_refuse(omega, (3,)), f"hat refused valid input {omega!r}"
        return
    assert not must_refuse(omega, (3,)), f"hat accepted invalid input {omega!r}"
    w = as_array(omega)
    assert w is not None
    assert result.dtype == expected_dtype(w)
    assert result.shape == (*w.shape, 3)
    # hat only moves entries: exact equality with the definition.
    assert np.array_equal(result, hat_ref(w.astype(result.dtype)))


@SETTINGS
@given(anything((3, 3)), st.sampled_from([None, None, 0.0, 1e-3, -1.0, np.nan, "x"]))
def test_vee(K: Any, atol: Any) -> None:
    kwargs = {} if atol is None else {"atol": atol}
    result = call(rodrigues.vee, K, names=("K", "atol"), **kwargs)
    arr = as_array(K)
    good_atol = atol is None or (isinstance(atol, float) and math.isfinite(atol) and atol >= 0)
    if isinstance(result, Refused) and (must_refuse(K, (3, 3)) or not good_atol):
        return  # bad data or a bad tolerance: refusal is the contract
    assert arr is not None
    k = arr.astype(np.float64)
    with np.errstate(over="ignore"):
        skew = np.abs(0.5 * k + 0.5 * np.swapaxes(k, -1, -2)) * 2
    scale = np.max(np.abs(k), axis=(-2, -1), initial=0.0)
    # The documented default: 16 eps max|K| with eps of K's dtype.
    eps_k = EPS32 if arr.dtype == np.float32 else EPS64
    allowed = (16 * eps_k * scale if atol is None else atol) + 1e-300
    worst = np.max(skew, axis=(-2, -1), initial=0.0)
    if isinstance(result, Refused):
        # Valid data and tolerance: refused only for a matrix that is not skew within it.
        assert np.any(worst >= allowed / 1.0001 - 4 * eps_k * scale), (
            f"vee refused a skew-symmetric input {K!r} (atol={atol!r})"
        )
        return
    assert not must_refuse(K, (3, 3)), f"vee accepted invalid input {K!r}"
    assert good_atol, f"vee took atol={atol!r}"
    assert np.all(worst <= allowed * 1.0001 + 4 * eps_k * scale), (
        "vee accepted a matrix that is not skew-symmetric within its tolerance"
    )
    expected = (
        np.stack(
            [
                k[..., 2, 1] - k[..., 1, 2],
                k[..., 0, 2] - k[..., 2, 0],
                k[..., 1, 0] - k[..., 0, 1],
            ],
            -1,
        )
        / 2
    )
    assert result.shape == arr.shape[:-1]
    tol = (EPS32 if result.dtype == np.float32 else EPS64) * 2
    assert np.allclose(result, expected, rtol=tol, atol=0), "vee is not the skew part"


def test_vee_refuses_non_skew() -> None:
    with pytest.raises(ValueError, match=r"\bK\b"):
        rodrigues.vee(np.eye(3))


@SETTINGS
@given(anything((3,)))
# the norm, 1.797e308, overflows float64 though every entry is far below the largest float
@example([1.0378986153331002e308] * 3)
def test_axis_angle(omega: Any) -> None:
    result = call(rodrigues.axis_angle, omega, names=("omega",))
    if isinstance(result, Refused):
        w = as_array(omega)
        refusable = must_refuse(omega, (3,)) or (w is not None and norm_overflows(w))
        assert refusable, f"axis_angle refused valid input {omega!r}"
        return
    assert not must_refuse(omega, (3,)), f"axis_angle accepted invalid input {omega!r}"
    w = as_array(omega)
    assert w is not None
    axis, angle = result
    eps = EPS32 if axis.dtype == np.float32 else EPS64
    assert axis.shape == w.shape
    assert angle.shape == w.shape[:-1]
    assert np.all(angle >= 0)
    norms = np.linalg.norm(axis.astype(np.float64), axis=-1)
    assert np.allclose(norms, 1.0, rtol=0, atol=4 * eps), "the axis is not a unit vector"
    w64 = w.astype(np.float64)
    big = np.max(np.abs(w64), axis=-1, keepdims=True, initial=0.0)
    scaled = np.divide(w64, big, out=np.zeros_like(w64), where=big > 0)
    ref_angle = big[..., 0] * np.linalg.norm(scaled, axis=-1)
    if np.all(np.isfinite(ref_angle)):
        assert np.allclose(angle, ref_angle, rtol=4 * eps, atol=0), "angle != |omega|"
        nonzero = ref_angle > 0
        ref_axis = np.divide(scaled, np.linalg.norm(scaled, axis=-1, keepdims=True),
                             out=np.zeros_like(scaled), where=nonzero[..., None])  # fmt: skip
        assert np.allclose(axis[nonzero], ref_axis[nonzero], rtol=0, atol=8 * eps)


@SETTINGS
@given(st.one_of(st.integers(-5, 60), TERMS))
def test_power_coefficients(k: Any) -> None:
    result = call(rodrigues.power_coefficients, k, names=("k",))
    if isinstance(result, Refused):
        valid = isinstance(k, (int, np.integer)) and not isinstance(k, (bool, np.bool_))
        assert not valid or int(k) < 1, f"power_coefficients refused k={k!r}"
        return
    assert isinstance(k, (int, np.integer))
    assert not isinstance(k, bool)
    assert int(k) >= 1
    a, b = result
    n = np.array([2.0, -3.0, 6.0]) / 7.0  # a unit vector with exact-ish entries
    N = hat_ref(n)
    power = np.linalg.matrix_power(N, int(k))
    assert np.allclose(power, a * N + b * (N @ N), atol=1e-12), f"k={k}: ({a}, {b}) is wrong"


# ---------------------------------------------------------------------------------------
# Rodrigues' formula and its inverse


def expm_reference(w: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    flat = w.reshape(-1, 3).astype(np.float64)
    return np.array([scipy.linalg.expm(hat_ref(v)) for v in flat]).reshape((*w.shape, 3))


@SETTINGS
@given(anything((3,)))
@example([1.0378986153331002e308] * 3)
def test_exp(omega: Any) -> None:
    result = call(rodrigues.exp, omega, names=("omega",))
    w = as_array(omega)
    if isinstance(result, Refused):
        overflow = w is not None and not must_refuse(omega, (3,)) and norm_overflows(w)
        assert must_refuse(omega, (3,)) or overflow, f"exp refused valid input {omega!r}"
        return
    assert not must_refuse(omega, (3,)), f"exp accepted invalid input {omega!r}"
    assert w is not None
    eps = EPS32 if result.dtype == np.float32 else EPS64
    assert result.dtype == expected_dtype(w)
    assert result.shape == (*w.shape, 3)
    assert_rotations(result, 16 * eps, "exp(omega)")
    # Against scipy where the angle is moderate (there scipy's expm is accurate to ~1e-13).
    with np.errstate(over="ignore"):
        phi = np.linalg.norm(w.astype(np.float64), axis=-1)
    moderate = phi <= 20
    if np.any(moderate):
        ref = expm_reference(w[moderate])
        tol = 64 * eps * (1 + phi[moderate].max()) + 1e-12
        assert np.allclose(result[moderate], ref, rtol=0, atol=tol), "exp != scipy expm"


@SETTINGS
@given(anything((3,)), anything((3,)))
@example(np.array([1.0, 1.0, 1.0], dtype=np.float32), [1, 1, 1])
@example([1.0378986153331002e308] * 3, [1.0, 0.0, 0.0])
def test_rotate(omega: Any, v: Any) -> None:
    result = call(rodrigues.rotate, omega, v, names=("omega", "v"))
    w, x = as_array(omega), as_array(v)
    if isinstance(result, Refused):
        if must_refuse(omega, (3,)) or must_refuse(v, (3,)):
            return
        assert w is not None
        assert x is not None
        try:
            np.broadcast_shapes(w.shape[:-1], x.shape[:-1])
        except ValueError:
            return  # leading shapes that do not broadcast
        assert norm_overflows(w), f"rotate refused valid input {omega!r}, {v!r}"
        return
    assert not must_refuse(omega, (3,)), "rotate accepted bad omega"
    assert not must_refuse(v, (3,)), "rotate accepted bad v"
    assert w is not None
    assert x is not None
    batch = np.broadcast_shapes(w.shape[:-1], x.shape[:-1])
    assert result.shape == (*batch, 3)
    # The reference: scipy's rotation of the exact (float64) omega applied to v in float64,
    # not the library's exp. A float32 omega beside a float64 (or integer) v is rotated in
    # float64 (found by the deep hypothesis run: [1, 1, 1] and [1, 1, 1]).
    w64, x64 = w.astype(np.float64), x.astype(np.float64)
    phi = np.linalg.norm(w64, axis=-1)
    if np.isfinite(phi).all() and np.max(np.abs(x64), initial=0) < 1e150:
        w_b = np.broadcast_to(w64, (*batch, 3)).reshape(-1, 3).copy()
        x_b = np.broadcast_to(x64, (*batch, 3)).reshape(-1, 3).copy()
        expected = Rotation.from_rotvec(w_b).apply(x_b).reshape((*batch, 3)) if w_b.size else x_b
        eps = EPS32 if result.dtype == np.float32 else EPS64
        scale = (1 + np.max(phi, initial=0)) * np.max(np.abs(x64), initial=0) + 1e-300
        assert np.allclose(result, expected.reshape(result.shape), rtol=0,
                           atol=64 * eps * scale), "rotate != R v"  # fmt: skip


@st.composite
def matrices_near_rotations(draw: st.DrawFn) -> tuple[np.ndarray[Any, Any], float]:
    """(M, distance of M from the rotation it was made from): rotations, perturbed
    rotations, reflections, singular and nearly singular matrices, random matrices."""
    w = draw(hnp.arrays(np.float64, (3,), elements=st.floats(-4, 4)))
    R = scipy.linalg.expm(hat_ref(w))
    kind = draw(st.sampled_from(["exact", "near-pi", "perturbed", "reflection", "singular",
                                 "nearly-singular", "random", "scaled"]))  # fmt: skip
    delta = 0.0
    if kind == "near-pi":
        n = w / (np.linalg.norm(w) or 1.0)
        if not np.any(n):
            n = np.array([0.0, 0.0, 1.0])
        R = scipy.linalg.expm(hat_ref((np.pi - draw(st.sampled_from([0, 1e-12, 1e-8]))) * n))
    elif kind == "perturbed":
        delta = draw(st.sampled_from([1e-15, 1e-10, 1e-7, 1e-4, 1e-1]))
        E = draw(hnp.arrays(np.float64, (3, 3), elements=st.floats(-1, 1)))
        R = R + delta * E
        delta *= 3
    elif kind == "reflection":
        R = R @ np.diag([1.0, 1.0, -1.0])
    elif kind == "singular":
        R = R @ np.diag([1.0, 1.0, 0.0]) if draw(st.booleans()) else np.outer(w, w)
    elif kind == "nearly-singular":
        R = R @ np.diag([1.0, 1.0, draw(st.sampled_from([1e-9, 1e-14, 1e-300]))])
    elif kind == "random":
        R = draw(hnp.arrays(np.float64, (3, 3), elements=st.floats(-3, 3)))
    elif kind == "scaled":
        R = R * draw(st.sampled_from([2.0, 0.5, -1.0, 1 + 1e-9]))
    return R, delta


def orthogonality(M: np.ndarray[Any, Any]) -> float:
    return float(np.max(np.abs(M.T @ M - np.eye(3))))


@SETTINGS
@given(matrices_near_rotations(), st.sampled_from([None, None, 1e-12, 1e-6, 0.1]))
def test_log(case: tuple[np.ndarray[Any, Any], float], atol: float | None) -> None:
    M, _ = case
    kwargs = {} if atol is None else {"atol": atol}
    result = call(rodrigues.log, M, names=("R", "atol"), **kwargs)
    tol = math.sqrt(EPS64) if atol is None else atol
    err = max(orthogonality(M), abs(float(np.linalg.det(M)) - 1))
    if isinstance(result, Refused):
        assert err > tol / 2, f"log refused a rotation within tolerance (error {err:.3g})"
        return
    assert err <= tol * 1.01 + 8 * EPS64, f"log accepted a non-rotation (error {err:.3g} > {tol})"
    assert result.shape == (3,)
    assert float(np.linalg.norm(result)) <= np.pi * (1 + 4 * EPS64)
    # Its exponential is the rotation nearest to M, hence within about err of M.
    back = scipy.linalg.expm(hat_ref(result))
    nearest = scipy.linalg.polar(M)[0]
    assert np.allclose(back, nearest, rtol=0, atol=64 * EPS64 + 4 * err), (
        f"exp(log(M)) is {np.max(np.abs(back - nearest)):.3g} away from the rotation nearest M"
    )


@SETTINGS
@given(anything((3, 3)))
def test_log_any_input(R: Any) -> None:
    """Arbitrary data: refused, or a rotation vector whose exponential is (close to) R."""
    result = call(rodrigues.log, R, names=("R",))
    arr = as_array(R)
    if isinstance(result, Refused):
        if must_refuse(R, (3, 3)):
            return
        assert arr is not None
        # The documented default atol is sqrt(eps) of R's dtype, on max |R^T R - I|, and
        # det R > 0 is required: a refusal needs a matrix outside that (with rounding slack).
        eps = EPS32 if arr.dtype == np.float32 else EPS64
        a = arr.astype(np.float64).reshape(-1, 3, 3)
        gram = np.abs(np.swapaxes(a, -1, -2) @ a - np.eye(3)).max(axis=(-2, -1), initial=0.0)
        det = np.linalg.det(a) if a.size else np.ones(0)
        bad = (gram > math.sqrt(eps) * 0.99 - 16 * eps) | (det <= 0.5)
        assert np.any(bad), f"log refused a rotation {R!r}"
        return
    assert not must_refuse(R, (3, 3)), f"log accepted invalid input {R!r}"
    assert arr is not None
    eps = EPS32 if arr.dtype == np.float32 else EPS64
    back = rodrigues.exp(result.astype(np.float64))
    assert np.allclose(back, arr.astype(np.float64), rtol=0, atol=2 * math.sqrt(eps) + 64 * eps)


@SETTINGS
@given(matrices_near_rotations())
# det < 0 with equal singular values: two rotations are equally near
@example((np.array([[1.0, 1e-310, 0.0], [0.0, 1.0, 0.0], [1e-310, 0.0, -1.0]]), 0.0))
def test_project_to_rotation(case: tuple[np.ndarray[Any, Any], float]) -> None:
    M, _ = case
    result = call(rodrigues.project_to_rotation, M, names=("M",))
    singular_values = np.linalg.svd(M, compute_uv=False)
    # The nearest rotation is unique iff s2 + sign(det M) s3 > 0 (special orthogonal
    # Procrustes): refused only near where that fails, accepted only away from it.
    s1, s2, s3 = singular_values
    margin = s2 + math.copysign(1.0, np.linalg.det(M)) * s3
    if isinstance(result, Refused):
        assert margin <= 1e-10 * max(s1, 1e-300), (
            f"project_to_rotation refused a matrix with a unique nearest rotation "
            f"(singular values {singular_values})"
        )
        return
    assert margin > 1e-17 * s1, f"accepted a matrix with no unique nearest rotation: {M!r}"
    assert_rotations(result, 32 * EPS64, "project_to_rotation(M)")
    # Nearest rotation: no rotation is closer (check against the polar factor when det > 0,
    # and against the SVD construction with the sign fix otherwise).
    U, _, Vt = np.linalg.svd(M)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt)) or 1.0])
    best = U @ D @ Vt
    gap = np.linalg.norm(M - result) - np.linalg.norm(M - best)
    assert gap <= 1e-9 * (1 + np.linalg.norm(M)), f"a rotation {gap:.3g} nearer to M exists"
    # The nearest rotation is unique when det(U V^T) = +1 (and rank >= 2); when it is -1, only
    # if the two smallest singular values differ (diag(1, 1, -1) is as near to diag(1, 1, 1)
    # as to diag(-1, 1, -1)).
    unique = D[2, 2] > 0 or s2 - s3 > 1e-6 * s1
    if unique and s2 > 1e-6 * s1 and s3 > 1e-6 * s1:
        assert np.allclose(result, best, atol=1e-8 * (1 + 1 / singular_values[2])), (
            "project_to_rotation differs from the SVD nearest rotation"
        )


@SETTINGS
@given(anything((3, 3)))
def test_project_to_rotation_any_input(M: Any) -> None:
    result = call(rodrigues.project_to_rotation, M, names=("M",))
    if isinstance(result, Refused):
        if must_refuse(M, (3, 3)):
            return
        arr = as_array(M)
        assert arr is not None
        # Refused only for rank below 2 (the second singular value zero to rounding).
        with np.errstate(over="ignore", invalid="ignore"):
            s = np.linalg.svd(arr.astype(np.float64).reshape(-1, 3, 3), compute_uv=False)
        assert np.any(~np.isfinite(s[:, 1]) | (s[:, 1] <= 1e-10 * s[:, 0])), (
            f"project_to_rotation refused a matrix of rank >= 2: {M!r}"
        )
        return
    assert not must_refuse(M, (3, 3)), f"project_to_rotation accepted invalid input {M!r}"
    eps = EPS32 if result.dtype == np.float32 else EPS64
    assert_rotations(result, 64 * eps, "project_to_rotation(M)")


# ---------------------------------------------------------------------------------------
# The series and the error analysis


@SETTINGS
@given(
    st.one_of(anything((3, 3)), arrays((2, 2)), arrays((4, 4)), arrays((3, 2))),
    TERMS,
)
def test_expm_series(A: Any, terms: Any) -> None:
    result = call(rodrigues.expm_series, A, terms, names=("A", "terms"))
    arr = as_array(A)
    square = arr is not None and arr.ndim >= 2 and arr.shape[-1] == arr.shape[-2]
    if isinstance(result, Refused):
        if arr is None or not square or not np.isfinite(arr).all() or not valid_terms(terms):
            return
        # Valid input: refused only for an overflow. Entries of A^k/k! (and of the product
        # T_{k-1} A) are at most ||A||_inf^k/(k-1)!.
        norm = float(np.abs(arr.astype(np.float64)).sum(axis=-1).max(initial=0.0))
        log_peak = max(
            (k * math.log(norm) - math.lgamma(max(k, 1)) for k in range(1, int(terms))),
            default=0.0,
        ) if norm > 0 else 0.0  # fmt: skip
        assert overflow_allowed(result, log_peak, expected_dtype(arr), int(terms)), (
            f"expm_series refused valid input (||A||_inf = {norm:.3g}, terms={terms!r}): "
            f"{result.error}"
        )
        return
    assert valid_terms(terms), f"expm_series accepted terms={terms!r}"
    assert arr is not None
    assert arr.ndim >= 2
    assert arr.shape[-1] == arr.shape[-2]
    assert np.isfinite(arr).all(), "expm_series accepted non-finite input"
    # Independent partial sum, in float64 with the terms' magnitudes for the tolerance.
    a = arr.astype(np.float64)
    n = a.shape[-1]
    term = np.broadcast_to(np.eye(n), a.shape).copy()
    total = np.zeros_like(a)
    magnitude = np.zeros(a.shape[:-2])
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(int(terms)):
            total += term
            magnitude = magnitude + np.max(np.abs(term), axis=(-2, -1), initial=0.0)
            term = term @ a / (k + 1)
    # Where a term exceeds the result's dtype (float32 overflows near 3.4e38), an infinite or
    # NaN entry is the honest answer; elsewhere the sum must match.
    limit = float(np.finfo(result.dtype).max) / 4
    finite = (magnitude < limit) & np.all(np.isfinite(total), axis=(-2, -1))
    eps = EPS32 if result.dtype == np.float32 else EPS64
    tol = (8 * n * eps * (int(terms) + 1)) * magnitude[..., None, None]
    assert np.all(
        np.abs(result - total)[finite] <= np.broadcast_to(tol, total.shape)[finite] + 1e-300
    ), "expm_series differs from the partial sum"


def exact_float(value: Fraction) -> float:
    """The float nearest to an exact rational, overflowing to +-inf as IEEE arithmetic would."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def scalar_series(phi: float, terms: int, parity: int) -> tuple[float, float]:
    """s_N (parity 1) or c_N (parity 0) at phi exactly, rounded once; and sum of |terms|."""
    x = Fraction(phi)
    total, size = Fraction(0), Fraction(0)
    for k in range(terms):
        if k % 2 != parity or k == 0:
            continue  # s_N keeps odd k; c_N = 1 - cos partial sum keeps even k >= 2
        t = x**k / math.factorial(k)
        total += (1 if parity == 1 else -1) * (-1) ** (k // 2) * t
        size += abs(t)
    return exact_float(total), exact_float(size)


def refuse_series_only_on_overflow(name: str, phi: Any, terms: Any, result: Refused) -> None:
    """A scalar series refuses bad data or terms, or the overflow of a term it sums."""
    arr = as_array(phi)
    if arr is None or not np.isfinite(arr).all() or not valid_terms(terms):
        return
    largest = max((abs(float(x)) for x in arr.astype(np.float64).ravel()), default=0.0)
    log_peak = log_largest_term(largest, int(terms))
    assert overflow_allowed(result, log_peak, expected_dtype(arr), int(terms)), (
        f"{name} refused valid input (|phi| up to {largest:.3g}, terms={terms!r}): {result.error}"
    )


def series_accepted(
    function: Callable[..., Any], phi: Any, terms: Any
) -> tuple[Any, np.ndarray[Any, Any]] | None:
    """function(phi, terms)'s result and phi as an array where it answered, after checking
    it was given valid input; None where it refused, after checking the refusal was an
    overflow it may raise."""
    name = function.__name__
    result = call(function, phi, terms, names=("phi", "terms"))
    if isinstance(result, Refused):
        refuse_series_only_on_overflow(name, phi, terms, result)
        return None
    assert valid_terms(terms), f"{name} took terms={terms!r}"
    arr = as_array(phi)
    assert arr is not None, f"{name} took {phi!r}"
    assert np.isfinite(arr).all(), f"{name} took {phi!r}"
    return result, arr


def series_given(*functions: Callable[..., Any]) -> Callable[[Callable[..., None]], Any]:
    """The robustness settings, given one of ``functions``, any scalar input and any terms."""
    return lambda test: SETTINGS(given(st.sampled_from(functions), anything(()), TERMS)(test))


def euler_sum(phi: float, terms: int) -> tuple[complex, float]:
    """The first ``terms`` terms of exp(i phi) summed, and the sum of their magnitudes."""
    want = sum((1j * phi) ** k / math.factorial(k) for k in range(terms))
    size = sum(abs(phi) ** k / math.factorial(k) for k in range(terms))
    return complex(want), float(size)


@series_given(rodrigues.sin_series, rodrigues.one_minus_cos_series)
def test_scalar_series(function: Callable[..., Any], phi: Any, terms: Any) -> None:
    parity = 1 if function is rodrigues.sin_series else 0
    accepted = series_accepted(function, phi, terms)
    if accepted is None:
        return
    result, arr = accepted
    eps = EPS32 if result.dtype == np.float32 else EPS64
    for x, got in zip(arr.astype(np.float64).ravel(), np.ravel(result), strict=True):
        want, size = scalar_series(float(x), int(terms), parity)
        if not math.isfinite(size):
            # The exact sum overflows (or a term does): a non-finite value is the honest
            # answer, a finite one must still be right.
            if math.isfinite(got):
                assert math.isfinite(want), (
                    f"{function.__name__}({x}, {terms}) = {got}, exact {want}"
                )
            continue
        if not math.isfinite(got):
            pytest.fail(f"{function.__name__}({x}, {terms}) = {got}; the exact value is {want}")
        assert abs(got - want) <= 8 * (int(terms) + 1) * eps * size + 1e-300, (
            f"{function.__name__}({x}, {terms}) = {got}, expected {want}"
        )


@series_given(rodrigues.euler_series, rodrigues.euler_partial_sums)
def test_euler_sums(function: Callable[..., Any], phi: Any, terms: Any) -> None:
    accepted = series_accepted(function, phi, terms)
    if accepted is None:
        return
    result, arr = accepted
    # euler_series gives the sum of N terms; euler_partial_sums those of m terms, m <= N.
    n = int(terms)
    counts = [n] if function is rodrigues.euler_series else list(range(n + 1))
    sums = np.asarray(result).reshape(arr.size, len(counts))
    # The rounding of a sum of m terms in the result's precision (complex64 for float32).
    eps = EPS32 if sums.dtype == np.complex64 else EPS64
    for x, row in zip(arr.astype(np.float64).ravel(), sums, strict=True):
        if abs(x) > 50:
            continue
        for m, got in zip(counts, row, strict=True):
            want, size = euler_sum(float(x), m)
            assert abs(got - want) <= 16 * (m + 1) * eps * size + 1e-300, (
                f"{function.__name__}({x}, {terms}): the sum of {m} terms is {got}, "
                f"expected {want}"
            )


@SETTINGS
@given(anything((3,)), TERMS)
def test_regrouped_series(omega: Any, terms: Any) -> None:
    result = call(rodrigues.regrouped_series, omega, terms, names=("omega", "terms"))
    w = as_array(omega)
    if isinstance(result, Refused):
        if must_refuse(omega, (3,)) or not valid_terms(terms):
            return
        assert w is not None
        with np.errstate(over="ignore"):
            phi_max = float(np.max(np.linalg.norm(w.astype(np.float64), axis=-1), initial=0.0))
        log_peak = log_largest_term(phi_max, int(terms)) if math.isfinite(phi_max) else math.inf
        assert overflow_allowed(result, log_peak, expected_dtype(w), int(terms)), (
            f"regrouped_series refused valid input (|omega| up to {phi_max:.3g}, "
            f"terms={terms!r}): {result.error}"
        )
        return
    assert valid_terms(terms), f"regrouped_series took terms={terms!r}"
    assert w is not None, "regrouped_series took bad data"
    assert not must_refuse(omega, (3,)), "regrouped_series took bad data"
    w64 = w.astype(np.float64)
    phi = np.linalg.norm(w64, axis=-1)
    moderate = phi <= 30
    # The matrix series summed here term by term in float64 (not the library's expm_series).
    a = hat_ref(w64[moderate])
    term = np.broadcast_to(np.eye(3), a.shape).copy()
    expected = np.zeros_like(a)
    for k in range(int(terms)):
        expected += term
        term = term @ a / (k + 1)
    size = np.exp(phi[moderate])[..., None, None]
    eps = EPS32 if result.dtype == np.float32 else EPS64
    assert np.all(
        np.abs(result[moderate] - expected) <= 16 * (int(terms) + 1) * eps * size + 1e-300
    ), "regrouped_series differs from the series of the matrix"


@SETTINGS
@given(anything(()), TERMS, st.sampled_from(["spectral", "fro", "max", 2, None]))
def test_truncation_error(phi: Any, terms: Any, norm: Any) -> None:
    kwargs = {} if norm is None else {"norm": norm}
    result = call(rodrigues.truncation_error, phi, terms, names=("phi", "terms", "norm"),
                  **kwargs)  # fmt: skip
    arr = as_array(phi)
    if isinstance(result, Refused):
        assert (
            must_refuse(phi, ()) or not valid_terms(terms) or norm not in (None, "spectral", "fro")
        ), f"truncation_error refused phi={phi!r}, terms={terms!r}, norm={norm!r}"
        return
    assert norm in (None, "spectral", "fro"), f"truncation_error took norm={norm!r}"
    assert valid_terms(terms), f"truncation_error took terms={terms!r}"
    assert arr is not None
    assert np.isfinite(arr).all()
    factor = math.sqrt(2) if norm == "fro" else 1.0
    if int(terms) == 0:
        # S_0 = 0: the error is ||e^{phi[n]}|| itself, 1 (spectral) or sqrt(3) (Frobenius).
        factor = math.sqrt(3) if norm == "fro" else 1.0
    # truncation_error's docstring: "the measured relative error against a 60-digit mpmath
    # evaluation is below one ulp for N <= 200, |phi| <= 100"; the Frobenius norm is one more
    # rounding (the product by sqrt 2), and a float32 result one rounding of the float64 one.
    dtype = np.asarray(result).dtype
    ulps = (1.0 if factor == 1.0 else 1.5) if dtype == np.float64 else 0.5 + 2 * EPS64 / EPS32
    for x, got in list(zip(arr.astype(np.float64).ravel(), np.ravel(result), strict=True))[:12]:
        if abs(x) > 100:
            continue
        want = factor * exact_remainder(float(x), int(terms))
        assert got >= 0
        assert within_ulps(float(got), want, ulps, dtype), (
            f"truncation_error({x}, {terms}) = {got}, expected {want}"
        )


@SETTINGS
@given(anything(()), TERMS)
def test_lagrange_bound(phi: Any, terms: Any) -> None:
    result = call(rodrigues.lagrange_bound, phi, terms, names=("phi", "terms"))
    if isinstance(result, Refused):
        assert must_refuse(phi, ()) or not valid_terms(terms), (
            f"lagrange_bound refused phi={phi!r}, terms={terms!r}"
        )
        return
    assert valid_terms(terms), f"lagrange_bound took terms={terms!r}"
    arr = as_array(phi)
    assert arr is not None
    assert np.isfinite(arr).all()
    for x, got in zip(arr.astype(np.float64).ravel(), np.ravel(result), strict=True):
        if abs(x) > 100:
            continue
        want = abs(float(x)) ** int(terms) / math.factorial(int(terms))
        f32 = np.asarray(result).dtype == np.float32
        rel = 8 * (EPS32 if f32 else EPS64)
        # A float32 result below 2^-126 is subnormal: its spacing, not eps, bounds the error.
        tiny = float(np.finfo(np.float32).smallest_subnormal) if f32 else 1e-300
        assert math.isclose(got, want, rel_tol=rel, abs_tol=tiny), (
            f"lagrange_bound({x}, {terms}) = {got}, expected phi^N/N! = {want}"
        )


@SETTINGS
@given(anything(()), st.sampled_from([1e-16, 1e-8, 0.5, 0.0, -1.0, np.nan, np.inf, "x"]))
def test_terms_needed(phi: Any, tol: Any) -> None:
    result = call(rodrigues.terms_needed, phi, tol, names=("phi", "tol"))
    if isinstance(result, Refused):
        arr = as_array(phi)
        # Documented refusals: bad phi, |phi| > TERMS_NEEDED_MAX_ANGLE (1e4), a bad tol.
        too_far = arr is not None and bool(np.any(np.abs(arr.astype(np.float64)) > 1e4))
        assert must_refuse(phi, ()) or too_far or not valid_positive(tol), (
            f"terms_needed refused phi={phi!r}, tol={tol!r}"
        )
        return
    assert isinstance(tol, float), f"took tol={tol!r}"
    assert tol > 0, f"took tol={tol!r}"
    assert math.isfinite(tol), f"took tol={tol!r}"
    arr = as_array(phi)
    assert arr is not None
    assert np.isfinite(arr).all()
    # The least N with truncation_error(phi, N) <= tol, that error being within one ulp of the
    # exact remainder (its docstring): checked against the incomplete gamma function.
    pairs = zip(arr.astype(np.float64).ravel(), np.ravel(result), strict=True)
    for x, count in list(pairs)[:12]:
        if abs(x) > 100:
            continue
        n = int(count)
        err = exact_remainder(float(x), n)
        assert err <= tol * (1 + 2 * EPS64), f"terms_needed({x}, {tol}) = {n}: error {err}"
        if n > 0:
            before = exact_remainder(float(x), n - 1)
            assert before > tol * (1 - 2 * EPS64), f"terms_needed({x}, {tol}) = {n} is not least"


@SETTINGS
@given(anything(()), TERMS, st.sampled_from([None, EPS64, EPS32, -1.0, np.nan, "e"]))
def test_rounding_error_model(phi: Any, terms: Any, eps: Any) -> None:
    kwargs = {} if eps is None else {"eps": eps}
    result = call(rodrigues.rounding_error_model, phi, terms, names=("phi", "terms", "eps"),
                  **kwargs)  # fmt: skip
    if isinstance(result, Refused):
        assert (
            must_refuse(phi, ())
            or not valid_terms(terms)
            or not (eps is None or valid_positive(eps))
        ), f"rounding_error_model refused phi={phi!r}, terms={terms!r}, eps={eps!r}"
        return
    assert valid_terms(terms), f"rounding_error_model took terms={terms!r}"
    assert eps is None or (isinstance(eps, float) and eps > 0), f"took eps={eps!r}"
    arr = as_array(phi)
    assert arr is not None
    assert np.isfinite(arr).all()
    assert np.all(np.asarray(result) >= 0), "a negative rounding error"
    # by default the model uses the epsilon of phi's dtype (float32 in, float32 eps)
    default = EPS32 if np.asarray(result).dtype == np.float32 else EPS64
    e = default if eps is None else eps
    # The model is c eps max_{k<N} |phi|^k/k! with c = ROUNDING_MODEL_CONSTANT = 1 (its
    # docstring, eq:rounding-model), evaluated through exp(log): a few eps of that log.
    dtype = np.asarray(result).dtype
    for x, got in zip(arr.astype(np.float64).ravel(), np.ravel(result), strict=True):
        if abs(x) > 700:
            continue
        if int(terms) == 0:
            assert got == 0, f"rounding_error_model({x}, 0) = {got}"
            continue
        largest = max(
            abs(Fraction(float(x))) ** k / math.factorial(k) for k in range(min(int(terms), 60))
        ) if abs(x) <= 40 else None  # fmt: skip
        if largest is None:
            continue
        want = exact_float(Fraction(e) * largest)
        rounding = 64 * EPS64 * (1 + abs(math.log(max(float(largest), 1e-300))))
        ulps = rounding / EPS64 if dtype == np.float64 else 0.5 + rounding / EPS32
        assert within_ulps(float(got), want, ulps, dtype), (
            f"rounding_error_model({x}, {terms}) = {got}, expected eps * max term = {want}"
        )


# ---------------------------------------------------------------------------------------
# Every public function, from rodrigues.__all__

#: What each public function is given here, positional argument by argument. A public name
#: missing here fails `test_every_public_function_has_an_input_description`.
INPUTS: dict[str, tuple[st.SearchStrategy[Any], ...]] = {
    "hat": (anything((3,)),),
    "vee": (anything((3, 3)),),
    "axis_angle": (anything((3,)),),
    "power_coefficients": (st.one_of(st.integers(-5, 60), TERMS),),
    "exp": (anything((3,)),),
    "rotate": (anything((3,)), anything((3,))),
    "log": (anything((3, 3)),),
    "project_to_rotation": (anything((3, 3)),),
    "expm_series": (anything((3, 3)), TERMS),
    "sin_series": (anything(()), TERMS),
    "one_minus_cos_series": (anything(()), TERMS),
    "euler_series": (anything(()), TERMS),
    "euler_partial_sums": (anything(()), TERMS),
    "regrouped_series": (anything((3,)), TERMS),
    "truncation_error": (anything(()), TERMS),
    "lagrange_bound": (anything(()), TERMS),
    "terms_needed": (anything(()), st.sampled_from([1e-16, 0.5, 0.0, -1.0, np.nan, "x"])),
    "rounding_error_model": (anything(()), TERMS),
}
#: The public functions, as the package declares them (its classes are not called here).
PUBLIC = sorted(
    name
    for name in rodrigues.__all__
    if not name.startswith("_") and not isinstance(getattr(rodrigues, name), type)
)


def test_every_public_function_has_an_input_description() -> None:
    missing = sorted(set(PUBLIC) - set(INPUTS))
    assert not missing, f"public functions with no entry in INPUTS (no robustness test): {missing}"
    assert not set(INPUTS) - set(PUBLIC), f"INPUTS names non-public: {set(INPUTS) - set(PUBLIC)}"
    for name, strategies in INPUTS.items():
        required = [
            p
            for p in inspect.signature(getattr(rodrigues, name)).parameters.values()
            if p.default is inspect.Parameter.empty
            and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
        ]
        assert len(strategies) >= len(required), f"{name}: INPUTS gives too few arguments"


@pytest.mark.parametrize("name", [n for n in PUBLIC if n in INPUTS])
@SETTINGS
@given(data=st.data())
def test_every_public_function_answers_or_refuses_by_name(name: str, data: st.DataObject) -> None:
    """Whatever it is given, a public function returns, or raises TypeError/ValueError with
    a message naming one of its arguments (`call` fails the test on anything else)."""
    function = getattr(rodrigues, name)
    args = [data.draw(strategy) for strategy in INPUTS[name]]
    names = tuple(inspect.signature(function).parameters)
    call(function, *args, names=names)
