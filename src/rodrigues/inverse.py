r"""The inverse of Rodrigues' formula: the rotation vector of a rotation matrix.

[`log`][] returns the principal rotation vector $\boldsymbol\omega = \phi\,\mathbf n$,
$0 \le \phi \le \pi$, with $e^{[\boldsymbol\omega]_\times} = R$; [`project_to_rotation`][]
returns the rotation nearest to a matrix that is only nearly one (for example a rotation
assembled from rounded entries, or read from a sensor), to be passed to [`log`][] or used
as is.

Dtypes
------
``float64`` in, ``float64`` out. The orthogonality check is done in ``float64`` and the
logarithm itself in numpy's ``longdouble`` (80-bit extended precision on x86-64 Linux; the
same as ``float64`` on platforms without it), rounded once into the result. ``float32`` input
is evaluated the same way and rounded once to ``float32`` on return, with the default
orthogonality tolerance of [`log`][] taken from ``float32``'s epsilon; integer input is
promoted to ``float64``. Everything else is refused (see `rodrigues._validation`).
"""

from __future__ import annotations

import functools
import math
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues import _half_turn as half_turn
from rodrigues._engine import RowError, Rows, batched, numpy_defaults
from rodrigues._numeric import power_of_two_scale
from rodrigues._validation import as_real_array, as_tolerance, at_index

__all__ = ["MAX_ATOL", "log", "project_to_rotation"]

#: The largest ``atol`` that `log` accepts. Up to it, every accepted matrix has a finite
#: logarithm (for NaN, the small-angle branch would need a sine above 1 with
#: tr R > 1 + 2 sqrt(3), so a diagonal entry above 1.48 and |R^T R - I| > 1.2); beyond it a
#: matrix accepted could be far from every rotation, and its logarithm would mean nothing.
MAX_ATOL = 0.5
_ATOL_WHY = (
    ": a matrix that far from orthogonal is near no one rotation; call "
    "project_to_rotation(R) first for the rotation nearest to it"
)

# Below phi = pi/6, f = phi/(2 sin phi) is asin(s)/(2s) with s = sin(phi) = ||vee(R - R^T)||/2:
# its sensitivity to the rounding of s is only s^2/3, and it avoids the trace, whose rounding,
# relative to 1 - cos(phi), is large at small angles.
_SMALL_ANGLE = math.pi / 6
# Where long double is float64 itself, f is summed from its Taylor series in s^2 below s = 1/16
# (8 terms leave a truncation below 2^-64): f = 1/2 + O(s^2) is then correct to half a rounding
# error, and it never divides by a tiny or underflowed norm. (In 80-bit long double the squares
# of float64 entries never underflow, and asin(s)/(2s) is already that accurate.)
_SERIES_S = 1.0 / 16.0
# Coefficients of asin(s)/(2s) = sum_k (2k)! / (4^k (k!)^2 (2k + 1)) s^(2k) / 2.
_ASIN_COEFFS = tuple(
    math.factorial(2 * k) / (4**k * math.factorial(k) ** 2 * (2 * k + 1)) / 2 for k in range(8)
)

# Where cos(phi) < -1/2 (phi > 2 pi/3, tr R - 1 = 2 cos(phi) < -1) the axis comes from the
# symmetric part of R: there the skew part 2 sin(phi) n has lost more than half its relative
# accuracy (its error is about eps/sin(phi) against eps/(1 - cos(phi)) for the symmetric part).
_NEAR_PI_TRACE = -1.0

# The logarithm proper is evaluated in numpy's long double, which is the x87 80-bit format
# (64-bit significand) on x86-64 Linux: its rounding errors, 2^-11 of float64's, leave only
# the final rounding to float64 and the rounding of R itself. Where long double is float64
# itself (MSVC, Apple arm64) the same code runs in float64; on aarch64 Linux
# it is IEEE quadruple precision, done in software: more accurate again, and much slower.
_WIDE = np.longdouble
_WIDE_IS_WIDER = np.finfo(_WIDE).nmant > np.finfo(np.float64).nmant

# Matrices per block: a fifteenth of the batch (the scratch, 600 bytes a matrix, and the
# transposed copy of the block that take() makes, 72, then stay below twice the output, 24
# bytes a matrix, once the batch has more than 15 * 1024 matrices), within bounds: the
# kernel's sixty or so ufunc calls per block cost little against 1024 matrices, and 4096
# stay in the L2 cache.
_BLOCK = 1024
_BLOCK_MAX = 4096
# In blocks of up to this many matrices the branches for small angles and half turns run on
# every row, and the rows that need them are kept: cheaper than gathering those rows while a
# ufunc call costs more than its arithmetic.
_DENSE = 64
_BUFSIZE = 1024
# log's constants as read-only 0-d arrays, one tuple per working dtype: shared by every call
# and thread, which can only read them.
_CONSTANTS: dict[np.dtype[Any], tuple[NDArray[Any], ...]] = {}
_ATOL: dict[np.dtype[Any], float] = {}


def _default_atol(dtype: np.dtype[Any]) -> float:
    """sqrt(eps): far above the rounding of any computed rotation, far below a wrong matrix."""
    tol = _ATOL.get(dtype)
    if tol is None:
        tol = _ATOL[dtype] = math.sqrt(float(np.finfo(dtype).eps))
    return tol


def log(R: ArrayLike, *, atol: float | None = None) -> NDArray[np.floating[Any]]:
    r"""The rotation vector $\boldsymbol\omega$, $\|\boldsymbol\omega\| \le \pi$, with
    $e^{[\boldsymbol\omega]_\times} = R$.

    Parameters
    ----------
    R : array_like of shape (..., 3, 3)
        Rotation matrices, any leading batch shape.
    atol : float, optional
        Largest accepted $\max_{ij} |(R^T R - I)_{ij}|$ ($\det R > \tfrac12$ is required as
        well, which separates rotations, $\det R = 1$, from reflections, $\det R = -1$). By default
        $\sqrt{\varepsilon}$ for the dtype of ``R`` ($1.5 \times 10^{-8}$ for ``float64``,
        $3.5 \times 10^{-4}$ for ``float32``): rotations computed in floating point are
        orthogonal to a few $\varepsilon$, so anything farther is not a rotation (pass it
        through [`project_to_rotation`][] first if it is one only approximately). At most
        $1/2$ (``rodrigues.inverse.MAX_ATOL``), below which every accepted matrix has a
        finite logarithm.

    Returns
    -------
    numpy.ndarray of shape (..., 3)
        $\boldsymbol\omega = \phi\,\mathbf n$ with $0 \le \phi \le \pi$. For $\phi < \pi$ it is
        unique. At exactly $\phi = \pi$ both $\pm\pi\mathbf n$ are logarithms, and when $R$
        does not tell them apart (its skew part is zero) the one whose largest-magnitude
        component is positive is returned.

    Raises
    ------
    TypeError
        If ``R`` is not real numeric data, or ``atol`` is not a real number.
    ValueError
        If ``R`` does not have shape ``(..., 3, 3)``, is not finite, if ``atol`` is negative,
        not finite or above ``MAX_ATOL`` ($1/2$), or if some matrix is not a rotation within
        ``atol``: the message gives the computed $\max |R^T R - I|$ or $\det R$ and the batch
        index.

    Notes
    -----
    The angle is \eqref{eq:log-angle},
    $\phi = \operatorname{atan2}(\|\mathbf a\|, \operatorname{tr} R - 1)$ with
    $\mathbf a = \operatorname{vee}(R - R^T) = 2\sin\phi\,\mathbf n$ and
    $\operatorname{tr} R - 1 = 2\cos\phi$ (\eqref{eq:trace}); unlike
    $\arccos((\operatorname{tr} R - 1)/2)$ it keeps full relative accuracy at $\phi \to 0$ and
    full accuracy at $\phi \to \pi$, where arccos loses half the digits.

    For $\cos\phi \ge -1/2$ the vector is $\boldsymbol\omega = \frac{\phi}{2\sin\phi}\,\mathbf a$
    (\eqref{eq:log-axis}). Below $\phi = \pi/6$ the factor is computed from
    $s = \sin\phi = \|\mathbf a\|/2$ alone, as $\arcsin(s)/(2s)$: it does not use the
    trace, whose rounding is large relative to $1 - \cos\phi$ at small angles, and in
    ``longdouble`` (whose range holds the squares of the smallest ``float64`` differences)
    it is $1/2$ plus a small correction, correct to far below a ``float64`` rounding, down to
    the subnormals (tiny angles come out to rounding). Where ``longdouble`` is ``float64``
    itself, the factor is summed from its Taylor series
    $\frac12(1 + s^2/6 + 3s^4/40 + \dots)$ (8 terms) for $s < 1/16$, which never divides by
    a tiny or underflowed norm, and the trace is summed as $2 + \sum_i (R_{ii} - 1)$, exact
    differences for $R_{ii} \ge 1/2$, so that its rounding is that of $1 - \cos\phi$.

    All of this is evaluated in ``numpy.longdouble`` (64-bit significand on x86-64 Linux), and
    each component of $\boldsymbol\omega$ is rounded to ``float64`` once: the skew part,
    the trace, the norm, $\operatorname{atan2}$ and the products then add errors about
    $2^{-11}$ of a ``float64`` rounding, and what is left is the final rounding and the
    rounding of $R$ itself. Where ``longdouble`` is ``float64`` (Windows, macOS on arm64) the
    same formulas run in ``float64``, accurate to up to 2.0 machine epsilons instead (the
    tests check that path too, by forcing it).

    For $\cos\phi < -1/2$, where $\mathbf a$ is small and dominated by rounding near $\pi$, the
    axis comes from the symmetric part, \eqref{eq:log-near-pi}:
    $\frac{R + R^T}{2} - \cos\phi\, I = (1 - \cos\phi)\,\mathbf n\mathbf n^T$; its column
    $k$ with the largest diagonal entry $d_k = (1 - \cos\phi)\,n_k^2$ gives
    $\mathbf n = \text{column}_k / \|\text{column}_k\|$ without cancellation (here
    $1 - \cos\phi = (3 - \operatorname{tr}R)/2 \ge 3/2$ and $d_k \ge (1 - \cos\phi)/3$). The sign
    of $\mathbf n$ is the one with $\mathbf n \cdot \mathbf a \ge 0$ ($\sin\phi > 0$), where
    $\mathbf a$ is the skew part of the rotation nearest to $R$ (to first order,
    $\mathbf a - \frac12\operatorname{vee}(RE - (RE)^T)$ with $E = R^TR - I$), so that a
    rounding error of $R$ comparable to $\sin\phi$ does not choose the sign.

    Accuracy: for rotations computed in ``float64`` (by [`rodrigues.exp`][], or rounded from
    exact ones), every component is within 1 machine epsilon of the logarithm of the rotation
    nearest to the given matrix, relative to $\|\boldsymbol\omega\|$, in every regime of
    angles, $\phi = \pi$ included (with 80-bit ``longdouble``; a matrix pushed off a rotation
    by a few units in the last place in a chosen direction near $\pi$ can come out slightly
    beyond it); 0 at $\phi = 0$
    and at tiny angles, where $\boldsymbol\omega$ is exactly half the skew part. The round
    trip $e^{[\log R]_\times}$ returns $R$ to within 5 machine epsilons (entrywise, for
    rotations computed by [`rodrigues.exp`][]). It cannot be exact: such an
    $R$ is itself up to about $2.7\,\varepsilon$ from a rotation, and near $\pi$ one unit
    in the last place of $\boldsymbol\omega$ moves $R$ by up to about $2\,\varepsilon$;
    through correctly rounded log and exp the same matrices come back within about
    $2\,\varepsilon$. The tests assert these bounds against a 60-digit reference
    ([`rodrigues.reference.log_reference`][]); the page
    [Performance and accuracy](../performance.md) shows the errors and the speed beside
    SciPy's, which ``log`` is no slower than at any batch size.

    Every matrix takes the same operations alone and in any batch, so ``log(R)`` and
    ``log(R[None])[0]`` are the same bits: a single ``float64`` matrix runs the batch
    kernel's operations, in the same order, on Python floats and ``longdouble`` scalars
    (the batch kernel itself where the matrix is refused or the sign at a half turn is in
    doubt): two codes written to the same operations in the same order, which the tests
    compare bit for bit over every branch. Batches are evaluated in blocks of a fifteenth of
    the batch (from 1024 to 4096 matrices) with preallocated buffers, so that the temporary
    memory stays below about twice the output for batches of more than 15 360 matrices (and
    below about 0.7 MB for smaller ones); the branches for small angles and half turns run
    only where a row of the block needs them. At a half turn the sign test
    needs the nearest rotation's skew part, which is of the size of a rounding error: it is
    evaluated in double-double arithmetic, so that exact half turns cost a small multiple of
    other rotations, and exact rational arithmetic is
    left to the (practically never seen) cases that double-double cannot decide.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import exp, log
    >>> w = np.array([0.3, -1.2, 0.4])
    >>> bool(np.allclose(log(exp(w)), w, rtol=1e-15, atol=0))
    True
    >>> log(np.diag([-1.0, -1.0, 1.0]))  # a half turn about e_3: +pi e_3 by convention
    array([0.        , 0.        , 3.14159265])
    >>> log(np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    ValueError: R must be a rotation (det R = +1); got det R = -1
    """
    # Non-finite entries make R^T R - I non-finite: the check of each block finds them, and
    # the finiteness test runs only then (or before an error about atol), for its message.
    r = as_real_array(R, "R", trailing=(3, 3), finite=False)
    if atol is None:
        tol = _default_atol(r.dtype)
    else:
        try:
            tol = as_tolerance(atol, "atol", maximum=MAX_ATOL, why=_ATOL_WHY)
        except (TypeError, ValueError):
            as_real_array(r, "R", trailing=(3, 3))
            raise
    if r.shape == (3, 3) and r.dtype == np.float64 and _WIDE is np.longdouble and _WIDE_IS_WIDER:
        one = _log_one(cast("NDArray[np.float64]", r), tol)
        if one is not None:
            return one
    n = r.size // 9
    # Blocks of a fifteenth of the batch, within bounds (see _BLOCK).
    block = max(1, min(n, max(_BLOCK, min(_BLOCK_MAX, n // 15))))
    return batched(
        functools.partial(_log_kernel, tol=tol),
        r,
        name="R",
        trailing=2,
        width=3,
        scratch=_Scratch,
        block=block,
        bufsize=_BUFSIZE,
        # Entries near the largest float overflow R^T R - I to inf: refused there, quietly;
        # and nothing in the blocks warns or raises, whatever the caller's error state.
        quiet=True,
    )


def _log_kernel(
    r: NDArray[np.float64], s: _Scratch, out: NDArray[np.floating[Any]], *, tol: float
) -> None:
    """The rotation vectors of an (m, 3, 3) block, into the (3, m) ``out``: refuse what is
    not a rotation within tol, then the logarithm in extended precision (see _WIDE), each
    component rounded once into out."""
    worst = _check_rotation_block(r, s, tol)
    _log_block(r, s, out, worst)


def _log_one(r: NDArray[np.float64], tol: float) -> NDArray[np.float64] | None:
    r"""`_log_kernel()` for one float64 rotation, on Python floats (the check) and long
    double scalars (the logarithm): the same operations in the same order, so the same bits,
    without the fixed cost of some sixty ufunc calls on one matrix.
    None where the batch kernel is needed: a matrix refused (for the message) or near a half
    turn with its sign in doubt.

    This restates the kernel line for line: with `rodrigues.closed_form._exp_one`, the library's
    one exception to "one formula is written once" (see CONTRIBUTING.md). A change to either
    is made to both. What holds them together is `tests/library/test_bitwise.py`, in
    `test_one_matrix_takes_the_scalar_path_with_the_batch_bits` (6500 rotations, every
    branch, each against its row of one batched call, and counted: nearly all, and over 500
    of each branch, must come through here), and in the batches of mixed rotations whose
    every row is compared with the single call.
    """
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r.tolist()
    # R^T R - I, entry by entry: |c_j|^2 - 1 and c_j . c_(j+1) for the columns c_j, summed
    # over the rows in order.
    c0, c1, c2 = (r00, r10, r20), (r01, r11, r21), (r02, r12, r22)
    gram = [abs(((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2]) - 1.0) for a in (c0, c1, c2)]
    gram += [
        abs((a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]) for a, b in ((c0, c1), (c1, c2), (c2, c0))
    ]
    if not all(g <= tol for g in gram):
        return None
    det = (r00 * (r11 * r22 - r12 * r21) + r01 * (r12 * r20 - r10 * r22)) + r02 * (
        r10 * r21 - r11 * r20
    )
    if not det > 0.5:
        return None
    wide = _WIDE
    # a = vee(R - R^T) = 2 sin(phi) n (eq:log-parts); t = tr R - 1 = 2 cos(phi) (eq:trace)
    a0, a1, a2 = wide(r21) - r12, wide(r02) - r20, wide(r10) - r01
    t = ((_MINUS_ONE + r00) + r11) + r22
    sn = _sqrt(((_TINY_WIDE + a0 * a0) + a1 * a1) + a2 * a2)
    phi = _arctan2(sn, t)  # eq:log-angle
    if t >= _NEAR_PI_TRACE:
        # omega = phi / (2 sin phi) a (eq:log-axis), the factor from sin phi alone at small
        # angles (see _SMALL_ANGLE)
        f = phi / sn if phi >= _SMALL_ANGLE else _arcsin(sn * _HALF_WIDE) / sn
        return np.array([float(a0 * f), float(a1 * f), float(a2 * f)])
    # Near a half turn (eq:log-near-pi): twice (R + R^T)/2 - cos(phi) I = (1 - cos phi) n n^T,
    # its column k of the largest diagonal entry (the first of equal ones) along n.
    d0, d1, d2 = (wide(r00) + r00) - t, (wide(r11) + r11) - t, (wide(r22) + r22) - t
    s12, s02, s01 = wide(r21) + r12, wide(r02) + r20, wide(r10) + r01
    if d0 >= d1 and d0 >= d2:
        n0, n1, n2 = d0, s01, s02
    elif d1 >= d2:
        n0, n1, n2 = s01, d1, s12
    else:
        n0, n1, n2 = s02, s12, d2
    norm = _sqrt((n0 * n0 + n1 * n1) + n2 * n2)
    dot = (a0 * n0 + a1 * n1) + a2 * n2
    # The sign of n: that of n . a where it clears the rounding of R (see
    # rodrigues._half_turn); in doubt, the batch kernel decides.
    if not abs(dot) / norm > 576.0 * (max(gram) + 4.0 * _EPS) ** 2 + _WIDE_EPS * 8.0:
        return None
    scale = _copysign(phi, dot) / norm
    return np.array([float(n0 * scale), float(n1 * scale), float(n2 * scale)])


_MINUS_ONE = np.longdouble(-1.0)
_HALF_WIDE = np.longdouble(0.5)
_TINY_WIDE = np.ldexp(np.longdouble(1.0), -16000)
_sqrt, _arctan2, _arcsin, _copysign = np.sqrt, np.arctan2, np.arcsin, np.copysign
_EPS = float(np.finfo(np.float64).eps)
_WIDE_EPS = float(np.finfo(np.longdouble).eps)


def _where(flat_index: int, shape: tuple[int, ...]) -> str:
    """' at index (i, j)' (the batch index) for a flat row index, or '' for a single matrix."""
    return at_index(np.unravel_index(flat_index, shape)) if shape else ""


# The rows of a block's scratch ``zf``, as flat indices 3i + j of the entries R_ij, all
# gathered from the block by one take(): first the entries log() reads, (R_21, R_02, R_10),
# (R_12, R_20, R_01) and the diagonal, copied into long double in one call; then the
# operands of the check's products, each a contiguous run of rows: R_i(j+d) for d = 0, 1
# (the orthogonality check), u = (R_1(j+1), R_1(j+2)) and v = (R_2(j+2), R_2(j+1)) (the
# determinant). (Contiguous operands of the working dtype: ufunc calls that widen their
# operands or step through strided views cost two to four times a plain one on small blocks.)
_LOG_ENTRIES = [7, 2, 3, 5, 6, 1, 0, 4, 8]
_GRAM_ENTRIES = [3 * i + (j + d) % 3 for i in range(3) for d in range(2) for j in range(3)]
_DET_ENTRIES = [3 + (j + 1 + p) % 3 for p in range(2) for j in range(3)] + [
    6 + (j + 2 - p) % 3 for p in range(2) for j in range(3)
]
_ENTRIES = np.array(_LOG_ENTRIES + _GRAM_ENTRIES + _DET_ENTRIES)
# Column k of the symmetric part (row k here), as rows of (d_0, d_1, d_2, s_12, s_02, s_01).
_NEAR_PI_COLUMNS = np.array([[0, 5, 4], [5, 1, 3], [4, 3, 2]])


class _Scratch:
    """The buffers of `log()` for blocks of m matrices, one layout for every m; named views
    into them (plain slices of whole rows); and its constants as 0-d arrays of the working
    dtype (cheaper operands than Python floats)."""

    __slots__ = (
        *("a", "dense", "det", "diag", "f", "gram", "gram_left", "gram_right", "half", "m"),
        *("near_pi", "one", "one64", "phi", "phi_t", "prod", "q", "row0", "small", "sn"),
        *("sq", "t", "tiny", "trace_tmp", "two", "u", "v", "wide", "wide_entries", "x", "y"),
        "zf",
    )

    def __init__(self, m: int) -> None:
        wide = _WIDE
        self.m, self.wide = m, np.dtype(wide)
        # Small blocks run their branches on every row (see _DENSE); the layout is the same.
        self.dense = m <= _DENSE
        self.zf = zf = np.empty((len(_ENTRIES), m))
        self.wide_entries = np.empty((9, m), dtype=wide)
        self.x, self.y, self.diag = self.wide_entries.reshape(3, 3, m)
        # gram_right[i, d, j] = R_i(j+d); gram_left[i, 0, j] = R_ij, broadcast over d:
        # gram[d, j] = sum_i R_ij R_i(j+d). det R = sum_j R_0j (u_0j v_0j - u_1j v_1j).
        self.gram_right = zf[9:27].reshape(3, 2, 3, m)
        self.gram_left = self.gram_right[:, 0:1]
        self.row0 = self.gram_right[0, 0]
        self.u, self.v = zf[27:33].reshape(2, 3, m), zf[33:39].reshape(2, 3, m)
        # The wide rows: a = vee(R - R^T), phi, t = tr R - 1, sn = |a|, f, and the squares of
        # a over f (which is written after them).
        buf = np.empty((9, m), dtype=wide)
        self.a, self.phi, self.t, self.sn, self.f = buf[0:3], buf[3], buf[4], buf[5], buf[6]
        self.phi_t, self.sq, self.trace_tmp = buf[3:5], buf[6:9], buf[6:9]
        # The squares are summed from this: 0, or where long double is wider a number below
        # half a unit of any nonzero sum of squares of float64 differences, which keeps sn = 0
        # out of the divisions.
        self.tiny = np.ldexp(wide(1.0), -16000) if _WIDE_IS_WIDER else wide(0.0)
        # The products of the check, over the wide rows (not yet in use then) where they fit;
        # their sums over i, the entries of R^T R - I, in the first of them.
        if buf.nbytes >= 18 * m * 8:
            self.prod = buf.view(np.float64).reshape(3, 2, 3, m)
        else:
            self.prod = np.empty((3, 2, 3, m))
        self.gram = self.prod[0]
        self.q = self.prod.reshape(-1)[: 6 * m].reshape(2, 3, m)
        self.det = self.prod.reshape(-1)[6 * m : 7 * m]
        kept = _CONSTANTS.get(self.wide)
        if kept is None:
            values = (1.0, 2.0, 0.5, _SMALL_ANGLE, _NEAR_PI_TRACE)
            kept = (*(np.array(c, dtype=wide) for c in values), np.array(1.0))
            for constant in kept:
                constant.flags.writeable = False
            kept = _CONSTANTS.setdefault(self.wide, kept)
        self.one, self.two, self.half, self.small, self.near_pi, self.one64 = kept

    def fits(self, m: int) -> bool:
        return self.m == m and self.wide == _WIDE


def _gram_entries(r: NDArray[np.float64], s: _Scratch) -> NDArray[np.float64]:
    """Fill the scratch ``s`` with the entries of the (m, 3, 3) block ``r``; return the six
    $|R^T R - I|$ entries of each matrix, (2, 3, m) (a view into the scratch)."""
    r.reshape(s.m, 9).T.take(_ENTRIES, axis=0, out=s.zf, mode="wrap")
    np.copyto(s.wide_entries, s.zf[0:9])
    # The six distinct entries of R^T R - I, dot products of columns summed over the rows in
    # order: gram[0, j] = |c_j|^2 - 1 and gram[1, j] = c_j . c_(j+1).
    gram: NDArray[np.float64] = s.gram
    prod = s.prod
    np.multiply(s.gram_left, s.gram_right, out=prod)
    np.add(gram, prod[1], out=gram)
    np.add(gram, prod[2], out=gram)
    np.subtract(gram[0], s.one64, out=gram[0])
    np.abs(gram, out=gram)
    return gram


def _check_rotation_block(r: NDArray[np.float64], s: _Scratch, tol: float) -> float:
    """Raise `RowError` unless every matrix of the block is finite, orthogonal within tol
    and has det 1.

    Fills the scratch ``s`` with the block's entries; returns the largest $|R^T R - I|$
    entry of the block.
    """
    gram = _gram_entries(r, s)
    worst = float(np.maximum.reduce(gram, axis=None))
    if not worst < math.inf:
        # NaN or inf: refused as such if an entry is not finite (the first one of the block).
        bad = ~np.isfinite(r)
        if bad.any():
            row, i, j = (int(k) for k in np.argwhere(bad)[0])
            raise RowError(row, f"R must be finite; got {r[row, i, j]}{{where}}", (i, j))
    if not worst <= tol:
        g = gram.reshape(6, -1)
        i = int(np.argmax(g.max(axis=0)))
        msg = (
            f"R must be a rotation matrix (orthogonal, R^T R = I): max |R^T R - I| = "
            f"{float(g[:, i].max()):.3g} exceeds atol = {tol:.3g}{{where}}; "
            "for a matrix that is a rotation only approximately (rounded or measured entries), "
            "call project_to_rotation(R) first, or pass a larger atol"
        )
        raise RowError(i, msg)
    # Orthogonal within tol, so det R is +-1 within about 2 tol: its sign separates rotations
    # from reflections. (Over the products, and over gram, no longer needed.)
    q, det = s.q, s.det
    np.multiply(s.u, s.v, out=q)
    np.subtract(q[0], q[1], out=q[0])
    np.multiply(q[0], s.row0, out=q[0])
    np.add.reduce(q[0], axis=0, out=det)
    if not float(np.minimum.reduce(det)) > 0.5:
        i = int(np.argmin(det))
        msg = f"R must be a rotation (det R = +1); got det R = {float(det[i]):.6g}{{where}}"
        raise RowError(i, msg)
    return worst


def _log_block(
    r: NDArray[np.float64], s: _Scratch, out: NDArray[np.floating[Any]], gram_max: float
) -> None:
    """out = the principal rotation vectors of an (m, 3, 3) block of ``float64`` rotations.

    ``s`` is the scratch as `_check_rotation_block()` left it, with the block's entries as
    rows (the ones it reads already in ``_WIDE``); ``gram_max`` is the largest $|R^T R - I|$
    entry of the block, which bounds how far its matrices are from rotations. Evaluated in
    ``_WIDE`` (see `log()`), each component rounded once, on the way into ``out``.
    """
    a, t, sn, phi, f = s.a, s.t, s.sn, s.phi, s.f
    # a = vee(R - R^T) = 2 sin(phi) n (eq:log-parts).
    np.subtract(s.x, s.y, out=a)
    # t = tr R - 1 = 2 cos(phi) (eq:trace). In long double the three float64 diagonal entries
    # add up with errors of order 2^-64; where long double is float64 itself, t is summed as
    # 2 + sum (R_ii - 1) instead: each R_ii - 1 is exact (Sterbenz) for R_ii >= 1/2, so the
    # trace's rounding is then that of 1 - cos(phi), not of 3.
    if _WIDE_IS_WIDER:
        np.add.reduce(s.diag, axis=0, out=t, initial=-1.0)
    else:
        np.subtract(s.diag, s.one, out=s.trace_tmp)
        np.add.reduce(s.trace_tmp, axis=0, out=t)
        np.add(t, s.two, out=t)
    # sn = |a| = 2 sin(phi)
    np.multiply(a, a, out=s.sq)
    np.add.reduce(s.sq, axis=0, out=sn, initial=s.tiny)
    np.sqrt(sn, out=sn)
    # phi = atan2(2 sin, 2 cos) (eq:log-angle): accurate at 0 and at pi, unlike arccos of the
    # trace.
    np.arctan2(sn, t, out=phi)
    # omega = f a with f = phi / (2 sin phi) (eq:log-axis)
    np.divide(phi, sn, out=f)
    # The least angle and trace say whether any row needs the branches below.
    least_phi, least_t = np.minimum.reduce(s.phi_t, axis=1)
    dense = s.dense
    if least_phi < _SMALL_ANGLE:
        # Small angles: f from sin(phi) alone, without the trace (see _SMALL_ANGLE).
        small = Rows(phi < s.small, dense=dense)
        small.put(f, _small_angle_factor(small.take(sn), s))
    np.multiply(a, f, out=out)
    if least_t < _NEAR_PI_TRACE:
        # Near a half turn: the axis from the symmetric part (eq:log-near-pi). (The entries'
        # copies are the callee's alone, freed as soon as it is done with them.)
        near = Rows(t < s.near_pi, dense=dense)
        entries = [near.take(s.diag), near.take(s.x), near.take(s.y)]
        a_, t_, phi_ = near.take(a), near.take(t), near.take(phi)
        v = _near_pi(entries, a_, t_, phi_, near=near, r=r, gram_max=gram_max)
        near.put(out, v)


def _small_angle_factor(sn: NDArray[np.floating[Any]], s: _Scratch) -> NDArray[np.floating[Any]]:
    """phi/(2 sin phi) from sn = 2 sin(phi) < 1 for phi < pi/6, without the trace."""
    half: NDArray[np.floating[Any]] = np.multiply(sn, s.half)
    if _WIDE_IS_WIDER:
        factor: NDArray[np.floating[Any]] = np.arcsin(half) / sn
        return factor
    x = half * half
    f = np.full_like(half, _ASIN_COEFFS[-1])
    for coeff in _ASIN_COEFFS[-2::-1]:
        f *= x
        f += coeff
    mid = half >= _SERIES_S
    if mid.any():
        f[mid] = np.arcsin(half[mid]) / sn[mid]
    return f


def _near_pi(
    entries: list[NDArray[np.floating[Any]]],
    a: NDArray[np.floating[Any]],
    t: NDArray[np.floating[Any]],
    phi: NDArray[np.floating[Any]],
    *,
    near: Rows,
    r: NDArray[np.float64],
    gram_max: float,
) -> NDArray[np.floating[Any]]:
    r"""Rotation vectors, as (3, k) rows, where cos(phi) < -1/2, from the symmetric part
    (eq:log-near-pi).

    The arguments are k columns of the block's rows: ``entries`` = [the diagonal,
    (R_21, R_02, R_10), (R_12, R_20, R_01)] (a list, emptied once read), a = vee(R - R^T),
    ``t`` = tr R - 1 and the angle, taken by ``near`` (the rows of the block near a half
    turn); ``r`` is the block and ``gram_max`` its largest $|R^T R - I|$ entry, from the
    check. Every matrix takes the same operations in any batch.
    """
    wide = t.dtype
    # Twice (R + R^T)/2 - cos(phi) I = (1 - cos phi) n n^T: the diagonal 2 R_ii - t and the
    # sums s_12, s_02, s_01 (the factors 2 are exact and cancel in n, so they are never undone).
    sym = np.empty((6, t.shape[0]), dtype=wide)
    np.add(entries[0], entries[0], out=sym[0:3], dtype=wide)
    np.subtract(sym[0:3], t, out=sym[0:3])
    np.add(entries[1], entries[2], out=sym[3:6], dtype=wide)
    entries.clear()
    # The column k of the largest diagonal entry (1 - cos phi) n_k^2 >= (1 - cos phi)/3: no
    # cancellation (the first of equal ones). Its direction is n.
    n = sym[0:3].argmax(axis=0).choose(sym.take(_NEAR_PI_COLUMNS, axis=0))
    # Its norm, and n . a: the products go over sym, no longer needed.
    products, norm = sym[0:3], sym[3]
    np.multiply(n, n, out=products)
    np.add(products[0], products[1], out=norm)
    np.add(norm, products[2], out=norm)
    np.sqrt(norm, out=norm)
    np.multiply(a, n, out=products)
    dot = np.add(products[0], products[1])
    np.add(dot, products[2], out=dot)
    # The sign of n: that of n . a, a = vee(R - R^T) = 2 sin(phi) n, for the rotation
    # nearest to R (see rodrigues._half_turn).
    sphi = half_turn.signed_angles(
        phi,
        dot,
        products=products,
        norm=norm,
        a=a,
        n=n,
        r=r,
        rows=near.rows,
        valid=near.valid,
        gram_max=gram_max,
        exact=_nearest_skew_sign,
    )
    # omega = phi n / |n| with the sign.
    np.divide(sphi, norm, out=sphi)
    n *= sphi
    vectors: NDArray[np.floating[Any]] = n
    return vectors


# The exact sign test at a half turn, looked up here on every call (so that the bench can
# count how often it is reached).
_nearest_skew_sign = half_turn.exact_sign

# The singular values of a float64 SVD are correct to a few eps times the largest.
_SVD_ROUNDING = 4.0 * float(np.finfo(np.float64).eps)


def _unscaled(s: NDArray[np.float64], exponent: NDArray[Any]) -> NDArray[np.float64]:
    """The (k, 3) singular values of the matrices M, from those of M scaled by 2^-exponent."""
    with np.errstate(over="ignore"):
        values: NDArray[np.float64] = np.ldexp(s, np.asarray(exponent)[..., None]).reshape(-1, 3)
    return values


@numpy_defaults
def project_to_rotation(M: ArrayLike) -> NDArray[np.floating[Any]]:
    r"""The rotation nearest to each matrix $M$ (in the Frobenius norm).

    Parameters
    ----------
    M : array_like of shape (..., 3, 3)
        Matrices, typically rotations spoiled by rounding, measurement or interpolation.

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3)
        $Q = U \operatorname{diag}(1, 1, \det(UV^T))\, V^T$ from the singular value
        decomposition $M = U \Sigma V^T$: orthogonal with $\det Q = +1$ to rounding. For
        $\det M > 0$ this is the orthogonal factor of the polar decomposition $M = QH$.

    Raises
    ------
    TypeError
        If ``M`` is not real numeric data.
    ValueError
        If ``M`` does not have shape ``(..., 3, 3)``, is not finite, or its nearest rotation
        is not unique (the criterion of the Notes; then several rotations are equally near,
        and none is returned). Any scale is accepted: the matrix is scaled by a power of two
        (exact) before its singular value decomposition, which does not change the nearest
        rotation.

    Notes
    -----
    This solves the orthogonal Procrustes problem restricted to rotations (Kabsch, 1976;
    Umeyama, 1991): among all rotations $Q$, $\|M - Q\|_F$ is least for the one above. The
    third singular vector's sign is flipped when $\det(UV^T) = -1$ so that the result is a
    rotation and not a reflection.

    Uniqueness: with singular values $\sigma_1 \ge \sigma_2 \ge \sigma_3 \ge 0$, the
    nearest rotation is unique if and only if
    $\sigma_2 + \operatorname{sign}(\det M)\,\sigma_3 > 0$. Minimising $\|M - Q\|_F$
    is maximising $\operatorname{tr}(W\Sigma)$ over $W = U^T Q V$ with $\det W =
    \det(UV^T)$: for $\det M > 0$ the maximum $\sigma_1 + \sigma_2 + \sigma_3$ is reached
    at $W = I$ alone unless $\sigma_2 = \sigma_3 = 0$ (rank below 2); for $\det M < 0$ the
    maximum $\sigma_1 + \sigma_2 - \sigma_3$ is reached at $\operatorname{diag}(1, 1, -1)$
    alone unless $\sigma_2 = \sigma_3$ (so $-I$ and $\operatorname{diag}(2, 1, -1)$ are
    refused, and $\operatorname{diag}(1, 10^{-15}, 10^{-15})$, whose nearest rotation is $I$,
    is not); at $\det M = 0$ both read $\sigma_2 > 0$. It is applied with the
    decomposition's rounding: refused where that sum is at most $4\varepsilon\sigma_1$.

    For a matrix within $\delta$ of a rotation the result is within about $\delta$ of $M$,
    and it is the rotation whose logarithm [`rodrigues.reference.log_reference`][] computes.

    References
    ----------
    N. J. Higham, "Functions of Matrices: Theory and Computation", SIAM, 2008, chapter 8.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import exp, project_to_rotation
    >>> M = exp([0.2, 0.1, -0.3]) + 1e-6 * np.arange(9.0).reshape(3, 3)
    >>> Q = project_to_rotation(M)
    >>> bool(np.allclose(Q.T @ Q, np.eye(3), rtol=0, atol=1e-15))
    True
    >>> round(float(np.linalg.det(Q)), 12)
    1.0
    """
    m = as_real_array(M, "M", trailing=(3, 3))
    m64 = m.astype(np.float64, copy=False)
    # The nearest rotation does not change with a positive scale: a power of two (exact)
    # bringing the largest entry near 1 keeps the singular values of huge or subnormal
    # matrices in range.
    exponent = power_of_two_scale(m64.reshape((*m64.shape[:-2], 9)))
    u, s, vt = np.linalg.svd(np.ldexp(m64, -exponent[..., None, None]))
    # sign(det M) = det(U V^T) = +-1.
    d = np.where(np.linalg.det(u) * np.linalg.det(vt) < 0, -1.0, 1.0)
    # The uniqueness criterion of the Notes, up to the decomposition's own rounding.
    gap = s[..., 1] + d * s[..., 2]
    degenerate = gap <= _SVD_ROUNDING * s[..., 0]
    if degenerate.any():
        i = int(np.flatnonzero(degenerate.reshape(-1))[0])
        where = _where(i, m.shape[:-2])
        sign = "+" if d.reshape(-1)[i] > 0 else "-"
        msg = (
            "M must have a unique nearest rotation (sigma_2 + sign(det M) sigma_3 > 0 for its "
            "singular values sigma_1 >= sigma_2 >= sigma_3); got singular values "
            f"{np.array2string(_unscaled(s, exponent)[i], precision=3)} and det M of sign "
            f"{sign}{where}: the nearest rotation is not unique"
        )
        raise ValueError(msg)
    # Flip the last singular vector where det(U V^T) = -1 (a reflection).
    u[..., :, 2] *= d[..., None]
    q = u @ vt
    # One Newton-Schulz step Q <- Q (3I - Q^T Q)/2 removes the SVD's own orthogonality error
    # (a few eps) to second order, leaving Q orthogonal to rounding.
    q = 1.5 * q - 0.5 * (q @ (np.swapaxes(q, -1, -2) @ q))
    result: NDArray[np.floating[Any]] = q.astype(m.dtype, copy=False)
    return result
