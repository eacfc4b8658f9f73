"""A single call and every row of a batched call give the same bits, for exp and for log.

exp and log are each one kernel: the same operations for a vector alone and inside any batch,
blocked or not. These tests hold every row of batches of 1, 2, 7 and a block plus one (the
first row of a second block), with tiny, huge, subnormal, zero, near-pi and exactly-pi rows
mixed in, to the result of the single call, bit for bit (signed zeros included).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from rodrigues import closed_form, exp, inverse, log


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal as bit patterns: -0.0 and 0.0 differ here, and a NaN would equal itself."""
    return a.shape == b.shape and bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1)[:, None]


def mixed_vectors(n: int, seed: int) -> np.ndarray:
    """n rotation vectors cycling through every regime of angles and magnitudes."""
    rng = np.random.default_rng(seed)
    u = unit(rng, n)
    sub = float(np.finfo(np.float64).smallest_subnormal)
    kinds = [
        lambda i: u[i] * 10.0 ** rng.uniform(-3, 0.5),  # moderate
        lambda i: u[i] * 10.0 ** rng.uniform(-300, -12),  # tiny
        lambda i: np.array([sub, -sub, 0.0]),  # subnormal components, underflowing squares
        lambda i: np.array([1.5, 2.2250738585072014e-308, -3 * sub]),  # subnormal beside normal
        lambda i: np.zeros(3),
        lambda i: np.array([0.0, -0.0, 0.0]),
        lambda i: u[i] * (np.pi - 10.0 ** rng.uniform(-16, -6)),  # near pi
        lambda i: u[i] * np.pi,  # the float nearest pi
        lambda i: u[i] * rng.uniform(np.pi, 50.0),  # beyond pi
        lambda i: u[i] * 10.0 ** rng.uniform(154, 307),  # huge: squares overflow
        lambda i: u[i] * 2.0**511,  # at the edge of the squares' range
    ]
    return np.array([kinds[i % len(kinds)](i) for i in range(n)])


def assert_rows_are_single_calls(
    function: Callable[[np.ndarray], np.ndarray], x: np.ndarray
) -> None:
    """Each row of function(x) has the bits of function(x[i]) alone; and a batch with a
    leading shape, and a slice starting elsewhere, give the same rows."""
    batched = function(x)
    for i in range(len(x)):
        assert same_bits(function(x[i]), batched[i]), (i, x[i])
    assert same_bits(function(x[None]), batched[None])
    assert same_bits(function(x[1:]), batched[1:])


def sizes(block: int) -> list[int]:
    return [1, 2, 7, block + 1]


@pytest.mark.parametrize("n", sizes(closed_form._BLOCK))
def test_exp_rows_are_single_calls(n: int) -> None:
    w = mixed_vectors(n, seed=n)
    assert_rows_are_single_calls(exp, w)


def mixed_rotations(n: int, seed: int) -> np.ndarray:
    """n rotation matrices: exp of mixed vectors (huge ones replaced by moderate angles),
    exact half turns with a symmetric matrix, and the identity."""
    w = mixed_vectors(n, seed)
    huge = np.abs(w).max(axis=-1) > 1e6
    w[huge] /= np.abs(w[huge]).max(axis=-1)[:, None]
    r = exp(w)
    rng = np.random.default_rng(seed + 1)
    for i in range(3, n, 13):
        a = unit(rng, 1)[0]
        r[i] = 2.0 * np.outer(a, a) - np.eye(3)  # symmetric: an exact half turn
    return r


# log's blocks of up to _DENSE matrices run its branches on every row, larger ones on the
# rows gathered: a batch just over _DENSE takes the second way.
@pytest.mark.parametrize("n", [*sizes(inverse._BLOCK), inverse._DENSE + 1])
def test_log_rows_are_single_calls(n: int) -> None:
    r = mixed_rotations(n, seed=n)
    assert_rows_are_single_calls(log, r)


def test_the_mixes_reach_every_branch() -> None:
    # The batches above hold rows of every branch of log (small angles, moderate ones, near
    # pi, exact half turns) and of the rare norm path of exp: otherwise they would test less.
    w = mixed_vectors(44, seed=0)
    assert (np.abs(w) > 2.0**511).any()
    assert (np.abs(w).max(axis=-1) == 0).any()
    r = mixed_rotations(44, seed=0)
    angles = np.linalg.norm(log(r), axis=-1)
    assert (angles < np.pi / 6).any()
    assert ((angles > np.pi / 6) & (angles < 2 * np.pi / 3)).any()
    assert (angles > 3.14).any()
    assert (r == np.swapaxes(r, -1, -2)).all(axis=(-2, -1)).any()


def test_one_vector_takes_the_python_float_path_with_the_batch_bits(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A single float64 vector below 2^511 is evaluated on Python floats, a batch by ufuncs:
    # the same operations in the same order, so the same bits, over every regime and many
    # random angles and magnitudes.
    rng = np.random.default_rng(12)
    w = np.concatenate(
        [
            mixed_vectors(2000, seed=5),
            rng.normal(size=(20000, 3)) * 10.0 ** rng.uniform(-320, 150, (20000, 1)),
            rng.normal(size=(5000, 3)) * rng.uniform(0, 4 * np.pi, (5000, 1)),
        ]
    )
    batched = exp(w)
    single = np.abs(w).max(axis=-1) <= 2.0**511
    assert single.sum() > 25000

    def no_batch(*args: object) -> None:
        raise AssertionError("a single float64 vector went through the batch kernel")

    monkeypatch.setattr(closed_form, "_exp_batch", no_batch)
    for i in np.flatnonzero(single):
        assert same_bits(exp(w[i]), batched[i]), (i, w[i])


@pytest.mark.skipif(
    not inverse._WIDE_IS_WIDER, reason="the scalar path runs only where long double is wider"
)
def test_one_matrix_takes_the_scalar_path_with_the_batch_bits(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A single float64 rotation is evaluated on Python floats and long double scalars unless
    # it is refused or its half-turn sign is in doubt: the same operations in the same order
    # as the batch kernel, so the same bits, over every branch (small angles, moderate ones,
    # near pi, exact half turns) and many random rotations. Counted, so that a scalar path
    # that gave up on every matrix (and left them all to the kernel) would fail.
    rng = np.random.default_rng(21)
    n = unit(rng, 6000)
    angles = np.concatenate(
        [
            rng.uniform(0.0, np.pi, 2000),
            rng.uniform(2 * np.pi / 3, np.pi, 2000),
            np.pi - 10.0 ** rng.uniform(-16, -3, 1000),
            10.0 ** rng.uniform(-300, -1, 1000),
        ]
    )
    r = np.concatenate([exp(n * angles[:, None]), mixed_rotations(500, seed=9)])
    batched = log(r)
    scalar_path = inverse._log_one
    taken = {"small": 0, "moderate": 0, "near pi": 0}

    def counted(matrix: np.ndarray, tol: float) -> np.ndarray | None:
        result = scalar_path(matrix, tol)
        if result is not None:
            phi = float(np.linalg.norm(result))
            kind = "small" if phi < np.pi / 6 else "moderate" if phi < 2 * np.pi / 3 else "near pi"
            taken[kind] += 1
        return result

    monkeypatch.setattr(inverse, "_log_one", counted)
    for i in range(len(r)):
        assert same_bits(log(r[i]), batched[i]), (i, r[i])
    # Nearly all of them on the scalar path, and every branch of it.
    assert sum(taken.values()) > 0.95 * len(r), taken
    assert min(taken.values()) > 500, taken
