"""Tests of rodrigues.inverse: log and project_to_rotation."""

from __future__ import annotations

import math
import re
from collections.abc import Callable

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.spatial.transform import Rotation

from helpers import angle_regimes, float_vectors, unit_vectors
from rodrigues import exp, hat, log, project_to_rotation
from rodrigues.reference import exp_reference, log_reference

EPS = float(np.finfo(np.float64).eps)

vectors = float_vectors(2.0, max_dims=1, max_side=1)[0]


def regimes() -> dict[str, np.ndarray]:
    """Rotation vectors (|omega| <= pi) in every regime of the issue, 60 of each (seeded)."""
    regimes = angle_regimes(np.random.default_rng(20261215), 60, zeros=2)
    return {name: w for name, w in regimes.items() if name not in ("beyond-pi", "large")}


# The target is 1.0 eps everywhere. log evaluates in numpy's longdouble: with the x87
# 80-bit format (64-bit significand, x86-64 Linux, where this project's CI runs) the worst
# cases over 10^5 samples per regime (scripts/rodrigues_site/bench/accuracy.py) are 0.63 at
# small angles, 0.58 at moderate ones, and 0.41 near pi and at the float nearest pi; the
# bounds keep a little room. Where longdouble is only float64 the same formulas reach 2.0
# (see below).
EXTENDED = np.finfo(np.longdouble).nmant >= 63
LOG_BOUND_EPS = {
    "zero": 0.0,
    "tiny": 1.0 if not EXTENDED else 0.7,
    "small": 1.1 if not EXTENDED else 0.7,
    "moderate": 1.6 if not EXTENDED else 0.7,
    "near-pi": 1.0 if not EXTENDED else 0.7,
    "pi": 1.0 if not EXTENDED else 0.7,
}


def log_error_eps(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """max_i |omega_i - exact_i| / max(|exact|, tiny) in eps, exact = log of the float R."""
    exact = log_reference(r, as_mpmath=True)
    diff = np.abs(exact - w.astype(object)).astype(float).max(axis=-1)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    return diff / np.maximum(norm, 1e-300) / EPS


@pytest.mark.parametrize("name", list(regimes()))
def test_log_accuracy_against_mpmath(name: str) -> None:
    r = exp_reference(regimes()[name])  # correctly rounded rotations: what log is given
    batched = log_error_eps(log(r), r)
    single = log_error_eps(np.array([log(m) for m in r]), r)
    assert batched.max() <= LOG_BOUND_EPS[name], (name, batched.max())
    assert single.max() <= LOG_BOUND_EPS[name], (name, single.max())
    # one kernel for a matrix alone and in a batch: the same bits
    assert np.array_equal(np.array([log(m) for m in r]).reshape(-1, 3), log(r)), name


# The float64 path's worst cases over 10^5 samples per regime are 1.4 (small), 2.0 (moderate)
# and 1.3 (near pi), as log's docstring says; these 60 samples reach less.
FLOAT64_LOG_BOUND_EPS = {
    "zero": 0.0,
    "tiny": 1.0,
    "small": 1.1,
    "moderate": 1.6,
    "near-pi": 1.0,
    "pi": 1.0,
}


@pytest.mark.parametrize("name", list(regimes()))
def test_log_where_longdouble_is_float64(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    # The code path of platforms whose long double is float64 (MSVC, Apple arm64), forced here:
    # the same formulas in float64, with the trace summed as 2 + sum(R_ii - 1).
    from rodrigues import inverse

    monkeypatch.setattr(inverse, "_WIDE", np.float64)
    monkeypatch.setattr(inverse, "_WIDE_IS_WIDER", False)
    r = exp_reference(regimes()[name])
    batched = log(r)
    single = np.array([log(m) for m in r]).reshape(-1, 3)
    assert log_error_eps(batched, r).max() <= FLOAT64_LOG_BOUND_EPS[name], name
    assert np.array_equal(single, batched), name


@pytest.mark.parametrize("name", list(regimes()))
def test_exp_of_log_round_trip(name: str) -> None:
    r = exp(regimes()[name])
    back = exp(log(r))
    # The target is 2 eps; log's docstring claims 5, the worst measured being 3.5 over
    # scripts/rodrigues_site/bench/accuracy.py's 10^5 samples per regime and 4.5 over
    # 2 x 10^5 in [3.0, 3.1] (test_accuracy_screened.py checks 20000 per regime). It cannot be
    # exact: R = exp(w) is itself up to 2.7 eps from a rotation, and near pi the components
    # of omega lie in [2, 4), where float64's spacing is 2 eps; correctly rounded log and exp
    # give 2.0 on the same matrices.
    assert np.abs(back - r).max() <= 5 * EPS


@given(vectors)
def test_log_of_exp_is_identity_below_pi(w: np.ndarray) -> None:
    phi = float(np.linalg.norm(w))
    if phi >= math.pi - 1e-6:
        w = w * ((math.pi - 1e-6) / phi)
        phi = math.pi - 1e-6
    got = log(exp(w))
    # The conditioning of log grows like 1/(pi - phi) near pi; bounded here by the clamp.
    assert np.abs(got - w).max() <= 8 * EPS * max(phi, 1e-300) + 4 * EPS * phi / (math.pi - phi)


@given(hnp.arrays(np.float64, (4, 3), elements=st.floats(-10.0, 10.0)))
def test_log_batched_matches_scipy(w: np.ndarray) -> None:
    r = exp(w)
    ours = log(r)
    theirs = Rotation.from_matrix(r).as_rotvec()
    phi = np.linalg.norm(ours, axis=-1)
    assert (phi <= math.pi).all()
    ok = phi < math.pi - 1e-6  # at pi the sign is a convention, which scipy need not share
    assert np.allclose(ours[ok], theirs[ok], rtol=0, atol=1e-12)
    assert np.allclose(exp(ours), r, rtol=0, atol=8 * EPS)


def test_log_matches_scipy_logm() -> None:
    rng = np.random.default_rng(7)
    for w in unit_vectors(rng, 10) * rng.uniform(0.1, 3.0, 10)[:, None]:
        k = scipy.linalg.logm(exp(w))
        assert np.allclose(log(exp(w)), [k[2, 1], k[0, 2], k[1, 0]], rtol=0, atol=1e-12)


def test_log_of_identity_is_zero() -> None:
    assert np.array_equal(log(np.eye(3)), [0.0, 0.0, 0.0])
    assert np.array_equal(log(np.broadcast_to(np.eye(3), (2, 3, 3))), np.zeros((2, 3)))


def test_log_tiny_angles_are_exact() -> None:
    for phi in (1e-300, 1e-200, 1e-160, 1e-20):
        w = np.array([phi, -2 * phi, 0.5 * phi])
        r = np.eye(3) + np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        assert np.array_equal(log(r), w)
        assert np.array_equal(log(r[None])[0], w)


def test_log_at_exactly_pi_convention() -> None:
    # Half turns whose matrices are symmetric: +pi n with the largest component of n positive.
    for n in (np.array([0.0, 0.0, 1.0]), np.array([0.6, -0.8, 0.0]), np.array([0.0, -1.0, 0.0])):
        r = 2.0 * np.outer(n, n) - np.eye(3)
        expected = math.pi * n * np.sign(n[np.argmax(np.abs(n))])
        assert np.allclose(log(r), expected, rtol=0, atol=4 * EPS)
        assert np.allclose(log(r[None])[0], expected, rtol=0, atol=4 * EPS)


def test_log_near_pi_takes_the_sign_from_the_skew_part() -> None:
    rng = np.random.default_rng(8)
    for n in unit_vectors(rng, 20):
        for delta in (1e-6, 1e-9, 1e-12):
            w = (math.pi - delta) * n
            got = log(exp(w))
            # A wrong sign is off by 2 pi. Right, the error is exp's (3 eps entrywise, its
            # docstring) plus log's (under 1 eps), in components near pi where one ulp is
            # 2 eps: 8 eps (measured: 4 over 2000 axes).
            assert np.abs(got - w).max() <= 8 * EPS


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_log_default_atol_is_sqrt_eps(dtype: type) -> None:
    # log's docstring: by default atol = sqrt(eps) of R's dtype on max |(R^T R - I)_ij|. A
    # rotation stretched along one axis by 1 + t has (R^T R - I)_00 = 2t + t^2: accepted at
    # 0.9 sqrt(eps), refused at 1.1 sqrt(eps), whatever the message says.
    tol = math.sqrt(float(np.finfo(dtype).eps))
    r = exp([0.3, -0.2, 0.9])
    for factor, accepted in ((0.9, True), (1.1, False)):
        t = factor * tol / 2
        m = (r @ np.diag([1.0 + t, 1.0, 1.0])).astype(dtype)
        gram = np.abs(m.astype(np.float64).T @ m.astype(np.float64) - np.eye(3)).max()
        assert bool(gram <= tol) is accepted, (factor, gram / tol)
        if accepted:
            assert np.allclose(log(m), [0.3, -0.2, 0.9], rtol=0, atol=2 * tol)
        else:
            with pytest.raises(ValueError, match=r"\bR\b"):
                log(m)


def test_log_float32() -> None:
    w = np.array([0.1, -0.4, 0.2])
    r32 = exp(w).astype(np.float32)
    got = log(r32)
    assert got.dtype == np.float32
    assert np.allclose(got, w, rtol=0, atol=4e-7)
    noisy = r32 + np.float32(1e-5)  # within float32's default sqrt(eps32) = 3.5e-4
    log(noisy)
    with pytest.raises(ValueError, match=r"max \|R\^T R - I\|"):
        log(exp(w) + 1e-5)  # not within float64's default sqrt(eps) = 1.5e-8


def test_log_refuses_reflections() -> None:
    with pytest.raises(ValueError, match=r"R must be a rotation \(det R = \+1\); got det R = -1"):
        log(np.diag([1.0, 1.0, -1.0]))
    batch = np.stack([np.eye(3), -np.eye(3)])
    with pytest.raises(ValueError, match=r"got det R = -1 at index \(1,\)"):
        log(batch)


def test_log_refuses_non_orthogonal_and_says_how_far() -> None:
    with pytest.raises(ValueError, match=r"max \|R\^T R - I\| = 3 exceeds atol = 1.49e-08"):
        log(2.0 * np.eye(3))
    batch = np.stack([np.eye(3)] * 3).reshape(3, 1, 3, 3).copy()
    batch[2, 0, 0, 1] = 1e-3
    with pytest.raises(ValueError, match=r"max \|R\^T R - I\| = 0.001 .* at index \(2, 0\)"):
        log(batch)


@pytest.mark.parametrize("n", [1, 5, 100, 3000])
def test_log_refuses_matrices_shrunk_from_a_rotation(n: int) -> None:
    # 0.999 R has R^T R - I = -0.001998 I: every entry of the difference at most 0 (and det
    # 0.997 > 0). The check bounds |R^T R - I|, so a deviation of either sign is refused;
    # alone, and in batches of small and large blocks, wherever in the batch it stands.
    w = np.random.default_rng(n).normal(size=(n, 3))
    r = exp(w)
    bad = n // 2
    r[bad] *= 0.999
    where = rf" at index \({bad},\)" if n > 1 else ""
    with pytest.raises(ValueError, match=rf"max \|R\^T R - I\| = 0.002 exceeds .*{where}"):
        log(r[0] if n == 1 else r)


def test_log_atol() -> None:
    r = exp([0.3, 0.2, 0.1])
    spoiled = r + 1e-6
    with pytest.raises(ValueError, match=r"exceeds atol"):
        log(spoiled)
    assert np.allclose(log(spoiled, atol=1e-4), [0.3, 0.2, 0.1], rtol=0, atol=1e-5)
    with pytest.raises(ValueError, match=r"exceeds atol = 1e-20"):
        log(np.diag([1.0, 1.0, 1.0 + 2 * EPS]), atol=1e-20)
    with pytest.raises(ValueError, match=r"atol must be a finite non-negative number"):
        log(r, atol=math.inf)


BAD = [
    (np.zeros((3, 2)), ValueError, r"must have shape \(\.\.\., 3, 3\); got shape \(3, 2\)"),
    (np.zeros(9), ValueError, r"must have shape \(\.\.\., 3, 3\); got shape \(9,\)"),
    (np.full((3, 3), np.nan), ValueError, r"must be finite; got nan at index \(0, 0\)"),
    (np.full((3, 3), np.inf), ValueError, r"must be finite; got inf"),
    (np.eye(3, dtype=complex), TypeError, r"must be real; got complex"),
    (np.eye(3, dtype=bool), TypeError, r"must be numeric; got boolean"),
    (np.eye(3).astype(object), TypeError, r"must be an array of real numbers"),
    (
        [[1.0, 0.0, 0.0], [0.0, 1.0], [0.0, 0.0, 1.0]],
        TypeError,
        r"must be an array of real .* ragged",
    ),
]


@pytest.mark.parametrize(("bad", "error", "text"), BAD)
def test_log_bad_input(bad: object, error: type[Exception], text: str) -> None:
    with pytest.raises(error, match="R " + text):
        log(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(("bad", "error", "text"), BAD)
def test_project_bad_input(bad: object, error: type[Exception], text: str) -> None:
    with pytest.raises(error, match="M " + text):
        project_to_rotation(bad)  # type: ignore[arg-type]


def test_project_refuses_rank_deficient() -> None:
    with pytest.raises(ValueError, match=r"M must have a unique nearest rotation .* not unique"):
        project_to_rotation(np.diag([1.0, 0.0, 0.0]))


@given(hnp.arrays(np.float64, (3,), elements=st.floats(-3.0, 3.0)), st.floats(1e-12, 1e-3))
def test_project_is_a_rotation_near_the_input(w: np.ndarray, size: float) -> None:
    rng = np.random.default_rng(int(abs(w).sum() * 1e6) % 2**32)
    r = exp(w)
    m = r + size * rng.normal(size=(3, 3))
    q = project_to_rotation(m)
    assert np.allclose(q.T @ q, np.eye(3), rtol=0, atol=8 * EPS)
    assert math.isclose(np.linalg.det(q), 1.0, abs_tol=8 * EPS)
    assert np.abs(q - r).max() <= 6 * size
    # it is the polar factor (scipy) and no farther from M than the original rotation
    u, _ = scipy.linalg.polar(m)
    assert np.allclose(q, u, rtol=0, atol=1e-13)
    assert np.linalg.norm(m - q) <= np.linalg.norm(m - r) * (1 + 1e-12)


def test_project_fixes_the_determinant_and_batches() -> None:
    rng = np.random.default_rng(9)
    m = rng.normal(size=(5, 2, 3, 3))
    q = project_to_rotation(m)
    assert q.shape == m.shape
    assert np.allclose(np.swapaxes(q, -1, -2) @ q, np.eye(3), rtol=0, atol=8 * EPS)
    assert np.allclose(np.linalg.det(q), 1.0, rtol=0, atol=8 * EPS)
    # a reflection is mapped to a rotation, and rotations are left alone
    flip = project_to_rotation(np.diag([3.0, 2.0, -1.0]))
    assert np.allclose(np.linalg.det(flip), 1.0)
    r = exp([0.5, -0.2, 1.0])
    assert np.abs(project_to_rotation(r) - r).max() <= 4 * EPS
    assert project_to_rotation(r.astype(np.float32)).dtype == np.float32


def test_project_then_log() -> None:
    r = exp([1.0, 2.0, 0.5])
    spoiled = r + 1e-7 * np.arange(9.0).reshape(3, 3)
    w = log(project_to_rotation(spoiled))
    assert np.allclose(w, [1.0, 2.0, 0.5], rtol=0, atol=1e-6)


def uneven_near_pi() -> np.ndarray:
    """Rotation vectors with cos(phi) < -1/2 about axes whose components differ by orders of
    magnitude, each component in turn the largest: only the column of the largest diagonal
    entry of the symmetric part gives such an axis to rounding."""
    base = [(1.0, 1e-3, 1e-7), (1.0, 0.5, 1e-9), (1.0, -1e-5, 0.3)]
    axes = []
    for b in base:
        for shift in range(3):
            n = np.roll(np.array(b), shift)
            axes.append(n / np.linalg.norm(n))
    angles = [2.2, 3.0, np.pi - 1e-6, np.pi - 1e-12, np.nextafter(np.pi, 0.0)]
    return np.array([phi * n for n in axes for phi in angles])


@pytest.mark.parametrize("wide", [True, False], ids=["longdouble", "float64"])
def test_log_near_pi_takes_the_axis_from_the_largest_diagonal(
    wide: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The second test of this behaviour besides test_accuracy_screened.py (which needs an
    # 80-bit long double): 45 matrices against mpmath, in both of log's code paths. The bound
    # is the near-pi one above (0.7 eps with an 80-bit long double; where long double is
    # float64, log's docstring quotes 1.3 eps measured near pi, so 1.3 here).
    from rodrigues import inverse

    if not wide:
        monkeypatch.setattr(inverse, "_WIDE", np.float64)
        monkeypatch.setattr(inverse, "_WIDE_IS_WIDER", False)
    bound = LOG_BOUND_EPS["near-pi"] if wide and EXTENDED else 1.3
    r = exp_reference(uneven_near_pi())
    batched = log(r)
    single = np.array([log(m) for m in r])
    assert log_error_eps(batched, r).max() <= bound
    assert np.array_equal(single, batched)


def test_project_accepts_rank_two() -> None:
    # Rank 2 is documented as accepted (the nearest rotation is then still unique): a rotation
    # with one direction flattened, and a matrix with two columns only.
    r = exp_reference(np.array([0.4, -1.1, 0.7]))
    for m in (
        r @ np.diag([1.0, 1.0, 0.0]),
        np.diag([3.0, 2.0, 0.0]),
        r @ np.diag([2.0, 0.0, 1.0]),
    ):
        q = project_to_rotation(m)
        u, s, vt = np.linalg.svd(m)
        assert s[2] <= 1e-15 * s[0]
        best = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
        assert np.allclose(q, best, rtol=0, atol=16 * EPS)
        assert np.allclose(q.T @ q, np.eye(3), rtol=0, atol=8 * EPS)
        assert math.isclose(np.linalg.det(q), 1.0, abs_tol=8 * EPS)
    assert np.array_equal(project_to_rotation(np.diag([3.0, 2.0, 0.0])), np.eye(3))


def test_log_near_pi_takes_its_sign_from_the_nearest_rotation() -> None:
    # Within ~1e-16 of a half turn the skew part of R, 2 sin(phi) n, is as small as the
    # rounding of R itself; matrices spoiled by up to one unit in the last place of each
    # entry put the float skew part's sign in doubt, and log must take it from the rotation
    # nearest to R (log's docstring), as the 60-digit reference does (polar factor, then log).
    from rodrigues import _guarantees

    rng = np.random.default_rng(20261217)
    n = rng.normal(size=(1000, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    w = (np.pi - 10.0 ** rng.uniform(-17, -15, len(n)))[:, None] * n
    r = exp_reference(w)
    r = r + rng.integers(-1, 2, size=r.shape) * np.spacing(np.abs(r))
    exact = log_reference(r, as_mpmath=True)
    norm = np.sqrt((exact * exact).sum(axis=-1).astype(float))
    error = np.abs(exact - log(r).astype(object)).astype(float).max(axis=-1) / norm / EPS
    # A wrong sign errs by 2 |omega|: the bound is far below that.
    assert error.max() <= _guarantees.LOG_EPS, error.max()


def _half_turns_with_tiny_entries(rng: np.random.Generator, count: int) -> np.ndarray:
    # A half turn about n = (n0, 0, n2) has exact zeros at (0, 1), (1, 0), (1, 2) and (2, 1).
    # Entries of 1e-22 to 1e-18 put there (a skew part across n, a symmetric part) and one
    # along n of 1e-42 to 1e-34 leave the nearest rotation within about 1e-34 of a half turn,
    # turned one way or the other by products of those entries with the rounding of the
    # others: far below what double-double arithmetic resolves (1e-29).
    out = np.empty((count, 3, 3))
    for r in out:
        n = np.array([rng.uniform(0.3, 1.0), 0.0, rng.uniform(-1.0, 1.0)])
        n /= np.linalg.norm(n)
        across = np.array([n[2], 0.0, -n[0]])
        size = rng.choice([-1.0, 1.0], 4) * 10.0 ** rng.uniform(-22, -18, 4)
        along = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-42, -34)
        skew = size[0] * hat(across) + along * hat(n)
        r[...] = 2.0 * np.outer(n, n) - np.eye(3)
        r[0, 1], r[1, 0] = skew[0, 1] + size[1], skew[1, 0] + size[1]
        r[1, 2], r[2, 1] = skew[1, 2] + size[2], skew[2, 1] + size[2]
    return out


def test_log_takes_the_sign_of_a_nearest_rotation_within_1e_30_of_a_half_turn() -> None:
    # There the sign of n . a, a the nearest rotation's skew part, is decided by the exact
    # rational computation (log's docstring: the sign is that of the rotation nearest to R).
    from rodrigues import _guarantees

    r = _half_turns_with_tiny_entries(np.random.default_rng(20261218), 40)
    exact = log_reference(r, dps=80)
    error = np.abs(log(r) - exact).max(axis=-1) / np.linalg.norm(exact, axis=-1) / EPS
    # A wrong sign errs by 2 |omega|: the bound is far below that.
    assert error.max() <= _guarantees.LOG_EPS, error.max()
    # Both ways round about n = (n0, 0, n2) occur.
    turn = np.sign(exact[:, 0])
    assert (turn > 0).any()
    assert (turn < 0).any()


def test_log_takes_the_sign_of_the_nearest_rotation_of_a_matrix_off_orthogonal() -> None:
    # R = Q (I + S), S symmetric of 1e-11 to 1e-9: Q = exp((pi - d) n) is R's polar factor,
    # the rotation nearest to R (to the rounding of the product), d of 1e-14 to 1e-9 either
    # way, and one component of n tiny (so that R has a small entry). R's own skew part is
    # within max |R^T R - I| of zero, so the sign comes from the first-order correction.
    rng = np.random.default_rng(20261219)
    r = np.empty((40, 3, 3))
    for m in r:
        n = rng.normal(size=3)
        n[rng.integers(3)] = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-12, -5)
        n /= np.linalg.norm(n)
        d = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-14, -9)
        s = rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-11, -9)
        m[...] = exp_reference((np.pi - d) * n) @ (np.eye(3) + (s + s.T) / 2)
    off = np.abs(np.swapaxes(r, -1, -2) @ r - np.eye(3)).max(axis=(-2, -1))
    exact = log_reference(r, dps=60)
    # log promises nothing finer for a matrix this far from orthogonal: its axis, read from
    # R's symmetric part, is off Q's by up to about max |E| (0.98 max |E| on 240 such
    # matrices). A wrong sign would move the largest component by 2 |omega_k| > 3.6.
    assert (np.abs(log(r) - exact).max(axis=-1) <= 2.0 * off).all()


def test_log_of_a_half_turn_with_a_skew_part_that_is_not_its_own() -> None:
    # R = Q + e [e_y]x with Q = diag(1, -1, -1), the half turn about e_x: R = Q (I + e Q[e_y]x)
    # with Q [e_y]x symmetric, so Q is R's polar factor, the rotation nearest to R, and R's
    # skew part 2 e e_y belongs to no rotation near it. Its logarithm is +-pi e_x; n . a = 0
    # exactly, and log's convention for a zero product is the positive largest component.
    e = 2.0**-60
    r = np.diag([1.0, -1.0, -1.0])
    r[0, 2], r[2, 0] = e, -e
    np.testing.assert_array_equal(log(r), [np.pi, 0.0, 0.0])
    np.testing.assert_array_equal(log(np.stack([r, r.T])), [[np.pi, 0.0, 0.0]] * 2)


def test_project_to_rotation_at_extreme_scales() -> None:
    # The nearest rotation does not depend on a positive scale, and the power-of-two scaling
    # is exact: huge and tiny multiples give the same bits as the matrix itself.
    m = exp(np.array([0.3, -1.2, 2.0])) + 1e-7 * np.arange(9.0).reshape(3, 3)
    q = project_to_rotation(m)
    for k in (1000, -1000):  # 2^-1000 M is still normal: the scaling is exact
        np.testing.assert_array_equal(project_to_rotation(np.ldexp(m, k)), q)
    # scipy's polar decomposition M = U P: U is the orthogonal matrix nearest to M.
    np.testing.assert_allclose(q, scipy.linalg.polar(m)[0], rtol=0, atol=4 * EPS)


@pytest.mark.parametrize(
    ("function", "batch", "at", "value", "msg"),
    [
        pytest.param(
            project_to_rotation,
            (2, 2),
            (1, 0),
            np.diag([np.pi / 4, 0.0, 0.0]),  # in [1/2, 1): no scaling before the SVD
            "M must have a unique nearest rotation (sigma_2 + sign(det M) sigma_3 > 0 for its "
            "singular values sigma_1 >= sigma_2 >= sigma_3); got singular values "
            "[0.785 0.    0.   ] and det M of sign + at index (1, 0): the nearest rotation is "
            "not unique",
            id="project-rank-deficient-naming-where",
        ),
        pytest.param(
            log,
            (3,),
            (2, 0, 1),
            # R = I + 1e-3 E_01: R^T R - I = 1e-3 (E_01 + E_10) + 1e-6 E_11, largest entry
            # 1e-3; the default atol is sqrt(eps) = 1.49e-8.
            1e-3,
            "R must be a rotation matrix (orthogonal, R^T R = I): max |R^T R - I| = 0.001 "
            "exceeds atol = 1.49e-08 at index (2,); for a matrix that is a rotation only "
            "approximately (rounded or measured entries), call project_to_rotation(R) first, "
            "or pass a larger atol",
            id="log-not-orthogonal-saying-what-to-do",
        ),
    ],
)
def test_refusal_names_the_matrix_and_what_is_wrong(
    function: Callable[[np.ndarray], np.ndarray],
    batch: tuple[int, ...],
    at: tuple[int, ...],
    value: object,
    msg: str,
) -> None:
    # A batch of identities with one entry (or matrix) at ``at`` set to ``value``.
    m = np.broadcast_to(np.eye(3), (*batch, 3, 3)).copy()
    m[at] = value
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        function(m)


def test_project_to_rotation_reports_the_singular_values_of_the_given_matrix() -> None:
    # The SVD runs on M scaled by a power of two; the message gives M's own singular values.
    for scale in (8.0, 2.0**600, 2.0**-600):
        with pytest.raises(ValueError, match="a unique nearest rotation") as caught:
            project_to_rotation(np.diag([scale, 0.0, 0.0]))
        shown = caught.value.args[0].split("singular values [")[1].split("]")[0].split()
        assert float(shown[0]) == pytest.approx(scale, rel=1e-3)
