"""Long double screens of exp and log, independent of the library (for the bench and tests).

Rodrigues' formula and the logarithm of the nearest rotation evaluated in numpy's
``longdouble`` (80-bit extended precision on x86-64 Linux), by other formulas than the
library's (the half-angle form; Newton-Schulz then a quaternion): fast enough to screen
10^5 samples per regime for the largest errors, which are then measured against the 60-digit
mpmath reference of `rodrigues.reference`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["WIDE", "exp_wide", "log_wide"]

WIDE = np.longdouble


def _hat_wide(w: np.ndarray) -> np.ndarray:
    k = np.zeros((*w.shape[:-1], 3, 3), dtype=WIDE)
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return k


def exp_wide(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula in long double (half-angle form), unrounded."""
    v = w.astype(WIDE)
    phi = np.sqrt((v * v).sum(axis=-1))
    safe = np.where(phi > 0, phi, 1)
    a = np.where(phi > 0, np.sin(phi) / safe, 1)
    b = np.where(phi > 0, 2 * (np.sin(phi / 2) / safe) ** 2, 0.5)
    k = _hat_wide(v)
    r: np.ndarray = np.eye(3, dtype=WIDE) + a[..., None, None] * k + b[..., None, None] * (k @ k)
    return r


def log_wide(r: np.ndarray) -> np.ndarray:
    """log of the rotation nearest to R in long double (Newton-Schulz, then a quaternion)."""
    q = r.astype(WIDE)
    eye = np.eye(3, dtype=WIDE)
    for _ in range(3):
        q = q @ (1.5 * eye - 0.5 * (np.swapaxes(q, -1, -2) @ q))
    tr = q[:, 0, 0] + q[:, 1, 1] + q[:, 2, 2]
    quat = np.empty((q.shape[0], 4), dtype=WIDE)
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
    # A symmetric matrix (a half turn): +-pi n are both logarithms; rodrigues.log and
    # log_reference return the one whose largest-magnitude component is positive.
    half = np.flatnonzero((r == np.swapaxes(r, -1, -2)).all(axis=(-2, -1)) & (tr < 0))
    big = np.abs(quat[half, 1:]).argmax(axis=-1)
    quat[half[quat[half, 1 + big] < 0]] *= -1
    vec = quat[:, 1:]
    norm = np.sqrt((vec * vec).sum(axis=-1))
    angle = 2 * np.arctan2(norm, quat[:, 0])
    factor = np.where(norm > 0, angle / np.where(norm > 0, norm, 1), 2)
    return factor[:, None] * vec
