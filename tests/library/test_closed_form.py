"""Tests of rodrigues.closed_form: exp and rotate, against identities, scipy and mpmath."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import scipy.linalg
from hypothesis import example, given
from scipy.spatial.transform import Rotation

from helpers import angle_regimes, float_vectors, unit_vectors
from rodrigues import exp, hat, rotate
from rodrigues.reference import exp_reference

EPS = float(np.finfo(np.float64).eps)

vectors, batches = float_vectors(20.0, max_dims=2, max_side=5)


def regimes() -> dict[str, np.ndarray]:
    """Rotation vectors in every regime of the issue, 60 of each (seeded)."""
    return angle_regimes(np.random.default_rng(20261214), 60, zeros=4)


def exp_error_eps(r: np.ndarray, w: np.ndarray) -> np.ndarray:
    """max_ij |R_ij - exact_ij| in eps (relative to |omega| beyond pi), against mpmath."""
    exact = exp_reference(w, as_mpmath=True)
    diff = np.abs(exact - r.astype(object)).astype(float).max(axis=(-2, -1))
    phi = np.linalg.norm(w, axis=-1)
    return diff / np.where(phi > np.pi, phi, 1.0) / EPS


@pytest.mark.parametrize("name", list(regimes()))
def test_exp_accuracy_against_mpmath(name: str) -> None:
    w = regimes()[name]
    batched = exp_error_eps(exp(w), w)
    single = exp_error_eps(np.array([exp(v) for v in w]), w)
    # What the docstring claims: 3 eps up to pi, 1.5 eps relative to |omega| beyond it (the
    # issue's target is 1.5 everywhere; the worst over 10^5 samples is 2.73 near pi, see
    # test_accuracy_screened.py, and these 60 samples see less).
    bound = 1.5 if name in ("beyond-pi", "large") else 3.0
    assert batched.max() <= bound, (name, batched.max())
    assert single.max() <= bound, (name, single.max())
    # One kernel for a vector alone and in a batch: the same bits.
    assert np.array_equal(np.array([exp(v) for v in w]), exp(w)), name


def test_exp_exactly_zero_is_identity() -> None:
    assert np.array_equal(exp([0.0, 0.0, 0.0]), np.eye(3))
    assert np.array_equal(exp(np.zeros((3, 3))), np.broadcast_to(np.eye(3), (3, 3, 3)))


@pytest.mark.parametrize("phi", [1e-300, 1e-200, 1e-160, 5e-324, 1e-20])
def test_exp_tiny_angles_keep_the_linear_term(phi: float) -> None:
    w = np.array([phi, -phi, 0.5 * phi])
    for r in (exp(w), exp(w[None])[0]):
        # off-diagonal entries are exactly -/+ omega_k (the quadratic term is far below them)
        assert r[1, 0] == w[2]
        assert r[0, 1] == -w[2]
        assert r[2, 1] == w[0]
        assert np.array_equal(np.diag(r), [1.0, 1.0, 1.0])


@given(vectors)
def test_exp_is_a_rotation_about_omega(w: np.ndarray) -> None:
    r = exp(w)
    assert np.allclose(r.T @ r, np.eye(3), rtol=0, atol=8 * EPS)
    assert math.isclose(np.linalg.det(r), 1.0, abs_tol=8 * EPS)
    phi = float(np.linalg.norm(w))
    scale = max(1.0, phi)
    # R omega = omega: the axis is fixed.
    assert np.allclose(r @ w, w, rtol=0, atol=8 * EPS * scale * max(phi, 1e-300))
    # tr R = 1 + 2 cos(phi)  (eq:trace)
    assert math.isclose(np.trace(r), 1.0 + 2.0 * math.cos(phi), abs_tol=8 * EPS * scale)
    # exp(-omega) = exp(omega)^T
    assert np.allclose(exp(-w), r.T, rtol=0, atol=4 * EPS * scale)


@given(batches)
def test_exp_batched_matches_single_and_scipy(w: np.ndarray) -> None:
    r = exp(w)
    assert r.shape == (*w.shape, 3)
    flat = w.reshape(-1, 3)
    singles = np.array([exp(v) for v in flat]).reshape(r.shape)
    # Identical bits, subnormal entries and intermediates included.
    assert np.array_equal(r, singles)
    scale = np.maximum(1.0, np.linalg.norm(w, axis=-1))[..., None, None]
    theirs = Rotation.from_rotvec(flat).as_matrix().reshape(r.shape)
    assert (np.abs(r - theirs) <= 8 * EPS * scale).all()


@given(vectors)
def test_exp_within_its_documented_bound(w: np.ndarray) -> None:
    # exp's docstring: "every entry is within 3 machine epsilons of the exact rotation of the
    # given omega up to phi = pi ... Beyond pi the error is within 1.5 eps phi". The exact
    # rotation from mpmath at 60 digits (exp_reference), not from another float64 method.
    phi = float(np.linalg.norm(w))
    bound = 3 * EPS if phi <= np.pi else max(3.0, 1.5 * phi) * EPS
    exact = exp_reference(w, as_mpmath=True)
    err = np.abs(exp(w).astype(object) - exact).astype(float).max()
    assert err <= bound, (phi, err / EPS)
    # scipy's expm agrees to its own accuracy (it loses about eps per squaring).
    assert np.allclose(exp(w), scipy.linalg.expm(hat(w)), rtol=0, atol=200 * EPS * phi**2 + EPS)


def test_exp_large_and_huge_norms_stay_rotations() -> None:
    rng = np.random.default_rng(3)
    for scale in (1e6, 1e100, 1e160, 1e200, 1e300):
        w = unit_vectors(rng, 5) * scale
        for r in (exp(w), np.array([exp(v) for v in w])):
            gram = np.swapaxes(r, -1, -2) @ r
            assert np.allclose(gram, np.eye(3), rtol=0, atol=8 * EPS)
            assert np.allclose(np.linalg.det(r), 1.0, rtol=0, atol=8 * EPS)
        # one kernel, whether alone or in a batch, the huge norms' path included
        assert np.array_equal(exp(w), [exp(v) for v in w])


def test_exp_single_is_batched_with_subnormal_components() -> None:
    # Components near 1e-308 beside a normal angle make Rodrigues' parameters and their
    # products subnormal, where two orders of the same operations would round differently
    # ([1.5, 2.2e-308, 2.2e-308] once came out one spacing apart). Magnitudes from 1e-323 to
    # 100.
    rng = np.random.default_rng(17)
    n = 20000
    w = 10.0 ** rng.uniform(-323.0, 2.0, size=(n, 3)) * rng.choice([-1.0, 1.0], size=(n, 3))
    w[np.arange(n), rng.integers(0, 3, n)] = rng.uniform(-4.0, 4.0, n)
    w[rng.random((n, 3)) < 0.1] = 0.0
    w[0] = [1.5, 2.2250738585072014e-308, 2.2250738585072014e-308]
    assert np.array_equal(exp(w), [exp(v) for v in w])
    # and the entries that are not exactly 0 or 1 are still correctly rounded to an eps
    # relative or a few subnormal spacings absolute
    exact = exp_reference(w[:200])
    sub = float(np.finfo(np.float64).smallest_subnormal)
    r = exp(w[:200])
    assert (np.abs(r - exact) <= np.maximum(3 * EPS * np.abs(exact), 4 * sub) + 3 * EPS).all()


def test_exp_row_beside_a_huge_row_gets_its_own_bits() -> None:
    # A row is redone with the scaled norm only if its own norm needs it: a vector with
    # components above 2^510 (norm below 2^511) gets the same bits in a batch that also holds
    # a norm of 1e300 as alone. (At such angles one ulp of the norm is 1e137 radians, so two
    # roundings of it give unrelated rotations.)
    rng = np.random.default_rng(19)
    for power in (510.3, 510.9, 511.0, 511.5, 600.0):
        w = rng.normal(size=(300, 3)) * 2.0**power
        w[0] = [1e300, 2e300, -1e299]
        assert np.array_equal(exp(w), [exp(v) for v in w]), power
        assert np.array_equal(exp(w[1:]), exp(w)[1:]), power


def test_exp_batch_spanning_blocks_with_tiny_and_huge_rows() -> None:
    # Rows of every kind (tiny angles, subnormals, zero, huge norms) inside a batch of several
    # blocks; each row is checked on its own.
    rng = np.random.default_rng(11)
    w = rng.normal(size=(20000, 3))
    special = {
        3: [0.0, 0.0, 0.0],
        7000: [5e-324, -5e-324, 0.0],
        7001: [1e-300, 2e-300, -1e-300],
        12345: [1e-160, 0.0, 3e-160],
        19999: [1e200, -2e200, 5e199],
    }
    for i, v in special.items():
        w[i] = v
    r = exp(w)
    assert np.array_equal(r, [exp(v) for v in w])
    for i in (3, 7000, 7001, 12345):
        # correctly rounded, to one unit of the smallest subnormal (5e-324)
        assert np.abs(r[i] - exp_reference(w[i])).max() <= 5e-324, i
        assert np.array_equal(np.diag(r[i]), [1.0, 1.0, 1.0])
    gram = r[19999].T @ r[19999]
    assert np.allclose(gram, np.eye(3), rtol=0, atol=8 * EPS)
    exact = exp_reference(w[:50], as_mpmath=True)
    diff = np.abs(exact - r[:50].astype(object)).astype(float)
    assert diff.max() <= 1.5 * EPS * max(1.0, float(np.linalg.norm(w[:50], axis=-1).max()))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_exp_non_finite_deep_in_a_batch_is_refused(bad: float, dtype: type) -> None:
    # The batched kernel detects non-finite input itself (its norm is NaN or infinite).
    w = np.ones((15000, 3), dtype=dtype)
    w[13001, 2] = bad
    text = "nan" if np.isnan(bad) else "-?inf"
    with pytest.raises(
        ValueError, match=rf"omega must be finite; got {text} at index \(13001, 2\)"
    ):
        exp(w)
    with pytest.raises(ValueError, match=r"omega must be finite"):
        exp(w[13001])


def test_exp_norm_overflow_is_refused() -> None:
    w = np.array([1.5e308, 1.5e308, 0.0])
    with pytest.raises(ValueError, match=r"omega's norm overflows float64"):
        exp(w)
    with pytest.raises(ValueError, match=r"omega's norm overflows float64 at index \(1,\)"):
        exp(np.stack([np.zeros(3), w]))


def test_exp_float32_is_rounded_once() -> None:
    rng = np.random.default_rng(4)
    w = rng.normal(size=(50, 3)).astype(np.float32)
    r = exp(w)
    assert r.dtype == np.float32
    r64 = exp(w.astype(np.float64))
    assert np.array_equal(r, r64.astype(np.float32))
    assert exp(w[0]).dtype == np.float32
    assert exp([1, 2, 3]).dtype == np.float64


def test_exp_of_list_and_leading_shapes() -> None:
    w = [[0.1, 0.2, 0.3], [0.0, 0.0, 1.0]]
    assert np.allclose(exp(w)[1], exp(np.array([0.0, 0.0, 1.0])), rtol=0, atol=0)
    assert exp(np.zeros((2, 0, 3))).shape == (2, 0, 3, 3)
    assert exp(np.zeros((7, 1, 4, 3))).shape == (7, 1, 4, 3, 3)


BAD = [
    (np.zeros((4, 2)), ValueError, r"omega must have shape \(\.\.\., 3\); got shape \(4, 2\)"),
    ([1.0, np.nan, 0.0], ValueError, r"omega must be finite; got nan at index \(1,\)"),
    (np.array([[0.0, 0.0, 0.0], [np.inf, 0, 0]]), ValueError, r"omega must be finite; got inf"),
    (np.ones(3, complex), TypeError, r"omega must be real; got complex"),
    (np.ones(3, bool), TypeError, r"omega must be numeric; got boolean"),
    (np.array([1, None, 2], dtype=object), TypeError, r"omega must be an array of real"),
    ([[1.0, 2.0, 3.0], [1.0]], TypeError, r"omega must be an array of real numbers; got a ragged"),
    ("abc", TypeError, r"omega must be an array of real numbers"),
]


@pytest.mark.parametrize(("bad", "error", "text"), BAD)
def test_exp_bad_input(bad: object, error: type[Exception], text: str) -> None:
    with pytest.raises(error, match=text):
        exp(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(("bad", "error", "text"), BAD)
def test_rotate_bad_input_names_the_argument(
    bad: object, error: type[Exception], text: str
) -> None:
    with pytest.raises(error, match=text):
        rotate(bad, [1.0, 0.0, 0.0])  # type: ignore[arg-type]
    with pytest.raises(error, match=text.replace("omega", "v")):
        rotate([1.0, 0.0, 0.0], bad)  # type: ignore[arg-type]


def test_rotate_shapes_that_do_not_broadcast() -> None:
    with pytest.raises(ValueError, match=r"leading shapes of omega \(2, 3\) and v \(4, 3\)"):
        rotate(np.zeros((2, 3)), np.zeros((4, 3)))


@given(batches, vectors)
@example(np.array([[0.0, 1.0, 1.0]]), np.full(3, 2.22507386e-313))  # subnormal v, found once
def test_rotate_equals_matrix_times_vector(w: np.ndarray, v: np.ndarray) -> None:
    got = rotate(w, v)
    assert got.shape == w.shape
    expected = exp(w) @ v
    scale = np.maximum(1.0, np.linalg.norm(w, axis=-1))[..., None]
    assert (np.abs(got - expected) <= 8 * EPS * scale * (np.abs(v).max() + 1e-300)).all()
    # lengths are preserved (compared after scaling by max |v|: np.linalg.norm squares the
    # components, which underflow for |v| below about 1e-154)
    k = 1.0 / max(float(np.abs(v).max()), 1e-300)
    # subnormal components carry an absolute rounding error of half their spacing, 2^-1075,
    # which no relative tolerance covers (v ~ 1e-313 has only ~12 significant digits)
    tiny = 4 * k * float(np.finfo(np.float64).smallest_subnormal)
    assert np.allclose(
        np.linalg.norm(got * k, axis=-1), np.linalg.norm(v * k), rtol=8 * EPS * 20, atol=tiny
    )


def test_rotate_broadcasts_both_ways() -> None:
    rng = np.random.default_rng(5)
    w = rng.normal(size=(4, 1, 3))
    v = rng.normal(size=(5, 3))
    got = rotate(w, v)
    assert got.shape == (4, 5, 3)
    expected = np.einsum("aij,bj->abi", exp(w[:, 0]), v)
    assert np.allclose(got, expected, rtol=0, atol=16 * EPS)
    assert rotate(w[0, 0], v).shape == (5, 3)
    assert rotate(w[:, 0], v[0]).shape == (4, 3)


def test_rotate_against_the_vector_form_in_high_precision() -> None:
    """v cos + (n x v) sin + n (n.v)(1 - cos) (eq:rodrigues-vector), with mpmath."""
    import mpmath

    rng = np.random.default_rng(6)
    for w in [*regimes().values()]:
        v = rng.normal(size=w.shape)
        got = rotate(w, v)
        exact = exp_reference(w, as_mpmath=True)
        for k in range(len(w)):
            ref = [
                mpmath.fsum(exact[k, i, j] * float(v[k, j]) for j in range(3)) for i in range(3)
            ]
            err = max(abs(float(got[k, i]) - ref[i]) for i in range(3))
            scale = max(1.0, float(np.linalg.norm(w[k]))) * float(np.linalg.norm(v[k]))
            assert err <= 4 * EPS * scale


def test_rotate_tiny_angle_and_axis_parallel_vector() -> None:
    w = np.array([1e-300, 0.0, 0.0])
    assert np.array_equal(rotate(w, [0.0, 1.0, 0.0]), [0.0, 1.0, 1e-300])
    n = np.array([0.0, 0.6, 0.8])
    assert np.allclose(rotate(2.0 * n, 3.0 * n), 3.0 * n, rtol=0, atol=4 * EPS)


def test_rotate_dtypes() -> None:
    w32 = np.array([0.1, 0.2, 0.3], np.float32)
    assert rotate(w32, w32).dtype == np.float32
    assert rotate(w32, [1.0, 0.0, 0.0]).dtype == np.float64
    assert rotate([0, 0, 1], [1, 0, 0]).dtype == np.float64


def test_rotate_norm_overflow_is_refused() -> None:
    with pytest.raises(ValueError, match=r"omega's norm overflows float64"):
        rotate([1.5e308, 1.5e308, 0.0], [1.0, 0.0, 0.0])


def test_rotate_dtype_is_float64_unless_both_are_float32() -> None:
    # rotate's docstring: float64 (float32 when both inputs are float32), either way round.
    w32, v32 = np.array([0.1, 0.2, 0.3], np.float32), np.array([1.0, 0.0, 0.0], np.float32)
    assert rotate(w32.astype(np.float64), v32).dtype == np.float64
    assert rotate(w32, v32.astype(np.float64)).dtype == np.float64
    assert rotate(w32, v32).dtype == np.float32


def test_rotate_shapes_that_do_not_broadcast_say_what_to_pass() -> None:
    msg = (
        "the leading shapes of omega (2, 3) and v (4, 3) do not broadcast against each other "
        "((2,) against (4,)); pass one rotation for many vectors, many for one, or as many of "
        "each"
    )
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        rotate(np.zeros((2, 3)), np.zeros((4, 3)))


def test_exp_and_rotate_in_a_fresh_thread_give_the_same_bits() -> None:
    # The kernels keep their scratch per thread: a thread's first call has none yet.
    import threading

    w = np.array([[0.3, -1.2, 2.0], [1e-9, 0.0, 2e-9], [0.0, 0.0, np.pi]])
    v = np.array([1.0, 2.0, -0.5])
    here = (exp(w), rotate(w, v), exp(w[0]))
    there: list[tuple[np.ndarray, ...]] = []
    thread = threading.Thread(target=lambda: there.append((exp(w), rotate(w, v), exp(w[0]))))
    thread.start()
    thread.join()
    assert len(there) == 1
    for a, b in zip(here, there[0], strict=True):
        np.testing.assert_array_equal(a, b)
