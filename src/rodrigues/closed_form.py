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
entries of $R$ stay of order 1, and nothing overflows either, up to the largest
$\|\boldsymbol\omega\|$ that ``float64`` holds: the largest intermediate,
$\mathbf g\cdot\mathbf g = \tan^2(\phi/2)$, is large only where $\phi/2$ lies within
rounding of an odd multiple of $\pi/2$ (about $3 \times 10^{32}$ at the ``float64`` angle
nearest $\pi$), far below the range of ``float64``.

Dtypes
------
``float64`` in, ``float64`` out. ``float32`` input is evaluated in ``float64`` and rounded once
to ``float32`` on return, so a ``float32`` result is correct to about half a ``float32``
rounding error; integer input is promoted to ``float64``. Everything else is refused (see
`rodrigues._validation`).
"""

from __future__ import annotations

import math
from typing import Any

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
    $\|\boldsymbol\omega\|$ is off by up to about 1.4 units in its last place, and near
    $\pi$ the matrix moves with the angle at slope up to 1. The tests assert these bounds
    against a 60-digit reference; the page [Performance and accuracy](../performance.md)
    shows the errors and the speed beside SciPy's.

    Each vector takes the same operations, whatever its angle and the size of its batch, so
    ``exp(w)`` and ``exp(w[None])[0]`` are the same bits: a batch runs them as ufuncs on
    blocks of 4096 vectors with preallocated buffers (the temporary memory does not grow with
    the batch), and a batch of up to 8 ``float64`` vectors with components up to $2^{511}$ in
    size (a single vector included) runs the same operations, in the same order, on Python
    floats (with numpy's own tangent), which skips the fixed cost of some thirty ufunc calls.
    These are two codes written to the same operations in the same order; the tests compare
    them bit for bit over every regime of angles and magnitudes.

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
        if all(
            abs(w0) <= _HUGE and abs(w1) <= _HUGE and abs(w2) <= _HUGE for w0, w1, w2 in vectors
        ):
            return np.array([_exp_one(*v) for v in vectors]).reshape((*w.shape[:-1], 3, 3))
    return _exp_batch(w)


# Up to this many float64 vectors are evaluated one by one on Python floats (`_exp_one`):
# below it that costs less than the kernel's few dozen ufunc calls on the whole batch.
_FEW = 8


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


# Vectors per block: the scratch rows and the block's output stay in the L2 cache, and the
# kernel's few dozen ufunc calls per block cost little against its arithmetic.
_BLOCK = 4096
# Batches of up to this many vectors are written straight into (a transposed view of) the
# output; larger ones into contiguous rows copied over (see _engine.batched).
_DIRECT = 256


class _ExpScratch:
    r"""The buffers of `_exp_kernel()` for blocks of m vectors, one (m,) row a quantity.

    Cyclic index pairs $(j, k)$ are slices: $\mathbf u$ has a fourth row $u_3 = u_0$ and
    $\mathbf g = \mathbf u / 2$ has $g_3 = g_0$, read as ``g_next`` $= (g_1, g_2, g_3)$.
    """

    __slots__ = (
        *("abs_w", "d", "e", "g", "g4", "g_next", "m", "phi", "s", "s_0", "s_1", "s_2", "s_21"),
        *("sq", "tan_h", "u", "u_0", "u3", "u4"),
        *("x", "x_0", "x_1", "x_12", "x_20", "y", "y_01", "y_2"),
    )

    def __init__(self, m: int) -> None:
        self.m = m
        buf = np.empty((23, m))
        # |omega_i|, then omega_i^2, then e_i (each once the one before is read).
        self.abs_w = self.sq = self.e = buf[0:3]
        self.phi, self.tan_h = buf[3], buf[4]
        self.u, self.u_0, self.u3, self.u4 = buf[5:8], buf[5], buf[8], buf[5:9]
        self.g, self.g4, self.g_next = buf[9:12], buf[9:13], buf[10:13]
        self.s, self.s_0, self.s_1, self.s_2 = buf[13:16], buf[13], buf[14], buf[15]
        self.s_21, self.d = buf[15:13:-1], buf[13:16]
        self.x, self.x_0, self.x_12 = buf[16:19], buf[16], buf[17:19]
        self.x_1, self.x_20 = buf[17], buf[18:15:-2]
        self.y, self.y_01, self.y_2 = buf[19:22], buf[19:21], buf[21]

    def fits(self, m: int) -> bool:
        return self.m == m
        # (row 22 is spare)


# Constants as 0-d arrays: a ufunc takes them about as fast as an array operand, where a
# Python float costs a scalar conversion on every call.
_HALF = np.array(0.5)
_ONE = np.array(1.0)
_TWO = np.array(2.0)
_SMALLEST = np.array(float(np.finfo(np.float64).smallest_subnormal))
# The sum of the squares of omega's components may overflow only where one is above 2^511
# in size (the largest |omega_i| of a block tells, and a NaN makes it NaN).
_HUGE = 2.0**511
_LARGEST = np.maximum.reduce


def _exp_kernel(
    block: NDArray[np.float64], s: _ExpScratch, res: NDArray[np.floating[Any]]
) -> None:
    r"""Rodrigues' formula for an (m, 3) block of float64 vectors, into the (9, m) ``res``,
    row $3i + j$ the entries $R_{ij}$: \eqref{eq:rodrigues} with the coefficients of
    \eqref{eq:stable-coefficients}, from the Gibbs vector.

    Every vector takes the same operations whatever its angle and whatever the size of its
    batch, so a vector gets the same bits alone and in any batch; `_exp_one()` is the same
    operations on Python floats.
    """
    wt = block.T
    # (Each ufunc writes to its last positional argument: cheaper than out= on small blocks.)
    # phi = |omega|, the rotation angle (exactly scaled where the squares would overflow).
    np.absolute(wt, s.abs_w)
    if _LARGEST(s.abs_w, None) <= _HUGE:
        _angle(wt, s)
    else:
        _angle_of_huge(wt, s)
    # h = phi/2, raised to the smallest subnormal where it is 0 (tan h / h is 1 there too).
    h = s.phi
    np.multiply(s.phi, _HALF, h)
    np.fmax(h, _SMALLEST, h)
    # u = (tan h / h) omega = 2 g, twice the Gibbs vector g = tan(phi/2) n
    # (eq:stable-coefficients). Below h = 2^-27 numpy's tan h is h itself (the relative
    # correction h^2/3 is under 2^-55): u = omega exactly, no division by a tiny angle.
    np.tan(h, s.tan_h)
    np.divide(s.tan_h, h, s.tan_h)
    np.multiply(s.tan_h, wt, s.u)
    np.copyto(s.u3, s.u_0)
    # g = u/2, the Gibbs vector itself (and g_3 = g_0).
    np.multiply(s.u4, _HALF, s.g4)
    # s_i = 2 g_i^2; X_i = s_j + s_k = 2(g_j^2 + g_k^2), Y_i = 2 + s_i = 2(1 + g_i^2).
    np.multiply(s.g, s.u, s.s)
    np.add(s.s_1, s.s_2, s.x_0)
    np.add(s.s_0, s.s_21, s.x_12)
    np.add(s.s, _TWO, s.y)
    # e_i = 2/(X_i + Y_i) = 1/(1 + g.g) = cos^2(phi/2), formed for each i from the same X_i
    # and Y_i as the diagonal below: that consistency halves the diagonal's worst error.
    np.add(s.x, s.y, s.e)
    np.divide(_TWO, s.e, s.e)
    # Diagonal (eq:rodrigues-entries): R_ii = 1 - e X_i = e Y_i - 1. Subtracting the smaller
    # of e X_i, e Y_i from 1 halves the rounding error of either plain form (1 - e X near pi,
    # e Y - 1 near 0), and Y_i - X_i carries the sign.
    np.subtract(s.y, s.x, s.d)
    np.minimum(s.x, s.y, out=s.y)
    np.multiply(s.y, s.e, s.y)
    np.subtract(_ONE, s.y, s.y)
    np.copysign(s.y, s.d, res[0::4])
    # Off the diagonal (eq:rodrigues-entries): l_i = e_i u_i = 2 e g_i, the products
    # p_ij = l_i g_j = 2e g_i g_j, and R_ij = p_ij -/+ l_k (over x and y, no longer needed).
    lin, p = s.x, s.y
    np.multiply(s.u, s.e, lin)
    np.multiply(lin, s.g_next, p)
    np.subtract(s.y_01, s.x_20, res[1:6:4])  # R_01 = p_01 - l_2, R_12 = p_12 - l_0
    np.add(s.y_01, s.x_20, res[3:8:4])  # R_10, R_21
    np.add(s.y_2, s.x_1, res[2])  # R_02 = p_20 + l_1
    np.subtract(s.y_2, s.x_1, res[6])  # R_20


def _exp_one(w0: float, w1: float, w2: float) -> list[float]:
    """`_exp_kernel()` for one vector of components at most 2^511 in size, in Python floats:
    the same operations in the same order (numpy's own tangent, IEEE arithmetic and square
    root), so the same bits, without the cost of some forty ufunc calls on one element.
    Python floats neither warn nor raise on underflow, whatever numpy's error state.

    This restates the kernel line for line: with `rodrigues.inverse._log_one`, the library's
    one exception to "one formula is written once" (see CONTRIBUTING.md). A change to either
    is made to both. What holds them together is `tests/library/test_bitwise.py`, in
    `test_one_vector_takes_the_python_float_path_with_the_batch_bits` (some 25 000 vectors of
    every regime through this function, the batch path patched to fail, each against its row
    of one batched call), and in the batches of mixed regimes whose every row is compared
    with the single call.
    """
    phi = math.sqrt((w0 * w0 + w1 * w1) + w2 * w2)
    h = max(phi * 0.5, _TINIEST)
    # numpy's tan h is h itself below 2^-27 (see _exp_kernel), where it would underflow
    # for a subnormal h under a caller's errstate
    k = (h if h < _TINY else float(np.tan(h))) / h
    # u = 2g, g = c the Gibbs vector (eq:stable-coefficients)
    u0, u1, u2 = k * w0, k * w1, k * w2
    c0, c1, c2 = u0 * 0.5, u1 * 0.5, u2 * 0.5
    s0, s1, s2 = c0 * u0, c1 * u1, c2 * u2
    x0, x1, x2 = s1 + s2, s0 + s2, s0 + s1
    y0, y1, y2 = s0 + 2.0, s1 + 2.0, s2 + 2.0
    e0, e1, e2 = 2.0 / (x0 + y0), 2.0 / (x1 + y1), 2.0 / (x2 + y2)
    # eq:rodrigues-entries, the diagonal and the rest
    r00 = math.copysign(1.0 - min(x0, y0) * e0, y0 - x0)
    r11 = math.copysign(1.0 - min(x1, y1) * e1, y1 - x1)
    r22 = math.copysign(1.0 - min(x2, y2) * e2, y2 - x2)
    l0, l1, l2 = u0 * e0, u1 * e1, u2 * e2
    p0, p1, p2 = l0 * c1, l1 * c2, l2 * c0
    return [r00, p0 - l2, p2 + l1, p0 + l2, r11, p1 - l0, p2 - l1, p1 + l0, r22]


_TINIEST = float(np.finfo(np.float64).smallest_subnormal)


def _angle(wt: NDArray[np.float64], s: _ExpScratch) -> None:
    """phi = sqrt((w_0^2 + w_1^2) + w_2^2) for a (3, m) block, into the scratch's row phi."""
    sq = s.sq
    np.multiply(wt, wt, sq)
    np.add(sq[0], sq[1], s.phi)
    np.add(s.phi, sq[2], s.phi)
    np.sqrt(s.phi, s.phi)


def _angle_of_huge(wt: NDArray[np.float64], s: _ExpScratch) -> None:
    """The norms of a block with a component above 2^511 in size (or not finite): refuse
    non-finite input, and give the rows whose squares overflowed their exactly scaled norm.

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
        _angle(wt, s)
    rows = np.flatnonzero(~(s.phi < np.inf))
    if not rows.size:
        return
    norm, _ = norm_scaled(np.ascontiguousarray(wt[:, rows].T))
    if not np.isfinite(norm).all():
        row = int(rows[np.flatnonzero(~np.isfinite(norm))[0]])
        raise RowError(row, norm_overflow_message("omega", where="{where}"))
    s.phi[rows] = norm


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
