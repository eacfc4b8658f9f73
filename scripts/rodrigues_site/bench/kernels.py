"""The comparison kernels the bench times beside the library: the least work any numpy exp
and log do (`floor_exp`, `floor_log`), and Rodrigues' formula in the fewest numpy calls found
(`plain_exp`), each on blocks of rows as the library runs."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from rodrigues import exp, log
from rodrigues_site.bench.samples import unit

EPS = float(np.finfo(np.float64).eps)

#: Rows per block of the comparison kernels below, as in the library: the scratch stays in the
#: cache however large the batch.
BLOCK = 4096


def blocked(
    kernel: Callable[[np.ndarray, np.ndarray, np.ndarray], object],
    x: np.ndarray,
    width: int,
    rows: int,
    shape: tuple[int, ...],
) -> np.ndarray:
    """Run ``kernel(block, out, scratch)`` on blocks of the (m, width) rows of ``x``, into
    (k, len(shape)) rows of a result of trailing shape ``shape``, with (rows, k) scratch."""
    flat = x.reshape(-1, width)
    m = flat.shape[0]
    out = np.empty((m, math.prod(shape)))
    scratch = np.empty((rows, min(m, BLOCK)))
    for start in range(0, m, BLOCK):
        block = flat[start : start + BLOCK]
        kernel(block, out[start : start + BLOCK], scratch[:, : block.shape[0]])
    return out.reshape((*x.shape[: x.ndim - (2 if width == 9 else 1)], *shape))


def floor_exp(w: np.ndarray) -> np.ndarray:
    """The least work any numpy exp does: the norm, one tangent of the half angle and one
    pass writing each of the nine entries into the (..., 3, 3) result; no arithmetic for the
    entries themselves, so the result is not a rotation."""
    return blocked(_floor_exp, w, 3, 13, (3, 3))


def _floor_exp(rows: np.ndarray, out: np.ndarray, buf: np.ndarray) -> None:
    wt = rows.T
    phi = _norm(wt, buf[0:3], buf[3])
    np.multiply(phi, 0.5, out=phi)
    np.tan(phi, out=phi)
    _write_rows(
        out, buf[4:13], lambda res: np.multiply(phi, wt[:, None], out=res.reshape(3, 3, -1))
    )


def plain_exp(w: np.ndarray) -> np.ndarray:
    r"""Rodrigues' formula in the fewest numpy calls found (22 a block), for comparison only:
    with $\mathbf g = \tan(\phi/2)\,\mathbf n$ and $f = 2/(1 + \mathbf g\cdot\mathbf g)$,
    $R_{ii} = 1 - f(g_j^2 + g_k^2)$ and $R_{ij} = f(g_i g_j \mp g_k)$, without the careful
    diagonal of `rodrigues.exp`, its guard at $\phi = 0$ or its check for overflow."""
    return blocked(_plain_exp, w, 3, 33, (3, 3))


def _plain_exp(rows: np.ndarray, out: np.ndarray, b: np.ndarray) -> None:
    wt = rows.T
    sq, phi, t, g, s, x, f, lin = b[0:3], b[3], b[4], b[5:10], b[10:15], b[15:18], b[18], b[19:24]
    _norm(wt, sq, phi)
    np.multiply(phi, 0.5, out=t)
    np.tan(t, out=t)
    np.divide(t, phi, out=t)
    np.multiply(t, wt, out=g[0:3])  # g_0, g_1, g_2, g_0, g_1: cyclic pairs are slices
    np.multiply(t, wt[0:2], out=g[3:5])
    np.multiply(g, g, out=s)
    np.add(s[1:4], s[2:5], out=x)
    np.add(x[0], s[0], out=f)
    np.add(f, 1.0, out=f)
    np.divide(2.0, f, out=f)

    def entries(o: np.ndarray) -> None:
        np.multiply(f, x, out=x)
        np.subtract(1.0, x, out=o[0::4])
        np.multiply(f, g, out=lin)
        np.multiply(lin[0:3], g[1:4], out=x)
        np.subtract(x[0:2], lin[2:4], out=o[1:6:4])
        np.subtract(x[2], lin[4], out=o[6])
        np.add(x[0:2], lin[2:4], out=o[3:8:4])
        np.add(x[2], lin[4], out=o[2])

    _write_rows(out, b[24:33], entries)


def floor_log(r: np.ndarray) -> np.ndarray:
    """The least work any numpy log does: the skew part, the trace, the angle by one
    ``float64`` arctan2 and one pass writing each of the three components; no check that the
    matrix is a rotation, no care at small angles or half turns."""
    return blocked(_floor_log, r, 9, 11, (3,))


def _floor_log(flat: np.ndarray, out: np.ndarray, buf: np.ndarray) -> None:
    rt = flat.T
    a, sq, c, s = buf[0:3], buf[3:6], buf[6], buf[7]
    np.subtract(rt[7], rt[5], out=a[0])
    np.subtract(rt[2], rt[6], out=a[1])
    np.subtract(rt[3], rt[1], out=a[2])
    _norm(a, sq, s)
    np.add(rt[0], rt[4], out=c)
    np.add(c, rt[8], out=c)
    np.subtract(c, 1.0, out=c)
    np.arctan2(s, c, out=c)
    np.divide(c, s, out=c)
    _write_rows(out, buf[8:11], lambda res: np.multiply(c, a, out=res))


def _norm(x: np.ndarray, sq: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out = sqrt((x_0^2 + x_1^2) + x_2^2) for (3, m) rows x, through the (3, m) scratch sq."""
    np.multiply(x, x, out=sq)
    np.add(sq[0], sq[1], out=out)
    np.add(out, sq[2], out=out)
    np.sqrt(out, out=out)
    return out


#: Rows below which the comparison kernels write their result straight into the transposed
#: output (see _write_rows).
_STRAIGHT = 1000


def _write_rows(
    out: np.ndarray, scratch: np.ndarray, last: Callable[[np.ndarray], object]
) -> None:
    """Write the (k, m) rows the call ``last(res)`` fills into the (m, k) ``out``, in the
    cheaper of two ways (measured): straight into the transposed view for small m, where
    each ufunc call costs more than its elements, and into contiguous ``scratch`` copied over
    in one pass for large m, where numpy's loop over a transposed output runs along its
    short axis."""
    if out.shape[0] < _STRAIGHT:
        last(out.T)
    else:
        last(scratch)
        np.copyto(out, scratch.T)


def check_comparators() -> None:
    """The plain formula computes the same rotations as exp, and the least log kernel the same
    rotation vectors as log away from 0 and pi, to a few rounding errors (else its timing
    would compare different work)."""
    w = np.random.default_rng(9).normal(size=(1000, 3))
    r = exp(w)
    moderate = exp(unit(np.random.default_rng(10), 1000) * 1.5)
    for what, got, want in (
        ("plain_exp", plain_exp(w), r),
        ("floor_log", floor_log(moderate), log(moderate)),
    ):
        gap = float(np.abs(got - want).max()) / EPS
        if not gap < 16:
            raise RuntimeError(f"{what} is {gap:.1f} eps from the library: not the same work")
