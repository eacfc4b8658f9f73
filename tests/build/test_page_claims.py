r"""The numbers the numerical chapters quote, recomputed, and their descriptions of the library
tied to the code paths they name.

Each test computes a claim of a page (``docs/convergence.md``, ``docs/floating-point.md``,
``docs/inverse.md``, ``docs/exercises.md``, ``docs/appendix.md``) and checks that the page
prints the computed value, in the page's own words and rounding: a page whose number goes
stale, or a library whose result moves, fails here. The counts of terms are checked against
mpmath (the remainder of the exponential series summed from its tail), the float64 errors
against ``mpmath.expm`` at 40 digits; the descriptions of ``log`` against what its private
helpers do, by calling them or watching them be called.

The numbers depend on float64 rounding by numpy and the platform's libm, so this module runs
with the build tests on Linux, where the pages are built.
"""

from __future__ import annotations

import json
import math
import types
from pathlib import Path
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.linalg

from rodrigues import _double_double, _half_turn, closed_form, exp, hat, inverse, log, vee
from rodrigues.error import rounding_error_model, terms_needed
from rodrigues.series import expm_series

DOCS = Path(__file__).resolve().parents[2] / "docs"
EPS = 2.0**-52


def page(name: str) -> str:
    """The page's text with its line breaks read as spaces (prose wraps anywhere)."""
    return " ".join((DOCS / name).read_text(encoding="utf-8").split())


def says(name: str, *phrases: str) -> None:
    text = page(name)
    missing = [p for p in phrases if p not in text]
    assert not missing, f"docs/{name} does not say: {missing}"


def remainder(phi: float, n: int) -> Any:
    r"""$|r_N(i\phi)|$ from the tail $\sum_{k \ge N} (i\phi)^k/k!$ (mpmath, 40 digits)."""
    with mpmath.workdps(40):
        x = mpmath.mpf(phi)
        term = mpmath.mpc(0, x) ** n / mpmath.factorial(n)
        total, k = mpmath.mpc(0), n
        while abs(term) > mpmath.mpf(10) ** -60 * (abs(total) + mpmath.mpf(10) ** -300):
            total += term
            k += 1
            term *= mpmath.mpc(0, x) / k
        return abs(total)


def needed(phi: float, tol: float) -> int:
    """The least N with |r_N(i phi)| <= tol, by mpmath, starting from the library's count."""
    n = int(terms_needed(phi, tol))
    assert remainder(phi, n) <= tol, (phi, n)
    assert n == 1 or remainder(phi, n - 1) > tol, (phi, n)
    return n


# --- Convergence ------------------------------------------------------------------------------


def test_the_excess_on_the_grid_of_41_angles() -> None:
    grid = 100.0 * 40.0 ** (np.arange(41) / 40)
    excess = np.asarray(terms_needed(grid, EPS)) - np.e * grid
    upto = grid <= 1000.0
    j = int(np.argmax(excess[upto]))
    n = needed(float(grid[j]), EPS)
    assert j == int(np.argmax(excess))  # the largest of the whole grid
    says(
        "convergence.md",
        f"between ${excess[upto].min():.2f}$ and ${excess[upto].max():.2f}$ at the grid angles up"
        " to $1000$",
        f"$\\phi_{{{j}}} = {grid[j]:.2f}$ (where $N^{{*}} = {n}$)",
    )


@pytest.mark.parametrize("phi", [1000.0, 3000.0, 1e4])
def test_the_excess_falls_at_large_angles(phi: float) -> None:
    n = needed(phi, EPS) if phi == 1000.0 else int(terms_needed(phi, EPS))
    shown = "10^4" if phi == 1e4 else f"{phi:.0f}"
    says(
        "convergence.md",
        f"${n - np.e * phi:.2f}$ at " + ("$\\phi = " if phi == 1000 else "$") + shown,
    )
    if phi == 1000.0:
        says("convergence.md", f"(where $N^{{*}} = {n}$)")


def test_the_excess_bound_needs_a_small_tolerance() -> None:
    n = needed(1e-8, 0.5)
    assert n == 1
    assert n - np.e * 1e-8 > math.log(2)
    says(
        "convergence.md",
        "at $\\tau = \\tfrac12$ and $\\phi = 10^{-8}$, $N^{*} = 1$ and $\\nu \\approx 1 > \\ln 2$",
    )
    phis = np.geomspace(1e-8, 1e3, 400)
    worst = float((np.asarray(terms_needed(phis, EPS)) - np.e * phis).max())
    assert worst < math.log(1 / EPS)
    says(
        "convergence.md",
        f"$400$ angles spread evenly on a logarithmic scale from $10^{{-8}}$ to $10^3$ is ${worst:.2f}$,"
        f" below $\\ln(1/\\varepsilon) \\approx {math.log(1 / EPS):.2f}$",
    )


def test_no_angle_up_to_pi_needs_more_than_29_terms() -> None:
    # |r_N(i phi)| <= phi^N/N! grows with phi: pi^29/29! below eps covers all of [0, pi].
    with mpmath.workdps(40):
        bound = mpmath.pi**29 / mpmath.factorial(29)
    assert bound < EPS
    assert needed(math.pi, EPS) == 29
    says(
        "convergence.md", f"\\pi^{{29}}/29! \\approx {float(bound) * 1e17:.1f} \\times 10^{{-17}}$"
    )


# --- Floating point ---------------------------------------------------------------------------

AXIS = np.array([0.6, -0.8, 0.0])


def spectral_error(phi: float, computed: np.ndarray) -> tuple[float, float]:
    """(spectral, largest entry) error of a float64 matrix against mpmath.expm at 40 digits."""
    with mpmath.workdps(40):
        exact = mpmath.expm(mpmath.matrix(hat(phi * AXIS).tolist()))
        diff = np.array(
            [
                [float(mpmath.mpf(float(computed[i, j])) - exact[i, j]) for j in range(3)]
                for i in range(3)
            ]
        )
    return float(np.linalg.norm(diff, 2)), float(np.abs(diff).max())


def test_the_hump_measured_against_the_model() -> None:
    phis = np.geomspace(0.1, 40.0, 60)
    errors = np.array([spectral_error(p, expm_series(hat(p * AXIS), 200))[0] for p in phis])
    models = np.array([float(rounding_error_model(p, 200)) for p in phis])
    ratio = errors / models
    assert ratio[phis >= 1].min() > 1 / 6
    assert ratio[phis >= 1].max() < 1.5
    assert ratio[phis >= 5].min() > 1 / 3
    assert ratio[phis >= 5].max() < 1.5
    below = errors[phis < 1] / EPS
    assert below.min() > 0.1
    assert below.max() < 1.6
    for phi in (0.69, 0.84):
        k = int(np.argmin(abs(phis - phi)))
        says("floating-point.md", f"${below[k]:.2f}\\,\\varepsilon$ at $\\phi = {phi}$")
    for phi, shown in ((10.0, "$\\phi = 10$"), (30.0, "$\\phi = 30$")):
        measured = spectral_error(phi, expm_series(hat(phi * AXIS), 200))[0]
        model = float(rounding_error_model(phi, 200))
        m, e = f"{measured:.1e}".split("e")
        mm, me = f"{model:.1e}".split("e")
        says(
            "floating-point.md",
            f"${m}\\times10^{{{int(e)}}}$ at {shown} (model ${mm}\\times10^{{{int(me)}}}$)",
        )
    at_40 = spectral_error(40.0, expm_series(hat(40.0 * AXIS), 200))[0]
    says(
        "floating-point.md",
        f"${at_40:.1f}$ at $\\phi = 40$ (model ${float(rounding_error_model(40.0, 200)):.1f}$)",
    )


def test_the_three_remedies_at_30_radians() -> None:
    A = hat(30.0 * AXIS)
    scipy_entry = spectral_error(30.0, scipy.linalg.expm(A))[1]
    naive_entry = spectral_error(30.0, expm_series(A, 200))[1]
    closed_entry = spectral_error(30.0, exp(30.0 * AXIS))[1]
    says(
        "floating-point.md",
        f"within ${scipy_entry:.1e}".replace("e-13", " \\times 10^{-13}$")
        + " of the exact rotation",
        f"some {round(scipy_entry / EPS, -2):.0f} $\\varepsilon$",
        f"(${naive_entry:.1e}".replace("e-04", "\\times10^{-4}$")
        + " in the same largest-entry measure",
        f"(${closed_entry:.1e}".replace("e-16", " \\times 10^{-16}$") + " in the same measure",
    )


def test_the_cancellation_of_one_minus_cosine() -> None:
    phis = np.linspace(0.9e-4, 1.1e-4, 1001)
    worst = 0.0
    with mpmath.workdps(40):
        for p in phis:
            exact = 1 - mpmath.cos(mpmath.mpf(float(p)))
            worst = max(
                worst, float(abs(mpmath.mpf(float(1 - np.cos(p))) - exact) / exact) * p * p
            )
    assert worst / EPS <= 0.5 + 1e-3  # the nearest float, u/2 away at most: eps/(2 phi^2)
    says(
        "floating-point.md",
        f"the largest relative error is ${worst / EPS:.4f}\\,\\varepsilon/\\phi^2$",
        f"At $\\phi = 10^{{-4}}$ that is ${EPS / (2 * 1e-8) / 1e-8:.1f} \\times 10^{{-8}}$",
        f"$\\phi = 2^{{-26.5}} \\approx {2**-26.5 * 1e8:.2f} \\times 10^{{-8}}$",
        f"${1 / (2 * 1e-6) / 1e5:.0f} \\times 10^{{5}}\\,\\varepsilon$ at $\\phi_0 = 10^{{-3}}$",
    )
    says(
        "exercises.md",
        f"\\varepsilon/(2\\phi^2) \\approx {EPS / 2 / 1e-10 * 1e6:.1f}\\times10^{{-6}}",
    )
    assert np.cos(2**-26.5 * 0.999) == 1.0
    assert np.cos(2**-26.5 * 1.001) < 1.0


def test_where_the_squares_become_subnormal_and_vanish() -> None:
    normal = math.sqrt(np.finfo(np.float64).tiny)
    vanish = 2.0**-537.5
    assert (vanish * 0.999) ** 2 == 0.0
    assert (vanish * 1.001) ** 2 > 0.0
    assert (normal * 0.999) ** 2 < np.finfo(np.float64).tiny <= (normal * 1.001) ** 2
    m1, e1 = f"{normal:.1e}".split("e")
    m2, e2 = f"{vanish:.1e}".split("e")
    for name in ("floating-point.md", "appendix.md"):
        says(name, f"{m1} \\times 10^{{{int(e1)}}}$", f"{m2} \\times 10^{{{int(e2)}}}$")


def test_the_threshold_of_exp_costs_nothing() -> None:
    # closed_form._TINY is the page's 2^-27: below it the exact coefficients round to 1, 1/2.
    assert closed_form._TINY == 2.0**-27
    says("floating-point.md", "\\text{for } \\phi < 2^{-27}", "Below $\\phi = 2^{-27}")
    with mpmath.workdps(40):
        x = mpmath.mpf(closed_form._TINY)
        assert float(mpmath.sin(x) / x) == 1.0
        assert float((1 - mpmath.cos(x)) / x**2) == 0.5
    phi = float(np.nextafter(closed_form._TINY, 0))
    R = exp([phi, 0.0, 0.0])
    assert R[2, 1] == phi
    assert R[1, 1] == 1.0


# --- The inverse: what the page says log does -------------------------------------------------


def _spy(monkeypatch: pytest.MonkeyPatch, owner: Any, name: str) -> list[Any]:
    calls: list[Any] = []
    real = getattr(owner, name)

    def spy(*args: Any, **kwargs: Any) -> Any:
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(owner, name, spy)
    return calls


def test_log_takes_the_small_angle_factor_below_pi_over_6(monkeypatch: pytest.MonkeyPatch) -> None:
    says("inverse.md", "Below $\\phi = \\pi/6$ the factor $\\phi/(2\\sin\\phi)$")
    assert math.pi / 6 == inverse._SMALL_ANGLE
    n = np.array([2.0, 3.0, 6.0]) / 7
    # A batch takes the kernel's factor; one matrix alone its scalar form, on Python floats.
    for name, batch in (("_small_angle_factor", (2,)), ("_arcsin", ())):
        calls = _spy(monkeypatch, inverse, name)
        log(np.broadcast_to(exp(0.99 * math.pi / 6 * n), (*batch, 3, 3)))
        assert calls, name
        calls.clear()
        log(np.broadcast_to(exp(1.01 * math.pi / 6 * n), (*batch, 3, 3)))
        assert not calls, name


def test_the_small_angle_factor_is_arcsin_in_longdouble() -> None:
    says("inverse.md", "$\\arcsin(\\sin\\phi)/(2\\sin\\phi)$ in [`longdouble`]")
    if not inverse._WIDE_IS_WIDER:
        pytest.skip("longdouble is float64 here: the series branch is the one that runs")
    s = np.array([1e-300, 1e-20, 1e-8, 0.01, 0.0624, 0.0626, 0.3, 0.49], dtype=np.longdouble)
    scratch = types.SimpleNamespace(half=np.longdouble(0.5))
    f = inverse._small_angle_factor(2 * s, scratch)
    assert f.dtype == np.longdouble
    lost = np.finfo(np.longdouble).eps
    with mpmath.workdps(40):
        for value, x in zip(f, s, strict=True):
            xm = mpmath.mpf(str(x))  # the long double value, to its 18+ digits
            exact = mpmath.asin(xm) / (2 * xm)
            assert abs(mpmath.mpf(str(value)) / exact - 1) < 4 * lost  # long double, not float64


def test_without_a_wider_longdouble_the_series_runs_below_one_sixteenth(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    says(
        "inverse.md",
        "Where `longdouble` is only float64, for $\\sin\\phi < 1/16$ the factor comes from its"
        " Taylor series",
        "eight terms",
    )
    assert inverse._SERIES_S == 1 / 16
    assert len(inverse._ASIN_COEFFS) == 8
    monkeypatch.setattr(inverse, "_WIDE_IS_WIDER", False)
    arcsin = _spy(monkeypatch, np, "arcsin")
    s = np.array([1e-300, 1e-8, 0.01, 0.0624, 0.0626, 0.3])
    f = inverse._small_angle_factor(2 * s, types.SimpleNamespace(half=0.5))
    (args,) = arcsin
    assert np.array_equal(args[0], s[s >= 1 / 16])  # arcsin only from 1/16 on
    with mpmath.workdps(40):
        for value, x in zip(f, s, strict=True):
            exact = mpmath.asin(mpmath.mpf(x)) / (2 * mpmath.mpf(x))
            assert abs(mpmath.mpf(value) / exact - 1) < EPS


def test_a_half_turn_sign_in_doubt_is_taken_in_double_double(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    says(
        "inverse.md",
        "within $576\\max|E_{ij}|^2$ (plus its own rounding) of zero",
        "with $R^TR - I$ in double-double",
        "is the sign computed again in exact rational arithmetic",
    )
    rng = np.random.default_rng(21)
    n = rng.standard_normal((64, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    # Rounded half turns: their skew parts are of the size of rounding, far above the second
    # order of their non-orthogonality, so the first-order product decides every sign.
    rounded = exp(math.pi * n)
    gram = _spy(monkeypatch, _half_turn, "_gram_double_double")
    log(rounded)
    assert not gram
    # Symmetric half turns made a little non-orthogonal (R = Q (I + S)) and given a skew part
    # far below |S|^2: the product n . vee(R - R^T) is in doubt, the double-double steps run,
    # and the exact rational computation stays the fallback, not the rule.
    q = 2 * n[:, :, None] * n[:, None, :] - np.eye(3)
    s = rng.uniform(-1e-9, 1e-9, size=(64, 3, 3))
    r = q @ (np.eye(3) + (s + s.transpose(0, 2, 1)) / 2) + np.cross(np.eye(3), 1e-30 * n[:, None])
    block = _spy(monkeypatch, _half_turn, "_nearest_skew_signs_block")
    two_sum = _spy(monkeypatch, _double_double, "two_sum")
    exact = _spy(monkeypatch, inverse, "_nearest_skew_sign")
    omega = log(r, atol=1e-6)
    assert gram
    assert block
    assert two_sum
    assert len(exact) < len(r)
    # Each sign agrees with the exact rational computation of the nearest rotation's skew part.
    for m, w in zip(r, omega, strict=True):
        unit = w / np.linalg.norm(w)
        assert inverse._nearest_skew_sign(m, unit) == 1.0


def test_log_takes_the_axis_from_the_symmetric_part_beyond_two_thirds_of_pi(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    says("inverse.md", "For $\\cos\\phi < -\\tfrac12$ it takes the axis from the symmetric part")
    calls = _spy(monkeypatch, inverse, "_near_pi")
    n = np.array([2.0, 3.0, 6.0]) / 7
    # A batch (one matrix alone takes the same branches on Python floats, bit for bit).
    log(np.broadcast_to(exp(0.99 * 2 * math.pi / 3 * n), (2, 3, 3)))
    assert not calls
    log(np.broadcast_to(exp(1.01 * 2 * math.pi / 3 * n), (2, 3, 3)))
    assert calls


def test_the_axis_from_the_skew_part_near_a_half_turn_keeps_five_digits() -> None:
    n, phi = np.array([2.0, -1.0, 2.0]) / 3, math.pi - 1e-12
    R = exp(phi * n)
    error = float(np.abs(vee(R - R.T) / (2 * math.sin(phi)) - n).max())
    digits = {4: "four", 5: "five", 6: "six"}[round(-math.log10(error))]
    says("exercises.md", f"the axis from the skew part keeps only about {digits} digits")


@pytest.mark.parametrize(("phi", "n", "digits"), [(1.0, 10, 5), (10.0, 40, 3)])
def test_the_ratio_of_the_error_to_the_bound(phi: float, n: int, digits: int) -> None:
    with mpmath.workdps(40):
        bound = mpmath.mpf(phi) ** n / mpmath.factorial(n)
    ratio = float(remainder(phi, n) / bound)
    first = 1 - phi**2 * n / (2 * (n + 1) ** 2 * (n + 2))
    says(
        "convergence.md",
        f"ratio is ${ratio:.{digits}f}$ (the first correction alone gives ${first:.{digits}f}$)"
        if digits == 5
        else f"it is ${ratio:.{digits}f}$ (first correction ${first:.{digits}f}$)",
    )


def test_the_peer_comparison_quotes_the_committed_benchmark() -> None:
    rows = json.loads((DOCS / "data" / "bench.json").read_text(encoding="utf-8"))["accuracy"]

    def worst(quantity: str, who: str, regimes: tuple[str, ...] | None = None) -> float:
        return max(
            r[who]
            for r in rows
            if r["quantity"] == quantity and (regimes is None or r["regime"] in regimes)
        )

    near_pi = ("pi - 1e-12..pi", "float nearest pi")
    small = ("1e-12..1e-3",)
    says(
        "floating-point.md",
        f"its exponential is off by up to ${worst('exp', 'scipy_eps', near_pi):.1f}\\varepsilon$"
        f" near $\\pi$ (this library: ${worst('exp', 'ours_eps', ('0', '1e-300..1e-12', '1e-12..1e-3', '1e-3..3 (moderate)', *near_pi)):.1f}\\varepsilon$)",
        f"its logarithm by up to ${worst('log', 'scipy_eps', small):.1f}\\varepsilon$ at small"
        f" angles (this library: ${worst('log', 'ours_eps', small):.2f}\\varepsilon$)",
    )
