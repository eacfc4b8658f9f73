r"""Double-double arithmetic (private): pairs of ``float64`` carrying about 32 digits.

A double-double number is a pair (hi, lo) of float64 with |lo| <= ulp(hi)/2 and value
hi + lo: about 106 bits of significand. The error-free transformations are Knuth's TwoSum and
Dekker's TwoProduct (with Veltkamp's split); see T. J. Dekker, "A floating-point technique for
extending the available precision", Numerische Mathematik 18 (1971), and Y. Hida, X. S. Li and
D. H. Bailey, "Algorithms for quad-double precision floating point arithmetic", ARITH 15
(2001). Written with arithmetic operators only (and ``numpy.ldexp``, ``numpy.sqrt``), so that
each function serves numpy arrays and Python floats alike, with the same roundings: the
truncation error of `rodrigues.error` and the half-turn sign of `rodrigues.inverse` use this
one copy, and the interactive figures' JavaScript port (docs/javascripts/interactive/numerics.js)
is held to it bit for bit by tests/site/test_double_double_port.py. The callers scale the
operands to a modest range first, so the split cannot overflow.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "DD",
    "SPLIT",
    "abs_to_float",
    "add",
    "div_d",
    "ldexp",
    "mul",
    "mul_d",
    "neg",
    "quick_two_sum",
    "split",
    "two_prod",
    "two_sum",
]

F64 = Any
I64 = Any
#: Veltkamp's splitting constant for float64, 2^27 + 1: x = hi + lo with halves of 26 bits,
#: whose products are exact in float64.
SPLIT = 134217729.0

DD = tuple[F64, F64]


def two_sum(a: F64, b: F64) -> DD:
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def quick_two_sum(a: F64, b: F64) -> DD:
    s = a + b
    return s, b - (s - a)


def split(a: F64) -> DD:
    c = SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a: F64, b: F64) -> DD:
    p = a * b
    ah, al = split(a)
    bh, bl = split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def add(a: DD, b: DD) -> DD:
    s, e = two_sum(a[0], b[0])
    t, f = two_sum(a[1], b[1])
    s, e = quick_two_sum(s, e + t)
    return quick_two_sum(s, e + f)


def neg(a: DD) -> DD:
    return -a[0], -a[1]


def mul(a: DD, b: DD) -> DD:
    p, e = two_prod(a[0], b[0])
    return quick_two_sum(p, e + (a[0] * b[1] + a[1] * b[0]))


def mul_d(a: DD, b: F64) -> DD:
    p, e = two_prod(a[0], b)
    return quick_two_sum(p, e + a[1] * b)


def div_d(a: DD, b: float) -> DD:
    q1 = a[0] / b
    p, e = two_prod(q1, b)
    r = ((a[0] - p) - e) + a[1]
    return quick_two_sum(q1, r / b)


def ldexp(a: DD, e: I64) -> DD:
    return np.ldexp(a[0], e), np.ldexp(a[1], e)


def abs_to_float(re: DD, im: DD, scale: DD | None = None) -> F64:
    """sqrt(scale^2 (re^2 + im^2)) rounded once to float64 (scale = 1 when None)."""
    q = add(mul(re, re), mul(im, im))
    if scale is not None:
        q = mul(q, mul(scale, scale))
    # one Newton step on the float64 square root gives it to double-double accuracy
    s0 = np.sqrt(q[0])
    safe = np.where(s0 > 0, s0, 1.0)
    p, e = two_prod(s0, s0)
    corr = (((q[0] - p) - e) + q[1]) / (2.0 * safe)
    return np.where(s0 > 0, s0 + corr, 0.0)
