"""Double-double arithmetic (rodrigues._double_double) against exact rational arithmetic.

Each error-free transformation is exact: TwoSum and TwoProduct return the rounded result and
its exact error, Veltkamp's split two halves that sum to the input and whose products are
exact. Each double-double operation is within a small multiple of $2^{-104}$ (relative) of
the exact result of its operands (Hida, Li and Bailey 2001 give the constants). The same
function gives the same bits on Python floats and on numpy arrays (error and inverse use
both). Expected values come from ``fractions.Fraction``, never from the module itself.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from rodrigues import _double_double as dd

N = 400
#: The unit roundoff of double-double arithmetic, 2^-104 (two float64 significands).
U2 = Fraction(1, 2**104)


def draws(seed: int, spread: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of signed float64 over 2 * spread binades, including near-cancelling pairs."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=N) * 2.0 ** rng.integers(-spread, spread, N)
    b = rng.normal(size=N) * 2.0 ** rng.integers(-spread, spread, N)
    b[: N // 4] = -a[: N // 4] * (1 + rng.normal(size=N // 4) * 2.0**-40)
    return a, b


def exact(x: float) -> Fraction:
    return Fraction(float(x))


def pairs(seed: int) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Two double-double arrays, each normalised (|lo| <= ulp(hi) / 2); in the last eighth
    the high parts cancel exactly, so that a sum is its low parts' alone."""
    a, b = draws(seed)
    c, d = draws(seed + 1)
    x = dd.two_sum(a, c * 2.0**-60)
    y = dd.two_sum(b, d * 2.0**-60)
    last = slice(N - N // 8, N)
    shrink = np.random.default_rng(seed).uniform(-1, 1, N // 8) * 2.0 ** -np.arange(N // 8)
    y[0][last] = -x[0][last]
    y[1][last] = x[1][last] * shrink
    return x, y


def value(x: tuple[np.ndarray, np.ndarray], i: int) -> Fraction:
    return exact(x[0][i]) + exact(x[1][i])


def test_two_sum_is_the_rounded_sum_and_its_exact_error() -> None:
    a, b = draws(1)
    s, e = dd.two_sum(a, b)
    np.testing.assert_array_equal(s, a + b)
    for i in range(N):
        assert exact(s[i]) + exact(e[i]) == exact(a[i]) + exact(b[i]), i
    # and the error is below half an ulp of the sum
    assert (np.abs(e) <= np.spacing(np.abs(s)) / 2).all()


def test_quick_two_sum_is_exact_when_the_first_is_the_larger() -> None:
    a, b = draws(2)
    big = np.where(np.abs(a) >= np.abs(b), a, b)
    small = np.where(np.abs(a) >= np.abs(b), b, a)
    s, e = dd.quick_two_sum(big, small)
    np.testing.assert_array_equal(s, big + small)
    for i in range(N):
        assert exact(s[i]) + exact(e[i]) == exact(big[i]) + exact(small[i]), i


def test_split_gives_halves_of_26_bits_that_sum_to_the_input() -> None:
    a, _ = draws(3)
    hi, lo = dd.split(a)
    for i in range(N):
        assert exact(hi[i]) + exact(lo[i]) == exact(a[i]), i
        for half in (hi[i], lo[i]):
            # a 26-bit significand: its mantissa in [1/2, 1) times 2^26 is an integer
            mantissa, _ = np.frexp(half)
            scaled = Fraction(float(mantissa)) * 2**26
            assert scaled.denominator == 1, (i, half)
            assert abs(scaled) <= 2**26, (i, half)
    # so the products of halves are exact in float64
    for i in range(N):
        assert exact(hi[i] * hi[i]) == exact(hi[i]) ** 2, i


def test_two_prod_is_the_rounded_product_and_its_exact_error() -> None:
    a, b = draws(4)
    p, e = dd.two_prod(a, b)
    np.testing.assert_array_equal(p, a * b)
    for i in range(N):
        assert exact(p[i]) + exact(e[i]) == exact(a[i]) * exact(b[i]), i


@pytest.mark.parametrize("operation", ["add", "mul"])
def test_add_and_mul_are_within_a_few_units_of_2_to_the_minus_104(operation: str) -> None:
    x, y = pairs(5)
    got = getattr(dd, operation)(x, y)
    # Relative to the exact result, cancellation included: the add of two TwoSums is within
    # 3 units of 2^-106 and this mul within 7 (Joldes, Muller and Popescu, "Tight and
    # rigorous error bounds for basic building blocks of double-word arithmetic", 2017).
    for i in range(N):
        a, b = value(x, i), value(y, i)
        want = a + b if operation == "add" else a * b
        assert abs(value(got, i) - want) <= 4 * U2 * abs(want), (operation, i)
        # normalised: the low part within half an ulp of the high part
        assert abs(got[1][i]) <= np.spacing(abs(got[0][i])) / 2, (operation, i)


def test_mul_d_and_div_d_are_within_a_few_units_of_2_to_the_minus_104() -> None:
    x, _ = pairs(6)
    _, b = draws(7)
    times = dd.mul_d(x, b)
    for i in range(N):
        want = value(x, i) * exact(b[i])
        assert abs(value(times, i) - want) <= 4 * U2 * abs(want), i
    for i in range(N):
        over = dd.div_d((float(x[0][i]), float(x[1][i])), float(b[i]))
        want = value(x, i) / exact(b[i])
        assert abs(exact(over[0]) + exact(over[1]) - want) <= 4 * U2 * abs(want), i


def test_neg_and_ldexp_are_exact() -> None:
    x, _ = pairs(8)
    e = np.random.default_rng(8).integers(-40, 40, N)
    negated = dd.neg(x)
    scaled = dd.ldexp(x, e)
    for i in range(N):
        assert value(negated, i) == -value(x, i)
        assert value(scaled, i) == value(x, i) * Fraction(2) ** int(e[i])


def rounded_root(square: Fraction) -> tuple[float, bool]:
    """The float64 nearest sqrt(square), and whether sqrt(square) lies so near the midpoint
    between two float64 (within 2^-88 relative, far below one rounding of a float64, far above
    the double-double error of the square) that either neighbour is a correct rounding."""
    guess = float(np.sqrt(float(square)))
    for c in (np.nextafter(guess, -np.inf), guess, np.nextafter(guess, np.inf)):
        below = (Fraction(float(c)) + Fraction(float(np.nextafter(c, -np.inf)))) / 2
        above = (Fraction(float(c)) + Fraction(float(np.nextafter(c, np.inf)))) / 2
        if below**2 <= square <= above**2:
            near = min(square - below**2, above**2 - square) <= square / 2**88
            return float(c), near
    raise AssertionError("sqrt rounded more than one ulp away")


def test_abs_to_float_is_the_modulus_rounded_once() -> None:
    re, im = pairs(9)
    scale, _ = pairs(10)
    for with_scale in (False, True):
        got = dd.abs_to_float(re, im, scale if with_scale else None)
        for i in range(N):
            square = value(re, i) ** 2 + value(im, i) ** 2
            if with_scale:
                square *= value(scale, i) ** 2
            nearest, near_a_tie = rounded_root(square)
            if near_a_tie:
                assert abs(got[i] - nearest) <= np.spacing(nearest), (with_scale, i)
            else:
                assert got[i] == nearest, (with_scale, i)
    # a zero modulus is exactly zero, not the Newton step's 0/0
    zero = (np.zeros(3), np.zeros(3))
    np.testing.assert_array_equal(dd.abs_to_float(zero, zero), np.zeros(3))


@pytest.mark.parametrize(
    "name", ["two_sum", "quick_two_sum", "two_prod", "add", "mul", "mul_d", "abs_to_float"]
)
def test_floats_and_arrays_give_the_same_bits(name: str) -> None:
    x, y = pairs(11)
    function = getattr(dd, name)
    if name in ("two_sum", "quick_two_sum", "two_prod"):
        args_array = (x[0], y[0])
        args_float = [(float(x[0][i]), float(y[0][i])) for i in range(N)]
    elif name == "mul_d":
        args_array = (x, y[0])
        args_float = [((float(x[0][i]), float(x[1][i])), float(y[0][i])) for i in range(N)]
    else:
        args_array = (x, y)
        args_float = [
            ((float(x[0][i]), float(x[1][i])), (float(y[0][i]), float(y[1][i]))) for i in range(N)
        ]
    batch = function(*args_array)
    for i, args in enumerate(args_float):
        one = function(*args)
        if name == "abs_to_float":
            assert float(one) == batch[i], i
        else:
            assert (float(one[0]), float(one[1])) == (batch[0][i], batch[1][i]), (name, i)
