r"""Rodrigues' formula: the rotation $e^{[\boldsymbol\omega]_\times}$ in closed form.

Two functions: [`exp`][] builds the rotation matrices, [`rotate`][] applies the rotations
to vectors without forming the matrices. Both take rotation vectors
$\boldsymbol\omega = \phi\,\mathbf n$ of any leading batch shape.

How it is evaluated
-------------------
Nothing subtracts nearly equal numbers: $1 - \cos\phi$, which cancels at small angles, is
never formed. [`exp`][] uses Rodrigues' own parameters, the Gibbs vector
$\mathbf g = \tan(\phi/2)\,\mathbf n$: from $\sin\phi = 2g/(1+g^2)$ and
$1 - \cos\phi = 2g^2/(1+g^2)$ with $g = \tan(\phi/2)$, \eqref{eq:rodrigues} becomes
$R = I + \frac{2}{1 + \mathbf g\cdot\mathbf g}([\mathbf g]_\times + [\mathbf g]_\times^2)$:
one tangent per vector (numpy's tangent costs less than its sine and cosine together).
[`rotate`][] uses the half angle, $\mathbf q = \sin(\phi/2)\,\mathbf n$ and
$q_0 = \cos(\phi/2)$, with $\sin\phi = 2q_0\sin(\phi/2)$ and $1 - \cos\phi = 2\sin^2(\phi/2)$,
\eqref{eq:half-angle}: $R = I + 2q_0[\mathbf q]_\times + 2[\mathbf q]_\times^2$, applied to the
vectors. Below $\phi = 2^{-27}$, $\tan(\phi/2)$ and $\sin(\phi/2)$ equal $\phi/2$ to rounding
(their relative corrections, $\phi^2/12$ and $\phi^2/24$, are under $2^{-57}$), so tiny angles
never enter the coefficients through a division by $\phi$ or its square: no underflow, down to
the smallest subnormal. This is how \eqref{eq:stable-coefficients} is carried out here. The
entries built from $\mathbf g$ and $\mathbf q$ stay of order 1, so nothing overflows either, up
to the largest $\|\boldsymbol\omega\|$ that ``float64`` holds.

Dtypes
------
``float64`` in, ``float64`` out. ``float32`` input is evaluated in ``float64`` and rounded once
to ``float32`` on return, so a ``float32`` result is correct to about half a ``float32``
rounding error; integer input is promoted to ``float64``. Everything else is refused (see
`rodrigues._validation`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._engine import RowError, batched, numpy_defaults
from rodrigues._numeric import norm_scaled, power_of_two_scale
from rodrigues._validation import (
    as_real_array,
    at_index,
    broadcast_batch,
    first_false,
    norm_overflow_message,
)

__all__ = ["exp", "rotate"]

# Below this angle sin(phi/2)/phi = (1 - phi^2/24 + ...)/2 rounds to exactly 1/2 (the relative
# correction is under 2^-57), so rotate() takes the coefficient as exactly 1/2.
_TINY = 2.0**-27


def exp(omega: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""The rotation matrix $R = e^{[\boldsymbol\omega]_\times}$ by Rodrigues' formula.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors $\boldsymbol\omega = \phi\,\mathbf n$ (axis times angle in radians),
        any leading batch shape; angles of any size, not only $\phi \le \pi$.

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3)
        The rotation matrices
        $R = I + \frac{\sin\phi}{\phi}[\boldsymbol\omega]_\times +
        \frac{1 - \cos\phi}{\phi^2}[\boldsymbol\omega]_\times^2$, in ``float64`` (``float32``
        for ``float32`` input).

    Raises
    ------
    TypeError
        If ``omega`` is not real numeric data (complex, boolean, object, ragged lists).
    ValueError
        If ``omega`` does not have shape ``(..., 3)``, holds a NaN or an infinity, or has a
        norm that overflows ``float64`` (above about $1.8 \times 10^{308}$).

    Notes
    -----
    This is \eqref{eq:rodrigues}, evaluated as the module docstring explains. Off the
    diagonal, $R_{ij} = 2e\,(g_i g_j - \epsilon_{ijk} g_k)$ with $e = 1/(1 + \mathbf g \cdot
    \mathbf g) = \cos^2(\phi/2)$. On the diagonal, $R_{ii} = 1 - 2eX_i = 2eY_i - 1$ with
    $X_i = g_j^2 + g_k^2$ and $Y_i = 1 + g_i^2$, taking whichever of $X_i$, $Y_i$ is the
    smaller, so that the rounding error of the subtracted term is at most half that of a plain
    $1 - 2eX_i$ near $\pi$ or of a plain $2eY_i - 1$ near 0. This is the same matrix as
    \eqref{eq:rodrigues-omega}, $I + \frac{\sin\phi}{\phi}[\boldsymbol\omega]_\times +
    \frac{1 - \cos\phi}{\phi^2}[\boldsymbol\omega]_\times^2$.

    Accuracy: every entry is within 3 machine epsilons of the exact rotation of the given
    ``omega`` up to $\phi = \pi$ (absolutely), and exact at $\phi = 0$; beyond $\pi$ within
    1.5 $\varepsilon\phi$, since the rounding of $\phi$ itself, relative error
    $\varepsilon$, moves the angle by $\varepsilon\phi$ radians. That rounding is also most
    of the error at large angles below $\pi$: the ``float64`` norm
    $\|\boldsymbol\omega\|$ is off by up to about 1.35 units in its last place, and near
    $\pi$ the matrix moves with the angle at slope up to 1. The tests assert these bounds
    against a 60-digit reference; the page [Performance and accuracy](../performance.md)
    shows the errors and the speed beside SciPy's.

    Each vector takes the same operations, whatever its angle and the size of its batch, so
    ``exp(w)`` and ``exp(w[None])[0]`` are the same bits: a batch runs them as ufuncs on
    blocks of 4096 vectors with preallocated buffers (the temporary memory does not grow with
    the batch), and a batch of up to 8 ``float64`` vectors with components up to $2^{511}$ in
    size (a single vector included) runs the same operations, in the same order, on Python
    floats (with numpy's own tangent), which skips the fixed cost of some thirty ufunc calls.
    The tests hold the two to the same bits.

    References
    ----------
    C. Moler and C. Van Loan, "Nineteen dubious ways to compute the exponential of a matrix,
    twenty-five years later", SIAM Review 45(1), 3-49, 2003: general methods for $e^A$,
    against which a closed form for the skew-symmetric case is the exact special case.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import exp
    >>> R = exp([0.0, 0.0, np.pi / 2])
    >>> np.round(R, 12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> exp(np.zeros((2, 4, 3))).shape
    (2, 4, 3, 3)
    >>> bool(np.allclose(exp([1e-300, 0.0, 0.0]), np.eye(3), rtol=0, atol=1e-299))
    True
    """
    w = as_real_array(omega, "omega", trailing=(3,), finite=False)
    if w.shape == (3,) and w.dtype == np.float64:
        w0, w1, w2 = w.tolist()
        # (a NaN fails its comparison and takes the batch path, which refuses it)
        if abs(w0) <= _HUGE and abs(w1) <= _HUGE and abs(w2) <= _HUGE:
            return np.array(_exp_one(w0, w1, w2)).reshape(3, 3)
    elif w.size <= 3 * _FEW and w.dtype == np.float64:
        vectors = w.reshape(-1, 3).tolist()
        # (a NaN fails its comparison and takes the batch path, which refuses it)
        if all(abs(a) <= _HUGE and abs(b) <= _HUGE and abs(c) <= _HUGE for a, b, c in vectors):
            return np.array([_exp_one(*v) for v in vectors]).reshape((*w.shape[:-1], 3, 3))
    return _exp_batch(w)


# Up to this many float64 vectors are evaluated one by one on Python floats (`_exp_one`):
# below it that costs less than the kernel's few dozen ufunc calls on the whole batch.
_FEW = 8
# The sum of the squares of omega's components may overflow only where one is above 2^511
# in size (the largest |omega_i| of a block tells, and a NaN makes it NaN).
_HUGE = 2.0**511
_TINIEST = float(np.finfo(np.float64).smallest_subnormal)


# Rodrigues' formula from the Gibbs vector, each equation written once, with arithmetic
# operators: its arguments are either Python floats (one vector, component by component) or
# (m,) and (3, m) rows of a block (the rows i, and i + 1, i + 2 cyclically, for the
# components i); `ops` holds the few functions that are not operators, for the one or the
# other. Every vector thus takes the same operations, in the same order, alone and in any
# batch: the same bits.


class _Ops(NamedTuple):
    """What the formula needs beyond operators: a few functions, and its constants (Python
    floats for Python floats; 0-d arrays for rows, which a ufunc takes about as fast as an
    array, where a Python float costs a scalar conversion on every call)."""

    sqrt: Callable[[Any], Any]
    tan: Callable[[Any], Any]
    fmax: Callable[[Any, Any], Any]
    minimum: Callable[[Any, Any], Any]
    copysign: Callable[[Any, Any], Any]
    half: Any
    one: Any
    two: Any
    tiniest: Any


def _scalar_tan(h: float) -> float:
    # numpy's tan h is h itself below 2^-27 (the relative correction h^2/3 is under 2^-55):
    # skipped there, where it could underflow under a caller's errstate for a subnormal h.
    return h if h < _TINY else float(np.tan(h))


_CONSTANTS = (0.5, 1.0, 2.0, _TINIEST)
_FLOATS = _Ops(math.sqrt, _scalar_tan, max, min, math.copysign, *_CONSTANTS)
_ROWS = _Ops(np.sqrt, np.tan, np.fmax, np.minimum, np.copysign, *map(np.array, _CONSTANTS))


def _angle(w0: Any, w1: Any, w2: Any, ops: _Ops) -> Any:
    """phi = |omega| = sqrt((w_0^2 + w_1^2) + w_2^2), for components up to 2^511 in size."""
    return ops.sqrt((w0 * w0 + w1 * w1) + w2 * w2)


def _gibbs_factor(phi: Any, ops: _Ops) -> Any:
    """tan(h)/h with h = phi/2 (raised to the smallest subnormal where it is 0, where tan h / h
    is 1 too): twice the Gibbs vector is u = (tan(h)/h) omega = 2 tan(phi/2) n
    (eq:stable-coefficients). Below h = 2^-27, tan h = h: no division by a tiny angle."""
    h = ops.fmax(phi * ops.half, ops.tiniest)
    return ops.tan(h) / h


def _gibbs(w_i: Any, factor: Any, ops: _Ops) -> tuple[Any, Any, Any]:
    """u_i = 2 g_i, the Gibbs vector's component g_i = u_i / 2, and s_i = 2 g_i^2."""
    u_i = factor * w_i
    g_i = u_i * ops.half
    return u_i, g_i, g_i * u_i


def _diagonal(s_i: Any, s_j: Any, s_k: Any, u_i: Any, ops: _Ops) -> tuple[Any, Any]:
    """R_ii and l_i = 2 e g_i (eq:rodrigues-entries), from s = 2 g^2 of the components i, j, k.

    X_i = s_j + s_k = 2(g_j^2 + g_k^2), Y_i = 2 + s_i = 2(1 + g_i^2), and
    e_i = 2/(X_i + Y_i) = 1/(1 + g.g) = cos^2(phi/2), formed for each i from the same X_i and
    Y_i as the diagonal: that consistency halves its worst error. R_ii = 1 - e X_i = e Y_i - 1:
    subtracting the smaller of e X_i, e Y_i from 1 halves the rounding error of either plain
    form (1 - e X near pi, e Y - 1 near 0), and Y_i - X_i carries the sign.
    """
    x_i = s_j + s_k
    y_i = s_i + ops.two
    e_i = ops.two / (x_i + y_i)
    return ops.copysign(ops.one - ops.minimum(x_i, y_i) * e_i, y_i - x_i), u_i * e_i


def _off_diagonal(l_i: Any, g_j: Any, l_k: Any) -> tuple[Any, Any]:
    """R_ij and R_ji for (i, j, k) cyclic (eq:rodrigues-entries): p = 2e g_i g_j -/+ 2e g_k."""
    p = l_i * g_j
    return p - l_k, p + l_k


def _exp_one(w0: float, w1: float, w2: float) -> list[float]:
    """The entries of R, row by row, for one vector of components up to 2^511 in size, in
    Python floats (which neither warn nor raise on underflow, whatever numpy's error state)."""
    phi = _angle(w0, w1, w2, _FLOATS)
    factor = _gibbs_factor(phi, _FLOATS)  # eq:stable-coefficients
    u0, g0, s0 = _gibbs(w0, factor, _FLOATS)
    u1, g1, s1 = _gibbs(w1, factor, _FLOATS)
    u2, g2, s2 = _gibbs(w2, factor, _FLOATS)
    r00, l0 = _diagonal(s0, s1, s2, u0, _FLOATS)  # eq:rodrigues-entries
    r11, l1 = _diagonal(s1, s2, s0, u1, _FLOATS)
    r22, l2 = _diagonal(s2, s0, s1, u2, _FLOATS)
    r01, r10 = _off_diagonal(l0, g1, l2)
    r12, r21 = _off_diagonal(l1, g2, l0)
    r20, r02 = _off_diagonal(l2, g0, l1)
    return [r00, r01, r02, r10, r11, r12, r20, r21, r22]


def _exp_kernel(
    block: NDArray[np.float64], s: _ExpScratch, res: NDArray[np.floating[Any]]
) -> None:
    r"""`_exp_one()` for an (m, 3) block of float64 vectors, into the (9, m) ``res``, row
    $3i + j$ the entries $R_{ij}$: each equation once on the rows of all three components."""
    # The components as contiguous rows, the first two again: w[j] = w_(i+1), w[k] = w_(i+2).
    w = block.T.take(_CYCLIC, axis=0, out=s.w, mode="wrap")
    if _LARGEST(np.absolute(w[0:3], out=s.abs_w), None) <= _HUGE:
        phi = _angle(w[0], w[1], w[2], _ROWS)
    else:
        phi = _angle_of_huge(w[0:3])
    factor = _gibbs_factor(phi, _ROWS)  # eq:stable-coefficients
    u, g, sq = _gibbs(w, factor, _ROWS)
    diag, lin = _diagonal(sq[0:3], sq[1:4], sq[2:5], u[0:3], _ROWS)  # eq:rodrigues-entries
    upper, lower = _off_diagonal(lin, g[1:4], lin.take(_K, axis=0))
    np.copyto(res[0::4], diag)
    res[_UPPER] = upper
    res[_LOWER] = lower


# The components i, i + 1, i + 2 (cyclically) of i = 0, 1, 2 as rows w[0:3], w[1:4], w[2:5]
# of _CYCLIC; k = i + 2 as _K; and the rows of the output that take R_ij and R_ji for them.
_CYCLIC, _K = np.array([0, 1, 2, 0, 1]), np.array([2, 0, 1])
_UPPER, _LOWER = np.array([1, 5, 6]), np.array([3, 7, 2])
_LARGEST = np.maximum.reduce


def _exp_batch(w: NDArray[np.floating[Any]]) -> NDArray[np.floating[Any]]:
    """`exp()` of validated vectors, in blocks through `_exp_kernel()` (see `_engine`)."""
    rows = batched(
        _exp_kernel,
        w,
        name="omega",
        trailing=1,
        width=9,
        scratch=_ExpScratch,
        block=_BLOCK,
        stage_above=_DIRECT,
    )
    return rows.reshape((*w.shape[:-1], 3, 3))


# Vectors per block: the block's temporaries and output stay in the L2 cache, and the
# kernel's few dozen ufunc calls per block cost little against its arithmetic.
_BLOCK = 3072
# Batches of up to this many vectors are written straight into (a transposed view of) the
# output; larger ones into contiguous rows copied over (see _engine.batched).
_DIRECT = 256


class _ExpScratch:
    """The buffers of `_exp_kernel()` for blocks of m vectors: the block's components as
    rows (cyclically extended), and their sizes. (The formula's quantities are its own
    results.)"""

    __slots__ = ("abs_w", "m", "w")

    def __init__(self, m: int) -> None:
        self.m = m
        self.w = np.empty((len(_CYCLIC), m))
        self.abs_w = np.empty((3, m))

    def fits(self, m: int) -> bool:
        return self.m == m


def _angle_of_huge(wt: NDArray[np.float64]) -> NDArray[np.float64]:
    """The norms of a (3, m) block with a component above 2^511 in size (or not finite):
    refuse non-finite input, and give the rows whose squares overflowed their exactly scaled
    norm.

    Which rows are redone depends on each row alone (its own squares overflowed), so a
    vector gets the same bits in any batch and alone.
    """
    bad = ~np.isfinite(wt)
    if bad.any():
        # The first bad row of the first block that has one is the first of the batch.
        row = int(np.flatnonzero(bad.any(axis=0))[0])
        j = int(np.flatnonzero(bad[:, row])[0])
        raise RowError(row, f"omega must be finite; got {wt[j, row]}{{where}}", (j,))
    with np.errstate(over="ignore"):
        phi: NDArray[np.float64] = _angle(wt[0], wt[1], wt[2], _ROWS)
    rows = np.flatnonzero(~(phi < np.inf))
    if not rows.size:
        return phi
    norm, _ = norm_scaled(np.ascontiguousarray(wt[:, rows].T))
    if not np.isfinite(norm).all():
        row = int(rows[np.flatnonzero(~np.isfinite(norm))[0]])
        raise RowError(row, norm_overflow_message("omega", where="{where}"))
    phi[rows] = norm
    return phi


@numpy_defaults
def rotate(omega: ArrayLike, v: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""Rotate vectors $\mathbf v$ by $e^{[\boldsymbol\omega]_\times}$ without forming the matrix.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors $\boldsymbol\omega = \phi\,\mathbf n$.
    v : array_like of shape (..., 3)
        Vectors to rotate. The leading shapes of ``omega`` and ``v`` broadcast against each
        other: one rotation applied to many vectors, many rotations to one vector, or
        pairwise.

    Returns
    -------
    numpy.ndarray of shape (..., 3)
        $\mathbf v' = \mathbf v\cos\phi + (\mathbf n \times \mathbf v)\sin\phi +
        \mathbf n(\mathbf n \cdot \mathbf v)(1 - \cos\phi)$, with the broadcast leading shape,
        in ``float64`` (``float32`` when both inputs are ``float32``).

    Raises
    ------
    TypeError
        If ``omega`` or ``v`` is not real numeric data.
    ValueError
        If either does not have shape ``(..., 3)``, holds a NaN or an infinity, if their
        leading shapes do not broadcast, if the norm of ``omega`` overflows ``float64`` (as
        [`exp`][] and [`rodrigues.axis_angle`][] refuse it), or if a rotated vector
        is not representable (a component above the largest float of the result's dtype).
        Vectors whose rotation is representable are rotated whatever their size: where the
        products would overflow, ``v`` is scaled by a power of two (exact) and back.

    Notes
    -----
    This is \eqref{eq:rodrigues-vector} in half angles: with
    $\mathbf q = \sin(\phi/2)\,\mathbf n$ and $q_0 = \cos(\phi/2)$,
    $\mathbf v' = \mathbf v + 2q_0\,(\mathbf q \times \mathbf v) +
    2\,\mathbf q \times (\mathbf q \times \mathbf v)$, which is the same vector because
    $2 q_0 \sin(\phi/2) = \sin\phi$, $2\sin^2(\phi/2) = 1 - \cos\phi$ (\eqref{eq:half-angle})
    and $\mathbf n \times (\mathbf n \times \mathbf v) = \mathbf n(\mathbf n \cdot \mathbf v)
    - \mathbf v$. In this form no $1 - \cos\phi$ is formed (no cancellation at small angles),
    the part of $\mathbf v$ along the axis passes through untouched, and the norm of
    $\boldsymbol\omega$ is computed with the overflow- and underflow-free scaling of
    [`rodrigues.axis_angle`][].

    It never builds the $3 \times 3$ matrices, so rotating $M$ vectors by one rotation, or
    $M$ vectors by $M$ rotations, takes memory proportional to the vectors only.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import exp, rotate
    >>> np.round(rotate([0.0, 0.0, np.pi / 2], [1.0, 0.0, 0.0]), 12)
    array([0., 1., 0.])
    >>> w = np.array([0.3, -0.2, 0.9])
    >>> vs = np.random.default_rng(0).normal(size=(5, 3))
    >>> bool(np.allclose(rotate(w, vs), vs @ exp(w).T, rtol=0, atol=1e-15))
    True
    """
    w = as_real_array(omega, "omega", trailing=(3,))
    vec = as_real_array(v, "v", trailing=(3,))
    lead = broadcast_batch(w, "omega", vec, "v", trailing=1)
    dtype = np.result_type(w.dtype, vec.dtype)
    w64 = w.astype(np.float64, copy=False)
    v64 = vec.astype(np.float64, copy=False)
    phi, _ = norm_scaled(w64)
    if not np.isfinite(phi).all():
        raise ValueError(norm_overflow_message("omega", first_false(np.isfinite(phi))))
    h = 0.5 * phi
    c2 = 2.0 * np.cos(h)
    # sin(h)/phi is 1/2 to rounding below _TINY (and 0/0 at phi = 0).
    tiny = phi < _TINY
    g = np.where(tiny, 0.5, np.sin(h) / np.where(tiny, 1.0, phi))
    q = g[..., None] * w64
    with np.errstate(over="ignore", invalid="ignore"):
        out = _rotate_half_angle(q, c2, v64, lead)
    if not np.isfinite(out).all():
        # v near the largest float: the products overflow though v' (|v'| = |v|) may not.
        # Rotate v scaled by a power of two (exact) and scale the result back.
        out = _rotate_scaled(q, c2, v64, lead, out)
    if dtype != np.float64 and not (np.abs(out) <= np.finfo(dtype).max).all():
        where = first_false(np.abs(out) <= np.finfo(dtype).max)
        msg = (
            f"v must be small enough for its rotation to be representable in {dtype}; the "
            f"rotated vector{at_index(where[:-1])} has a component {float(out[where]):.6g} above "
            f"{float(np.finfo(dtype).max):.3g} (pass float64 input)"
        )
        raise ValueError(msg)
    return out.astype(dtype, copy=False)


def _rotate_half_angle(
    q: NDArray[np.float64], c2: NDArray[np.float64], v: NDArray[np.float64], lead: tuple[int, ...]
) -> NDArray[np.float64]:
    """v + c2 (q x v) + 2 q x (q x v): the rotation of v in half angles, c2 = 2 cos(phi/2)."""
    qxv = _cross(q, v)
    out = np.empty((*lead, 3))
    np.multiply(c2[..., None], qxv, out=out)
    out += v
    out += 2.0 * _cross(q, qxv)
    return out


def _rotate_scaled(
    q: NDArray[np.float64],
    c2: NDArray[np.float64],
    v: NDArray[np.float64],
    lead: tuple[int, ...],
    out: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Redo the non-finite rows of ``out`` on v scaled by 2^-e; refuse a v' above float64."""
    qb = np.broadcast_to(q, (*lead, 3))
    cb = np.broadcast_to(c2, lead)
    vb = np.broadcast_to(v, (*lead, 3))
    rows = ~np.isfinite(out).all(axis=-1)
    e = power_of_two_scale(vb[rows])[..., None]
    vs = np.ldexp(vb[rows], -e)
    with np.errstate(over="ignore"):
        redone = np.ldexp(_rotate_half_angle(qb[rows], cb[rows], vs, vs.shape[:-1]), e)
    out = out.copy()
    out[rows] = redone
    if not np.isfinite(redone).all():
        where = np.argwhere(rows)[int(np.flatnonzero(~np.isfinite(redone).all(axis=-1))[0])]
        msg = (
            "v must be small enough for its rotation to be representable in float64; the "
            f"rotated vector{at_index(where)} has a component above the "
            "largest float64 (about 1.8e308): scale v down first"
        )
        raise ValueError(msg)
    return out


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The cross product of broadcastable (..., 3) arrays (np.cross without its overhead)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)
