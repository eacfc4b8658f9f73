r"""Rodrigues' formula: the rotation $e^{[\boldsymbol\omega]_\times}$ in closed form.

Two functions: :func:`exp` builds the rotation matrices, :func:`rotate` applies the rotations
to vectors without forming the matrices. Both take rotation vectors
$\boldsymbol\omega = \phi\,\mathbf n$ of any leading batch shape.

How it is evaluated
-------------------
Nothing subtracts nearly equal numbers: $1 - \cos\phi$, which cancels at small angles, is
never formed. Batches use Rodrigues' own parameters, the Gibbs vector
$\mathbf c = \tan(\phi/2)\,\mathbf n$: from $\sin\phi = 2t/(1+t^2)$ and
$1 - \cos\phi = 2t^2/(1+t^2)$ with $t = \tan(\phi/2)$, \eqref{eq:rodrigues} becomes
$R = I + \frac{2}{1 + \mathbf c\cdot\mathbf c}([\mathbf c]_\times + [\mathbf c]_\times^2)$:
one tangent per vector (vectorized in numpy, where sine and cosine are not). A single
vector and :func:`rotate` use the half angle, $\mathbf q = \sin(\phi/2)\,\mathbf n$ and
$q_0 = \cos(\phi/2)$, with $\sin\phi = 2q_0\sin(\phi/2)$ and $1 - \cos\phi = 2\sin^2(\phi/2)$,
\eqref{eq:half-angle}: $R = I + 2q_0[\mathbf q]_\times + 2[\mathbf q]_\times^2$. In both,
$\tan(\phi/2)/\phi$ and $\sin(\phi/2)/\phi$ equal $1/2$ to rounding below $\phi = 2^{-27}$
(their relative corrections, $\phi^2/12$ and $\phi^2/24$, are under $2^{-57}$), so tiny angles
never divide by $\phi$ or square it: no underflow, down to the smallest subnormal. This is how
\eqref{eq:stable-coefficients} is carried out here. The entries built from $\mathbf c$ and
$\mathbf q$ stay of order 1, so nothing overflows either, up to the largest
$\|\boldsymbol\omega\|$ that ``float64`` holds.

Dtypes
------
``float64`` in, ``float64`` out. ``float32`` input is evaluated in ``float64`` and rounded once
to ``float32`` on return, so a ``float32`` result is correct to about half a ``float32``
rounding error; integer input is promoted to ``float64``. Everything else is refused (see
:mod:`rodrigues._validation`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._validation import as_real_array
from rodrigues.cross import _norm_scaled

__all__ = ["exp", "rotate"]

# Below this angle tan(phi/2)/phi = (1 + phi^2/12 + ...)/2 and sin(phi/2)/phi =
# (1 - phi^2/24 + ...)/2 both round to exactly 1/2 (the relative corrections are under 2^-57),
# so the coefficients are taken as exactly 1/2 (1 for their doubles).
_TINY = 2.0**-27

# Above this norm the squares of omega's components may overflow (2^511 squared is 2^1022):
# such rows get their norm from the exactly scaled computation of `axis_angle`.
_HUGE = 2.0**511

# Vectors per block of the batched kernel: its 16 scratch rows (8 bytes each, about 0.5 MB)
# stay in the L2 cache, and the ~55 ufunc calls per block cost little against its arithmetic.
_BLOCK = 4096


def exp(omega: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""The rotation matrix $R = e^{[\boldsymbol\omega]_\times}$ by Rodrigues' formula.

    Parameters
    ----------
    omega : array_like, shape (..., 3)
        Rotation vectors $\boldsymbol\omega = \phi\,\mathbf n$ (axis times angle in radians),
        any leading batch shape; angles of any size, not only $\phi \le \pi$.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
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
    diagonal, $R_{ij} = 2e\,(c_i c_j - \epsilon_{ijk} c_k)$ with $e = 1/(1 + \mathbf c \cdot
    \mathbf c) = \cos^2(\phi/2)$. On the diagonal, $R_{ii} = 1 - 2eX_i = 2eY_i - 1$ with
    $X_i = c_j^2 + c_k^2$ and $Y_i = 1 + c_i^2$, taking whichever of $X_i$, $Y_i$ is the
    smaller, so that the rounding error of the subtracted term is at most half that of a plain
    $1 - 2eX_i$ near $\pi$ or of a plain $2eY_i - 1$ near 0 (the single-vector path does the
    same with $\mathbf q$, $q_0$). This is the same matrix as \eqref{eq:rodrigues-omega},
    $I + \frac{\sin\phi}{\phi}[\boldsymbol\omega]_\times +
    \frac{1 - \cos\phi}{\phi^2}[\boldsymbol\omega]_\times^2$.

    Accuracy, measured against a 60-digit reference by ``scripts/bench.py`` and asserted by
    the tests: every entry is within 1.5 machine epsilons (about 1 in the worst of a few
    hundred samples per regime) of the exact rotation of the given ``omega`` at
    $\phi = 0$, at tiny angles down to $10^{-300}$ and below, at moderate angles and at and
    near $\pi$; beyond $\pi$ the error grows like $\varepsilon\,\phi$, since the rounding of
    $\phi$ itself (relative error $\varepsilon$) moves the angle by $\varepsilon\phi$ radians.

    A single vector (shape ``(3,)``, ``float64``) takes a fast path in Python scalars
    (``math.hypot``, ``math.sin``, ``math.cos``) of a few microseconds; batches are evaluated
    in blocks of 4096 vectors with preallocated buffers, so that the temporary memory does
    not grow with the batch (it is at most about 1.7 times the output for small batches).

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
    if type(omega) is np.ndarray and omega.shape == (3,) and omega.dtype == np.float64:
        single = _exp_single(*omega.tolist())
        if single is not None:
            return single
    w = as_real_array(omega, "omega", trailing=(3,))
    if w.shape == (3,) and w.dtype == np.float64:
        single = _exp_single(*w.tolist())
        if single is not None:
            return single
    shape = w.shape[:-1]
    flat = w.reshape(-1, 3)
    n = flat.shape[0]
    out = np.empty((n, 3, 3), dtype=w.dtype)
    out9 = out.reshape(n, 9)
    size = min(n, _BLOCK)
    scratch = np.empty((16, size))
    mask = np.empty(size, dtype=bool)
    # The kernel writes each entry R_ij straight into out (a strided row of out9.T): for
    # float32 output each ufunc rounds its float64 result once, on the way out.
    rows = out9.T
    huge = False
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for start in range(0, n, _BLOCK):
            stop = min(start + _BLOCK, n)
            m = stop - start
            # A no-op for float64 (no copy); float32 blocks are widened one at a time.
            wb = flat[start:stop].astype(np.float64, copy=False)
            buf = scratch[:, :m]
            phi = buf[0]
            _norm_fast(wb, phi, buf[1])
            # The squares overflow only for |omega| > 1.3e154: such rows are redone below.
            huge |= bool(phi.max() > _HUGE)
            _exp_block(wb, phi, rows[:, start:stop], buf[1:], mask[:m])
        if huge:
            _exp_fix_huge(flat, out)
    return out.reshape((*shape, 3, 3))


def _norm_fast(w: NDArray[np.float64], phi: NDArray[np.float64], tmp: NDArray[np.float64]) -> None:
    """phi = sqrt(x^2 + y^2 + z^2) of an (m, 3) block, in place (may underflow or overflow)."""
    x, y, z = w[:, 0], w[:, 1], w[:, 2]
    np.multiply(x, x, out=phi)
    np.multiply(y, y, out=tmp)
    np.add(phi, tmp, out=phi)
    np.multiply(z, z, out=tmp)
    np.add(phi, tmp, out=phi)
    np.sqrt(phi, out=phi)


def _exp_block(
    w: NDArray[np.float64],
    phi: NDArray[np.float64],
    out: NDArray[np.floating[Any]],
    buf: NDArray[np.float64],
    small: NDArray[np.bool_],
) -> None:
    r"""Rodrigues' formula for an (m, 3) block of float64 vectors with norms phi, into out.

    ``out`` is (9, m): row 3i + j receives the entries R_ij (a view of the output or a buffer).

    In Rodrigues' own (Gibbs) parameters $c = \tan(\phi/2)\,n$:
    $R = I + \frac{2}{1 + c \cdot c}([c]_\times + [c]_\times^2)$, one tangent per vector
    (numpy's tan is vectorized and correctly rounded to within an ulp, where sin and cos are
    several times slower), and no cancellation: $\tan$ carries $\sin$ and $1 - \cos$ at once.
    """
    x, y, z = w[:, 0], w[:, 1], w[:, 2]
    h, k, ux, uy, uz, cx, cy, cz, sx, sy, sz, e, xs, ys, t = buf[:15]
    dd = k  # k is free once u is formed
    np.multiply(phi, 0.5, out=h)
    np.tan(h, out=t)
    # k = tan(h)/h = 2 tan(phi/2)/phi is 0/0 at phi = 0, and 1 to rounding below _TINY
    # (tan(h)/h = 1 + h^2/3 + ...): set it so, which keeps an underflowed or subnormal phi
    # (|omega| < 1e-154) out of the result and makes u = omega exactly there.
    np.divide(t, h, out=k)
    np.less(phi, _TINY, out=small)
    if small.any():
        k[small] = 1.0
    # u = 2c and c = tan(phi/2) n.
    np.multiply(k, x, out=ux)
    np.multiply(k, y, out=uy)
    np.multiply(k, z, out=uz)
    np.multiply(ux, 0.5, out=cx)
    np.multiply(uy, 0.5, out=cy)
    np.multiply(uz, 0.5, out=cz)
    np.multiply(cx, cx, out=sx)
    np.multiply(cy, cy, out=sy)
    np.multiply(cz, cz, out=sz)
    # e = 1/(1 + c.c) = cos^2(phi/2); near pi c.c ~ 1e32, still far from overflow. It is summed
    # from the same squares as X and Y below (not from tan^2), which keeps X + Y = 1/e
    # consistent to rounding: that halves the measured worst error.
    np.add(sx, sy, out=e)
    np.add(e, sz, out=e)
    np.add(e, 1.0, out=e)
    np.divide(1.0, e, out=e)
    e2 = h
    np.add(e, e, out=e2)
    # Diagonal: R_ii = 1 - 2e X = 2e Y - 1 with X = c_j^2 + c_k^2, Y = 1 + c_i^2 (X + Y = 1/e):
    # subtracting the smaller of 2eX, 2eY from 1 halves the rounding error of either plain
    # form (1 - 2eX near pi, 2eY - 1 near 0), and Y - X carries the sign.
    for i, (si, sj, sk) in enumerate(((sx, sy, sz), (sy, sx, sz), (sz, sx, sy))):
        np.add(sj, sk, out=xs)
        np.add(si, 1.0, out=ys)
        np.subtract(ys, xs, out=dd)
        np.minimum(xs, ys, out=ys)
        np.multiply(ys, e2, out=ys)
        np.subtract(1.0, ys, out=ys)
        np.copysign(ys, dd, out=out[4 * i])
    # Off the diagonal: 2e (c_i c_j -/+ c_k) = (e u_i) c_j -/+ e u_k; rows reused.
    ex, ey, ez, p = sx, sy, sz, xs
    np.multiply(e, ux, out=ex)
    np.multiply(e, uy, out=ey)
    np.multiply(e, uz, out=ez)
    np.multiply(ex, cy, out=p)
    np.subtract(p, ez, out=out[1])
    np.add(p, ez, out=out[3])
    np.multiply(ex, cz, out=p)
    np.add(p, ey, out=out[2])
    np.subtract(p, ey, out=out[6])
    np.multiply(ey, cz, out=p)
    np.subtract(p, ex, out=out[5])
    np.add(p, ex, out=out[7])


def _exp_fix_huge(flat: NDArray[np.floating[Any]], out: NDArray[np.floating[Any]]) -> None:
    """Redo the rows whose squared norm may have overflowed, with an exactly scaled norm."""
    w = flat.astype(np.float64, copy=False)
    rows = np.flatnonzero(np.abs(w).max(axis=-1) > _HUGE / 2.0)
    wr = np.ascontiguousarray(w[rows])
    phi, _ = _norm_scaled(wr)
    if not np.isfinite(phi).all():
        i = int(rows[np.flatnonzero(~np.isfinite(phi))[0]])
        msg = (
            f"omega's norm overflows float64 at index {i} (|omega| > 1.8e308); "
            "its rotation angle is not representable"
        )
        raise ValueError(msg)
    res = np.empty((9, len(rows)))
    _exp_block(wr, phi, res, np.empty((15, len(rows))), np.empty(len(rows), dtype=bool))
    out[rows] = res.T.reshape(-1, 3, 3)


def _exp_single(x: float, y: float, z: float) -> NDArray[np.float64] | None:
    """Rodrigues' formula for one float64 vector in Python floats; None if not finite."""
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        return None
    # hypot scales internally: no overflow or underflow, and it is accurate to < 1 ulp.
    phi = math.hypot(x, y, z)
    if not math.isfinite(phi):
        return None
    h = 0.5 * phi
    c = math.cos(h)
    # 2 sin(h)/phi -> 1 at phi -> 0; below _TINY it is 1 to rounding (and 0/0 at 0).
    g = 1.0 if phi < _TINY else 2.0 * math.sin(h) / phi
    # u = 2q (exactly omega at tiny angles), q = sin(h) n, as in _exp_block.
    ux, uy, uz = g * x, g * y, g * z
    qx, qy, qz = 0.5 * ux, 0.5 * uy, 0.5 * uz
    sx, sy, sz, cc = ux * qx, uy * qy, uz * qz, 2.0 * c * c
    d0 = _diag(sy + sz, cc + sx)
    d1 = _diag(sx + sz, cc + sy)
    d2 = _diag(sx + sy, cc + sz)
    cx, cy, cz = c * ux, c * uy, c * uz
    pxy, pxz, pyz = ux * qy, ux * qz, uy * qz
    # A flat list and a reshape build the array about twice as fast as nested lists.
    return np.array(
        [d0, pxy - cz, pxz + cy, pxy + cz, d1, pyz - cx, pxz - cy, pyz + cx, d2]
    ).reshape(3, 3)


def _diag(xs: float, ys: float) -> float:
    """1 - xs = ys - 1 (xs + ys = 2), from the smaller of the two (half the rounding)."""
    return 1.0 - xs if xs <= ys else ys - 1.0


def rotate(omega: ArrayLike, v: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""Rotate vectors $\mathbf v$ by $e^{[\boldsymbol\omega]_\times}$ without forming the matrix.

    Parameters
    ----------
    omega : array_like, shape (..., 3)
        Rotation vectors $\boldsymbol\omega = \phi\,\mathbf n$.
    v : array_like, shape (..., 3)
        Vectors to rotate. The leading shapes of ``omega`` and ``v`` broadcast against each
        other: one rotation applied to many vectors, many rotations to one vector, or
        pairwise.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        $\mathbf v' = \mathbf v\cos\phi + (\mathbf n \times \mathbf v)\sin\phi +
        \mathbf n(\mathbf n \cdot \mathbf v)(1 - \cos\phi)$, with the broadcast leading shape,
        in ``float64`` (``float32`` when both inputs are ``float32``).

    Raises
    ------
    TypeError
        If ``omega`` or ``v`` is not real numeric data.
    ValueError
        If either does not have shape ``(..., 3)``, holds a NaN or an infinity, if their
        leading shapes do not broadcast, or if the norm of ``omega`` overflows ``float64``.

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
    :func:`rodrigues.axis_angle`.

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
    try:
        lead = np.broadcast_shapes(w.shape[:-1], vec.shape[:-1])
    except ValueError:
        msg = (
            f"the leading shapes of omega {w.shape} and v {vec.shape} do not broadcast "
            "against each other"
        )
        raise ValueError(msg) from None
    dtype = np.result_type(w.dtype, vec.dtype)
    w64 = w.astype(np.float64, copy=False)
    v64 = vec.astype(np.float64, copy=False)
    phi, _ = _norm_scaled(w64)
    if not np.isfinite(phi).all():
        msg = "omega's norm overflows float64 (|omega| > 1.8e308); its angle is not representable"
        raise ValueError(msg)
    h = 0.5 * phi
    c2 = 2.0 * np.cos(h)
    # sin(h)/phi is 1/2 to rounding below _TINY (and 0/0 at phi = 0).
    tiny = phi < _TINY
    g = np.where(tiny, 0.5, np.sin(h) / np.where(tiny, 1.0, phi))
    q = g[..., None] * w64
    qxv = _cross(q, v64)
    out = np.empty((*lead, 3))
    np.multiply(c2[..., None], qxv, out=out)
    out += v64
    out += 2.0 * _cross(q, qxv)
    return out.astype(dtype, copy=False)


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The cross product of broadcastable (..., 3) arrays (np.cross without its overhead)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)
