"""log near a half turn: the sign of the axis without the exact fallback, and right.

Near $\\phi = \\pi$ the axis comes from the symmetric part of R, and its sign from the skew
part of the rotation nearest to R. These tests hold that the matrices the bench times (a few
units off a half turn, as scipy and rounding make them) never reach the exact rational sign
test, and that the sign is right on matrices whose nearest rotation is known by construction:
$R = Q H$ with $H$ symmetric positive definite has the orthogonal polar factor $Q$, the nearest
rotation, whatever the size of $H - I$ (here up to $10^{-7}$, under a loosened ``atol``).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rodrigues import _half_turn as half_turn
from rodrigues import exp, inverse, log
from rodrigues.reference import exp_reference, log_reference
from rodrigues_site.bench.kernels import plain_exp
from rodrigues_site.bench.samples import near_half_turns

EPS = float(np.finfo(np.float64).eps)


def no_exact_fallback(*args: Any) -> float:
    raise AssertionError("the exact rational sign test was reached")


@pytest.mark.parametrize("case", sorted(near_half_turns(1)))
def test_the_bench_classes_never_reach_the_exact_fallback(
    case: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    r = near_half_turns(5000)[case]
    want = log(r)
    monkeypatch.setattr(inverse, "_nearest_skew_sign", no_exact_fallback)
    np.testing.assert_array_equal(log(r), want)


@pytest.mark.parametrize("case", sorted(near_half_turns(1)))
def test_the_bench_classes_get_the_sign_of_the_nearest_rotation(case: str) -> None:
    # the 60-digit reference takes the log of the nearest rotation (polar factor) of R itself
    r = near_half_turns(60, seed=3)[case]
    got = log(r)
    want = log_reference(r)
    assert (np.einsum("ij,ij->i", got, want) > 0).all()
    np.testing.assert_allclose(got, want, rtol=0, atol=4e-15)


def polar_products(
    count: int, offset: float, spoil: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """R = Q H with Q = exp((pi - d) n), d = offset times 10^U(0,1), and H = I + S, S symmetric
    with entries up to spoil: the nearest rotation of R is Q (to the rounding of R)."""
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    angle = np.pi - offset * 10.0 ** rng.uniform(0, 1, count)
    q = Rotation.from_rotvec(n * angle[:, None]).as_matrix()
    s = rng.uniform(-spoil, spoil, size=(count, 3, 3))
    h = np.eye(3) + (s + np.swapaxes(s, 1, 2)) / 2
    return q @ h, n * angle[:, None]


@pytest.mark.parametrize(
    ("offset", "spoil"),
    [(1e-6, 1e-7), (1e-9, 1e-7), (1e-12, 1e-9), (1e-11, 1e-8), (1e-14, 1e-10), (1e-15, 1e-16)],
)
def test_the_half_turn_sign_off_orthogonal_under_a_loosened_atol(
    offset: float, spoil: float
) -> None:
    # Where the angle's distance from pi (offset) is far above the second order in the
    # non-orthogonality (spoil^2), the sign follows from the first order, which R determines.
    r, w = polar_products(3000, offset, spoil, seed=int(-np.log10(offset * spoil)))
    got = log(r, atol=1e-6)
    assert (np.einsum("ij,ij->i", got, w) > 0).all()
    # and the vector is that of Q to first order in H - I (its size times a few)
    np.testing.assert_allclose(got, w, rtol=0, atol=8 * spoil + 1e-14)


def test_the_careful_diagonal_gains_near_pi() -> None:
    # exp's diagonal subtracts the smaller of e X_i and e Y_i from 1, where the plain formula
    # (the bench's comparator) forms 1 - e X_i, which near pi loses up to twice as much. On a
    # fixed sample near pi, against the 60-digit reference, exp's worst diagonal error stays
    # within 1.5 eps and below the plain formula's.
    rng = np.random.default_rng(31)
    n = rng.normal(size=(600, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    w = n * (np.pi - 10.0 ** rng.uniform(-8, -1, 600))[:, None]
    exact = exp_reference(w, as_mpmath=True)
    diagonal = (slice(None), [0, 1, 2], [0, 1, 2])

    def worst(r: np.ndarray) -> float:
        return float(np.abs(exact[diagonal] - r[diagonal].astype(object)).astype(float).max())

    ours, plain = worst(exp(w)) / EPS, worst(plain_exp(w)) / EPS
    assert ours <= 1.5
    assert ours < 0.75 * plain


# The rows the screen cannot decide. A half turn about a coordinate axis has entries 0 and
# +-1, so a matrix near one, with off-diagonal entries of size x, has its skew part known to
# ulp(x) and R^T R - I of size x: the sign of n . a for the nearest rotation is then a
# matter of x^2, which only the double-double and exact stages resolve. The expected logs
# are the 60-digit (or more) reference's, of the polar factor of R.


def near_axis_half_turns(
    count: int, x: float, skew: float, seed: int, *, proportional: float = 0.0
) -> np.ndarray:
    """P R P^T, R = [[1, p, q], [p', -1, u], [q', u + c, -1]] with p..u of size x, c =
    +-skew (the skew part's x component), P a random signed permutation (exact: the axis
    becomes any signed coordinate axis). With ``proportional`` = lam != 0, p' = lam p and
    q' = lam q (lam a power of two), so that n . a of R itself is exactly 0."""
    rng = np.random.default_rng(seed)
    out = np.empty((count, 3, 3))
    for i in range(count):
        p, pp, q, qq, u = x * rng.uniform(0.5, 1.0, 5) * rng.choice([-1.0, 1.0], 5)
        if proportional:
            pp, qq = proportional * p, proportional * q
        c = skew * rng.choice([-1.0, 1.0])
        r = np.array([[1.0, p, q], [pp, -1.0, u], [qq, u + c, -1.0]])
        perm = np.eye(3)[rng.permutation(3)] * rng.choice([-1.0, 1.0], 3)[:, None]
        out[i] = perm @ r @ perm.T
    return out


class StageCounts:
    """The rows that reach the double-double stage and the exact stage of the sign."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, *, exact_allowed: bool = True) -> None:
        self.double_double = 0
        self.exact = 0
        block, exact = half_turn._nearest_skew_signs_block, inverse._nearest_skew_sign

        def counted_block(r: np.ndarray, n: np.ndarray, exact_: Any) -> np.ndarray:
            self.double_double += len(r)
            return block(r, n, exact_)

        def counted_exact(r: np.ndarray, n: np.ndarray) -> float:
            if not exact_allowed:
                no_exact_fallback()
            self.exact += 1
            return exact(r, n)

        monkeypatch.setattr(half_turn, "_nearest_skew_signs_block", counted_block)
        monkeypatch.setattr(inverse, "_nearest_skew_sign", counted_exact)


def assert_the_logs_of_the_nearest_rotations(r: np.ndarray, dps: int, atol: float) -> None:
    got = log(r)
    want = log_reference(r, dps=dps)
    # both signs of the axis occur (a sign lost or doubled in one of them would show)
    signs = np.sign(np.einsum("ij,ij->i", want, np.abs(want)))
    assert (signs > 0).any()
    assert (signs < 0).any()
    np.testing.assert_allclose(got, want, rtol=0, atol=atol)


def test_the_double_double_stage_decides_the_sign(monkeypatch: pytest.MonkeyPatch) -> None:
    # x = 1e-14: |R^T R - I| ~ 1e-14, so the screen's second-order bound is ~6e-26, above
    # n . a ~ 4c = 8e-27, while double-double resolves that well above its own ~1e-28.
    r = near_axis_half_turns(40, 1e-14, 2e-27, seed=5)
    stages = StageCounts(monkeypatch, exact_allowed=False)
    # Q differs from R by about x, and so do their logs.
    assert_the_logs_of_the_nearest_rotations(r, dps=60, atol=4e-14)
    assert stages.double_double == len(r)


@pytest.mark.parametrize(
    ("x", "skew", "proportional", "dps"),
    [(1e-17, 0.0, 0.0, 60), (1e-14, 0.0, 2.0, 60), (1e-14, 0.0, -0.5, 60)],
)
def test_the_exact_stage_decides_the_sign(
    x: float, skew: float, proportional: float, dps: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    # n . a of the nearest rotation is of size x^2 (or the skew part of R cancels exactly in
    # n . a), below what double-double can vouch for: the exact rational test decides.
    r = near_axis_half_turns(40, x, skew, seed=7, proportional=proportional)
    stages = StageCounts(monkeypatch)
    assert_the_logs_of_the_nearest_rotations(r, dps=dps, atol=4 * x + 8 * EPS)
    assert stages.exact == len(r)


def test_the_exact_stage_near_the_bottom_of_the_exponent_range(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # x = 1e-280: the float64 products of the double-double stage underflow (x^2 = 1e-560),
    # and its bounds with them: the floor of its bound (not the bound itself) sends the rows
    # on. The reference needs the 560 digits below the entries of size 1.
    r = near_axis_half_turns(12, 1e-280, 0.0, seed=11, proportional=2.0)
    stages = StageCounts(monkeypatch)
    assert_the_logs_of_the_nearest_rotations(r, dps=800, atol=8 * EPS)
    assert stages.exact == len(r)


def test_the_double_double_gram_matrix_against_exact_fractions() -> None:
    # E = R^T R - I for rotations rounded to float64 (E ~ 1e-16, from sums of products of
    # size 1 that cancel) and for matrices off orthogonal by 1e-14: each of the six entries
    # within the returned error bound of the exact rational value, and that bound about
    # eps |E| (the docstring's 1e-32 where E is 1e-16), not a mere bound of size eps.
    rng = np.random.default_rng(17)
    r = Rotation.random(300, random_state=rng).as_matrix()
    r[150:] += rng.uniform(-1e-14, 1e-14, size=(150, 3, 3))
    gram, size_e, error_e = half_turn._gram_double_double(r.reshape(-1, 9).T)
    pairs = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
    for m in range(len(r)):
        f = [[Fraction(float(v)) for v in row] for row in r[m]]
        exact = [sum(f[k][i] * f[k][j] for k in range(3)) - (i == j) for i, j in pairs]
        errors = [abs(Fraction(float(gram[e, m])) - exact[e]) for e in range(6)]
        assert max(errors) <= Fraction(float(error_e[m]))
        assert float(size_e[m]) == float(max(abs(Fraction(float(g))) for g in gram[:, m]))
        assert error_e[m] <= 64 * EPS * float(max(abs(x) for x in exact)) + 2e-300
