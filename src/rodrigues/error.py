r"""How far the truncated series is from the rotation: exact error, bound, terms needed, rounding.

For a unit axis $\mathbf n$ and an angle $\phi$, the matrix $[\mathbf n]_\times$ is normal (it
is skew-symmetric) with eigenvalues $0$ and $\pm i$. So the truncation error of the exponential
series, $\Delta_N(\phi) = e^{\phi[\mathbf n]_\times} - S_N(\phi[\mathbf n]_\times)$, is the
same function of the matrix, $r_N(\phi[\mathbf n]_\times)$, with
$r_N(z) = e^z - \sum_{k<N} z^k/k!$ the remainder of the scalar series; its eigenvalues are
$r_N(0)$ and $r_N(\pm i\phi)$, with orthonormal eigenvectors. For $N \ge 1$, $r_N(0) = 0$ and
$|r_N(-i\phi)| = |r_N(i\phi)|$, hence $\|\Delta_N\|_2 = |r_N(i\phi)|$ and
$\|\Delta_N\|_F = \sqrt{2}\,|r_N(i\phi)|$, independently of the axis,
\eqref{eq:truncation-error} and \eqref{eq:frobenius-error}. For $N = 0$,
$\Delta_0 = e^{\phi[\mathbf n]_\times}$ is itself a rotation: $\|\Delta_0\|_2 = 1$ and
$\|\Delta_0\|_F = \sqrt 3$.

[`truncation_error`][] evaluates $|r_N(i\phi)|$ to about one unit in the last place for
every $\phi$ and $N$ (including values that underflow), using double-double arithmetic
(pairs of ``float64`` carrying about 32 digits) so that neither the cancellation in
$e^{i\phi} - S_N$ nor the rounding of the $N$ products in $\phi^N/N!$ shows in the result.
The rest of the module builds on it.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues import _double_double as dd
from rodrigues._engine import numpy_defaults
from rodrigues._validation import (
    as_choice,
    as_flag,
    as_positive,
    as_real_array,
    as_terms,
    at_index,
    check_output_size,
)

__all__ = [
    "lagrange_bound",
    "rounding_error_model",
    "terms_needed",
    "truncation_error",
]

_F64 = NDArray[np.float64]
_I64 = NDArray[np.int64]
_FloatArray = NDArray[np.floating[Any]]
Norm = Literal["spectral", "fro"]
_NORMS = ("spectral", "fro")

# The constant of the rounding-error model, measured (see rounding_error_model's Notes).
ROUNDING_MODEL_CONSTANT = 1.0

# Stop summing a tail once what is left is below 2^-110 of the sum: below the double-double
# working precision (2^-106), so the tail is complete to the precision it is carried in.
_TAIL_STOP = 2.0**-110
# Exponents beyond these certainly underflow / overflow once applied to a mantissa in
# [2^-130, 2^130]; clipping keeps np.ldexp in its int range.
_EXP_CLIP = 1 << 16
_R1_IS_X = 2.0**-26


def _ldexp_out(m: _F64, e: _I64) -> _F64:
    """m 2^e as float64; underflows to subnormals or 0 and overflows to inf silently."""
    with np.errstate(over="ignore", under="ignore"):
        return np.ldexp(m, np.clip(e, -_EXP_CLIP, _EXP_CLIP))


# --- the remainder |r_N(i x)| -------------------------------------------------------------------


def _add_power_of_i(re: dd.DD, im: dd.DD, a: dd.DD, k: int) -> tuple[dd.DD, dd.DD]:
    """(re, im) + i^k a."""
    r = k % 4
    if r == 0:
        return dd.add(re, a), im
    if r == 1:
        return re, dd.add(im, a)
    if r == 2:
        return dd.add(re, dd.neg(a)), im
    return re, dd.add(im, dd.neg(a))


def _tail_factor(x: _F64, n: int) -> tuple[dd.DD, dd.DD]:
    r"""T = sum_{j>=0} (i x)^j n! / (n + j)!, so that r_n(i x) = (i x)^n / n! T.

    Used only where 0 <= x <= n: the ratio of consecutive terms, x/(n + j), is below 1
    from the first step, so the terms decrease and their sum is at most about
    min(n + 1, sqrt(pi n / 2)) times |T| (|T| stays above 0.7 there): the cancellation costs
    at most a few digits out of the ~32 of double-double, nothing at float64 precision.
    """
    one = np.ones_like(x)
    zero = np.zeros_like(x)
    b: dd.DD = (one, zero.copy())
    re: dd.DD = (one.copy(), zero.copy())
    im: dd.DD = (zero.copy(), zero.copy())
    active = x > 0
    j = 0
    while active.any():
        j += 1
        b = dd.div_d(dd.mul_d(b, x), float(n + j))
        b = (np.where(active, b[0], 0.0), np.where(active, b[1], 0.0))
        re, im = _add_power_of_i(re, im, b, j)
        # what is left after term j is below b_j rho / (1 - rho), rho = x / (n + j + 1) < 1
        rest = b[0] * x / (n + j + 1 - x)
        active &= rest > _TAIL_STOP * (np.abs(re[0]) + np.abs(im[0]))
    return re, im


def _remainder_moduli(x: _F64, nmax: int, every: bool) -> _F64:
    r"""|r_M(i x)| for M = nmax (shape x.shape), or for M = 0..nmax (shape x.shape + (nmax+1,)).

    x is a 1-D float64 array of finite values >= 0, nmax >= 0. Two representations of the
    same number are used, each where it is well conditioned:

    * M < x ("head"): r_M(i x) = e^{ix} - S_M(ix), accumulated forward from
      1 - e^{ix} = 2 sin^2(x/2) - i sin x. Here the terms x^k/k! (k < M < x) increase, and
      |S_M - e^{ix}| is at least about the last term added (the minimum of |r_M(ix)| over
      2 <= M < x is 1.787..., at M = 2, x -> 2), so the sum in double-double is accurate and
      the float64 rounding of sin and cos (about 1e-16 absolute) costs at most a fraction of
      an ulp of the result.
    * M >= x ("tail"): r_M(ix) = (ix)^M/M! T_M with the tail factor of `_tail_factor`, a sum
      of decreasing terms. (A direct difference here would lose the digits of the largest
      term, up to e^x/sqrt(2 pi x), against a result that can be as small as underflow.)
      With every=True the tails for M < nmax come from the one at nmax by the backward
      recurrence r_M = r_{M+1} + (ix)^M/M!, which adds terms in increasing size and is
      stable for the same reason.

    M = 0 is 1 and M = 1 is 2|sin(x/2)| (exact formulas, one rounding each).

    x^k/k! is carried as a double-double mantissa in [1/2, 1) and an integer exponent, so
    it neither overflows nor underflows for any input; the result is rounded once.
    """
    size = x.shape[0]
    mx, ex = np.frexp(x)
    ex = ex.astype(np.int64)
    a: dd.DD = (np.ones(size), np.zeros(size))
    big_e = np.zeros(size, dtype=np.int64)
    s_half = np.sin(0.5 * x)
    # |r_1(ix)| = 2 sin(x/2), which is x to rounding below 2^-26 (relative correction
    # x^2/24): taken as x there, since x/2 loses the last bit of a subnormal x.
    r1 = np.where(x < _R1_IS_X, x, 2.0 * np.abs(s_half))
    two_s2 = dd.two_prod(2.0 * s_half, s_half)
    acc_re: dd.DD = two_s2
    acc_im: dd.DD = (-np.sin(x), np.zeros(size))

    out = np.empty((size, nmax + 1)) if every else np.empty(size)
    if every:
        out[:, 0] = 1.0
        if nmax >= 1:
            out[:, 1] = r1
    store: list[tuple[dd.DD, _I64]] = [(a, big_e.copy())]
    head_last = np.zeros(size)
    for k in range(1, nmax + 1):
        a = dd.div_d(dd.mul_d(a, mx), float(k))
        d = np.frexp(a[0])[1].astype(np.int64)
        a = dd.ldexp(a, -d)
        shift = ex + d  # x^k/k! = a 2^big_e with a back in [1/2, 1)
        big_e = big_e + shift
        if every:
            store.append((a, big_e.copy()))
        if k < nmax:
            # acc holds S_k - e^{ix}; keep it only while the head is the branch in use
            # (k + 1 < x), otherwise drop it before it can grow out of range
            live = (k + 1) < x
            acc_re = dd.ldexp(acc_re, -shift)
            acc_im = dd.ldexp(acc_im, -shift)
            acc_re, acc_im = _add_power_of_i(acc_re, acc_im, a, k)
            acc_re = (np.where(live, acc_re[0], 0.0), np.where(live, acc_re[1], 0.0))
            acc_im = (np.where(live, acc_im[0], 0.0), np.where(live, acc_im[1], 0.0))
            head = _ldexp_out(dd.abs_to_float(acc_re, acc_im), big_e)
            if every:
                out[:, k + 1] = np.where(live, head, np.nan)
            elif k + 1 == nmax:
                head_last = head

    if not every:
        if nmax == 0:
            return np.ones(size)
        if nmax == 1:
            return r1
        tail_part = x <= nmax
        result: _F64 = np.array(head_last, dtype=np.float64)
        if tail_part.any():
            xt = x[tail_part]
            t_re, t_im = _tail_factor(xt, nmax)
            at = (a[0][tail_part], a[1][tail_part])
            m = dd.abs_to_float(t_re, t_im, at)
            result[tail_part] = _ldexp_out(m, big_e[tail_part])
        return result

    # every=True: tails for nmax >= M >= max(x, 2), by the backward recurrence
    if nmax >= 2:
        t_re, t_im = _tail_factor(np.minimum(x, nmax), nmax)
        a_n, e_n = store[nmax]
        # R = i^nmax a_nmax T, scaled by 2^-e_nmax
        p_re, p_im = dd.mul(t_re, a_n), dd.mul(t_im, a_n)
        zero: dd.DD = (np.zeros(size), np.zeros(size))
        r_re, r_im = _add_power_of_i(zero, zero, p_re, nmax)
        r_re, r_im = _add_power_of_i(r_re, r_im, p_im, nmax + 1)
        e_prev = e_n
        for m_ in range(nmax, 1, -1):
            if m_ < nmax:
                a_m, e_m = store[m_]
                shift = e_prev - e_m
                r_re = dd.ldexp(r_re, shift)
                r_im = dd.ldexp(r_im, shift)
                r_re, r_im = _add_power_of_i(r_re, r_im, a_m, m_)
                e_prev = e_m
            use = m_ >= x
            r_re = (np.where(use, r_re[0], 0.0), np.where(use, r_re[1], 0.0))
            r_im = (np.where(use, r_im[0], 0.0), np.where(use, r_im[1], 0.0))
            val = _ldexp_out(dd.abs_to_float(r_re, r_im), e_prev)
            out[:, m_] = np.where(use, val, out[:, m_])
    return out


# --- public functions ----------------------------------------------------------------------------


def _check_norm(norm: Any) -> Norm:
    return "fro" if as_choice(norm, "norm", _NORMS) == "fro" else "spectral"


#: The most terms `truncation_error` and `lagrange_bound` evaluate: each term costs some 40
#: vector operations, so this limit is some seconds of work. It is above what
#: `terms_needed` asks for at its largest angle (27912 terms at 10^4 rad and the smallest
#: tolerance).
MAX_TERMS = 30_000

_TERMS_WHY = (
    " (each term costs some 40 vector operations); beyond about e |phi| + 800 terms the "
    "float64 error has underflowed to 0 anyway"
)


def _check_terms(terms: Any) -> int:
    return as_terms(terms, maximum=MAX_TERMS, why=_TERMS_WHY)


def _apply_norm(spectral: _F64, terms: _I64 | int, norm: Norm) -> _F64:
    if norm == "spectral":
        return spectral
    with np.errstate(over="ignore"):  # past the float64 range the result is inf, as documented
        return np.where(np.asarray(terms) == 0, math.sqrt(3.0), math.sqrt(2.0) * spectral)


def _as_result(values: _F64, like: _FloatArray) -> _FloatArray:
    with np.errstate(over="ignore", under="ignore"):
        return np.asarray(values.astype(like.dtype, copy=False))


@numpy_defaults
def truncation_error(
    phi: ArrayLike, terms: int, norm: Norm = "spectral", *, every: bool = False
) -> _FloatArray:
    r"""The exact truncation error $\|e^{\phi[\mathbf n]_\times} - S_N(\phi[\mathbf n]_\times)\|$.

    Parameters
    ----------
    phi : array_like
        Angles $\phi$, any shape. The error depends on $|\phi|$ only (and not on the axis).
    terms : int
        $N \ge 0$, the number of terms kept (powers $k < N$), as in
        [`rodrigues.expm_series`][].
    norm : {"spectral", "fro"}
        The matrix norm: ``"spectral"`` (the 2-norm, largest singular value) or ``"fro"``
        (Frobenius).
    every : bool
        If true, return the errors for every number of terms $0, 1, \dots, N$ at once, along
        a new last axis (one pass, cheaper than $N + 1$ calls).

    Returns
    -------
    numpy.ndarray
        The errors, shape of ``phi`` (with ``every``: ``phi.shape + (N + 1,)``), in the dtype
        of ``phi`` (``float64`` for integers). Values too large for the dtype are ``inf``;
        values below its range underflow to subnormals or 0, as the exact value rounds.

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data, ``terms`` is not an integer, or ``every`` is not
        a boolean.
    ValueError
        If ``phi`` is not finite, ``terms`` is negative or above ``MAX_TERMS`` (30000: each
        term costs some 40 vector operations; past about $e|\phi| + 800$ terms the error has
        underflowed to 0 anyway), ``norm`` is not one of the two names, or, with ``every``,
        the result would have more than $2^{26}$ entries.

    Notes
    -----
    This evaluates \eqref{eq:truncation-error},
    $\|\Delta_N\|_2 = |r_N(i\phi)| = |e^{i\phi} - \sum_{k<N} (i\phi)^k / k!|$, and, for
    ``norm="fro"``, \eqref{eq:frobenius-error}, $\|\Delta_N\|_F = \sqrt 2\,|r_N(i\phi)|$ for
    $N \ge 1$. (The module docstring derives both from the eigenvalues $0, \pm i$ of the
    normal matrix $[\mathbf n]_\times$.) For $N = 0$ the "error" is the rotation itself:
    1 in the spectral norm and $\sqrt 3$ in the Frobenius norm.

    The value is the exact one for the given ``float64`` $\phi$, rounded once: the measured
    relative error against a 60-digit mpmath evaluation is below one ulp for $N \le 200$,
    $|\phi| \le 100$ and down to underflow. Subtracting the float64 partial sum from
    $e^{i\phi}$ would instead lose everything below about $\varepsilon$ times the largest
    term. The computation has three regimes:

    * $N = 0$ and $N = 1$: $1$ and $|e^{i\phi} - 1| = 2|\sin(\phi/2)|$, in closed form.
    * $N < |\phi|$: $e^{i\phi} - S_N(i\phi)$ accumulated directly; the terms grow towards
      the last one kept and the difference is at least about that last term (its smallest
      value over $2 \le N < |\phi|$ is $1.79$), so there is little cancellation.
    * $N \ge |\phi|$: $r_N(i\phi) = \frac{(i\phi)^N}{N!} \sum_{j \ge 0}
      \frac{(i\phi)^j N!}{(N+j)!}$, the tail summed with decreasing terms until what is
      left is below $2^{-110}$ of the sum.

    Both sums, and the factor $\phi^N/N!$, are carried in double-double arithmetic with a
    separate binary exponent, so neither cancellation nor the $N$ roundings of the
    product show, and nothing overflows before the final rounding. ``float32`` input is
    evaluated in this way too and rounded once to ``float32``. The cost is $O(N)$ vector
    operations plus the length of the tail (about $\sqrt{N}$ terms when $N \approx \phi$).

    References
    ----------
    1. [Moler and Van Loan 2003](../references.md#ref-moler2003): C. Moler and C. Van Loan,
       "Nineteen dubious ways to compute the exponential of a matrix, twenty-five years later",
       SIAM Review 45(1):3-49, 2003, section 2.
    2. [Higham 2008](../references.md#ref-higham2008): N. J. Higham, "Functions of Matrices:
       Theory and Computation", SIAM, 2008, theorem 4.8 (the remainder of a matrix power
       series) and section 10.3.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.error import truncation_error
    >>> float(truncation_error(np.pi, 1))        # |e^{i pi} - 1| = 2
    2.0
    >>> float(truncation_error(1.0, 2))           # |e^i - 1 - i|
    0.4862647618817629
    >>> float(truncation_error(1e-100, 3))        # phi^3/3!, where 1 - cos cancels fully
    1.6666666666666667e-301
    >>> truncation_error(2.0, 3, every=True)      # N = 0, 1, 2, 3
    array([1.        , 1.68294197, 1.78748537, 1.2371405 ])
    >>> float(truncation_error(0.5, 4, norm="fro") / truncation_error(0.5, 4))
    1.4142135623730951
    """
    x_in = as_real_array(phi, "phi")
    n_terms = _check_terms(terms)
    which = _check_norm(norm)
    every = as_flag(every, "every")
    if every:
        check_output_size(
            x_in.size * (n_terms + 1),
            f"truncation_error(phi, {n_terms}, every=True) for phi of shape {x_in.shape}",
            "ask for fewer terms or pass fewer angles per call",
        )
    x = np.abs(x_in.astype(np.float64)).ravel()
    values = _remainder_moduli(x, n_terms, every)
    if every:
        values = values.reshape((*x_in.shape, n_terms + 1))
        values = _apply_norm(values, np.arange(n_terms + 1), which)
    else:
        values = _apply_norm(values.reshape(x_in.shape), n_terms, which)
    return _as_result(values, x_in)


def _log_power_over_factorial(x: _F64, n: _I64 | _F64) -> _F64:
    """log(x^n / n!) in float64 (about 1e-15 relative; used for sizes, not for results)."""
    lg = np.array([math.lgamma(float(k) + 1.0) for k in n.ravel()]).reshape(n.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n == 0, 0.0, n * np.log(x) - lg)


@numpy_defaults
def lagrange_bound(phi: ArrayLike, terms: int) -> _FloatArray:
    r"""The Lagrange bound $|\phi|^N / N!$ on the truncation error (spectral norm).

    Parameters
    ----------
    phi : array_like
        Angles $\phi$, any shape.
    terms : int
        $N \ge 0$, the number of terms kept.

    Returns
    -------
    numpy.ndarray
        $|\phi|^N/N!$, shape and dtype of ``phi`` (``float64`` for integers); ``inf`` if it
        exceeds the dtype's range, subnormal or 0 below it. $N = 0$ gives 1.

    Raises
    ------
    TypeError
        If ``phi`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite or ``terms`` is negative or above ``MAX_TERMS`` (30000), as
        for [`truncation_error`][].

    Notes
    -----
    This is \eqref{eq:lagrange-bound}. From the integral form of the remainder,
    $r_N(z) = \frac{z^N}{(N-1)!}\int_0^1 (1-t)^{N-1} e^{tz}\,dt$, and $|e^{ti\phi}| = 1$,
    so $\|\Delta_N\|_2 = |r_N(i\phi)| \le |\phi|^N/N!$ for $N \ge 1$ (Lagrange's form of the
    remainder of $\cos$ and $\sin$ gives the same bound for each coefficient). For
    $N < |\phi|$ the error grows with $N$ as the bound does, and the bound exceeds it by a
    factor of about $|\phi|/N$ at small $N$, about $\sqrt2$ near $N = |\phi|$; for
    $N \gg |\phi|$ it is sharp: the ratio tends to 1.
    The product $\prod_{k \le N} |\phi|/k$ is formed in double-double with a separate
    exponent, so it is correctly rounded to about one ulp with no intermediate overflow.

    Examples
    --------
    >>> from rodrigues.error import lagrange_bound, truncation_error
    >>> float(lagrange_bound(2.0, 3))        # 2^3 / 3!
    1.3333333333333333
    >>> float(lagrange_bound(100.0, 200))    # 100^200 / 200!, no overflow on the way
    1.2679769534809625e+25
    >>> bool(truncation_error(2.0, 3) <= lagrange_bound(2.0, 3))
    True
    """
    x_in = as_real_array(phi, "phi")
    n_terms = _check_terms(terms)
    x = np.abs(x_in.astype(np.float64)).ravel()
    mx, ex = np.frexp(x)
    a: dd.DD = (np.ones(x.shape), np.zeros(x.shape))
    big_e = np.zeros(x.shape, dtype=np.int64)
    for k in range(1, n_terms + 1):
        a = dd.div_d(dd.mul_d(a, mx), float(k))
        d = np.frexp(a[0])[1].astype(np.int64)
        a = dd.ldexp(a, -d)
        big_e = big_e + ex + d
    values = _ldexp_out(a[0] + a[1], big_e).reshape(x_in.shape)
    return _as_result(values, x_in)


#: The largest angle `terms_needed` accepts.
TERMS_NEEDED_MAX_ANGLE = 1e4


@numpy_defaults
def terms_needed(phi: ArrayLike, tol: float, norm: Norm = "spectral") -> NDArray[np.int64]:
    r"""The number of terms from which on the series is within ``tol`` of the rotation.

    Parameters
    ----------
    phi : array_like
        Angles $\phi$, any shape.
    tol : float
        The tolerance, a finite number $> 0$ (an absolute error; the rotation has norm 1).
    norm : {"spectral", "fro"}
        The matrix norm the error is measured in.

    Returns
    -------
    numpy.ndarray of int64
        For each angle, the smallest $N$ such that ``truncation_error(phi, M, norm) <= tol``
        for every $M \ge N$; shape of ``phi``.

    Raises
    ------
    TypeError
        If ``phi`` or ``tol`` is not real numeric data.
    ValueError
        If ``phi`` is not finite or exceeds `TERMS_NEEDED_MAX_ANGLE` ($10^4$) in absolute
        value, ``tol`` is not a finite positive number, or ``norm`` is not one of the two
        names.

    Notes
    -----
    This is \eqref{eq:terms-needed}, computed from the exact errors of [`truncation_error`][],
    not from the bound \eqref{eq:lagrange-bound} (the smallest $N \ge |\phi|$ with
    $|\phi|^N/N! \le$ ``tol`` can ask for a term more than is needed). For $N \ge |\phi|$ the
    error decreases with $N$ (proved for $N + 1 > 1.62\,|\phi|$ in the convergence chapter,
    and checked numerically below that by the tests), so this is the smallest $N$ from which
    on every error is $\le$ ``tol``, and
    ``error(N) <= tol < error(N - 1)``. It is stated "from which on" because below $|\phi|$ the
    error is not monotone: $N = 0$ has error 1 for every angle, and at $\phi = 2\pi$ the single
    term $I$ is exact while $N = 2, 3, \dots$ are not; such isolated early hits are not
    convergence and are skipped. The search ends at the first $N \ge |\phi|$ with
    $|\phi|^N/N! \le$ ``tol`` (beyond which every error is within ``tol`` by the bound), found
    by bisection. Below $|\phi| = 100$ the errors of every $M$ up to there come from one pass
    of [`truncation_error`][] with ``every=True`` for many angles at once; from $100$ on, the
    exact error is evaluated at one $M$ at a time, from the end down to the first that exceeds
    ``tol`` (usually one or two of them), which costs one scalar pass over the $N$ factors of
    $|\phi|^N/N!$.

    The work is bounded: the search ends before $e|\phi| + 750$ terms or so, at most 27912
    terms (at $|\phi| = 10^4$ with the smallest positive ``tol``, $5 \times 10^{-324}$;
    smaller tolerances do not exist in ``float64``), and the errors are tabulated for chunks
    of at most $2^{21}$ entries, so the memory does not grow with the batch. The time grows
    linearly with the number of distinct angles, and for each with the number of terms
    searched, at most the 27912 above.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.error import terms_needed, truncation_error
    >>> terms_needed([0.1, 1.0, np.pi, 10.0], 1e-15)
    array([10, 18, 28, 51])
    >>> n = int(terms_needed(np.pi, 1e-15))
    >>> bool(truncation_error(np.pi, n) <= 1e-15 < truncation_error(np.pi, n - 1))
    True
    """
    x_in = as_real_array(phi, "phi")
    which = _check_norm(norm)
    tol_f = as_positive(tol, "tol")
    x = np.abs(x_in.astype(np.float64)).ravel()
    if x.size == 0:
        return np.zeros(x_in.shape, dtype=np.int64)
    # The answer is about e|phi| + 40 terms; past this angle MAX_TERMS would not reach it.
    if x.max() > TERMS_NEEDED_MAX_ANGLE:
        where = np.unravel_index(int(np.argmax(x)), x_in.shape)
        msg = (
            f"phi must have |phi| <= {TERMS_NEEDED_MAX_ANGLE:g} for terms_needed "
            f"(about {math.e * TERMS_NEEDED_MAX_ANGLE:.0f} terms); got "
            f"{float(x_in[where])!r}{at_index(where)}; reduce the angle modulo 2 pi first"
        )
        raise ValueError(msg)
    # In the Frobenius norm the error is sqrt(2) times larger (N >= 1): compare with tol/sqrt 2.
    tol_spec = tol_f / math.sqrt(2.0) if which == "fro" else tol_f
    # Each distinct angle once, in increasing order; the search ends at the first N >= |phi|
    # whose Lagrange bound is below tol_spec (with a margin of 1e-6 in the logarithm against
    # the rounding of the logs), beyond which every error is within tol.
    values, inverse = np.unique(x, return_inverse=True)
    ends = _first_bound_below(values, math.log(tol_spec) - 1e-6)
    result = np.empty(values.shape, dtype=np.int64)
    by_table = values < _SCAN_FROM
    for i in np.flatnonzero(~by_table):
        found = _last_excess_near_end(float(values[i]), int(ends[i]), tol_f, which)
        if found is None:
            by_table[i] = True
        else:
            result[i] = found + 1
    result[by_table] = _terms_needed_by_table(values[by_table], ends[by_table], tol_f, which)
    return result[inverse.ravel()].reshape(x_in.shape)


def _first_bound_below(values: _F64, log_tol: float) -> _I64:
    """The first N >= max(ceil x, 1) with log(x^N / N!) <= log_tol, for each x >= 0.

    By bisection: the bound decreases in N from x on, and N >= max(e^2 x, -log_tol) is in,
    because x^N/N! < (e x/N)^N <= e^-N there.
    """
    lo = np.maximum(np.ceil(values), 1.0).astype(np.int64)
    hi = np.maximum(np.ceil(math.e**2 * values).astype(np.int64), math.ceil(-log_tol)) + 1
    hi = np.maximum(hi, lo)
    active = lo < hi
    while active.any():
        mid = (lo + hi) // 2
        below = _log_power_over_factorial(values, mid) <= log_tol
        hi = np.where(active & below, mid, hi)
        lo = np.where(active & ~below, mid + 1, lo)
        active = lo < hi
    return lo


def _terms_needed_by_table(values: _F64, ends: _I64, tol_f: float, which: Norm) -> _I64:
    """Last M <= end with error > tol, plus one (0 if none), from the errors of every M.

    The angles are sorted; they are tabulated in chunks of neighbours whose table stays below
    _CHUNK entries, so the memory is bounded whatever the batch.
    """
    result = np.empty(values.shape, dtype=np.int64)
    start = 0
    while start < values.size:
        nmax = int(ends[start])
        stop = start + 1
        while stop < values.size:
            wider = max(nmax, int(ends[stop]))
            if (stop - start + 1) * (wider + 1) > _CHUNK:
                break
            nmax, stop = wider, stop + 1
        errs = truncation_error(values[start:stop], nmax, which, every=True)
        bad = errs > tol_f
        result[start:stop] = np.where(
            bad.any(axis=-1), nmax + 1 - np.argmax(bad[:, ::-1], axis=-1), 0
        )
        start = stop
    return result


def _last_excess_near_end(x: float, end: int, tol_f: float, which: Norm) -> int | None:
    """The last M in [max(ceil x, end - _SCAN_WINDOW), end] with error > tol, or None if none.

    A scan down from the end of the search, evaluating the exact error of one M at a time: the
    answer is usually end - 1 or end, so this costs one product x^k/k! up to the end plus a
    few tails, against a table of every M. None sends the angle to the table.
    """
    # x^k/k! for k <= end: the steps of _remainder_moduli (a double-double mantissa in
    # [1/2, 1) and an exponent) on Python floats, the same roundings.
    mx, ex = math.frexp(x)
    hi, lo, big_e = 1.0, 0.0, 0
    first = max(math.ceil(x), end - _SCAN_WINDOW)
    kept: dict[int, tuple[float, float, int]] = {}
    for k in range(1, end + 1):
        hi, lo = dd.div_d(dd.mul_d((hi, lo), mx), float(k))
        d = math.frexp(hi)[1]
        hi, lo = math.ldexp(hi, -d), math.ldexp(lo, -d)
        big_e += ex + d
        if k >= first:
            kept[k] = (hi, lo, big_e)
    xa = np.array([x])
    for m in range(end, first - 1, -1):
        a_hi, a_lo, a_e = kept[m]
        t_re, t_im = _tail_factor(xa, m)
        modulus = dd.abs_to_float(t_re, t_im, (np.array([a_hi]), np.array([a_lo])))
        err = _apply_norm(_ldexp_out(modulus, np.array([a_e], dtype=np.int64)), m, which)
        if float(err[0]) > tol_f:
            return m
    return None


# Angles from which terms_needed scans down from the end of its search instead of tabulating
# every M (below, one table for many angles is cheaper than a scalar product per angle), and
# how far down the scan goes before it hands the angle to the table.
_SCAN_FROM = 100.0
_SCAN_WINDOW = 64

# Entries of one table of errors in terms_needed (2^21 float64: 16 MiB, and about 3 times
# that in the intermediate terms it is computed from).
_CHUNK = 2**21


@numpy_defaults
def rounding_error_model(phi: ArrayLike, terms: int, eps: float | None = None) -> _FloatArray:
    r"""A model of the rounding error of the summed series, $c\,\varepsilon\max_{k<N}\phi^k/k!$.

    Parameters
    ----------
    phi : array_like
        Angles $\phi$, any shape.
    terms : int
        $N \ge 0$, the number of terms summed.
    eps : float, optional
        The unit of rounding $\varepsilon$. By default the machine epsilon of ``phi``'s
        dtype ($2^{-52}$ for ``float64`` and integers, $2^{-23}$ for ``float32``).

    Returns
    -------
    numpy.ndarray
        The modelled error (spectral norm), shape and dtype of ``phi``; 0 for $N = 0$, and
        ``inf`` where it is above the largest float of the dtype (for example at
        $\phi = 10^{10}$, $N = 10^{11}$, whose largest term is beyond ``float64``).

    Raises
    ------
    TypeError
        If ``phi`` or ``eps`` is not real numeric data or ``terms`` is not an integer.
    ValueError
        If ``phi`` is not finite, ``eps`` is not a finite positive number, or ``terms`` is
        negative.

    Notes
    -----
    This is \eqref{eq:rounding-model}, a model and not a bound: recursive summation of terms as
    large as $T = \max_{k<N} |\phi|^k/k!$ makes rounding errors of about $\varepsilon T$ in the
    partial sums near the largest term, and when the terms later cancel down to a result of
    size 1 that absolute error stays. The largest term is at $k = \lfloor|\phi|\rfloor$ once
    $N > |\phi|$ (about $e^{|\phi|}/\sqrt{2\pi|\phi|}$), so the modelled error reaches 1 near
    $|\phi| \approx 38.8$, whatever the number of terms. The constant is $c = 1$
    (``ROUNDING_MODEL_CONSTANT``), fitted to the spectral norm of the error of
    ``expm_series(hat(omega), N)`` against the exact truncated series (high-precision
    [`rodrigues.reference.expm_series_reference`][]), with $N$ large enough that the truncation
    is negligible. The test suite holds that error between $1/20$ and $4$ times this model for
    $\phi \in [0.1, 40]$, and between $1/4$ and $2$ times for $\phi \ge 5$, where the large
    terms dominate (below $\phi \approx 1$ the error is a fraction of one rounding and the
    model, $\varepsilon$, is an upper estimate); the same constant serves ``float32`` with its
    own $\varepsilon = 2^{-23}$. The actual error fluctuates with the rounding of the
    individual terms: read the model as an order of magnitude.

    References
    ----------
    1. [Higham 2002](../references.md#ref-higham2002): N. J. Higham, "Accuracy and Stability of
       Numerical Algorithms", 2nd ed., SIAM, 2002, section 4.2 (recursive summation).
    2. [Moler and Van Loan 2003](../references.md#ref-moler2003): C. Moler and C. Van Loan,
       "Nineteen dubious ways to compute the exponential of a matrix, twenty-five years later",
       SIAM Review 45(1):3-49, 2003, section 2.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.error import rounding_error_model
    >>> float(rounding_error_model(0.5, 20)) == float(np.finfo(float).eps)   # largest term 1
    True
    >>> float(rounding_error_model(30.0, 100)) > 1e-4    # eps * 30^30/30!
    True
    """
    x_in = as_real_array(phi, "phi")
    n_terms = as_terms(terms)
    eps_f = float(np.finfo(x_in.dtype).eps) if eps is None else as_positive(eps, "eps")
    x = np.abs(x_in.astype(np.float64))
    if n_terms == 0:
        return _as_result(np.zeros(x.shape), x_in)
    # phi^k/k! grows while k < phi: its maximum over k < N is at k = min(N - 1, floor(phi))
    # (as floats: N - 1 and floor(phi) may be beyond int64, and the model is then inf anyway)
    k = np.minimum(float(n_terms - 1), np.floor(x))
    with np.errstate(over="ignore"):
        largest = np.exp(_log_power_over_factorial(np.where(k == 0, 1.0, x), k))
        values = ROUNDING_MODEL_CONSTANT * eps_f * largest
    return _as_result(values, x_in)
