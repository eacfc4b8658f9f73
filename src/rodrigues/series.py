r"""Truncated exponential series: of a matrix, of $\sin$ and $1 - \cos$, and of $e^{i\phi}$.

Everything here sums the series *as written*, term after term, in the working precision. That
is deliberate: these functions are the objects the site studies, including how the plain
summation loses accuracy in floating point once the terms grow large (the "hump" of the chapter
on floating point). Nothing is scaled and squared, reordered or compensated; for an accurate
rotation matrix use [`rodrigues.exp`][] (Rodrigues' formula), and for the exact size of the
truncation error use [`rodrigues.truncation_error`][].

The meaning of ``terms`` is the same everywhere: with $N$ = ``terms``, the powers
$k = 0, 1, \dots, N - 1$ of the exponential series are kept. So ``expm_series(A, 0)`` is the
empty sum (the zero matrix), ``expm_series(A, 1)`` is $I$, ``sin_series(phi, N)`` keeps the odd
$k < N$ and ``one_minus_cos_series(phi, N)`` the even $2 \le k < N$, which makes
``regrouped_series(omega, N)`` equal to ``expm_series(hat(omega), N)`` in exact arithmetic.

Dtypes follow `rodrigues._validation`: ``float64`` and ``float32`` input is summed in its own
precision and returned in the same dtype (the complex results of [`euler_series`][] are
``complex128`` and ``complex64``), integers are promoted to ``float64``.

The terms $|\phi|^k/k!$ grow to about $e^{|\phi|}/\sqrt{2\pi|\phi|}$ before they shrink, and
the recurrence $t_k = t_{k-1}\phi/k$ multiplies by $\phi$ before it divides by $k$, so for a
large enough argument (about $|\phi| > 707$ in ``float64``, $|\phi| > 87$ in ``float32``, and
sooner for matrices with huge entries, whose products overflow on the way) a term or a partial
sum leaves the dtype's range. Rather than return infinities or NaNs with numpy warnings, every
function here then raises [`SeriesOverflowError`][] (an `OverflowError` and a `ValueError`),
naming the argument, the value (the angle for the scalar series) and the term $k$ at which it
happened. Nothing is rescaled or rerouted to another method: the series is the object studied.

The work is bounded by the argument, not by ``terms``: the terms shrink once $k > |\phi|$ and
soon underflow to exactly zero, after which every later term is zero as well and adds nothing,
so the summation stops there with the same result, bit for bit, as summing all of them
(``sin_series(1.0, 10**9)`` stops at the first power past $k = 178$, where $1/k!$ has
underflowed). Nothing is kept
but the running term and sum. [`euler_partial_sums`][] returns every partial sum, so its memory
is its result's: it refuses a result of more than $2^{26}$ entries with a `ValueError` before
allocating it.
"""

from __future__ import annotations

from typing import Any, NoReturn

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._engine import numpy_defaults
from rodrigues._numeric import norm_scaled
from rodrigues._validation import (
    as_real_array,
    as_terms,
    at_index,
    check_output_size,
    first_false,
    norm_overflow_message,
)
from rodrigues.cross import hat

__all__ = [
    "SeriesOverflowError",
    "euler_partial_sums",
    "euler_series",
    "expm_series",
    "one_minus_cos_series",
    "regrouped_series",
    "sin_series",
]

_FloatArray = NDArray[np.floating[Any]]
_ComplexArray = NDArray[np.complexfloating[Any, Any]]


class SeriesOverflowError(OverflowError, ValueError):
    r"""A term or a partial sum of a series does not fit in the floating-point dtype.

    Raised by every function of [`rodrigues.series`][] instead of returning infinities or
    NaNs. It is an `OverflowError` (the result is out of range, as for
    ``math.exp(1000)``) and a `ValueError` (the argument's value is too large for the
    series in its dtype), so either ``except`` clause catches it. The message names the
    argument, its offending value and the term $k$ of the series at which the overflow
    happened.
    """


def _overflow(
    name: str,
    value: str,
    k: int,
    dtype: np.dtype[Any],
    *,
    term_overflowed: bool,
    what: str,
    growth: str = "|phi|^k/k! up to k = |phi|",
) -> NoReturn:
    """Raise [`SeriesOverflowError`][] for the term ``k`` of a series."""
    real = np.finfo(dtype)
    where = (
        f"computing the term {what} at k = {k}"
        if term_overflowed
        else f"the partial sum up to k = {k}"
    )
    msg = (
        f"{name} is too large to sum the series in {real.dtype}: {value}; {where} overflows "
        f"(the largest {real.dtype} is {float(real.max):.4g}). The terms grow like "
        f"{growth} before they shrink; for the rotation itself use rodrigues.exp"
    )
    raise SeriesOverflowError(msg)


def _check_scalar_sum(
    total: NDArray[Any],
    term: NDArray[Any],
    k: int,
    x: _FloatArray,
    *,
    name: str,
    angle: str,
    what: str = "phi^k/k!",
) -> None:
    """Raise if the partial sum ``total`` of a scalar series at ``x`` is not finite."""
    ok = np.isfinite(total)
    if ok.all():
        return
    index = first_false(ok)
    value = f"{angle} = {float(x[index])!r}{at_index(index)}"
    _overflow(
        name,
        value,
        k,
        x.dtype,
        term_overflowed=not bool(np.isfinite(term[index])),
        what=what,
    )


@numpy_defaults
def expm_series(A: ArrayLike, terms: int) -> _FloatArray:
    r"""The truncated Taylor series $S_N(A) = \sum_{k=0}^{N-1} A^k / k!$ of $e^A$.

    Parameters
    ----------
    A : array_like of shape (..., n, n)
        Square matrices of any size $n$, any leading batch shape.
    terms : int
        $N \ge 0$, the number of terms kept: the powers $k = 0, \dots, N - 1$.
        ``terms=0`` is the empty sum, the zero matrix; ``terms=1`` is $I$.

    Returns
    -------
    numpy.ndarray of shape (..., n, n)
        $S_N(A)$ in the dtype of ``A`` (``float64`` for integer input).

    Raises
    ------
    TypeError
        If ``A`` is not real numeric data, or ``terms`` is not an integer (booleans and
        floats are refused).
    ValueError
        If ``A`` is not a (batch of) square matrices or is not finite, or ``terms`` is
        negative.
    SeriesOverflowError
        If a term $A^k/k!$ (or the product $T_{k-1}A$ it is computed from) or a partial sum
        overflows the dtype, which happens when $\|A\|$ is large (for
        $A = [\boldsymbol\omega]_\times$ the terms peak near
        $e^{\phi}/\sqrt{2\pi\phi}$, so at about $\phi > 707$ in ``float64``) or its entries
        are huge. The message gives the index of the first such matrix in the batch, its
        spectral norm and $k$. A subclass of `OverflowError` and of
        `ValueError`.

    Notes
    -----
    This is the partial sum \eqref{eq:expm-partial} of the series \eqref{eq:expm-series}.
    It is computed by the naive recurrence

    $T_0 = I, \qquad T_k = T_{k-1} A / k, \qquad S_N = T_0 + T_1 + \dots + T_{N-1},$

    one matrix product and one division per term, accumulated left to right in the working
    precision. No scaling and squaring is done, on purpose: in ``float64`` the rounding
    error of each addition is of the order of $\varepsilon$ times the largest partial sum,
    so when the terms first grow (for $\|A\| \gg 1$ the largest is about
    $\|A\|^{k}/k!$ at $k \approx \|A\|$) and then cancel, the result keeps an absolute error
    of about $\varepsilon \max_k \|A\|^k / k!$ however many terms are added. This is the
    behaviour \eqref{eq:rounding-model} describes and the reason Moler and Van Loan list the
    plain Taylor series among the "dubious" ways [1]; production codes scale the matrix
    first [2], [3]. Each term costs one $n \times n$ product, so the cost is
    $O(N n^3)$ per matrix.

    References
    ----------
    1. [Moler and Van Loan 1978](../references.md#ref-moler1978): C. Moler and C. Van Loan,
       "Nineteen dubious ways to compute the exponential of a matrix", SIAM Review
       20(4):801-836, 1978; [Moler and Van Loan 2003](../references.md#ref-moler2003):
       "... twenty-five years later", SIAM Review 45(1):3-49, 2003, section 2 (Taylor series).
    2. [Higham 2008](../references.md#ref-higham2008): N. J. Higham, "Functions of Matrices:
       Theory and Computation", SIAM, 2008, chapter 10.
    3. [Al-Mohy and Higham 2009](../references.md#ref-almohy2009): A. H. Al-Mohy and N. J.
       Higham, "A new scaling and squaring algorithm for the matrix exponential", SIAM J.
       Matrix Anal. Appl. 31(3):970-989, 2009.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.series import expm_series
    >>> expm_series(np.zeros((2, 2)), 0)
    array([[0., 0.],
           [0., 0.]])
    >>> expm_series([[0.0, 1.0], [0.0, 0.0]], 5)   # nilpotent: e^A = I + A exactly
    array([[1., 1.],
           [0., 1.]])
    >>> A = np.array([[0.0, -1.0], [1.0, 0.0]])    # e^A turns the plane by 1 radian
    >>> bool(np.allclose(expm_series(A, 20), [[np.cos(1), -np.sin(1)],
    ...                                       [np.sin(1), np.cos(1)]]))
    True
    """
    a = as_real_array(A, "A", trailing=(-2, -2))
    n_terms = as_terms(terms)
    total = np.zeros(a.shape, dtype=a.dtype)
    if n_terms == 0:
        return total
    term = np.broadcast_to(np.eye(a.shape[-1], dtype=a.dtype), a.shape).copy()
    total += term
    # Overflow is detected on the partial sums (an infinite or NaN term makes the sum so)
    # and reported, instead of numpy's warnings and a meaningless result.
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        for k in range(1, n_terms):
            term = (term @ a) / a.dtype.type(k)
            if not term.any():
                # Every later term is exactly zero too, and adding zeros changes nothing.
                break
            total += term
            ok = np.asarray(np.isfinite(total).all(axis=(-2, -1)))
            if not ok.all():
                _matrix_overflow(a, term, ok, k)
    return total


def _matrix_overflow(a: _FloatArray, term: _FloatArray, ok: NDArray[np.bool_], k: int) -> NoReturn:
    index = first_false(ok)
    with np.errstate(all="ignore"):
        norm = float(np.linalg.norm(a[index].astype(np.float64), ord=2))
    value = f"spectral norm ||A||_2 = {norm:.6g}{at_index(index)}"
    term_overflowed = not bool(np.isfinite(term[index]).all())
    _overflow(
        "A",
        value,
        k,
        a.dtype,
        term_overflowed=term_overflowed,
        what="A^k/k!",
        growth="||A||^k/k! up to k = ||A||",
    )


def _phi_array(phi: ArrayLike) -> _FloatArray:
    return as_real_array(phi, "phi")


def _alternating_sum(
    x: _FloatArray, n_terms: int, parity: int, name: str, angle: str
) -> _FloatArray:
    """s_N (parity 1) or c_N (parity 0) at x: the signed terms of one parity, k >= parity + 1.

    The terms x^k/k! are formed by t_k = t_{k-1} x / k and summed as they come (none is
    kept). Once every term has underflowed to zero, every later one is zero as well and the
    sum is final: the loop stops there, so the work is bounded by x, not by ``n_terms``.
    """
    total = np.zeros(x.shape, dtype=x.dtype)
    first = 1 if parity == 1 else 2
    term = np.ones(x.shape, dtype=x.dtype)
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        for k in range(1, n_terms):
            term = term * x / x.dtype.type(k)
            if k < first or k % 2 != parity:
                continue
            if not term.any():
                break
            total = total + term if k % 4 == first else total - term
            _check_scalar_sum(total, term, k, x, name=name, angle=angle)
    if parity == 1 and n_terms >= 2:
        # s_N is odd, but a zero sum is +0 in IEEE arithmetic (0 + t_1 loses the sign of
        # phi = -0.0): give zeros the sign of phi, as s_N(-phi) = -s_N(phi) asks.
        total = np.where(total == 0, np.copysign(total, x), total)
    return np.asarray(total)


@numpy_defaults
def sin_series(phi: ArrayLike, terms: int) -> _FloatArray:
    r"""The partial sum $s_N(\phi) = \sum_{k < N,\ k \text{ odd}} (-1)^{(k-1)/2} \phi^k / k!$.

    Parameters
    ----------
    phi : array_like
        Angles $\phi$ (any real values, any shape).
    terms : int
        $N \ge 0$: the odd powers $k < N$ are kept, so $s_0 = s_1 = 0$, $s_2 = s_3 = \phi$,
        $s_4 = s_5 = \phi - \phi^3/6$, ...

    Returns
    -------
    numpy.ndarray
        $s_N(\phi)$, same shape and dtype as ``phi`` (0-d for a scalar).

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite or ``terms`` is negative.
    SeriesOverflowError
        If a term $|\phi|^k/k!$ that is summed (or the product of the term before and $\phi$
        it is computed from), or the partial sum, overflows the dtype (about $|\phi| > 707$
        in ``float64``, $|\phi| > 87$ in ``float32``, when enough terms are kept to reach the
        largest ones).
        The message names the first such angle, its index and $k$. A subclass of
        `OverflowError` and `ValueError`.

    Notes
    -----
    This is \eqref{eq:sin-partial}: the coefficient of $[\mathbf n]_\times$ once the powers
    of $[\mathbf n]_\times$ in $S_N(\phi[\mathbf n]_\times)$ are regrouped,
    \eqref{eq:regrouped}. It is also the imaginary part of [`euler_series`][]. The terms
    $\phi^k/k!$ are formed by the recurrence $t_k = t_{k-1}\phi/k$ and added in increasing
    $k$, in the working precision.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.series import sin_series
    >>> sin_series([0.5, 1.0], 4)       # phi - phi^3/6
    array([0.47916667, 0.83333333])
    >>> bool(abs(sin_series(1.0, 30) - np.sin(1.0)) < 1e-15)
    True
    """
    x = _phi_array(phi)
    return _alternating_sum(x, as_terms(terms), 1, "phi", "phi")


@numpy_defaults
def one_minus_cos_series(phi: ArrayLike, terms: int) -> _FloatArray:
    r"""The partial sum $c_N(\phi) = \sum_{2 \le k < N,\ k \text{ even}} (-1)^{k/2+1}\phi^k/k!$.

    Parameters
    ----------
    phi : array_like
        Angles $\phi$ (any real values, any shape).
    terms : int
        $N \ge 0$: the even powers $2 \le k < N$ are kept, so $c_0 = c_1 = c_2 = 0$,
        $c_3 = c_4 = \phi^2/2$, $c_5 = c_6 = \phi^2/2 - \phi^4/24$, ...

    Returns
    -------
    numpy.ndarray
        $c_N(\phi)$, same shape and dtype as ``phi`` (0-d for a scalar).

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite or ``terms`` is negative.
    SeriesOverflowError
        If a term $\phi^k/k!$ that is summed (or the product it is computed from), or the
        partial sum, overflows the dtype (see [`sin_series`][]). A subclass of
        `OverflowError` and `ValueError`.

    Notes
    -----
    This is \eqref{eq:cos-partial}, the partial sum of $1 - \cos\phi$: the coefficient of
    $[\mathbf n]_\times^2$ in the regrouped series \eqref{eq:regrouped}. The $k = 0$ term
    of $\cos$ is not part of it (it is the $I$ of the regrouped series), so
    $1 - \operatorname{Re}\,$``euler_series(phi, N)`` equals $c_N(\phi)$ for $N \ge 1$.
    Terms are formed by $t_k = t_{k-1}\phi/k$ and added in increasing $k$.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.series import one_minus_cos_series
    >>> float(one_minus_cos_series(1.0, 5))     # 1/2 - 1/24
    0.4583333333333333
    >>> bool(abs(one_minus_cos_series(1.0, 30) - (1 - np.cos(1.0))) < 1e-15)
    True
    """
    x = _phi_array(phi)
    return _alternating_sum(x, as_terms(terms), 0, "phi", "phi")


@numpy_defaults
def regrouped_series(omega: ArrayLike, terms: int) -> _FloatArray:
    r"""The regrouped series $I + s_N(\phi)[\mathbf n]_\times + c_N(\phi)[\mathbf n]_\times^2$.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors $\boldsymbol\omega = \phi\mathbf n$, any leading batch shape.
    terms : int
        $N \ge 0$, the number of terms of the exponential series kept (see
        [`expm_series`][]). For $N = 0$ the result is the zero matrix (the $I$ is the
        $k = 0$ term, kept only when $N \ge 1$).

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3)
        The matrices, in the dtype of ``omega`` (``float64`` for integers).

    Raises
    ------
    TypeError
        If ``omega`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``omega`` does not have shape ``(..., 3)``, is not finite, or ``terms`` is
        negative.
    SeriesOverflowError
        If a summed term $\phi^k/k!$ of $s_N$ or $c_N$ (or the product it is computed from) or
        a partial sum overflows the dtype, $\phi = \|\boldsymbol\omega\|$ (see
        [`sin_series`][]); the message names the angle and the index of the first such
        vector. A subclass of `OverflowError` and `ValueError`.

    Notes
    -----
    This is \eqref{eq:regrouped}. Since $[\mathbf n]_\times^3 = -[\mathbf n]_\times$,
    \eqref{eq:n-cubed}, every power $k \ge 1$ of $\phi[\mathbf n]_\times$ is
    $\pm\phi^k$ times $[\mathbf n]_\times$ (odd $k$) or $[\mathbf n]_\times^2$ (even $k$),
    so in exact arithmetic the result equals ``expm_series(hat(omega), terms)``: the same
    $N$ terms, grouped by the matrix they multiply. In floating point the two differ by
    rounding only. Here $\phi = \|\boldsymbol\omega\|$ is computed as
    [`rodrigues.axis_angle`][] computes it (scaled by a power of two: no overflow or
    underflow), $\mathbf n = \boldsymbol\omega/\phi$, and $s_N$, $c_N$ come from
    [`sin_series`][] and [`one_minus_cos_series`][]. At $\boldsymbol\omega = 0$ the axis
    is undefined but $s_N(0) = c_N(0) = 0$, so the result is $I$ for $N \ge 1$.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import hat
    >>> from rodrigues.series import expm_series, regrouped_series
    >>> omega = np.array([0.3, -0.2, 0.9])
    >>> bool(np.allclose(regrouped_series(omega, 7), expm_series(hat(omega), 7),
    ...                  rtol=0, atol=1e-15))
    True
    >>> regrouped_series([0.0, 0.0, 0.0], 3)
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    w = as_real_array(omega, "omega", trailing=(3,))
    n_terms = as_terms(terms)
    norm, _ = norm_scaled(w.astype(np.float64, copy=False))
    if not np.isfinite(norm).all():
        raise SeriesOverflowError(norm_overflow_message("omega", first_false(np.isfinite(norm))))
    with np.errstate(over="ignore"):
        phi = norm.astype(w.dtype)
    if not np.isfinite(phi).all():
        where = first_false(np.isfinite(phi))
        msg = (
            f"omega is too large to sum the series in {w.dtype}: its angle "
            f"{float(norm[where]):.6g}{at_index(where)} is above the largest {w.dtype}; "
            "for the rotation itself use rodrigues.exp"
        )
        raise SeriesOverflowError(msg)
    s = _alternating_sum(phi, n_terms, 1, "omega", "angle |omega|")
    c = _alternating_sum(phi, n_terms, 0, "omega", "angle |omega|")
    safe = np.where(phi > 0, phi, np.ones_like(phi))
    axis = np.where((phi > 0)[..., None], w / safe[..., None], np.zeros_like(w))
    k1 = hat(axis)
    k2 = k1 @ k1
    eye = np.eye(3, dtype=w.dtype) if n_terms >= 1 else np.zeros((3, 3), dtype=w.dtype)
    # s_N and c_N were checked: they stay far below the top of the range (the terms they
    # are summed from overflow long before their cancelling sums come near it), so this
    # combination of them with entries of size at most 1 is finite.
    return eye + s[..., None, None] * k1 + c[..., None, None] * k2


@numpy_defaults
def euler_series(phi: ArrayLike, terms: int) -> _ComplexArray:
    r"""The partial sum $\sum_{k=0}^{N-1} (i\phi)^k / k!$ of Euler's $e^{i\phi}$.

    Parameters
    ----------
    phi : array_like
        Real angles $\phi$, any shape.
    terms : int
        $N \ge 0$, the number of terms kept (powers $k = 0, \dots, N - 1$; $N = 0$ gives 0).

    Returns
    -------
    numpy.ndarray
        Complex partial sums, same shape as ``phi``: ``complex128`` for ``float64`` (and
        integer) input, ``complex64`` for ``float32``.

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite or ``terms`` is negative.
    SeriesOverflowError
        If a term $(i\phi)^k/k!$ (or the product it is computed from) or the partial sum
        overflows the dtype (see [`sin_series`][]). A subclass of `OverflowError` and `ValueError`.

    Notes
    -----
    This is \eqref{eq:euler-partial}. Its real part is $1 - c_N(\phi)$ (for $N \ge 1$) and
    its imaginary part is $s_N(\phi)$, the two coefficients of the regrouped matrix series
    \eqref{eq:regrouped}; the modulus of its difference from $e^{i\phi}$ is the spectral
    norm of the matrix truncation error, \eqref{eq:truncation-error}. The terms are formed
    by $t_k = t_{k-1}\, i\phi / k$ and added in increasing $k$. See
    [`euler_partial_sums`][] for all partial sums at once.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.series import euler_series
    >>> complex(euler_series(2.0, 3))     # 1 + 2i + (2i)^2/2
    (-1+2j)
    >>> bool(abs(euler_series(np.pi, 40) + 1) < 1e-14)
    True
    """
    x = _phi_array(phi)
    return _euler_sums(x, as_terms(terms), keep_all=False)


@numpy_defaults
def euler_partial_sums(phi: ArrayLike, terms: int) -> _ComplexArray:
    r"""All the partial sums $S_0, S_1, \dots, S_N$ of Euler's series, in one array.

    Parameters
    ----------
    phi : array_like
        Real angles $\phi$, any shape.
    terms : int
        $N \ge 0$, the last number of terms.

    Returns
    -------
    numpy.ndarray of shape phi.shape + (N + 1,)
        Entry ``[..., m]`` is $S_m = \sum_{k<m} (i\phi)^k/k!$, so entry 0 is 0, entry 1 is 1
        and entry ``N`` is ``euler_series(phi, N)``. ``complex128`` for ``float64`` (and
        integer) input, ``complex64`` for ``float32``.

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite or ``terms`` is negative.
    SeriesOverflowError
        If a term or a partial sum overflows the dtype, as in [`euler_series`][].

    Notes
    -----
    Consecutive partial sums of \eqref{eq:euler-partial} are the vertices of the polygonal
    path from 0 to (near) $e^{i\phi}$ in the complex plane: each step is one term
    $(i\phi)^k/k!$, a quarter turn from the previous one. The sums are accumulated exactly
    as [`euler_series`][] does, so the last entry equals it bit for bit.

    Examples
    --------
    >>> from rodrigues.series import euler_partial_sums
    >>> euler_partial_sums(1.0, 3).tolist()     # 0, 1, 1 + i, 1 + i - 1/2
    [0j, (1+0j), (1+1j), (0.5+1j)]
    """
    x = _phi_array(phi)
    return _euler_sums(x, as_terms(terms), keep_all=True)


def _euler_sums(x: _FloatArray, n_terms: int, *, keep_all: bool) -> _ComplexArray:
    """S_N (keep_all=False) or S_0..S_N along a new last axis, summed term by term.

    As in `_alternating_sum`, the loop stops once every term is zero (the later partial sums
    all equal the last one), so the work is bounded by x; the memory is the result's.
    """
    ctype = np.result_type(x.dtype, np.complex64)
    out = None
    if keep_all:
        check_output_size(
            x.size * (n_terms + 1),
            f"euler_partial_sums(phi, {n_terms}) for phi of shape {x.shape}",
            "ask for fewer terms (the partial sums stop changing once phi^k/k! underflows "
            "to zero) or pass fewer angles per call",
        )
        out = np.zeros((*x.shape, n_terms + 1), dtype=ctype)
    iphi = (1j * x).astype(ctype)
    term = np.ones(x.shape, dtype=ctype)
    total = np.zeros(x.shape, dtype=ctype)
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        for k in range(n_terms):
            if k > 0:
                term = term * iphi / x.dtype.type(k)
                if not term.any():
                    if out is not None:
                        out[..., k + 1 :] = total[..., None]
                    break
            total = total + term
            _check_scalar_sum(total, term, k, x, name="phi", angle="phi", what="(i phi)^k/k!")
            if out is not None:
                out[..., k + 1] = total
    return np.asarray(total) if out is None else out
