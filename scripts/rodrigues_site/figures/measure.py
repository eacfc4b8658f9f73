r"""Measuring float64 results against the library's high-precision reference.

Shared by the figures that plot the error of something computed in float64: the difference
from :mod:`rodrigues.reference` is taken in mpmath, at the reference's precision, and only
then rounded, so that the measured error of a float64 result is not itself limited by
float64.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import mpmath
import numpy as np

from rodrigues.cross import hat
from rodrigues.reference import exp_reference, log_reference
from rodrigues.series import expm_series

__all__ = [
    "AXIS",
    "DIGITS",
    "FLOOR",
    "matrix_error",
    "reference_angles",
    "relative_errors",
    "summed_error",
]

#: The rotation axis of every error figure: a unit vector with no special direction
#: (2, 3, 6)/7, so that no entry of the matrices is structurally zero.
AXIS = np.array([2.0, 3.0, 6.0]) / 7.0
#: Significant digits of the references.
DIGITS = 40
#: Where an error of exactly zero is drawn on a log axis (at the bottom of every plot).
FLOOR = 1e-30


def _spectral_norms(difference: np.ndarray) -> np.ndarray:
    """Spectral norms of a stack (..., 3, 3) of mpmath differences of nearly equal matrices."""
    # Each difference is tiny next to the matrices, so rounding it to float64 before the
    # norm costs a relative error of eps in the error itself, nothing more.
    norms: np.ndarray = np.linalg.norm(difference.astype(np.float64), ord=2, axis=(-2, -1))
    return norms


def matrix_error(omega: np.ndarray, computed: Sequence[Any]) -> list[float]:
    r"""$\|C - e^{[\boldsymbol\omega]_\times}\|_2$ for each float64 matrix $C$ in ``computed``."""
    with mpmath.workdps(DIGITS):
        exact = exp_reference(omega, dps=DIGITS, as_mpmath=True)
        stack = np.stack([np.asarray(c, dtype=np.float64) for c in computed]).astype(object)
        errors: list[float] = _spectral_norms(stack - exact).tolist()
        return errors


def summed_error(omega: np.ndarray, terms: Iterable[int]) -> np.ndarray:
    r"""$\|S_N([\boldsymbol\omega]_\times) - e^{[\boldsymbol\omega]_\times}\|_2$ for each $N$,
    with $S_N$ summed in float64 by :func:`rodrigues.series.expm_series`."""
    K = hat(omega)
    sums = [expm_series(K, int(n)) for n in terms]
    return np.array(matrix_error(omega, sums))


def reference_angles(R: np.ndarray) -> list[Any]:
    """The angle of each float64 matrix in ``R`` (shape (m, 3, 3)) as a 40-digit mpmath number.

    It is the angle of the rotation nearest to ``R`` (see
    :func:`rodrigues.reference.log_reference`).
    """
    with mpmath.workdps(DIGITS):
        omega = log_reference(R, dps=DIGITS, as_mpmath=True)
        return [mpmath.sqrt(sum(c * c for c in row)) for row in omega]


def relative_errors(values: np.ndarray, references: Sequence[Any]) -> np.ndarray:
    """$|x - r| / r$ for float64 values $x$ and mpmath references $r$, as float64."""
    with mpmath.workdps(DIGITS):
        return np.array(
            [
                float(abs(mpmath.mpf(float(x)) - r) / r)
                for x, r in zip(values, references, strict=True)
            ]
        )
