"""The long double screens of rodrigues.reference against its 60-digit references.

`exp_long_double` and `log_long_double` state their error as a guarantee,
``LONG_DOUBLE_ERROR_UNITS`` units of $2^{-64}$ (times $\\max(1, |\\omega|)$ for exp and
$|\\omega|$ for log) where numpy's longdouble has a 64-bit significand: this measures it on
every angle class the benchmark screens, each long double value converted to mpmath exactly.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from helpers import angle_regimes
from rodrigues.reference import (
    LONG_DOUBLE_ERROR_UNITS,
    LONG_DOUBLE_IS_EXTENDED,
    LONG_DOUBLE_ORTHOGONALITY,
    exp_long_double,
    exp_reference,
    log_long_double,
    log_reference,
)

UNIT = 2.0**-64
N = 300

needs_long_double = pytest.mark.skipif(
    not LONG_DOUBLE_IS_EXTENDED, reason="the stated precision needs an 80-bit long double"
)


def classes() -> dict[str, np.ndarray]:
    """N rotation vectors per angle class of the benchmark (rodrigues_site.bench.samples)."""
    # "pi" is the float nearest pi; "large" the huge norms
    return angle_regimes(np.random.default_rng(23), N, near_pi_exponents=(-16.0, -3.0))


BEYOND = ("beyond-pi", "large")


def exact(x: np.ndarray) -> np.ndarray:
    """The long double values as mpmath numbers, exactly: a 64-bit significand is the sum of
    its float64 rounding and the float64 remainder."""
    hi = x.astype(np.float64)
    lo = (x - hi).astype(np.float64)
    out = np.empty(x.shape, dtype=object)
    with mpmath.workprec(128):  # the sum exact: mpmath's default 53 bits would round it
        for i in np.ndindex(x.shape):
            out[i] = mpmath.mpf(float(hi[i])) + mpmath.mpf(float(lo[i]))
    return out


@needs_long_double
@pytest.mark.parametrize("name", list(classes()))
def test_exp_long_double_is_within_its_bound(name: str) -> None:
    w = classes()[name]
    got = exp_long_double(w)
    assert got.dtype == np.longdouble
    assert got.shape == (N, 3, 3)
    want = exp_reference(w, as_mpmath=True)
    scale = np.maximum(1.0, np.linalg.norm(w, axis=-1))
    error = (np.abs(want - exact(got)).max(axis=(-2, -1)) / scale / UNIT).astype(float)
    assert error.max() <= LONG_DOUBLE_ERROR_UNITS, (name, error.max())


@needs_long_double
@pytest.mark.parametrize("name", [n for n in classes() if n not in BEYOND])
def test_log_long_double_is_within_its_bound(name: str) -> None:
    r = exp_reference(classes()[name])  # correctly rounded rotations
    got = log_long_double(r)
    assert got.dtype == np.longdouble
    want = log_reference(r, as_mpmath=True)
    norm = np.array([mpmath.sqrt(v) if v > 0 else mpmath.mpf(1) for v in (want * want).sum(-1)])
    error = (np.abs(want - exact(got)).max(axis=-1) / norm / UNIT).astype(float)
    assert error.max() <= LONG_DOUBLE_ERROR_UNITS, (name, error.max())


def test_the_screens_keep_the_batch_shape() -> None:
    w = np.random.default_rng(1).normal(size=(2, 4, 3))
    r = exp_long_double(w)
    assert r.shape == (2, 4, 3, 3)
    assert exp_long_double(w[0, 0]).shape == (3, 3)
    np.testing.assert_array_equal(exp_long_double(w[0, 0]), r[0, 0])
    back = log_long_double(r.astype(np.float64))
    assert back.shape == (2, 4, 3)
    assert log_long_double(r[1, 2].astype(np.float64)).shape == (3,)
    np.testing.assert_allclose(back.astype(np.float64), w, rtol=0, atol=1e-14)


def test_exp_long_double_of_zero_is_the_identity() -> None:
    np.testing.assert_array_equal(exp_long_double(np.zeros(3)), np.eye(3))


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_an_exact_half_turn_gets_the_references_sign(axis: int) -> None:
    # diag with -1 off the axis: both +-pi e_axis are logarithms; the reference picks +.
    r = -np.eye(3)
    r[axis, axis] = 1.0
    got = log_long_double(r).astype(np.float64)
    np.testing.assert_array_equal(got, log_reference(r))
    assert got[axis] == np.pi


def test_a_matrix_far_from_orthogonal_is_refused_with_its_index() -> None:
    r = np.stack([np.eye(3)] * 3)
    r[2] *= 1 + 10 * LONG_DOUBLE_ORTHOGONALITY
    with pytest.raises(
        ValueError, match=r"R must be within 1e-06 of a rotation.* at index \(2,\)"
    ):
        log_long_double(r)
    # just inside the limit it is accepted, and its polar factor I gives omega = 0
    r[2] = np.eye(3) * (1 + LONG_DOUBLE_ORTHOGONALITY / 4)
    assert (log_long_double(r) == 0).all()


def test_a_reflection_is_refused() -> None:
    with pytest.raises(ValueError, match=r"det R = -1"):
        log_long_double(np.diag([1.0, 1.0, -1.0]))


@pytest.mark.parametrize(
    ("function", "arg", "message"),
    [
        (exp_long_double, [1.0, 2.0], r"omega must have shape \(\.\.\., 3\)"),
        (exp_long_double, [np.nan, 0.0, 0.0], "omega"),
        (log_long_double, np.eye(2), r"R must have shape \(\.\.\., 3, 3\)"),
    ],
)
def test_bad_input_is_refused_by_name(function: object, arg: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        function(arg)  # type: ignore[operator]
