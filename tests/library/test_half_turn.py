"""log near a half turn: the sign of the axis without the exact fallback, and right.

Near $\\phi = \\pi$ the axis comes from the symmetric part of R, and its sign from the skew
part of the rotation nearest to R. These tests hold that the matrices the bench times (a few
units off a half turn, as scipy and rounding make them) never reach the exact rational sign
test, and that the sign is right on matrices whose nearest rotation is known by construction:
$R = Q H$ with $H$ symmetric positive definite has the orthogonal polar factor $Q$, the nearest
rotation, whatever the size of $H - I$ (here up to $10^{-7}$, under a loosened ``atol``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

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
