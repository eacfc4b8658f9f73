r"""High-precision references (mpmath) for tests and figures.

Each function takes ``float64`` input, reads every entry as the exact binary number it is,
evaluates the mathematical object in ``dps`` significant decimal digits (60 by default) with
mpmath, and returns the result rounded to the nearest ``float64`` (subnormals included). So
the returned array is the correctly rounded exact value, except in the rare case where the
exact value lies within about $10^{-\text{dps}}$ (relative) of a rounding boundary. With
``as_mpmath=True`` the high-precision values themselves are returned, in a numpy array of
dtype ``object`` holding ``mpmath.mpf`` (or ``mpc``) numbers, for tests that need more than
``float64`` (for example to measure an error that is itself below ``float64``'s resolution).

The functions loop over the batch in Python, at roughly a millisecond per vector or matrix:
they are references, not fast paths.

The working precision is raised where the mathematics takes digits away: by the number of
digits of a large angle (whose rounding in ``dps`` digits would otherwise move the rotation)
and by the digits that cancel in a sum whose terms are larger than its result. Every
function does bounded work: ``dps`` is at most ``MAX_DPS`` (1000), ``terms`` at most
``rodrigues.error.MAX_TERMS`` (30000), the series stop once the rest of the sum is below the
working precision, and a computation that would need more than ``MAX_WORKING_DIGITS``
(3000) significant digits is refused with a `ValueError` that says so, rather than run for
minutes (for example a series of an angle above about 6500 summed past its largest term).

mpmath is an optional dependency (the ``reference`` extra); it is imported when a function is
called, and a missing install raises an `ImportError` saying how to get it.

Two screens need no mpmath: `exp_long_double` and `log_long_double` evaluate the same objects
in numpy's ``longdouble``, by other formulas than the library's, vectorised and unrounded,
with their precision stated where ``longdouble`` is wider than ``float64``. The tests and the
benchmark estimate the errors of $10^5$ samples with them and measure only the largest
against the references.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rodrigues._validation import (
    as_choice,
    as_flag,
    as_integer,
    as_real_array,
    as_terms,
    at_index,
)
from rodrigues.error import MAX_TERMS

__all__ = [
    "euler_series_reference",
    "exp_long_double",
    "exp_reference",
    "expm_series_reference",
    "log_long_double",
    "log_reference",
    "truncation_error_reference",
]

Norm = Literal["spectral", "fro"]

#: The largest ``dps`` accepted.
MAX_DPS = 1000
#: The most significant digits any reference works in (``dps`` plus the digits an angle's
#: size or a cancellation takes): beyond it, a reference refuses rather than run for minutes.
MAX_WORKING_DIGITS = 3000
_LN10 = math.log(10.0)


def _mpmath() -> Any:
    try:
        import mpmath  # noqa: PLC0415  (optional dependency, imported on use)
    except ImportError as exc:
        msg = (
            "rodrigues.reference needs mpmath, which is not installed; install the "
            "'reference' extra: pip install 'rodrigues[reference]' (or pip install mpmath)"
        )
        raise ImportError(msg) from exc
    return mpmath


def _check_dps(dps: Any) -> int:
    return as_integer(
        dps, "dps", minimum=20, maximum=MAX_DPS, why=" (digits beyond float64's 17 are for tests)"
    )


def _check_terms(terms: Any) -> int:
    return as_terms(terms, maximum=MAX_TERMS, why=" (the limit of rodrigues.error)")


def _working_digits(digits: int, extra: float, what: str) -> int:
    """``digits + extra`` rounded up, or a ValueError beyond MAX_WORKING_DIGITS."""
    total = digits + math.ceil(max(extra, 0.0))
    if total > MAX_WORKING_DIGITS:
        msg = (
            f"{what} would need {total} significant digits of working precision, more than "
            f"the limit of {MAX_WORKING_DIGITS}; use a smaller angle or fewer terms"
        )
        raise ValueError(msg)
    return total


def _log10_largest_term(x: float, n: int) -> float:
    """log10 of max_{k<n} x^k/k! for x >= 0, n >= 1 (the terms grow while k < x)."""
    if x <= 0.0 or n <= 1:
        return 0.0
    k = min(n - 1, math.floor(x))
    return max(0.0, (k * math.log(x) - math.lgamma(k + 1)) / _LN10)


@contextmanager
def _precision(mp: Any, dps: int) -> Iterator[None]:
    with mp.workdps(dps):
        yield


def _to_float(mp: Any, x: Any) -> float:
    """Round an mpf to the nearest float64, subnormals included (a single rounding)."""
    if not mp.isfinite(x):
        return float(x)
    if x == 0:
        return 0.0
    if abs(x) < mp.ldexp(1, -1022):
        # below the normal range the spacing is 2^-1074: round x 2^1074 to an integer
        with mp.workprec(2 * int(mp.mp.prec) + 64):
            n = int(mp.nint(x * mp.ldexp(1, 1074)))
        return math.ldexp(n, -1074)
    with mp.workprec(53):
        return float(+x)  # mpmath's default rounding is to nearest


def _out(mp: Any, values: NDArray[Any], as_mpmath: bool, complex_: bool = False) -> NDArray[Any]:
    if as_mpmath:
        return values
    flat = values.ravel()
    if complex_:
        res = np.array(
            [complex(_to_float(mp, v.real), _to_float(mp, v.imag)) for v in flat],
            dtype=np.complex128,
        )
    else:
        res = np.array([_to_float(mp, v) for v in flat], dtype=np.float64)
    return res.reshape(values.shape)


def _hat_mp(mp: Any, w: list[Any]) -> Any:
    x, y, z = w
    return mp.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def _matrix_to_object(m: Any, n: int) -> NDArray[Any]:
    out = np.empty((n, n), dtype=object)
    for i in range(n):
        for j in range(n):
            out[i, j] = m[i, j]
    return out


def exp_reference(omega: ArrayLike, dps: int = 60, *, as_mpmath: bool = False) -> NDArray[Any]:
    r"""The rotation $e^{[\boldsymbol\omega]_\times}$ in high precision, by Rodrigues' formula.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors, read exactly.
    dps : int
        Working precision in significant decimal digits (at least 20).
    as_mpmath : bool
        Return the mpmath numbers (dtype ``object``) instead of rounding to ``float64``.

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3)
        $I + \frac{\sin\phi}{\phi}[\boldsymbol\omega]_\times +
        \frac{2\sin^2(\phi/2)}{\phi^2}[\boldsymbol\omega]_\times^2$ with
        $\phi = \|\boldsymbol\omega\|$ (and $I$ at $\boldsymbol\omega = 0$), correctly
        rounded to ``float64``.

    Raises
    ------
    ImportError
        If mpmath is not installed.
    TypeError, ValueError
        For input that is not a finite real array of shape ``(..., 3)``, or a bad ``dps``.

    Notes
    -----
    This is \eqref{eq:rodrigues-omega}, with $1 - \cos\phi$ written as $2\sin^2(\phi/2)$,
    \eqref{eq:half-angle}, so that no digits cancel even for $\phi$ far below
    $10^{-\text{dps}}$. The norm $\phi$ is irrational in general; it is carried in
    ``dps`` $+ 10 + \log_{10}\max_i|\omega_i|$ digits, so that its rounding stays below
    $10^{-\text{dps}-9}$ radians however large the angle (up to the largest ``float64``):
    at ``dps`` digits alone, an angle of $10^{60}$ would be uncertain by a whole radian.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.reference import exp_reference
    >>> R = exp_reference([0.0, 0.0, np.pi / 2])
    >>> np.round(R, 15) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    mp = _mpmath()
    w = as_real_array(omega, "omega", trailing=(3,)).astype(np.float64)
    digits = _check_dps(dps)
    as_mpmath = as_flag(as_mpmath, "as_mpmath")
    batch = w.shape[:-1]
    out = np.empty((*batch, 3, 3), dtype=object)
    for idx in np.ndindex(batch):
        big = float(np.abs(w[idx]).max())
        # phi carries a relative error of 10^-working: the angle's own digits come on top.
        extra = 10 + (math.log10(big) + 1 if big > 1 else 0)
        with _precision(mp, digits + math.ceil(extra)):
            v = [mp.mpf(float(c)) for c in w[idx]]
            phi = mp.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
            if phi == 0:
                r = mp.eye(3)
            else:
                k = _hat_mp(mp, v)
                a = mp.sin(phi) / phi
                b = 2 * (mp.sin(phi / 2) / phi) ** 2
                r = mp.eye(3) + a * k + b * (k * k)
            out[idx] = _matrix_to_object(r, 3)
    with _precision(mp, digits):
        return _out(mp, out, as_mpmath)


def _det3(mp: Any, a: Any) -> Any:
    """The determinant of a 3x3 mp matrix by cofactors (mpmath's LU calls a matrix with a
    pivot below its epsilon, such as diag(1, 1e-300, 1e-300), singular and returns 0)."""
    return (
        a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
        - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
        + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0])
    )


def _inverse_transpose3(mp: Any, a: Any, det: Any) -> Any:
    """(a^{-1})^T of a 3x3 mp matrix: its cofactor matrix over the determinant."""
    c = mp.matrix(3, 3)
    for i in range(3):
        for j in range(3):
            r0, r1 = [r for r in range(3) if r != i]
            c0, c1 = [col for col in range(3) if col != j]
            minor = a[r0, c0] * a[r1, c1] - a[r0, c1] * a[r1, c0]
            c[i, j] = (-1) ** (i + j) * minor / det
    return c


def _polar_rotation(mp: Any, a: Any, digits: int, where: tuple[int, ...]) -> Any:
    """The orthogonal polar factor of a 3x3 mp matrix with det > 0, by scaled Newton."""
    det = _det3(mp, a)
    if not det > 0:
        msg = (
            "R must be a rotation or close to one (positive determinant); "
            f"got det(R) = {mp.nstr(det, 6)}{at_index(where)}"
        )
        raise ValueError(msg)
    q = a
    tol = mp.mpf(10) ** (-digits)
    for _ in range(200):
        # Newton's iteration for the polar factor with Higham's determinant scaling:
        # Q <- (g Q + (g Q)^{-T}) / 2, g = |det Q|^{-1/3}; quadratic convergence.
        g = abs(det) ** (mp.mpf(-1) / 3)
        new = (g * q + _inverse_transpose3(mp, g * q, g**3 * det)) / 2
        diff = mp.mnorm(new - q, 1)
        q = new
        det = _det3(mp, q)
        if diff <= tol:
            break
    return q


def log_reference(R: ArrayLike, dps: int = 60, *, as_mpmath: bool = False) -> NDArray[Any]:
    r"""The rotation vector $\boldsymbol\omega$ with $e^{[\boldsymbol\omega]_\times} = R$ (mpmath).

    Parameters
    ----------
    R : array_like of shape (..., 3, 3)
        Rotation matrices, read exactly. A ``float64`` matrix is at best a rotation to
        within rounding; see Returns for what is computed.
    dps : int
        Working precision in significant decimal digits (at least 20).
    as_mpmath : bool
        Return the mpmath numbers (dtype ``object``) instead of rounding to ``float64``.

    Returns
    -------
    numpy.ndarray of shape (..., 3)
        The principal logarithm $\boldsymbol\omega = \phi\mathbf n$, $0 \le \phi \le \pi$, of
        the rotation $Q$ nearest to $R$: the orthogonal factor of the polar decomposition
        $R = QH$, which is the rotation closest to $R$ in the Frobenius norm (and in every
        orthogonally invariant norm). When $R$ is exactly a rotation, $Q = R$. For a
        ``float64`` matrix within $\delta$ of orthogonal, $Q$ differs from $R$ by about
        $\delta$, so any formula applied to $R$'s own entries agrees with this to
        $O(\delta)$ only.

    Raises
    ------
    ImportError
        If mpmath is not installed.
    TypeError, ValueError
        For input that is not a finite real array of shape ``(..., 3, 3)``, a bad ``dps``,
        or a matrix with $\det R \le 0$ (no rotation is near it in a meaningful sense).

    Notes
    -----
    $Q$ comes from Newton's iteration $Q \leftarrow (\gamma Q + (\gamma Q)^{-T})/2$,
    $\gamma = |\det Q|^{-1/3}$, run to the working precision [1], with the determinant and
    the inverse by cofactors, exact to the working precision whatever the scale of the
    entries (a matrix such as $\operatorname{diag}(1, 10^{-300}, 10^{-300})$, whose polar
    factor is $I$, is not singular to it). Then, on $Q$:
    $\cos\phi = (\operatorname{tr} Q - 1)/2$ and
    $\sin\phi = \|\operatorname{vee}(Q - Q^T)\|/2$, $\phi = \operatorname{atan2}(\sin\phi,
    \cos\phi)$, \eqref{eq:log-angle}; for $\phi \le \pi/2$,
    $\boldsymbol\omega = \frac{\phi}{2\sin\phi}\operatorname{vee}(Q - Q^T)$,
    \eqref{eq:log-axis} ($\boldsymbol\omega = 0$ when $Q = I$); for $\phi > \pi/2$ the axis
    comes from the symmetric part, $\frac{Q + Q^T}{2} - \cos\phi\, I = (1 - \cos\phi)\,
    \mathbf n\mathbf n^T$, \eqref{eq:log-near-pi}, from its column with the largest
    diagonal entry, with the sign that makes $\mathbf n \cdot \operatorname{vee}(Q - Q^T)
    \ge 0$. At exactly $\phi = \pi$ both $\pm\pi\mathbf n$ are logarithms; the one whose
    largest-magnitude component is positive is returned.

    References
    ----------
    1. [Higham 2008](../references.md#ref-higham2008): N. J. Higham, "Functions of Matrices:
       Theory and Computation", SIAM, 2008, chapter 8 (the polar decomposition) and chapter 11
       (the logarithm).

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.reference import exp_reference, log_reference
    >>> w = np.array([0.1, -0.7, 0.3])
    >>> bool(np.allclose(log_reference(exp_reference(w)), w, rtol=1e-15, atol=0))
    True
    >>> log_reference(np.diag([-1.0, -1.0, 1.0]))   # a half turn about z
    array([0.        , 0.        , 3.14159265])
    """
    mp = _mpmath()
    r = as_real_array(R, "R", trailing=(3, 3)).astype(np.float64)
    digits = _check_dps(dps)
    as_mpmath = as_flag(as_mpmath, "as_mpmath")
    batch = r.shape[:-2]
    out = np.empty((*batch, 3), dtype=object)
    with _precision(mp, digits + 10):
        for idx in np.ndindex(batch):
            a = mp.matrix([[mp.mpf(float(c)) for c in row] for row in r[idx]])
            q = _polar_rotation(mp, a, digits + 5, idx)
            skew = [q[2, 1] - q[1, 2], q[0, 2] - q[2, 0], q[1, 0] - q[0, 1]]  # 2 sin(phi) n
            s = mp.sqrt(skew[0] ** 2 + skew[1] ** 2 + skew[2] ** 2) / 2
            c = (q[0, 0] + q[1, 1] + q[2, 2] - 1) / 2
            phi = mp.atan2(s, c)
            if c >= 0:
                if s == 0:
                    w = [mp.mpf(0)] * 3
                else:
                    f = phi / (2 * s)
                    w = [f * v for v in skew]
            else:
                b = [
                    [(q[i, j] + q[j, i]) / 2 - (c if i == j else 0) for j in range(3)]
                    for i in range(3)
                ]
                j = max(range(3), key=lambda i: b[i][i])
                scale = mp.sqrt(b[j][j] * (1 - c))
                n = [b[i][j] / scale for i in range(3)]
                if sum(n[i] * skew[i] for i in range(3)) < 0:
                    n = [-v for v in n]
                w = [phi * v for v in n]
            for i in range(3):
                out[idx][i] = w[i]
        return _out(mp, out, as_mpmath)


def expm_series_reference(
    A: ArrayLike, terms: int, dps: int = 60, *, as_mpmath: bool = False
) -> NDArray[Any]:
    r"""The truncated series $S_N(A) = \sum_{k<N} A^k/k!$ of the exact entries of ``A``.

    Parameters
    ----------
    A : array_like of shape (..., n, n)
        Square matrices, read exactly.
    terms : int
        $N \ge 0$, the number of terms kept, as in [`rodrigues.expm_series`][].
    dps : int
        Significant decimal digits wanted in the result (at least 20).
    as_mpmath : bool
        Return the mpmath numbers (dtype ``object``) instead of rounding to ``float64``.

    Returns
    -------
    numpy.ndarray of shape (..., n, n)
        $S_N(A)$, correctly rounded to ``float64``: what [`rodrigues.expm_series`][] would
        return without rounding errors. The difference between the two is the rounding error of
        the ``float64`` summation, \eqref{eq:rounding-model}.

    Raises
    ------
    ImportError
        If mpmath is not installed.
    TypeError, ValueError
        As for [`rodrigues.expm_series`][], for a bad ``dps``, for more than ``MAX_TERMS``
        terms, and where the working precision would pass ``MAX_WORKING_DIGITS`` (see the
        module docstring).

    Notes
    -----
    This is \eqref{eq:expm-partial} in exact arithmetic. The terms can be as large as
    $\max_{k<N}\|A\|_1^k/k! \le e^{\|A\|_1}$ before they cancel, so the sum is carried with
    that many extra digits (the most that cancellation can take), leaving ``dps`` digits
    relative to the larger of 1 and the result. Past $k = 2\|A\|_1$ the rest of the sum is
    below twice the current term, so the summation stops once that is below the working
    precision: the work is bounded by $\|A\|_1$, not by ``terms``. Refused (`ValueError`)
    where the working precision would pass ``MAX_WORKING_DIGITS``, about
    $\|A\|_1 > 6500$.

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues import hat
    >>> from rodrigues.reference import expm_series_reference
    >>> from rodrigues.series import expm_series
    >>> A = hat([0.0, 0.0, 30.0])
    >>> err = np.abs(expm_series(A, 120) - expm_series_reference(A, 120)).max()
    >>> bool(1e-6 < err < 1e-2)    # float64 summation of terms up to ~1e12
    True
    """
    mp = _mpmath()
    a = as_real_array(A, "A", trailing=(-2, -2)).astype(np.float64)
    n_terms = _check_terms(terms)
    digits = _check_dps(dps)
    as_mpmath = as_flag(as_mpmath, "as_mpmath")
    n = a.shape[-1]
    batch = a.shape[:-2]
    out = np.empty(a.shape, dtype=object)
    for idx in np.ndindex(batch):
        m = a[idx]
        norm1 = float(np.abs(m).sum(axis=0).max()) if n else 0.0
        # The terms grow to the largest ||A||^k/k! (k < N) before they cancel: its digits
        # come on top of those wanted.
        work = _working_digits(
            digits,
            5 + _log10_largest_term(norm1, n_terms),
            f"expm_series_reference(A, {n_terms}) with ||A||_1 = {norm1:.6g}{at_index(idx)}",
        )
        with _precision(mp, work):
            am = mp.matrix([[mp.mpf(float(c)) for c in row] for row in m])
            total = mp.zeros(n, n)
            term = mp.eye(n)
            negligible = mp.mpf(10) ** (-work)
            for k in range(n_terms):
                if k > 0:
                    term = term * am / k
                    # Past k = 2 ||A||_1 every later term is at most half the one before, so
                    # the rest of the sum is below twice this term: stop once that is below
                    # the working precision.
                    if k > 2 * norm1 and mp.mnorm(term, 1) <= negligible * max(
                        1, mp.mnorm(total, 1)
                    ):
                        break
                total += term
            out[idx] = _matrix_to_object(total, n)
    with _precision(mp, digits):
        return _out(mp, out, as_mpmath)


def euler_series_reference(
    phi: ArrayLike, terms: int, dps: int = 60, *, as_mpmath: bool = False
) -> NDArray[Any]:
    r"""The partial sum $\sum_{k<N} (i\phi)^k/k!$ of the exact ``phi``, in high precision.

    Parameters
    ----------
    phi : array_like
        Real angles, read exactly, any shape.
    terms : int
        $N \ge 0$, the number of terms kept.
    dps : int
        Significant decimal digits wanted (at least 20).
    as_mpmath : bool
        Return ``mpmath.mpc`` numbers (dtype ``object``) instead of ``complex128``.

    Returns
    -------
    numpy.ndarray
        The partial sums \eqref{eq:euler-partial}, real and imaginary parts each correctly
        rounded to ``float64``.

    Raises
    ------
    ImportError
        If mpmath is not installed.
    TypeError, ValueError
        As for [`rodrigues.euler_series`][], for a bad ``dps``, for more than ``MAX_TERMS``
        terms, and where the working precision would pass ``MAX_WORKING_DIGITS`` (see the
        module docstring).

    Examples
    --------
    >>> from rodrigues.reference import euler_series_reference
    >>> complex(euler_series_reference(2.0, 3))
    (-1+2j)
    """
    mp = _mpmath()
    x = as_real_array(phi, "phi").astype(np.float64)
    n_terms = _check_terms(terms)
    digits = _check_dps(dps)
    as_mpmath = as_flag(as_mpmath, "as_mpmath")
    out = np.empty(x.shape, dtype=object)
    for idx in np.ndindex(x.shape):
        xi = float(x[idx])
        work = _working_digits(
            digits,
            5 + _log10_largest_term(abs(xi), n_terms),
            f"euler_series_reference(phi, {n_terms}) with phi = {xi!r}{at_index(idx)}",
        )
        with _precision(mp, work):
            z = mp.mpc(0, xi)
            total = mp.mpc(0)
            term = mp.mpc(1)
            negligible = mp.mpf(10) ** (-work)
            for k in range(n_terms):
                if k > 0:
                    term = term * z / k
                    # As in expm_series_reference: the rest is below twice this term.
                    if k > 2 * abs(xi) and abs(term) <= negligible * max(1, abs(total)):
                        break
                total += term
            out[idx] = total
    with _precision(mp, digits):
        return _out(mp, out, as_mpmath, complex_=True)


def _remainder_abs(mp: Any, x: float, n: int, digits: int) -> Any:
    """|e^{ix} - sum_{k<n} (ix)^k/k!| to `digits` significant digits, x >= 0.

    By the direct difference, in a working precision raised by the digits the cancellation
    takes (measured, as log10 of the largest term over the result). Where that would pass
    MAX_WORKING_DIGITS and n >= x (a result far below the terms it is the difference of),
    by the tail sum_{k>=n} (ix)^k/k! instead, whose terms decrease: no cancellation.
    """
    if n == 0:
        return mp.mpf(1)
    if x == 0:
        return mp.mpf(0)
    largest = _log10_largest_term(x, n)
    # log10 of x^n/n!: for n >= x the result is between 0.7 and 1 times it
    bound = (n * math.log(x) - math.lgamma(n + 1)) / _LN10
    extra = 20 + max(0.0, largest - bound) if n >= x else 20.0
    # A result far below both e^{ix} and the terms (x near a multiple of 2 pi) loses more
    # digits than the terms show: each retry adds the loss seen in the last result, plus a margin.
    for _ in range(4):
        if n >= x and digits + extra > MAX_WORKING_DIGITS:
            return _tail_abs(mp, x, n, digits)
        work = _working_digits(
            digits, extra, f"truncation_error_reference(phi, {n}) with phi = {x!r}"
        )
        with _precision(mp, work):
            z = mp.mpc(0, x)
            total = mp.mpc(0)
            term = mp.mpc(1)
            top = mp.mpf(1)
            for k in range(n):
                if k > 0:
                    term = term * z / k
                    top = max(top, abs(term))
                total += term
            r = abs(mp.expj(x) - total)
            # digits lost to cancellation: log10(top / r); accept if enough are left
            lost = float(mp.log10(top / r)) if r > 0 else 2.0 * extra
            if lost < extra - 5:
                return +r
            extra = max(extra + 20, lost + 25)
    msg = f"truncation_error_reference(phi, {n}) with phi = {x!r}: no working precision held"
    raise ValueError(msg)


def _tail_abs(mp: Any, x: float, n: int, digits: int) -> Any:
    """|sum_{k>=n} (ix)^k/k!| for n >= x > 0: decreasing terms summed to `digits` digits."""
    with _precision(mp, digits + 20):
        z = mp.mpc(0, x)
        term = mp.power(z, n) / mp.factorial(n)
        total = mp.mpc(0)
        negligible = mp.mpf(10) ** (-(digits + 20))
        k = n
        while True:
            total += term
            k += 1
            term = term * z / k
            # past k = 2x the rest is below twice the current term
            if k > 2 * x and abs(term) <= negligible * abs(total):
                return abs(total)


def truncation_error_reference(
    phi: ArrayLike,
    terms: int,
    dps: int = 60,
    norm: Norm = "spectral",
    *,
    as_mpmath: bool = False,
) -> NDArray[Any]:
    r"""The truncation error $|e^{i\phi} - \sum_{k<N}(i\phi)^k/k!|$ (times $\sqrt 2$ for "fro").

    Parameters
    ----------
    phi : array_like
        Angles, read exactly, any shape.
    terms : int
        $N \ge 0$.
    dps : int
        Significant decimal digits wanted (at least 20).
    norm : {"spectral", "fro"}
        As in [`rodrigues.truncation_error`][].
    as_mpmath : bool
        Return ``mpmath.mpf`` numbers (dtype ``object``) instead of ``float64``.

    Returns
    -------
    numpy.ndarray
        \eqref{eq:truncation-error} (or \eqref{eq:frobenius-error}), correctly rounded.

    Raises
    ------
    ImportError
        If mpmath is not installed.
    TypeError, ValueError
        As for [`rodrigues.truncation_error`][], for a bad ``dps``, for more than ``MAX_TERMS``
        terms, and where the working precision would pass ``MAX_WORKING_DIGITS`` (see the
        module docstring).

    Notes
    -----
    An independent evaluation for testing [`rodrigues.truncation_error`][]: the plain
    difference of $e^{i\phi}$ and the partial sum, in a working precision raised by the digits
    lost to cancellation (estimated from $\max_{k<N}|\phi|^k/k!$ and $|\phi|^N/N!$, then
    read off the result as $\log_{10}$ of the largest term over it) so that ``dps`` of them are
    left. Where that would take more than ``MAX_WORKING_DIGITS`` digits and $N \ge |\phi|$ (a
    result far below its terms, such as $\phi = 10^{-20}$, $N = 180$), the tail
    $\sum_{k \ge N} (i\phi)^k/k!$ is summed instead: its terms decrease, so nothing cancels.
    For $N < |\phi|$ the difference loses few digits (the result is about the last term), so
    huge angles are cheap: ``(1e150, 3)``, about $5 \times 10^{299}$, takes about ``dps`` + 20
    digits, as a small angle does. A case that would still need
    more than ``MAX_WORKING_DIGITS`` is refused.

    Examples
    --------
    >>> from rodrigues.reference import truncation_error_reference
    >>> float(truncation_error_reference(1e-100, 3))
    1.6666666666666667e-301
    """
    mp = _mpmath()
    x = as_real_array(phi, "phi").astype(np.float64)
    n_terms = _check_terms(terms)
    digits = _check_dps(dps)
    which = as_choice(norm, "norm", ("spectral", "fro"))
    as_mpmath = as_flag(as_mpmath, "as_mpmath")
    out = np.empty(x.shape, dtype=object)
    with _precision(mp, digits):
        for idx in np.ndindex(x.shape):
            r = _remainder_abs(mp, abs(float(x[idx])), n_terms, digits)
            if which == "fro":
                r = mp.sqrt(3) if n_terms == 0 else mp.sqrt(2) * r
            out[idx] = r
        return _out(mp, out, as_mpmath)


# The long double screens: fast evaluations in numpy's ``longdouble``, by other formulas than
# the library's, for finding the worst of 10^5 samples before mpmath measures them.

#: Whether numpy's ``longdouble`` carries more bits than ``float64`` here (the x87 80-bit
#: format of x86-64 Linux has a 64-bit significand): the precision `exp_long_double` and
#: `log_long_double` state holds only where it does.
LONG_DOUBLE_IS_EXTENDED = bool(np.finfo(np.longdouble).nmant >= 63)
#: The bound on the error of `exp_long_double` and `log_long_double`, in units of $2^{-64}$
#: (the unit roundoff of an 80-bit long double) and of $\max(1, \|\boldsymbol\omega\|)$
#: (exp) or $\|\boldsymbol\omega\|$ (log); `tests/library/test_long_double.py` measures it.
LONG_DOUBLE_ERROR_UNITS = 16
#: How far from orthogonal $\max_{ij}|(R^TR - I)_{ij}|$ a matrix given to `log_long_double`
#: may be: three Newton-Schulz steps take that to below long double's resolution.
LONG_DOUBLE_ORTHOGONALITY = 1e-6


def _hat_long_double(w: NDArray[np.longdouble]) -> NDArray[np.longdouble]:
    k = np.zeros((*w.shape[:-1], 3, 3), dtype=np.longdouble)
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return k


def exp_long_double(omega: ArrayLike) -> NDArray[np.longdouble]:
    r"""The rotation $e^{[\boldsymbol\omega]_\times}$ in numpy's ``longdouble``, unrounded.

    Parameters
    ----------
    omega : array_like of shape (..., 3)
        Rotation vectors, read exactly.

    Returns
    -------
    numpy.ndarray of shape (..., 3, 3) and dtype longdouble
        Rodrigues' formula evaluated in long double. Where ``longdouble`` has a 64-bit
        significand (`LONG_DOUBLE_IS_EXTENDED`), every entry is within
        `LONG_DOUBLE_ERROR_UNITS` $\cdot 2^{-64} \max(1, \|\boldsymbol\omega\|)$ of the
        exact value: below $2^{-60}$, a 256th of a ``float64`` epsilon, up to $\phi = 1$.
        Elsewhere (``longdouble`` is ``float64`` on Windows and macOS on arm64) it is a
        ``float64`` evaluation, with no such guarantee.

    Raises
    ------
    TypeError, ValueError
        For input that is not a finite real array of shape ``(..., 3)``.

    Notes
    -----
    A screen, not a reference: vectorised numpy where [`exp_reference`][] loops over mpmath
    numbers, so that the errors of $10^5$ samples can be estimated and only the largest
    measured in mpmath.
    It is written apart from [`rodrigues.exp`][], in another form of the formula,
    \eqref{eq:rodrigues-omega} with $1 - \cos\phi = 2\sin^2(\phi/2)$,
    \eqref{eq:half-angle}:
    $I + \frac{\sin\phi}{\phi}[\boldsymbol\omega]_\times +
    \frac{2\sin^2(\phi/2)}{\phi^2}[\boldsymbol\omega]_\times^2$. The bound holds for the
    angle classes of the benchmark (up to $\|\boldsymbol\omega\| = 10^6$), where it is
    measured (`tests/library/test_long_double.py`, against [`exp_reference`][]).

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.reference import exp_long_double
    >>> R = exp_long_double([0.0, 0.0, np.pi / 2])
    >>> R.dtype == np.longdouble
    True
    >>> np.round(R.astype(np.float64), 15) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    v = as_real_array(omega, "omega", trailing=(3,)).astype(np.longdouble)
    phi = np.sqrt((v * v).sum(axis=-1))
    safe = np.where(phi > 0, phi, 1)
    a = np.where(phi > 0, np.sin(phi) / safe, 1)
    b = np.where(phi > 0, 2 * (np.sin(phi / 2) / safe) ** 2, 0.5)
    k = _hat_long_double(v)
    eye = np.eye(3, dtype=np.longdouble)
    r: NDArray[np.longdouble] = eye + a[..., None, None] * k + b[..., None, None] * (k @ k)
    return r


def log_long_double(R: ArrayLike) -> NDArray[np.longdouble]:
    r"""The rotation vector of the rotation nearest to $R$ in numpy's ``longdouble``.

    Parameters
    ----------
    R : array_like of shape (..., 3, 3)
        Matrices within `LONG_DOUBLE_ORTHOGONALITY` of orthogonal
        ($\max_{ij}|(R^TR - I)_{ij}|$), with $\det R > 0$, read exactly.

    Returns
    -------
    numpy.ndarray of shape (..., 3) and dtype longdouble
        The principal logarithm $\boldsymbol\omega$ of the rotation $Q$ nearest to $R$, as
        [`log_reference`][] defines it, unrounded. Where ``longdouble`` has a 64-bit significand
        (`LONG_DOUBLE_IS_EXTENDED`), every component is within
        `LONG_DOUBLE_ERROR_UNITS` $\cdot 2^{-64}\|\boldsymbol\omega\|$ of
        [`log_reference`][]'s, with one exception: a half turn whose skew part is below long
        double's resolution (about $10^{-19}$) but not zero may get $-\boldsymbol\omega$
        (an exactly symmetric $R$ gets `log_reference`'s choice: the largest-magnitude
        component positive). Elsewhere it is a ``float64`` evaluation, with no such
        guarantee.

    Raises
    ------
    TypeError, ValueError
        For input that is not a finite real array of shape ``(..., 3, 3)``, or a matrix
        farther from orthogonal than `LONG_DOUBLE_ORTHOGONALITY` or with $\det R \le 0$
        (the message gives its index).

    Notes
    -----
    A screen, not a reference (see [`exp_long_double`][]), written apart from
    [`rodrigues.log`][]: three Newton-Schulz steps $Q \leftarrow Q(3I - Q^TQ)/2$ take $R$ to
    its orthogonal polar factor (each squares the distance from orthogonal), then $Q$'s
    quaternion is read from its largest diagonal entry or its trace, whichever is largest, and
    $\phi = 2\operatorname{atan2}(\|\mathbf q\|, q_0)$: the logarithm of
    \eqref{eq:log-angle} and \eqref{eq:log-axis} by another route. The bound is measured on
    the angle classes of the benchmark (`tests/library/test_long_double.py`, against
    [`log_reference`][]).

    Examples
    --------
    >>> import numpy as np
    >>> from rodrigues.reference import exp_long_double, log_long_double
    >>> w = np.array([0.1, -0.7, 0.3])
    >>> R = exp_long_double(w).astype(np.float64)
    >>> bool(np.allclose(log_long_double(R).astype(np.float64), w, rtol=1e-15, atol=0))
    True
    >>> log_long_double(np.diag([-1.0, -1.0, 1.0])).astype(np.float64)  # a half turn about z
    array([0.        , 0.        , 3.14159265])
    """
    given = as_real_array(R, "R", trailing=(3, 3))
    batch = given.shape[:-2]
    q = given.astype(np.longdouble).reshape(-1, 3, 3)
    eye = np.eye(3, dtype=np.longdouble)
    gram = np.swapaxes(q, -1, -2) @ q
    off = np.abs(gram - eye).max(axis=(-2, -1))
    det = np.einsum("ni,ni->n", q[:, 0], np.cross(q[:, 1], q[:, 2]))
    bad = ~((off <= LONG_DOUBLE_ORTHOGONALITY) & (det > 0))
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        where = at_index(np.unravel_index(first, batch)) if batch else ""
        msg = (
            f"R must be within {LONG_DOUBLE_ORTHOGONALITY:g} of a rotation (max |R^T R - I| "
            f"and det R > 0); got max |R^T R - I| = {float(off[first]):.3g} and det R = "
            f"{float(det[first]):.3g}{where}"
        )
        raise ValueError(msg)
    for _ in range(3):
        q = q @ (1.5 * eye - 0.5 * (np.swapaxes(q, -1, -2) @ q))
    tr = q[:, 0, 0] + q[:, 1, 1] + q[:, 2, 2]
    quat = np.empty((q.shape[0], 4), dtype=np.longdouble)
    # The quaternion from the largest of 1 + tr and the 1 + 2 Q_ii - tr (each 4 q_i^2):
    # dividing by the largest component loses nothing.
    case = np.stack([tr, q[:, 0, 0], q[:, 1, 1], q[:, 2, 2]], axis=-1).argmax(axis=-1)
    for c in range(4):
        m = case == c
        a = q[m]
        if c == 0:
            q0 = np.sqrt(1 + tr[m]) / 2
            quat[m, 0] = q0
            quat[m, 1] = (a[:, 2, 1] - a[:, 1, 2]) / (4 * q0)
            quat[m, 2] = (a[:, 0, 2] - a[:, 2, 0]) / (4 * q0)
            quat[m, 3] = (a[:, 1, 0] - a[:, 0, 1]) / (4 * q0)
        else:
            i, j, k = c - 1, c % 3, (c + 1) % 3
            qi = np.sqrt(1 + 2 * a[:, i, i] - tr[m]) / 2
            quat[m, 1 + i] = qi
            quat[m, 0] = (a[:, k, j] - a[:, j, k]) / (4 * qi)
            quat[m, 1 + j] = (a[:, j, i] + a[:, i, j]) / (4 * qi)
            quat[m, 1 + k] = (a[:, k, i] + a[:, i, k]) / (4 * qi)
    quat[quat[:, 0] < 0] *= -1
    # An exactly symmetric R (a half turn): +-pi n are both logarithms; take log_reference's.
    flat = given.reshape(-1, 3, 3)
    half = np.flatnonzero((flat == np.swapaxes(flat, -1, -2)).all(axis=(-2, -1)) & (tr < 0))
    big = np.abs(quat[half, 1:]).argmax(axis=-1)
    quat[half[quat[half, 1 + big] < 0]] *= -1
    vec = quat[:, 1:]
    norm = np.sqrt((vec * vec).sum(axis=-1))
    angle = 2 * np.arctan2(norm, quat[:, 0])
    factor = np.where(norm > 0, angle / np.where(norm > 0, norm, 1), 2)
    w: NDArray[np.longdouble] = (factor[:, None] * vec).reshape((*batch, 3))
    return w
