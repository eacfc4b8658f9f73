r"""The sign of the axis at a half turn (private): which of $\pm\mathbf n$ `rodrigues.log`
returns where the axis comes from the symmetric part, \eqref{eq:log-near-pi}.

Near $\phi = \pi$ the symmetric part gives $\mathbf n$ up to its sign; the sign is the one
with $\mathbf n \cdot \mathbf a \ge 0$, $\mathbf a = \operatorname{vee}(Q - Q^T) = 2\sin\phi\,
\mathbf n$ the skew part of the rotation $Q$ nearest to $R$ (\eqref{eq:log-parts}). Where
$\mathbf n \cdot \mathbf a$, computed from $R$ itself, clears the second-order effect of
$R$'s non-orthogonality (bounded with the check's largest $|R^T R - I|$, which
`rodrigues.log` hands over), its sign is that of $Q$'s. Only the rows in doubt go further: the
same test with $|R^T R - I|$ in double-double arithmetic, then the skew part of $Q$ to first
order in double-double, and last (practically never) in exact rational arithmetic.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rodrigues import _double_double as dd

__all__ = ["exact_sign", "signed_angles"]

#: The exact sign test's signature: a matrix and a unit axis, the sign +-1.0.
ExactSign = Callable[[NDArray[np.float64], NDArray[np.float64]], float]
_EPS = float(np.finfo(np.float64).eps)
# The rounding unit of the working precision of log (2^-63 in 80-bit long double).
_WIDE_EPS = float(np.finfo(np.longdouble).eps)


def signed_angles(
    phi: NDArray[np.floating[Any]],
    dot: NDArray[np.floating[Any]],
    *,
    products: NDArray[np.floating[Any]],
    norm: NDArray[np.floating[Any]],
    a: NDArray[np.floating[Any]],
    n: NDArray[np.floating[Any]],
    r: NDArray[np.float64],
    rows: NDArray[np.intp] | None,
    valid: NDArray[np.bool_] | None,
    gram_max: float,
    exact: ExactSign,
) -> NDArray[np.floating[Any]]:
    r"""$\pm\phi$ for k columns near a half turn: the sign of $\mathbf n \cdot \mathbf a$ for
    the rotation nearest to each R.

    ``dot`` $= \mathbf n \cdot \mathbf a$ and ``products`` its three terms, as computed from
    R (both are overwritten); ``norm`` $= |\mathbf n|$ for the unnormalised column ``n`` of
    the symmetric part; ``a`` the skew part of R; ``r`` the block of matrices, whose rows
    these columns are (``rows``, or all of them when None, of which only the ``valid`` ones
    are wanted); ``gram_max`` the largest $|R^T R - I|$ entry of the block, from the check;
    ``exact`` the exact test for what double-double cannot decide (`exact_sign`, passed in so
    that a caller can count its uses).
    """
    # The sign: n . a >= 0 with a = vee(R - R^T) = 2 sin(phi) n (eq:log-parts). The
    # non-orthogonality E = R^T R - I of R moves n . a only by a relative O(|E|) to first
    # order (with R = Q (I + E/2), the symmetric part of Q adds (1 - cos phi) n . ((E n) x n)
    # = 0, its skew part sin(phi) (tr E - n^T E n)/2), so the sign of n . a is that of the
    # nearest rotation Q unless |n . a| is within the second order, at most
    # 64 |E|_2^2 <= 576 max|E|^2 (taking the float64 rounding of max|E| into account) plus
    # the rounding of n . a itself. Only there is the skew part of Q evaluated.
    sphi: NDArray[np.floating[Any]] = np.copysign(phi, dot)
    np.abs(dot, out=dot)
    dot /= norm
    # (fmin: the rows that are not wanted, in a block that runs this on all its rows, may be
    # NaN.)
    limit = 576.0 * (gram_max + 4.0 * _EPS) ** 2
    if np.fmin.reduce(dot) <= limit + _WIDE_EPS * 8.0:
        np.abs(products, out=products)
        spread = products.sum(axis=0) / norm
        doubt = dot <= limit + 8.0 * _WIDE_EPS * spread
        if valid is not None:
            doubt &= valid
        cols = doubt.nonzero()[0]
        block_rows = cols if rows is None else rows[cols]
        # An exactly symmetric R (a = 0: an exact half turn) has a symmetric nearest
        # rotation: its sign is the convention +1, without the exact computation.
        zero = (a[:, cols] == 0).all(axis=0)
        sphi[cols[zero]] = phi[cols[zero]]
        cols, block_rows = cols[~zero], block_rows[~zero]
        if cols.size:
            # The same test with max|E| known to double-double accuracy: a matrix orthogonal to
            # far below a rounding error (a rotation rounded from a quaternion whose scalar
            # part is 1e-35) is decided here.
            _, size_e, error_e = _gram_double_double(r[block_rows].reshape(-1, 9).T)
            keep = dot[cols] <= 576.0 * (size_e + error_e) ** 2 + 8.0 * _WIDE_EPS * spread[cols]
            cols, block_rows = cols[keep], block_rows[keep]
        if cols.size:
            unit = (n[:, cols] / norm[cols]).astype(np.float64)
            sphi[cols] = phi[cols] * _nearest_skew_signs(r[block_rows], unit, exact)
    return sphi


# The entries (0,0), (1,1), (2,2), (0,1), (0,2), (1,2) of R^T R as sums over k of
# R_ki R_kj: flat indices of R_ki (left) and R_kj (right), k-major; and the full matrix
# from the six.
_GRAM_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
_GRAM_LEFT = np.array([3 * k + i for k in range(3) for i, _ in _GRAM_PAIRS])
_GRAM_RIGHT = np.array([3 * k + j for k in range(3) for _, j in _GRAM_PAIRS])
_GRAM_FULL = np.array([0, 3, 4, 3, 1, 5, 4, 5, 2])


def _nearest_skew_signs(
    r: NDArray[np.float64], n: NDArray[np.float64], exact: ExactSign
) -> NDArray[np.float64]:
    """`_nearest_skew_signs_block()` in chunks whose temporaries stay small (fresh pages for
    large temporaries cost more than the arithmetic); ``n`` holds the axes as (3, m) rows."""
    sign = np.empty(len(r))
    for start in range(0, len(r), _SIGN_CHUNK):
        stop = start + _SIGN_CHUNK
        sign[start:stop] = _nearest_skew_signs_block(r[start:stop], n[:, start:stop], exact)
    return sign


_SIGN_CHUNK = 2048
# (R E)_jk for the pairs (j, k) = (2, 1), (1, 2), (0, 2), (2, 0), (1, 0), (0, 1): the sum over m
# of R_jm E_mk, as flat indices of R (left) and E (right), m-major.
_SKEW_PAIRS = ((2, 1), (1, 2), (0, 2), (2, 0), (1, 0), (0, 1))
_RE_LEFT = np.array([3 * j + m for m in range(3) for j, _ in _SKEW_PAIRS])
_RE_RIGHT = np.array([3 * m + k for m in range(3) for _, k in _SKEW_PAIRS])


def _nearest_skew_signs_block(
    r: NDArray[np.float64], n: NDArray[np.float64], exact: ExactSign
) -> NDArray[np.float64]:
    r"""The signs of $\mathbf n \cdot \operatorname{vee}(Q - Q^T)$, $Q$ the rotation nearest
    to each R of an (m, 3, 3) stack, for the axes ``n`` as (3, m) rows.

    $Q = R(I - E/2)$ to first order in $E = R^T R - I$, as in `exact_sign()`, which
    decides exactly; here $E$ is formed in double-double arithmetic (each product split
    exactly by Dekker's method, each sum by TwoSum), so that it is known to about $10^{-32}$
    where it is itself of the size of a rounding error, $10^{-16}$. The rest, in ``float64``,
    adds errors of the same order. Each matrix gets its own bound on all of them, from the
    sizes of its own terms: the sign is taken where the product clears it, and only the rest
    (a product within about $10^{-31}$ of 0 for a matrix $10^{-16}$ off orthogonal, and exact
    zeros) is decided by the exact rational computation.
    """
    f = r.reshape(-1, 9).T
    gram, size_e, error_e = _gram_double_double(f)
    e = gram.take(_GRAM_FULL, axis=0)
    re = (f.take(_RE_LEFT, axis=0) * e.take(_RE_RIGHT, axis=0)).reshape(3, 6, -1)
    re = (re[0] + re[1]) + re[2]
    skew = f.take([7, 2, 3], axis=0) - f.take([5, 6, 1], axis=0)
    half = 0.5 * (re[0::2] - re[1::2])
    terms = n * (skew - half)
    dot = (terms[0] + terms[1]) + terms[2]
    # The rounding of the skew part, of R E (a few eps of sum_m |R_jm| |E_mk| <= 2.8 max |E|:
    # a row of R has |row|^2 <= 2.5 for |R^T R - I| <= 1/2), of the differences and of the
    # dot, plus E's own error carried through R E (2.8 times, halved, three to a unit dot),
    # plus what subnormal products may lose.
    spread = np.abs(n) * (np.abs(skew) + np.abs(half) + 3.0 * size_e)
    bound = 16.0 * _EPS * spread.sum(axis=0) + 8.0 * error_e + 1e-290
    sign = np.where(dot < 0, -1.0, 1.0)
    for i in np.flatnonzero(~(np.abs(dot) > bound)):
        sign[i] = exact(r[i], n[:, i])
    return sign


def _gram_double_double(
    f: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The six distinct entries of $E = R^T R - I$ for the (9, m) rows ``f`` of the entries
    of m matrices, in double-double arithmetic rounded once: the (6, m) entries, and per
    matrix their largest size and a bound on their error."""
    # Each entry split once into halves of 26 bits, hi + lo.
    hi, lo = dd.split(f)
    a, b = f.take(_GRAM_LEFT, axis=0), f.take(_GRAM_RIGHT, axis=0)
    ah, bh = hi.take(_GRAM_LEFT, axis=0), hi.take(_GRAM_RIGHT, axis=0)
    al, bl = lo.take(_GRAM_LEFT, axis=0), lo.take(_GRAM_RIGHT, axis=0)
    # Each product r_ki r_kj of the six distinct entries (row k of the 18, k-major), and its
    # exact rounding error (Dekker's TwoProduct), in place over the halves.
    p = a * b
    err = ah * bh
    err -= p
    err += np.multiply(ah, bl, out=a)
    err += np.multiply(al, bh, out=bh)
    err += np.multiply(al, bl, out=al)
    s1, e1 = dd.two_sum(p[0:6], p[6:12])
    s2, e2 = dd.two_sum(s1, p[12:18])
    # s2 is within atol (at most 1/2) of 1 on the diagonal, where s2 - 1 is then exact.
    s2[0:3] -= 1.0
    gram = s2 + ((e1 + e2) + ((err[0:6] + err[6:12]) + err[12:18]))
    # The error of each entry of E: the rounding of the low part's four sums and of the last
    # one, below 4 eps (|e1| + |e2| + sum |err|) + eps |E| (doubled for safety).
    np.abs(err, out=err)
    small = np.abs(e1)
    small += np.abs(e2)
    small += err[0:6]
    small += err[6:12]
    small += err[12:18]
    size_e = np.abs(gram).max(axis=0)
    # (plus what products of subnormal size lose: the 1e-300)
    error_e = 8.0 * _EPS * (small.max(axis=0) + size_e) + 1e-300
    return gram, size_e, error_e


def exact_sign(r: NDArray[np.float64], n: NDArray[np.float64]) -> float:
    r"""The sign of $\mathbf n \cdot \operatorname{vee}(Q - Q^T)$, $Q$ the rotation nearest to R.

    To first order in $E = R^T R - I$ (the second order is below $10^{-30}$ for a rotation
    rounded to ``float64``), $Q = R(I - E/2)$; evaluated in exact rational arithmetic, since
    $E$ is itself of the size of a rounding error and would be lost in ``float64``. A zero
    product (for example a symmetric $R$, an exact half turn) gives $+1$: the convention that
    the largest component of $\mathbf n$, which is positive by construction, stays positive.
    """
    f = [[Fraction(float(x)) for x in row] for row in r]
    e = [
        [sum(f[k][i] * f[k][j] for k in range(3)) - (1 if i == j else 0) for j in range(3)]
        for i in range(3)
    ]
    re = [[sum(f[i][m] * e[m][j] for m in range(3)) for j in range(3)] for i in range(3)]
    q = [[f[i][j] - re[i][j] / 2 for j in range(3)] for i in range(3)]
    a = (q[2][1] - q[1][2], q[0][2] - q[2][0], q[1][0] - q[0][1])
    dot = sum(Fraction(float(n[i])) * a[i] for i in range(3))
    return -1.0 if dot < 0 else 1.0
