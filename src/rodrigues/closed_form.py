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
import threading
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._engine import numpy_defaults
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
    the batch), and a single ``float64`` vector with components up to $2^{511}$ in size runs
    the same operations, in the same order, on Python floats (with numpy's own tangent),
    which skips the fixed cost of some forty ufunc calls. The tests hold the two to the same
    bits.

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
    return _exp_batch(w)


@numpy_defaults
def _exp_batch(w: NDArray[np.floating[Any]]) -> NDArray[np.floating[Any]]:
    """`exp()` of validated vectors, in blocks through `_exp_kernel()`."""
    shape = w.shape[:-1]
    flat = w.reshape(-1, 3)
    n = flat.shape[0]
    out = np.empty((n, 3, 3), dtype=w.dtype)
    rows = out.reshape(n, 9)
    views = _exp_scratch(min(n, _BLOCK), keep=True)
    direct = n <= _KEEP
    for start in range(0, n, _BLOCK):
        stop = start + _BLOCK
        # A no-op for float64 (no copy); float32 blocks are widened one at a time.
        block = flat[start:stop].astype(np.float64, copy=False)
        if stop > n:
            views = _exp_scratch(n - start, views[-1])
        # Row 3i + j of res holds the entries R_ij of the block (for float32 output, the one
        # rounding of each entry is on the way into out). Small batches are written straight
        # into a transposed view of out; large blocks into contiguous scratch rows, copied
        # over in one pass (strided writes in each of the last ufuncs cost more).
        dest = rows[start:stop].T
        res = dest if direct else views[26]
        _exp_kernel(block, views, w, start, res)
        if not direct:
            np.copyto(dest, res)
    if n <= _KEEP:
        _kept.exp = (n, views)
    return out.reshape((*shape, 3, 3))


# Vectors per block: the scratch rows and the block's output stay in the L2 cache, and the
# kernel's few dozen ufunc calls per block cost little against its arithmetic.
_BLOCK = 4096
# Scratch of up to this many vectors is kept (per thread) for the next call of the same
# size: for small batches, taking the kernel's views of a fresh buffer would cost about as
# much as a third of its arithmetic. A call takes it out of its slot and puts it back when
# done, so that a call re-entering meanwhile (a signal handler, a trace hook) builds its own.
_KEEP = 256
_kept = threading.local()


def _exp_scratch(
    m: int, within: NDArray[np.float64] | None = None, *, keep: bool = False
) -> tuple[NDArray[np.float64], ...]:
    """The scratch of `_exp_kernel()` for m vectors: (32, m) rows and the views it uses
    (the first m columns of the scratch ``within`` of a larger block, if given); the last
    view is the whole scratch. With ``keep``, the kept scratch of that size if there is one,
    taken out of its slot (the caller puts it back when it is done)."""
    if keep:
        # One dict.pop: no signal handler or hook can run between the look and the taking.
        kept = _kept.__dict__.pop("exp", None)
        if kept is not None and kept[0] == m:
            views: tuple[NDArray[np.float64], ...] = kept[1]
            return views
    buf = np.empty((32, m)) if within is None else within[:, :m]
    sq, phi, t, u, c = buf[0:3], buf[3], buf[4], buf[6:10], buf[10:14]
    s, x, y, res = buf[14:17], buf[17:20], buf[20:23], buf[23:32]
    return (
        *(sq, sq[0], sq[1], sq[2], phi, t),
        *(u, u[0:3], u[3], u[0], c, c[0:3], c[1:4]),
        *(s, s[0], s[1], s[2], s[2:0:-1], x, x[0], x[1:3], x[1], x[2::-2], y, y[0:2], y[2]),
        *(res, res[0::4], res[1:6:4], res[3:8:4], res[2], res[6]),
        buf,
    )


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
    block: NDArray[np.float64],
    views: tuple[NDArray[np.float64], ...],
    w: NDArray[np.floating[Any]],
    start: int,
    res: NDArray[np.floating[Any]],
) -> None:
    r"""Rodrigues' formula for an (m, 3) block of float64 vectors, into the (9, m) ``res``,
    row $3i + j$ the entries $R_{ij}$.

    ``views`` is the scratch of `_exp_scratch()`; ``w`` (the whole validated input) and
    ``start`` (the block's first row) only serve the rare blocks of `_exp_suspect()`. Every
    vector takes the same operations whatever its angle and whatever the size of its batch,
    so a vector gets the same bits alone and in any batch.

    With $h = \phi/2$ and $k = \tan(h)/h$, $\mathbf u = k\,\boldsymbol\omega = 2\mathbf g$
    is twice the Gibbs vector. Below $h = 2^{-27}$ numpy's $\tan h$ is $h$ itself (the
    relative correction $h^2/3$ is under $2^{-55}$), so $k = 1$ exactly and $\mathbf u =
    \boldsymbol\omega$: no division by a tiny angle and no square of it enters the linear
    term, down to the smallest subnormal. $h$ is raised to the smallest subnormal where it is
    0 (a zero vector, or squares that underflow), where $\tan h / h$ is then 1 as well.
    """
    sq, phi, t, u, u03, u3, u0, c, c03, c14 = views[0], *views[4:13]
    (s, s0, s1, s2, s21, x, x0, x12, x1, x20, y, y01, y2) = views[13:26]
    diag, r15, r37, r2, r6 = res[0::4], res[1:6:4], res[3:8:4], res[2], res[6]
    wt = block.T
    np.absolute(wt, out=sq)  # the squares overwrite it
    if _LARGEST(sq, None) <= _HUGE:
        _norm_squared(wt, views)
    else:
        _exp_suspect(wt, views, w, start)
    h = phi
    np.multiply(phi, _HALF, out=h)
    np.fmax(h, _SMALLEST, out=h)
    np.tan(h, out=t)
    np.divide(t, h, out=t)
    # u = 2c = k omega, with u_3 = u_0 so that cyclic index pairs are slices.
    np.multiply(t, wt, out=u03)
    np.copyto(u3, u0)
    np.multiply(u, _HALF, out=c)
    # s_i = 2 c_i^2, X_i = s_j + s_k = 2(c_j^2 + c_k^2), Y_i = 2 + s_i = 2(1 + c_i^2).
    np.multiply(c03, u03, out=s)
    np.add(s1, s2, out=x0)
    np.add(s0, s21, out=x12)
    np.add(s, _TWO, out=y)
    # e = 2/(X_i + Y_i) = 1/(1 + c.c) = cos^2(phi/2), formed for each i from the same X_i and
    # Y_i as the diagonal below: that consistency halves the diagonal's worst error.
    e = sq
    np.add(x, y, out=e)
    np.divide(_TWO, e, out=e)
    # Diagonal: R_ii = 1 - e X_i = e Y_i - 1. Subtracting the smaller of e X_i, e Y_i from 1
    # halves the rounding error of either plain form (1 - e X near pi, e Y - 1 near 0), and
    # Y_i - X_i carries the sign.
    d = s
    np.subtract(y, x, out=d)
    np.minimum(x, y, out=y)
    np.multiply(y, e, out=y)
    np.subtract(_ONE, y, out=y)
    np.copysign(y, d, out=diag)
    # Off the diagonal: l = e u = 2e c and p_ij = l_i c_j = 2e c_i c_j, R_ij = p_ij -/+ l_k,
    # with (l_2, l_0) the rows x[2], x[0] and (p_01, p_12), p_20 the rows of y.
    lin, l20, lin1 = x, x20, x1
    np.multiply(u03, e, out=lin)
    np.multiply(lin, c14, out=y)
    np.subtract(y01, l20, out=r15)
    np.add(y01, l20, out=r37)
    np.add(y2, lin1, out=r2)
    np.subtract(y2, lin1, out=r6)


def _exp_one(w0: float, w1: float, w2: float) -> list[float]:
    """`_exp_kernel()` for one vector of components at most 2^511 in size, in Python floats:
    the same operations in the same order (numpy's own tangent, IEEE arithmetic and square
    root), so the same bits, without the cost of some forty ufunc calls on one element.
    Python floats neither warn nor raise on underflow, whatever numpy's error state."""
    phi = math.sqrt((w0 * w0 + w1 * w1) + w2 * w2)
    h = max(phi * 0.5, _TINIEST)
    k = float(np.tan(h)) / h
    u0, u1, u2 = k * w0, k * w1, k * w2
    c0, c1, c2 = u0 * 0.5, u1 * 0.5, u2 * 0.5
    s0, s1, s2 = c0 * u0, c1 * u1, c2 * u2
    x0, x1, x2 = s1 + s2, s0 + s2, s0 + s1
    y0, y1, y2 = s0 + 2.0, s1 + 2.0, s2 + 2.0
    e0, e1, e2 = 2.0 / (x0 + y0), 2.0 / (x1 + y1), 2.0 / (x2 + y2)
    r00 = math.copysign(1.0 - min(x0, y0) * e0, y0 - x0)
    r11 = math.copysign(1.0 - min(x1, y1) * e1, y1 - x1)
    r22 = math.copysign(1.0 - min(x2, y2) * e2, y2 - x2)
    l0, l1, l2 = u0 * e0, u1 * e1, u2 * e2
    p0, p1, p2 = l0 * c1, l1 * c2, l2 * c0
    return [r00, p0 - l2, p2 + l1, p0 + l2, r11, p1 - l0, p2 - l1, p1 + l0, r22]


_TINIEST = float(np.finfo(np.float64).smallest_subnormal)


def _norm_squared(wt: NDArray[np.float64], views: tuple[NDArray[np.float64], ...]) -> None:
    """phi = sqrt((x^2 + y^2) + z^2) for a (3, m) block, into the scratch's row phi."""
    sq, sq0, sq1, sq2, phi = views[:5]
    np.multiply(wt, wt, out=sq)
    np.add(sq0, sq1, out=phi)
    np.add(phi, sq2, out=phi)
    np.sqrt(phi, out=phi)


def _exp_suspect(
    wt: NDArray[np.float64],
    views: tuple[NDArray[np.float64], ...],
    w: NDArray[np.floating[Any]],
    start: int,
) -> None:
    """The norms of a block with a component above 2^511 in size (or not finite): refuse
    non-finite input, and give the rows whose squares overflowed their exactly scaled norm.

    Which rows are redone depends on each row alone (its own squares overflowed), so a
    vector gets the same bits in any batch and alone.
    """
    if not np.isfinite(wt).all():
        # Only on the way to the error: the whole input is read again for the message.
        as_real_array(w, "omega")  # raises for a NaN or an infinity, naming where
    phi = views[4]
    with np.errstate(over="ignore"):
        _norm_squared(wt, views)
    rows = np.flatnonzero(~(phi < np.inf))
    if not rows.size:
        return
    norm, _ = norm_scaled(np.ascontiguousarray(wt[:, rows].T))
    if not np.isfinite(norm).all():
        i = start + int(rows[np.flatnonzero(~np.isfinite(norm))[0]])
        raise ValueError(norm_overflow_message("omega", np.unravel_index(i, w.shape[:-1])))
    phi[rows] = norm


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
