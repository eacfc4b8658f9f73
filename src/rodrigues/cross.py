r"""The cross-product matrix $[\boldsymbol\omega]_\times$, its inverse, the axis-angle split and
the powers of $[\mathbf n]_\times$.

Dtypes follow `rodrigues._validation`: ``float64`` and ``float32`` input is returned in
the same dtype, integers are promoted to ``float64``, everything else is refused with a
`TypeError`. [`hat`][] only moves entries and [`vee`][] averages pairs of them, so both are
exact in either precision on floating-point input ([`vee`][] on exactly skew-symmetric
input; integers beyond $2^{53}$ are rounded once, when promoted); [`axis_angle`][] evaluates
in ``float64`` and rounds once to the input's dtype.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._engine import numpy_defaults
from rodrigues._numeric import norm_scaled
from rodrigues._validation import (
    as_integer,
    as_real_array,
    as_tolerance,
    at_index,
    first_false,
    norm_overflow_message,
)

__all__ = ["axis_angle", "hat", "power_coefficients", "vee"]

# Default relative tolerance of `vee`'s skew-symmetry check, in units of the dtype's epsilon:
# a matrix assembled from a few rounded operations (for example (R - R^T)/2 of a computed
# rotation, or hat(omega) after a change of basis) is skew to within a few eps of its scale.
_SKEW_RTOL_EPS = 16.0

# The largest float32 and float64, by itemsize: an angle above it is not representable.
_LARGEST = {4: float(np.finfo(np.float32).max), 8: float(np.finfo(np.float64).max)}


@numpy_defaults
def hat(omega: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""The cross-product matrix $[\boldsymbol\omega]_\times$ of a vector.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Vectors $\boldsymbol\omega = (\omega_1, \omega_2, \omega_3)$; any leading batch shape.

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3)
        The skew-symmetric matrices
        $\begin{pmatrix} 0 & -\omega_3 & \omega_2 \\ \omega_3 & 0 & -\omega_1 \\
        -\omega_2 & \omega_1 & 0 \end{pmatrix}$, in the dtype of ``omega`` (``float64`` for
        integer input). The entries are copies of the input's, so the result is exact for
        floating-point input (integers beyond $2^{53}$ are rounded once, when promoted).

    Raises
    ------
    TypeError
        If ``omega`` is not real numeric data (complex, boolean, object, ragged lists).
    ValueError
        If ``omega`` does not have shape ``(..., 3)`` or holds a NaN or an infinity.

    Notes
    -----
    This is \eqref{eq:hat-def}; it is built so that $[\boldsymbol\omega]_\times \mathbf v =
    \boldsymbol\omega \times \mathbf v$ for every $\mathbf v$, \eqref{eq:hat-cross}, and it is
    skew-symmetric, \eqref{eq:skew}. [`vee`][] is its inverse.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import hat
    >>> hat([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    >>> v = np.array([4.0, 5.0, 6.0])
    >>> bool(np.array_equal(hat([1.0, 2.0, 3.0]) @ v, np.cross([1.0, 2.0, 3.0], v)))
    True
    """
    w = as_real_array(omega, "omega", trailing=(3,))
    out = np.zeros((*w.shape[:-1], 3, 3), dtype=w.dtype)
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    out[..., 0, 1] = -z
    out[..., 0, 2] = y
    out[..., 1, 0] = z
    out[..., 1, 2] = -x
    out[..., 2, 0] = -y
    out[..., 2, 1] = x
    return out


@numpy_defaults
def vee(K: ArrayLike, *, atol: float | None = None) -> NDArray[np.floating[Any]]:
    r"""The vector $\boldsymbol\omega$ of a skew-symmetric matrix $K = [\boldsymbol\omega]_\times$.

    Parameters
    ----------
    K : array_like of shape (..., 3, 3)
        Skew-symmetric matrices, any leading batch shape.
    atol : float, optional
        Largest accepted $\max_{ij} |K_{ij} + K_{ji}|$ (an absolute tolerance). By default
        it is $16\,\varepsilon \max_{ij} |K_{ij}|$ per matrix, with $\varepsilon$ the
        machine epsilon of ``K``'s dtype: relative to the matrix's own scale, so that the
        check means the same for tiny and for huge matrices.

    Returns
    -------
    numpy.ndarray of shape (..., 3)
        $\boldsymbol\omega$ with $\omega_1 = (K_{32} - K_{23})/2$, $\omega_2 = (K_{13} -
        K_{31})/2$, $\omega_3 = (K_{21} - K_{12})/2$ (averaging the two copies of each
        entry, which is the nearest skew matrix's vector); exact when ``K`` is exactly skew.

    Raises
    ------
    TypeError
        If ``K`` is not real numeric data.
    ValueError
        If ``K`` does not have shape ``(..., 3, 3)``, is not finite, if ``atol`` is negative
        or not finite, or if some matrix is farther from skew-symmetric than the tolerance
        (the message gives the computed $\max |K + K^T|$, the tolerance and the batch index).

    Notes
    -----
    This is \eqref{eq:vee}, the inverse of \eqref{eq:hat-def}: ``vee(hat(w)) == w`` exactly.
    A skew-symmetric matrix has a zero diagonal, so the check on $K + K^T$ also bounds the
    diagonal.

    Examples
    --------
    >>> from rodrigues import hat, vee
    >>> vee(hat([1.0, -2.0, 0.5]))
    array([ 1. , -2. ,  0.5])
    >>> vee([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    Traceback (most recent call last):
    ...
    ValueError: K must be skew-symmetric (K^T = -K): max |K + K^T| = 2 exceeds the tolerance
    3.6e-15 (16 eps times max |K| = 1); for a matrix that is skew only to within rounding, pass
    its skew part (K - K^T)/2, or a larger atol
    """
    k = as_real_array(K, "K", trailing=(3, 3))
    eps = float(np.finfo(k.dtype).eps)
    tol_abs = None if atol is None else as_tolerance(atol, "atol")
    kt = np.swapaxes(k, -1, -2)
    scale = np.abs(k).max(axis=(-2, -1))
    tol = _SKEW_RTOL_EPS * eps * scale if tol_abs is None else np.full(scale.shape, tol_abs)
    with np.errstate(over="ignore"):
        asym = np.abs(k + kt).max(axis=(-2, -1))
    if np.isfinite(asym).all():
        bad = np.asarray(asym > tol)
        shown = asym
    else:
        # K + K^T overflows only for entries near the largest float, where halving first is
        # exact: compare the halves.
        half = np.abs(0.5 * k + 0.5 * kt).max(axis=(-2, -1))
        bad = np.asarray(half > 0.5 * tol)
        shown = half
    if bad.any():
        where = first_false(~bad)
        value = float(shown[where]) * (1.0 if shown is asym else 2.0)
        # Only a matrix whose own K + K^T overflows is reported as twice its half.
        got = f"{value:.3g}" if value < math.inf else f"2 x {float(shown[where]):.3g}"
        how = (
            f"the tolerance {float(tol[where]):.2g} ({_SKEW_RTOL_EPS:g} eps times max |K| = "
            f"{float(scale[where]):.3g})"
            if tol_abs is None
            else f"atol = {tol_abs:.3g}"
        )
        msg = (
            f"K must be skew-symmetric (K^T = -K): max |K + K^T| = {got} exceeds "
            f"{how}{at_index(where)}; for a matrix that is skew only to within rounding, pass "
            "its skew part (K - K^T)/2, or a larger atol"
        )
        raise ValueError(msg)
    out = np.empty((*k.shape[:-2], 3), dtype=k.dtype)
    with np.errstate(over="ignore"):
        # (a - b)/2 is exact for exactly skew input (a - b = 2a), unless 2a overflows.
        np.subtract(k[..., 2, 1], k[..., 1, 2], out=out[..., 0])
        np.subtract(k[..., 0, 2], k[..., 2, 0], out=out[..., 1])
        np.subtract(k[..., 1, 0], k[..., 0, 1], out=out[..., 2])
    out *= 0.5
    big = ~np.isfinite(out)
    if big.any():
        # Only entries above half the largest float overflow: halve those before subtracting
        # (exact there, while halving a subnormal first would lose it).
        pairs = ((2, 1, 1, 2), (0, 2, 2, 0), (1, 0, 0, 1))
        for c, (i, j, p, q) in enumerate(pairs):
            rows = big[..., c]
            out[..., c][rows] = 0.5 * k[..., i, j][rows] - 0.5 * k[..., p, q][rows]
    return out


@numpy_defaults
def axis_angle(omega: ArrayLike) -> tuple[NDArray[np.floating[Any]], NDArray[np.floating[Any]]]:
    r"""Split rotation vectors $\boldsymbol\omega = \phi\,\mathbf n$ into unit axis and angle.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors, any leading batch shape.

    Returns
    -------
    axis : numpy.ndarray of shape (..., 3)
        The unit vectors $\mathbf n = \boldsymbol\omega / \|\boldsymbol\omega\|$. For
        $\boldsymbol\omega = \mathbf 0$ the axis is undetermined and, by convention, is
        $\mathbf e_3 = (0, 0, 1)$.
    angle : numpy.ndarray of shape (...)
        The angles $\phi = \|\boldsymbol\omega\| \ge 0$.

    Raises
    ------
    TypeError
        If ``omega`` is not real numeric data.
    ValueError
        If ``omega`` does not have shape ``(..., 3)`` or is not finite, or if an angle is not
        representable: a norm above the largest ``float64`` (refused as by
        [`rodrigues.exp`][] and [`rodrigues.rotate`][]), or, for ``float32`` input, above the
        largest ``float32``.

    Notes
    -----
    This is \eqref{eq:axis-angle}. The norm is computed after scaling each vector by a power
    of two (an exact operation) that brings its largest component near 1, so that
    $\|\boldsymbol\omega\|$ neither underflows (components near $10^{-300}$, whose squares
    are below the smallest float) nor overflows (components near $10^{300}$): the angle
    is accurate to a few rounding errors across the whole float range, and the axis has unit
    length to rounding.

    Examples
    --------
    >>> from rodrigues import axis_angle
    >>> n, phi = axis_angle([0.0, 3.0, 4.0])
    >>> n, float(phi)
    (array([0. , 0.6, 0.8]), 5.0)
    >>> n, phi = axis_angle([3 * 2.0**-1000, 0.0, 4 * 2.0**-1000])  # squares underflow
    >>> n, float(phi) == 5 * 2.0**-1000
    (array([0.6, 0. , 0.8]), True)
    >>> axis_angle([0.0, 0.0, 0.0])[0]
    array([0., 0., 1.])
    """
    w = as_real_array(omega, "omega", trailing=(3,))
    norm, unit = norm_scaled(w.astype(np.float64, copy=False))
    # An infinite norm (and, for float32, one above float32's range) fails the comparison.
    representable = norm <= _LARGEST[w.dtype.itemsize]
    if not representable.all():
        where = first_false(representable)
        if w.dtype == np.float64:
            msg = norm_overflow_message("omega", where)
        else:
            msg = (
                f"omega must have a norm below the largest {w.dtype} ("
                f"{float(np.finfo(w.dtype).max):.3g}) for its angle to be returned in "
                f"{w.dtype}; got {float(norm[where]):.6g}{at_index(where)} (pass it as float64)"
            )
        raise ValueError(msg)
    # The convention for the zero vector: axis e_3.
    unit[norm == 0, 2] = 1.0
    # (asarray: for one vector the norm is a numpy scalar, and an array is promised)
    return unit.astype(w.dtype, copy=False), np.asarray(norm.astype(w.dtype, copy=False))


@numpy_defaults
def power_coefficients(k: int) -> tuple[int, int]:
    r"""Coefficients $(a, b)$ with $[\mathbf n]_\times^k = a\,[\mathbf n]_\times +
    b\,[\mathbf n]_\times^2$ for a unit vector $\mathbf n$.

    Parameters
    ----------
    k : int
        The power, an integer $k \ge 1$ (Python or numpy integer; not a bool or a float).

    Returns
    -------
    a, b : int
        For odd $k$: $a = (-1)^{(k-1)/2}$, $b = 0$; for even $k$: $a = 0$,
        $b = (-1)^{k/2 - 1}$. The pattern has period 4:
        $(1, 0), (0, 1), (-1, 0), (0, -1), (1, 0), \dots$ for $k = 1, 2, 3, 4, 5, \dots$

    Raises
    ------
    TypeError
        If ``k`` is not an integer (floats such as ``2.0`` and booleans are refused).
    ValueError
        If ``k < 1``: $[\mathbf n]_\times^0 = I$ is not a combination of
        $[\mathbf n]_\times$ and $[\mathbf n]_\times^2$ (they are singular and $I$ is not).

    Notes
    -----
    This is \eqref{eq:power-pattern}. It follows from \eqref{eq:n-cubed},
    $[\mathbf n]_\times^3 = -[\mathbf n]_\times$ (Cayley-Hamilton for a skew matrix with
    eigenvalues $0, \pm i$, \eqref{eq:cayley-hamilton}), by induction: multiplying by
    $[\mathbf n]_\times$ maps $(a, b)$ to $(-b, a)$.

    Examples
    --------
    >>> from rodrigues import power_coefficients
    >>> [power_coefficients(k) for k in range(1, 7)]
    [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 0), (0, 1)]
    """
    n = as_integer(k, "k", minimum=1)
    if n % 2 == 1:
        return (1 if n % 4 == 1 else -1), 0
    return 0, (1 if n % 4 == 2 else -1)
