"""The page's double-double arithmetic (docs/javascripts/interactive/numerics.js) bit for bit
against the library's (rodrigues._double_double), in Chromium.

The port's double-double functions are the module's operations in the module's order: IEEE
float64 operations in the same order give the same bits, so every high part and every low
part must agree exactly. The operands stress them: random doubles over most of float64's
binades, subnormals and signed zeros, exact and near cancellations, addends at and beside half
an ulp (the ties of round-to-nearest-even), square roots at and beside a midpoint, and the
operands the partial-sum explorer feeds them (the Lagrange loop of `truncation_error` for the
explorer's angles). The expected bits are the library module's, run on the same operands; the
module itself is held to exact rational arithmetic by tests/library/test_double_double.py.
Floats travel as the hex of their 64 bits, so that no conversion can round or drop a sign.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

from rodrigues import _double_double as dd

EXPLORER_PAGE = "convergence.html"
EXPLORER = "fig-partial-sum-explorer"
#: Operands per function: a few thousand, each class a share.
N = 4000

Pair = tuple[np.ndarray, np.ndarray]

#: Each module function: the port's name and its arguments' kinds, "f" a float64, "d" a
#: double-double, "i" an integer exponent; a result is a pair unless the name says float.
SIGNATURES: dict[str, tuple[str, str]] = {
    "two_sum": ("twoSum", "ff"),
    "quick_two_sum": ("quickTwoSum", "ff"),
    "split": ("split", "f"),
    "two_prod": ("twoProd", "ff"),
    "add": ("add", "dd"),
    "neg": ("neg", "d"),
    "mul": ("mul", "dd"),
    "mul_d": ("mulD", "df"),
    "div_d": ("divD", "df"),
    "ldexp": ("ldexp", "di"),
    "abs_to_float": ("absToFloat", "ddd"),
}
FLOAT_RESULT = {"abs_to_float"}

# Calls window.RodriguesNumerics.dd[name] on each row of columns of arguments (a float as
# the hex of its bits, a double-double as two, an exponent as an integer, null as null) and
# returns each result in the same encoding.
CALL_JS = """
([name, kinds, columns, rows]) => {
  const port = window.RodriguesNumerics.dd;
  const view = new DataView(new ArrayBuffer(8));
  const load = (h) => { view.setBigUint64(0, BigInt("0x" + h)); return view.getFloat64(0); };
  const save = (x) => {
    view.setFloat64(0, x);
    return view.getBigUint64(0).toString(16).padStart(16, "0");
  };
  const arg = (kind, value) => {
    if (value === null) return null;
    if (kind === "d") return [load(value[0]), load(value[1])];
    if (kind === "f") return load(value);
    return value;
  };
  const out = [];
  for (let i = 0; i < rows; i++) {
    const result = port[name](...columns.map((column, j) => arg(kinds[j], column[i])));
    out.push(typeof result === "number" ? save(result) : [save(result[0]), save(result[1])]);
  }
  return out;
}
"""


def to_hex(x: np.ndarray) -> list[str]:
    return [f"{int(v):016x}" for v in np.ascontiguousarray(x, dtype=np.float64).view(np.uint64)]


def from_hex(h: list[str]) -> np.ndarray:
    return np.array([int(v, 16) for v in h], dtype=np.uint64).view(np.float64)


def binades(rng: np.random.Generator, n: int, low: int, high: int) -> np.ndarray:
    """Signed float64 with full random significands and exponents in [low, high)."""
    sign = rng.choice([-1.0, 1.0], n)
    return sign * np.ldexp(rng.uniform(1.0, 2.0, n), rng.integers(low, high, n))


def specials(n: int) -> np.ndarray:
    """Zeros of both signs, subnormals, the smallest normal, powers of two, odd integers."""
    values = [0.0, -0.0, 5e-324, -5e-324, 1e-310, 2.2250738585072014e-308, 1.0, -1.0, 0.5,
              3.0, 2.0**52 + 1, 2.0**-26, 2.0**27 + 1, math.pi, -math.e, 1e300,
              2.0**-1022 * 3]  # fmt: skip
    return np.resize(np.array(values), n)


def operands(seed: int, low: int, high: int) -> Pair:
    """Pairs (a, b) for the binary error-free transformations, in six classes."""
    rng = np.random.default_rng(seed)
    k = N // 6
    a = binades(rng, N, low, high)
    b = binades(rng, N, low, high)
    # 1: independent exponents (a, b as drawn); 2: exponents within 60 of each other
    b[k : 2 * k] = a[k : 2 * k] * binades(rng, k, -60, 60)
    # 3: cancellation, exact and within a few ulps
    near = -a[2 * k : 3 * k] * (1.0 + rng.integers(-8, 9, k) * 2.0**-52)
    b[2 * k : 3 * k] = near
    # 4: b at half an ulp of a, and one ulp of that beside it (round-to-even's ties)
    half = np.spacing(np.abs(a[3 * k : 4 * k])) / 2
    b[3 * k : 4 * k] = (
        rng.choice([-1.0, 1.0], k) * half * (1.0 + rng.integers(-1, 2, k) * 2.0**-52)
    )
    # 5: the subnormal range and its edge
    a[4 * k : 5 * k] = binades(rng, k, -1074, -1000)
    b[4 * k : 5 * k] = binades(rng, k, -1074, -1000)
    # 6: the special values against everything
    a[5 * k :] = specials(N - 5 * k)
    return a, b


def explorer_operands() -> tuple[Pair, np.ndarray, Pair, np.ndarray]:
    """The explorer's operands: for its angles, each step a_k = (a_{k-1} m) / k of the
    Lagrange loop of truncation_error (m the angle's significand), scaled back to [1/2, 1).
    Returns the (a, m) of the mul_d steps and the (a m, k) of the div_d steps."""
    rng = np.random.default_rng(7)
    phis = np.concatenate([[1e-8, 0.1, 1.0, 2.0, math.pi, 7.5, 10.0, 20.0, 38.6, 40.0],
                           rng.uniform(0.0, 40.0, 16)])  # fmt: skip
    mantissa, _ = np.frexp(phis)
    a: Pair = (np.ones_like(phis), np.zeros_like(phis))
    times_in: list[Pair] = []
    times_b: list[np.ndarray] = []
    over_in: list[Pair] = []
    over_b: list[np.ndarray] = []
    for k in range(1, 151):
        times_in.append(a)
        times_b.append(mantissa)
        t = dd.mul_d(a, mantissa)
        over_in.append(t)
        over_b.append(np.full_like(phis, float(k)))
        a = dd.div_d(t, float(k))
        a = dd.ldexp(a, -np.frexp(a[0])[1])

    def cat(pairs: list[Pair]) -> Pair:
        return np.concatenate([p[0] for p in pairs]), np.concatenate([p[1] for p in pairs])

    return cat(times_in), np.concatenate(times_b), cat(over_in), np.concatenate(over_b)


def double_doubles(seed: int, low: int, high: int) -> tuple[Pair, Pair]:
    """Two normalised double-double arrays (|lo| <= ulp(hi)/2) from operands(): their high
    parts cancel where the operands' do; in the last eighth the high parts cancel exactly."""
    a, b = operands(seed, low, high)
    rng = np.random.default_rng(seed + 100)
    x = dd.quick_two_sum(a, a * rng.uniform(-1, 1, N) * 2.0**-53)
    y = dd.quick_two_sum(b, b * rng.uniform(-1, 1, N) * 2.0**-53)
    last = slice(N - N // 8, N)
    y[0][last] = -x[0][last]
    y[1][last] = x[1][last] * rng.uniform(-1, 1, N // 8)
    return x, y


def midpoint_moduli() -> tuple[Pair, Pair]:
    """(re, im) whose modulus is a midpoint between two float64, or within half an ulp of one:
    abs_to_float's last rounding. An integer Pythagorean triple p^2 + q^2 = r^2 with r odd of
    54 bits (r = s^2 + t^2, p = s^2 - t^2, q = 2 s t) has r halfway between two float64; p
    and q (exact as double-doubles) are moved by -1, 0 or 1, then scaled by a power of two."""
    rng = np.random.default_rng(17)
    re_hi, re_lo, im_hi, im_lo = (np.empty(N) for _ in range(4))
    for i in range(N):
        while True:
            s_, t_ = (int(v) for v in rng.integers(2**26, 2**27, 2))
            r = s_ * s_ + t_ * t_
            if r % 2 == 1 and 2**53 <= r < 2**54:
                break
        p = abs(s_ * s_ - t_ * t_) + int(rng.integers(-1, 2))
        q = 2 * s_ * t_
        scale = 2.0 ** int(rng.integers(-300, 300))
        for value, hi, lo in ((p, re_hi, re_lo), (q, im_hi, im_lo)):
            hi[i] = float(value)
            lo[i] = float(value - int(hi[i]))
            hi[i] *= scale
            lo[i] *= scale
    return (re_hi, re_lo), (im_hi, im_lo)


def cases() -> Iterator[tuple[str, str, list[Any]]]:
    """(case id, module function, its arguments as arrays)."""
    wide = operands(1, -1000, 960)
    for name in ("two_sum", "quick_two_sum"):
        yield f"{name}-wide", name, list(wide)
    # |a| >= |b|: what quick_two_sum is for (its result is then exact)
    big = np.where(np.abs(wide[0]) >= np.abs(wide[1]), wide[0], wide[1])
    small = np.where(np.abs(wide[0]) >= np.abs(wide[1]), wide[1], wide[0])
    yield "quick_two_sum-ordered", "quick_two_sum", [big, small]
    # products and the split within +-480 binades, so that nothing overflows
    modest = operands(2, -480, 480)
    yield "split", "split", [modest[0]]
    yield "split-ties", "split", [np.concatenate([modest[1], np.resize(specials(64), 64)])]
    yield "two_prod", "two_prod", list(modest)
    # products at the subnormals, where the error terms round and their order matters
    rng = np.random.default_rng(12)
    tiny = binades(rng, N, -560, -480), binades(rng, N, -560, -480)
    yield "two_prod-underflow", "two_prod", list(tiny)
    x, y = double_doubles(3, -1000, 960)
    yield "add", "add", [x, y]
    yield "neg", "neg", [x]
    xm, ym = double_doubles(4, -480, 480)
    yield "mul", "mul", [xm, ym]
    yield "mul_d", "mul_d", [xm, ym[0]]
    divisors = ym[0].copy()
    divisors[divisors == 0] = 3.0
    divisors[: N // 8] = np.resize(np.arange(1.0, 151.0), N // 8)
    yield "div_d", "div_d", [xm, divisors]
    times_a, times_m, over_a, over_k = explorer_operands()
    yield "mul_d-explorer", "mul_d", [times_a, times_m]
    yield "div_d-explorer", "div_d", [over_a, over_k]
    shifts = np.random.default_rng(5).integers(-1100, 1100, N)
    yield "ldexp", "ldexp", [x, shifts]
    # results at and below the subnormals, and past the largest normal: the rounded steps
    exponents = np.frexp(xm[0])[1]
    into = -exponents - np.random.default_rng(7).integers(1000, 1090, N)
    into[: N // 4] = 1000 - exponents[: N // 4] + np.random.default_rng(8).integers(0, 40, N // 4)
    yield "ldexp-subnormal-and-huge", "ldexp", [xm, into]
    # x in [2^-52, 1) by 2^n with n < -1022 to a subnormal: a port that scaled by 2^-1022
    # first would round twice
    rng = np.random.default_rng(9)
    near_one = binades(rng, N, -52, 0)
    low = dd.quick_two_sum(near_one, near_one * rng.uniform(-1, 1, N) * 2.0**-53)
    top = -1074 - np.frexp(near_one)[1] + 1
    yield "ldexp-to-subnormal", "ldexp", [low, rng.integers(np.minimum(top, -1023), -1022)]
    yield "ldexp-small-shifts", "ldexp", [xm, np.random.default_rng(6).integers(-60, 60, N)]
    re, im = double_doubles(8, -240, 240)
    scale, _ = double_doubles(9, -100, 100)
    yield "abs_to_float", "abs_to_float", [re, im, None]
    yield "abs_to_float-scaled", "abs_to_float", [re, im, scale]
    yield "abs_to_float-midpoints", "abs_to_float", [*midpoint_moduli(), None]


CASES = list(cases())


def encode(kind: str, value: Any, rows: int) -> list[Any]:
    if value is None:
        return [None] * rows
    if kind == "d":
        return [list(p) for p in zip(to_hex(value[0]), to_hex(value[1]), strict=True)]
    if kind == "f":
        return to_hex(value)
    return [int(v) for v in value]


def same_bits(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Equal bits, or both NaN (a NaN's payload is the machine's, not the formula's)."""
    bits = got.view(np.uint64) == want.view(np.uint64)
    return bits | (np.isnan(got) & np.isnan(want))


@pytest.fixture(scope="module")
def explorer_tab(browser: Any, server: Any) -> Iterator[Any]:
    context = browser.new_context()
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda e: errors.append(str(e)))
    tab.goto(server.url(EXPLORER_PAGE), wait_until="load")
    tab.wait_for_selector(f"#{EXPLORER}[data-ready]", state="attached")
    yield tab
    context.close()
    assert not errors, errors


def test_the_port_has_the_module_s_functions(explorer_tab: Any) -> None:
    """Every function of the module is ported, under the names SIGNATURES gives, and the
    splitting constant is the module's."""
    names = explorer_tab.evaluate("() => Object.keys(window.RodriguesNumerics.dd)")
    functions = {n for n in dd.__all__ if callable(getattr(dd, n)) and n != "DD"}
    assert functions == set(SIGNATURES), "SIGNATURES and the module's functions differ"
    assert sorted(names) == sorted([*(js for js, _ in SIGNATURES.values()), "SPLIT"])
    assert explorer_tab.evaluate("() => window.RodriguesNumerics.dd.SPLIT") == dd.SPLIT


@pytest.mark.parametrize(("case", "name", "args"), CASES, ids=[c[0] for c in CASES])
def test_the_port_gives_the_module_s_bits(
    explorer_tab: Any, case: str, name: str, args: list[Any]
) -> None:
    js_name, kinds = SIGNATURES[name]
    rows = len(args[0][0] if kinds[0] == "d" else args[0])
    function: Callable[..., Any] = getattr(dd, name)
    with np.errstate(all="ignore"):
        want = function(*args)
    columns = [encode(kind, value, rows) for kind, value in zip(kinds, args, strict=True)]
    got = explorer_tab.evaluate(CALL_JS, [js_name, kinds, columns, rows])
    parts = [np.asarray(want, dtype=np.float64)] if name in FLOAT_RESULT else list(want)
    shown = (
        [from_hex(got)]
        if name in FLOAT_RESULT
        else [from_hex([g[i] for g in got]) for i in (0, 1)]
    )
    # a NaN compares only as a NaN: the cases are drawn so that few results are one
    nans = np.isnan(parts[0]).mean()
    assert nans < 0.02, f"{case}: {nans:.1%} of the results are NaN"
    problems = []
    for part, (w, g) in enumerate(zip(parts, shown, strict=True)):
        for i in np.flatnonzero(~same_bits(g, np.broadcast_to(w, g.shape).copy()))[:8]:
            inputs = [
                (float(a[0][i]), float(a[1][i])) if k == "d" and a is not None
                else (None if a is None else a[i])
                for k, a in zip(kinds, args, strict=True)
            ]  # fmt: skip
            problems.append(
                f"{case} row {i}, {'low' if part else 'high'} part: port {g[i]!r}, "
                f"module {w[i]!r}; operands {inputs}"
            )
    assert not problems, "\n".join(problems[:16])
