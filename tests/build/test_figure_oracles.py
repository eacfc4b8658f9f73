r"""The figures' data against oracles that share no code with the figures, and their drawings
against that data.

Each test renders one figure in-process (``rodrigues_site.figures.build.render``, the entry point the
build uses), reads its table back from the CSV bytes the build writes, and takes the plotted
coordinates from the figure object before it is saved. The oracles are written here:

* the exact truncation error $\|e^{K} - S_N(K)\|_2 = |r_N(i\phi)|$ for $K = \phi[\mathbf
  n]_\times$ (the eigenvalues of the normal matrix $K$ are $0, \pm i\phi$), summed in mpmath
  with the digits its cancellation needs;
* the exponential itself by ``mpmath.expm`` and the spectral norm of an error by
  ``mpmath.svd_r``, both at 40 digits;
* the float64 sums by the recurrence that :func:`rodrigues.series.expm_series` documents,
  $T_0 = I$, $T_k = T_{k-1} K / k$, $S_N = T_0 + \dots + T_{N-1}$ accumulated left to right,
  written out here with the cross-product matrix built here; the figures' "measured float64
  error" columns are the error of exactly that sum, so they are checked against it, and,
  wherever truncation dominates, against the exact truncation error with no float64 sum at
  all, within a rigorous bound on the rounding.

One test per figure, each rendering its own figure: mutation testing runs only the tests that
reach a mutated function, so a shared, cached render would be credited to one test only.
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import mpmath
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
from rodrigues import _guarantees

EPS = float(np.finfo(np.float64).eps)
AXIS = np.array([2.0, 3.0, 6.0]) / 7.0  # the axis the error figures state they use
DIGITS = 40


# ---------------------------------------------------------------------------------------
# Rendering


class Rendered:
    """A figure's table (read back from its CSV bytes) and what its axes draw."""

    def __init__(self, name: str) -> None:
        import matplotlib.colors as mcolors
        import matplotlib.pyplot as plt

        from rodrigues_site.figures.build import csv_bytes, render

        fig, data = render(name)
        # Insets are children of their axes, not of the figure.
        axes = [a for ax in fig.axes for a in (ax, *ax.child_axes)]
        try:
            text = csv_bytes(data).decode("utf-8")
            self.rows: list[dict[str, str]] = list(csv.DictReader(io.StringIO(text)))
            #: Per axes, the lines drawn in data coordinates (axhline and the like excluded).
            self.lines = [
                [
                    (np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
                    for line in ax.get_lines()
                    if line.get_transform() == ax.transData
                ]
                for ax in axes
            ]
            self.images = [list(ax.get_images()) for ax in axes]
            self.texts = [t.get_text() for ax in axes for t in ax.texts]
            self.label_colours = [
                mcolors.to_hex(label.get_color())
                for ax in axes
                for label in (
                    ax.xaxis.label,
                    ax.yaxis.label,
                    *ax.get_xticklabels(),
                    *(ax.get_legend().get_texts() if ax.get_legend() else ()),
                )
            ]
        finally:
            plt.close(fig)

    def column(self, key: str, rows: list[dict[str, str]] | None = None) -> np.ndarray:
        return np.array([float(row[key]) for row in (self.rows if rows is None else rows)])


def take_line(lines: list[Any], x: np.ndarray, y: np.ndarray, what: str) -> None:
    """Remove from ``lines`` the one plotted line whose points are exactly (x, y)."""
    for i, (lx, ly) in enumerate(lines):
        if lx.shape == x.shape and np.array_equal(lx, x) and np.array_equal(ly, y, equal_nan=True):
            del lines[i]
            return
    pytest.fail(f"no plotted line draws {what}")


def floored(values: np.ndarray) -> np.ndarray:
    """Errors as drawn on a log axis: an exact zero at the figures' floor."""
    from rodrigues_site.figures.measure import FLOOR

    return np.maximum(values, FLOOR)


# ---------------------------------------------------------------------------------------
# Oracles


def hat(omega: np.ndarray) -> np.ndarray:
    x, y, z = (float(c) for c in omega)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def float64_series(omega: np.ndarray, terms: int) -> np.ndarray:
    """$S_N$ of ``hat(omega)`` in float64, by the recurrence expm_series documents."""
    K = hat(omega)
    term, total = np.eye(3), np.zeros((3, 3))
    for k in range(terms):
        total = total + term
        term = (term @ K) / float(k + 1)
    return total


def float64_scaled_and_squared(omega: np.ndarray, phi: float, terms: int) -> np.ndarray:
    """The remedy float64-hump states: 18 terms for ``omega / 2^s`` with the least ``s``
    making its norm at most 1, then ``s`` squarings."""
    s = 0
    while phi / 2.0**s > 1.0:
        s += 1
    result = float64_series(omega / 2.0**s, terms)
    for _ in range(s):
        result = result @ result
    return result


def expm_mp(omega: np.ndarray) -> Any:
    with mpmath.workdps(DIGITS):
        return mpmath.expm(mpmath.matrix(hat(omega).tolist()))


def spectral_error(computed: np.ndarray, exact: Any) -> float:
    r"""$\|C - E\|_2$ for a float64 matrix C and a 40-digit matrix E, by mpmath's SVD."""
    with mpmath.workdps(DIGITS):
        diff = mpmath.matrix(computed.tolist()) - exact
        return float(max(mpmath.svd_r(diff, compute_uv=False)))


def remainder(phi: float, terms: int) -> float:
    r"""$|e^{i\phi} - \sum_{k<N} (i\phi)^k/k!|$ in mpmath, with digits for the cancellation."""
    x = abs(phi)
    # The terms reach about e^x before they cancel: carry that many digits more.
    with mpmath.workdps(DIGITS + int(x / math.log(10)) + 10):
        z = mpmath.mpc(0, mpmath.mpf(x))
        partial, term = mpmath.mpc(0), mpmath.mpc(1)
        for k in range(terms):
            partial += term
            term = term * z / (k + 1)
        return float(abs(mpmath.exp(z) - partial))


def lagrange(phi: float, terms: int) -> float:
    with mpmath.workdps(DIGITS):
        return float(abs(mpmath.mpf(phi)) ** terms / mpmath.factorial(terms))


def rounding_allowance(phi: float, terms: int) -> float:
    r"""A rigorous bound on the rounding of the float64 recurrence, in the spectral norm.

    Each entry of $T_k$ is computed with $3k$ roundings at most, so it errs by at most
    $\gamma_{3k}$ times the same entry of $|K|^k/k!$; the $N$ additions add $\gamma_N$ times
    the sum. $\| |K| \|_2 \le \sqrt 2\,\phi$ for a unit axis, and the spectral norm of the
    error is at most its Frobenius norm, $\le 3\times$ the largest entry. Taken generously
    (twice $\gamma$, which is about $m\varepsilon$ for small $m\varepsilon$).
    """
    growth = sum((math.sqrt(2.0) * phi) ** k / math.factorial(k) for k in range(max(terms, 1)))
    return 3.0 * 2.0 * (4 * terms + 1) * (EPS / 2) * growth


def check_measured(measured: float, omega: np.ndarray, terms: int, phi: float) -> None:
    """A figure's measured error of the float64 sum of ``terms`` terms, two ways."""
    exact = expm_mp(omega)
    assert measured == pytest.approx(
        spectral_error(float64_series(omega, terms), exact), rel=1e-12
    ), (phi, terms)
    # By mathematics alone: the truncation error, give or take the sum's rounding.
    truncation = remainder(phi, terms)
    assert abs(measured - truncation) <= rounding_allowance(phi, terms), (phi, terms)


# ---------------------------------------------------------------------------------------
# The oracles themselves, where they can be checked by another route


def test_the_oracles_agree_with_closed_forms() -> None:
    # |r_1(i phi)| = |e^{i phi} - 1| = 2 |sin(phi/2)|, and r_0 is e^{i phi} itself.
    for phi in (0.1, 1.0, math.pi, 10.0, 40.0):
        assert remainder(phi, 1) == pytest.approx(2 * abs(math.sin(phi / 2)), rel=EPS)
        assert remainder(phi, 0) == pytest.approx(1.0, rel=EPS)
        # mpmath's expm against Rodrigues' formula, in mpmath.
        with mpmath.workdps(DIGITS):
            K = mpmath.matrix(hat(phi * AXIS).tolist())
            p = mpmath.sqrt(sum(mpmath.mpf(float(c)) ** 2 for c in phi * AXIS))
            closed = mpmath.eye(3) + mpmath.sin(p) / p * K + (1 - mpmath.cos(p)) / p**2 * K * K
            assert mpmath.mnorm(expm_mp(phi * AXIS) - closed, 1) < mpmath.mpf(10) ** -35
    # The recurrence: S_2 = I + K exactly, S_3 = I + K + K^2/2 to rounding.
    K = hat(AXIS)
    np.testing.assert_array_equal(float64_series(AXIS, 2), np.eye(3) + K)
    np.testing.assert_allclose(float64_series(AXIS, 3), np.eye(3) + K + K @ K / 2, atol=EPS)
    # The spectral norm by mpmath's SVD: of diag(3, -4, 0) it is 4.
    assert spectral_error(np.diag([3.0, -4.0, 0.0]), mpmath.zeros(3)) == 4.0


# ---------------------------------------------------------------------------------------
# One test per figure


def test_truncation_vs_terms_against_oracles() -> None:
    fig = Rendered("truncation-vs-terms")
    for phi_text in sorted({row["phi"] for row in fig.rows}):
        group = [row for row in fig.rows if row["phi"] == phi_text]
        phi = float(phi_text)
        exact = expm_mp(phi * AXIS)
        for row in group:
            n = int(row["terms"])
            truncation = remainder(phi, n)
            # truncation_error: "relative error ... below one ulp"; lagrange_bound: "about one".
            assert float(row["truncation_error_spectral"]) == pytest.approx(truncation, rel=EPS)
            assert float(row["lagrange_bound"]) == pytest.approx(lagrange(phi, n), rel=EPS)
            measured = float(row["float64_summed_error_spectral"])
            own = spectral_error(float64_series(phi * AXIS, n), exact)
            assert measured == pytest.approx(own, rel=1e-12), (phi, n)
            assert abs(measured - truncation) <= rounding_allowance(phi, n), (phi, n)
        # The curves drawn are these columns (the markers every second N, on the floor).
        lines = fig.lines[0]
        n = fig.column("terms", group)
        take_line(lines, n, fig.column("truncation_error_spectral", group), "the error")
        take_line(lines, n, fig.column("lagrange_bound", group), "the bound")
        markers = floored(fig.column("float64_summed_error_spectral", group))
        take_line(lines, n[::2], markers[::2], "the float64 sums")
    assert fig.lines[0] == [], "curves drawn that are not in the data"


def test_error_vs_angle_against_oracles() -> None:
    fig = Rendered("error-vs-angle")
    terms = sorted({int(row["terms"]) for row in fig.rows})
    assert terms == [2, 4, 8, 16, 32]
    measured_rows = [row for row in fig.rows if row["float64_summed_error_spectral"] != "nan"]
    assert len(measured_rows) == 5 * 26  # every sixth of the 151 angles
    for row in measured_rows:
        phi, n = float(row["phi"]), int(row["terms"])
        check_measured(float(row["float64_summed_error_spectral"]), phi * AXIS, n, phi)
    for row in fig.rows[::7]:
        phi, n = float(row["phi"]), int(row["terms"])
        assert float(row["truncation_error_spectral"]) == pytest.approx(remainder(phi, n), rel=EPS)
        assert float(row["lagrange_bound"]) == pytest.approx(lagrange(phi, n), rel=EPS)
    lines = fig.lines[0]
    for n in terms:
        group = [row for row in fig.rows if int(row["terms"]) == n]
        phi = fig.column("phi", group)
        take_line(lines, phi, fig.column("truncation_error_spectral", group), f"error N={n}")
        take_line(lines, phi, fig.column("lagrange_bound", group), f"bound N={n}")
        measured = fig.column("float64_summed_error_spectral", group)
        shown = ~np.isnan(measured)
        np.testing.assert_array_equal(np.flatnonzero(shown), np.arange(0, 151, 6))
        take_line(lines, phi[shown], floored(measured[shown]), f"sums N={n}")
    assert lines == [], "curves drawn that are not in the data"


def test_float64_hump_against_oracles() -> None:
    fig = Rendered("float64-hump")
    phis = fig.column("phi")
    for row in fig.rows:
        phi, n = float(row["phi"]), int(row["terms"])
        reduced, n_reduced = float(row["reduced_phi"]), int(row["reduced_terms"])
        # The least numbers of terms within eps, by the exact truncation error.
        assert remainder(phi, n) <= EPS < remainder(phi, n - 1), phi
        assert remainder(reduced, n_reduced) <= EPS < remainder(reduced, n_reduced - 1), phi
        # The same rotation: phi and its reduced angle differ by a whole number of turns.
        turns = (phi - reduced) / (2 * math.pi)
        assert abs(turns - round(turns)) < 1e-13
        assert -math.pi < reduced <= math.pi
        omega = phi * AXIS
        exact = expm_mp(omega)
        naive = float(row["naive_series_error"])
        assert naive == pytest.approx(spectral_error(float64_series(omega, n), exact), rel=1e-12)
        # Enough terms, so what is left is rounding: below the rigorous bound.
        assert naive <= rounding_allowance(phi, n) + EPS
        assert float(row["reduced_angle_series_error"]) == pytest.approx(
            spectral_error(float64_series(reduced * AXIS, n_reduced), exact), rel=1e-12
        )
        assert float(row["scaling_and_squaring_error"]) == pytest.approx(
            spectral_error(float64_scaled_and_squared(omega, phi, 18), exact), rel=1e-12
        )
        # Rodrigues' formula within its documented entrywise bound (spectral <= 3 x entry).
        if phi <= math.pi:
            entry = _guarantees.EXP_EPS_UP_TO_PI * EPS
        else:
            entry = _guarantees.EXP_EPS_BEYOND_PI * EPS * phi
        assert 0.0 < float(row["closed_form_exp_error"]) <= 3.0 * entry, phi
        with mpmath.workdps(DIGITS):
            largest = max(mpmath.mpf(phi) ** k / mpmath.factorial(k) for k in range(n))
        assert float(row["rounding_error_model"]) == pytest.approx(float(EPS * largest), rel=EPS)
    # The inset: phi^k/k! at phi = 30 for k = 0..100, NaN beyond.
    hump = fig.column("term_phi30_k")
    np.testing.assert_array_equal(fig.column("k"), np.arange(len(fig.rows)))
    assert np.isnan(hump[101:]).all()
    for k in range(101):
        assert hump[k] == pytest.approx(lagrange(30.0, k), rel=EPS), k
    # The drawing: main axes, then the inset.
    main, inset = fig.lines
    take_line(main, phis, floored(fig.column("naive_series_error")), "the naive sum")
    take_line(main, phis, fig.column("rounding_error_model"), "the model")
    for key in ("reduced_angle_series_error", "scaling_and_squaring_error"):
        take_line(main, phis[::4], floored(fig.column(key))[::4], key)
    take_line(main, phis[::4], floored(fig.column("closed_form_exp_error"))[::4], "exp")
    assert main == [], "curves drawn that are not in the data"
    take_line(inset, fig.column("k"), hump, "the terms at phi = 30")
    top = int(np.nanargmax(hump))
    assert top in (29, 30)  # 30^29/29! = 30^30/30!
    take_line(inset, np.array([top], float), np.array([hump[top]]), "the largest term")
    assert inset == []


def test_terms_heatmap_against_oracles() -> None:
    fig = Rendered("terms-heatmap")
    phis = np.unique(fig.column("phi"))
    terms = np.unique(fig.column("terms")).astype(int)
    np.testing.assert_allclose(phis, 0.25 * np.arange(1, 161), rtol=EPS)
    np.testing.assert_array_equal(terms, np.arange(1, 151))
    error = fig.column("truncation_error_spectral").reshape(len(phis), len(terms))
    rng = np.random.default_rng(17)
    for i, j in zip(rng.integers(0, len(phis), 60), rng.integers(0, len(terms), 60), strict=True):
        exact = remainder(float(phis[i]), int(terms[j]))
        if exact > 1e-300:
            assert error[i, j] == pytest.approx(exact, rel=EPS), (phis[i], terms[j])
    needed = {}
    for key, tol in (("terms_needed_eps", EPS), ("terms_needed_1e-8", 1e-8)):
        per_phi = fig.column(key).reshape(len(phis), len(terms))
        assert (per_phi == per_phi[:, :1]).all()
        needed[key] = per_phi[:, 0]
        for phi, n in zip(phis, needed[key].astype(int), strict=True):
            assert remainder(float(phi), n) <= tol < remainder(float(phi), n - 1), (key, phi)
    # The image is log10 of the error, one pixel per grid point, clipped to its colour scale.
    (image,) = fig.images[0]
    low, high = image.norm.vmin, image.norm.vmax
    with np.errstate(divide="ignore"):
        np.testing.assert_array_equal(
            np.asarray(image.get_array()), np.clip(np.log10(error), low, high)
        )
    assert image.origin == "lower"
    np.testing.assert_allclose(image.get_extent(), (0.5, 150.5, 0.125, 40.125), rtol=0, atol=1e-12)
    lines = fig.lines[0]
    take_line(lines, needed["terms_needed_eps"], phis, "the staircase for eps")
    take_line(lines, needed["terms_needed_1e-8"], phis, "the staircase for 1e-8")
    assert lines == []


def test_cancellation_draws_its_data() -> None:
    fig = Rendered("cancellation")
    phis = fig.column("phi")
    lines = fig.lines[0]
    take_line(lines, phis, fig.column("relative_error_one_minus_cos"), "1 - cos")
    take_line(lines, phis, fig.column("relative_error_two_sin_squared_half"), "2 sin^2")
    guide = EPS / (2 * phis**2)  # the bound of the floating-point chapter
    shown = guide <= 2.0
    take_line(lines, phis[shown], guide[shown], "eps / (2 phi^2)")
    assert lines == []
    # Every reference value, against mpmath's 1 - cos at 60 digits (no cancellation there).
    with mpmath.workdps(60):
        for row in fig.rows:
            exact = 1 - mpmath.cos(mpmath.mpf(float(row["phi"])))
            assert float(row["one_minus_cos_reference"]) == pytest.approx(float(exact), rel=EPS)


def test_angle_recovery_draws_its_data() -> None:
    fig = Rendered("angle-recovery")
    for near, lines in zip(("0", "pi"), fig.lines, strict=True):
        panel = [row for row in fig.rows if row["near"] == near]
        distance = fig.column("distance", panel)
        np.testing.assert_allclose(distance, np.logspace(-10.0, 0.0, 41), rtol=EPS)
        phi = fig.column("phi", panel)
        np.testing.assert_array_equal(phi, distance if near == "0" else np.pi - distance)
        for key in ("arccos_relative_error", "log_relative_error"):
            take_line(lines, distance, floored(fig.column(key, panel)), f"{key} near {near}")
            # Each error is that of its angle column against the reference column (which is
            # the 40-digit reference rounded: half an ulp, at most eps/2 relative, apart).
            angle = fig.column(key.replace("relative_error", "angle"), panel)
            ref = fig.column("reference_angle", panel)
            np.testing.assert_allclose(
                fig.column(key, panel), np.abs(angle - ref) / ref, rtol=0, atol=EPS / 2
            )
        assert lines == []
        # log is within its documented bound (LOG_EPS, relative to the angle) of the truth.
        assert fig.column("log_relative_error", panel).max() <= 2 * _guarantees.LOG_EPS * EPS


def test_euler_partial_sums_draws_its_data() -> None:
    fig = Rendered("euler-partial-sums")
    sums = fig.column("re_E_N") + 1j * fig.column("im_E_N")
    n = fig.column("terms").astype(int)
    np.testing.assert_array_equal(n, np.arange(16))
    with mpmath.workdps(DIGITS):
        target = mpmath.exp(mpmath.mpc(0, 2))
        for k, z in zip(n, sums, strict=True):
            partial = sum((mpmath.mpc(0, 2) ** j / mpmath.factorial(j) for j in range(k)), 0)
            assert abs(complex(partial) - z) <= 4 * EPS * max(1.0, abs(z)), k
            gap = float(abs(target - partial))
            if k:
                assert float(fig.rows[k]["abs_exp_i_phi_minus_E_N"]) == pytest.approx(
                    gap, rel=1e-9, abs=4 * EPS
                )
                assert float(fig.rows[k]["matrix_truncation_error_spectral"]) == pytest.approx(
                    remainder(2.0, int(k)), rel=EPS
                )
    lines = fig.lines[0]
    take_line(lines, sums[:6].real, sums[:6].imag, "E_0 .. E_5")
    take_line(lines, sums[5:].real, sums[5:].imag, "the partial sums after E_5")
    take_line(lines, np.array([math.cos(2.0)]), np.array([math.sin(2.0)]), "e^{2i}")
    (cx, cy) = lines.pop(0)
    np.testing.assert_allclose(np.hypot(cx, cy), 1.0, rtol=4 * EPS)  # the unit circle
    assert lines == []
    # The numbers printed beside the drawing are the gaps after N = 5, to 4 decimals.
    (side,) = [t for t in fig.texts if "after" in t]
    printed = [float(x) for x in re.findall(r"= (\d+\.\d{4})\$", side)]
    assert printed == [round(float(abs(target - complex(sums[5]))), 4)] * 2


def test_bench_cost_draws_its_data() -> None:
    fig = Rendered("bench-cost")
    n = fig.column("n")
    np.testing.assert_array_equal(n, _guarantees.BATCH_SIZES)
    # Drawn in the site's style: every label and legend entry in the light palette's ink.
    from rodrigues_site.figures import style

    assert set(fig.label_colours) == {style.INK}
    lines = fig.lines[0]
    for function in ("exp", "log"):
        for who in ("ours", "scipy", "least"):
            key = f"{function}_{who}_ns"
            take_line(lines, n, fig.column(key), key)
    assert lines == []
    for function in ("exp", "log"):
        ratio = fig.column(f"{function}_ratio")
        ours, theirs = fig.column(f"{function}_ours_ns"), fig.column(f"{function}_scipy_ns")
        np.testing.assert_allclose(ratio, ours / theirs, rtol=1e-12)


def test_power_cycle_against_matrix_powers() -> None:
    import matplotlib.pyplot as plt

    from rodrigues_site.figures.build import csv_bytes, render

    fig, data = render("power-cycle")
    try:
        rows = list(csv.DictReader(io.StringIO(csv_bytes(data).decode("utf-8"))))
        texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    finally:
        plt.close(fig)
    K = hat(AXIS)
    name = r"[\mathbf{n}]_\times"
    for row in rows:
        k, a, b = int(row["k"]), int(row["a"]), int(row["b"])
        # K^k = a K + b K^2, read off numpy's matrix power (a, b in {-1, 0, 1}).
        power = np.linalg.matrix_power(K, k)
        np.testing.assert_allclose(power, a * K + b * K @ K, rtol=0, atol=1e-14)
        assert float(row["max_abs_residual"]) <= 1e-14
        written = {
            (1, 0): name,
            (0, 1): name + "^2",
            (-1, 0): "-" + name,
            (0, -1): "-" + name + "^2",
        }
        assert row["position"] == written[(a, b)], k
    # The four places of the cycle are drawn with those expressions, k = 1..4 listed at each.
    for k in range(1, 5):
        a, b = int(rows[k - 1]["a"]), int(rows[k - 1]["b"])
        assert "$" + written[(a, b)] + "$" in texts, k
        assert f"$k = {k}, {k + 4}, {k + 8}, \\dots$" in texts, k


@contextlib.contextmanager
def geometry_3d() -> Iterator[tuple[Any, dict[str, dict[str, str]]]]:
    """The figure ``geometry-3d`` freshly rendered, and its table's rows by vector name."""
    import matplotlib.pyplot as plt

    from rodrigues_site.figures.build import csv_bytes, render

    fig, data = render("geometry-3d")
    table = csv.DictReader(io.StringIO(csv_bytes(data).decode("utf-8")))
    try:
        yield fig, {row["vector"]: row for row in table}
    finally:
        plt.close(fig)


def test_geometry_3d_draws_its_vectors() -> None:
    from mpl_toolkits.mplot3d import proj3d
    from scipy.spatial.transform import Rotation

    with geometry_3d() as (fig, rows):
        fig.savefig(io.BytesIO(), format="svg")  # drawing projects every 3D arrow
        drawn = []
        for ax in (a for a in fig.axes if hasattr(a, "M")):
            for arrow in (p for p in ax.patches + ax.artists if hasattr(p, "_points")):
                tail, head = arrow._points
                # Drawn where the axes' projection puts its ends.
                xs, ys, _ = proj3d.proj_transform(*arrow._points.T, ax.M)
                ends = arrow._posA_posB
                np.testing.assert_allclose(ends, [(xs[0], ys[0]), (xs[1], ys[1])], atol=1e-12)
                # and the arrow's outline starts exactly there (not shrunk away from its tail)
                start = arrow.get_path().vertices[0]
                np.testing.assert_allclose(start, (xs[0], ys[0]), rtol=0, atol=1e-9)
                drawn.append((tuple(np.round(tail, 12)), tuple(np.round(head, 12))))

    def point(name: str, end: str) -> tuple[float, ...]:
        return tuple(np.round([float(rows[name][f"{end}_{c}"]) for c in "xyz"], 12))

    # Every vector of the table is drawn as an arrow from its tail to its head.
    for name in rows:
        assert (point(name, "tail"), point(name, "head")) in drawn, name
    n, v = np.array(point("n", "head")), np.array(point("v", "head"))
    across = np.array(point("v_perp", "head")) - np.array(point("v_perp", "tail"))
    turned = np.array(point("v_rotated", "head"))
    turned_across = turned - np.array(point("v_perp_rotated", "tail"))
    angle = math.atan2(np.linalg.norm(np.cross(across, turned_across)), across @ turned_across)
    np.testing.assert_allclose(turned, Rotation.from_rotvec(angle * n).apply(v), atol=1e-12)


def test_geometry_3d_view_box_is_the_box_of_its_drawing() -> None:
    with geometry_3d() as (fig, rows):
        panels = [a for a in fig.axes if hasattr(a, "M")]
        views = []
        for ax in panels:
            points = [np.column_stack(line.get_data_3d()) for line in ax.lines]
            points += [p._points for p in ax.patches + ax.artists if hasattr(p, "_points")]
            drawn = np.vstack(points)
            limits = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
            views.append((drawn.min(axis=0), drawn.max(axis=0), limits, ax.get_box_aspect()))

    v_perp = [
        float(rows["v_perp"][f"head_{c}"]) - float(rows["v_perp"][f"tail_{c}"]) for c in "xyz"
    ]
    radius = float(np.linalg.norm(v_perp))
    assert len(views) == 2
    for low, high, limits, aspect in views:
        # The view box is the bounding box of what each panel draws: nothing outside it, no
        # empty margin in it.
        np.testing.assert_allclose(limits[:, 0], low, rtol=0, atol=1e-12)
        np.testing.assert_allclose(limits[:, 1], high, rtol=0, atol=1e-12)
        # Across the axis that box is the orbit's: a circle of radius |v_perp| about the axis.
        np.testing.assert_allclose(limits[:2], [[-radius, radius]] * 2, rtol=0, atol=1e-12)
        # One unit is as long along x as along y, so the orbit is drawn as a circle seen
        # obliquely, not an ellipse stretched along one of them.
        spans = limits[:, 1] - limits[:, 0]
        assert aspect[0] / aspect[1] == pytest.approx(spans[0] / spans[1], rel=1e-12)


NUMBER_RE = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)")
#: Attributes whose numbers compact_svg rounds; every other attribute must be unchanged.
ROUNDED = {"d", "x", "y", "width", "height", "transform"}


def numbers(text: str) -> list[float]:
    return [float(n) for n in NUMBER_RE.findall(text)]


def effective_styles(root: ET.Element) -> list[str | None]:
    """The style each ``<use>`` draws with: its own, else its parent group's."""
    found: list[str | None] = []
    for parent in root.iter():
        for child in parent:
            if child.tag.endswith("}use"):
                found.append(child.get("style") or parent.get("style"))
    return found


@pytest.mark.parametrize("name", ["cancellation", "terms-heatmap", "geometry-3d"])
def test_compact_svg_draws_the_same(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Same elements, same attributes, every coordinate within half of 0.01 pt of
    matplotlib's, and each marker drawn in the style it had (moved to its group or not)."""
    from rodrigues_site.figures import style, svg_compaction
    from rodrigues_site.figures.build import render

    compact_svg = svg_compaction.compact_svg
    # matplotlib's own SVG (a second savefig of the same figure may lay it out anew, so
    # both versions are made from one).
    monkeypatch.setattr(svg_compaction, "compact_svg", lambda svg: svg)
    raw = style.svg_bytes(render(name)[0])
    compact = compact_svg(raw)
    assert len(compact) < 0.95 * len(raw), (len(compact), len(raw))

    before, after = ET.fromstring(raw), ET.fromstring(compact)
    old, new = list(before.iter()), list(after.iter())
    assert [e.tag for e in old] == [e.tag for e in new]
    for a, b in zip(old, new, strict=True):
        assert (a.text or "").strip() == (b.text or "").strip(), a.tag
        moved = {"style"} if a.tag.endswith("}g") or a.tag.endswith("}use") else set()
        keys = set(a.attrib) | set(b.attrib)
        for key in keys - ROUNDED - moved:
            assert a.get(key) == b.get(key), (a.tag, key)
        for key in keys & ROUNDED:
            x, y = a.get(key) or "", b.get(key) or ""
            # The same commands and words (translate, scale, pt), in the same order ...
            assert re.sub(NUMBER_RE, "#", x).replace(" ", "") == re.sub(NUMBER_RE, "#", y).replace(
                " ", ""
            ), (a.tag, key)
            # ... and the same numbers, rounded to two decimals.
            xs, ys = numbers(x), numbers(y)
            assert len(xs) == len(ys), (a.tag, key)
            assert all(abs(p - q) <= 0.005 + 1e-9 for p, q in zip(xs, ys, strict=True)), (
                a.tag,
                key,
            )
    assert effective_styles(before) == effective_styles(after)
    if name == "cancellation":  # one marker style per data series, written once
        assert compact.count(b"<use") == raw.count(b"<use")
        assert compact.count(b'style="fill: #d55e00; stroke: #d55e00"') < 5


def test_compact_svg_keeps_every_markers_style() -> None:
    from rodrigues_site.figures.svg_compaction import compact_svg

    def declarations(style: str | None) -> dict[str, str]:
        pairs = (part.split(":", 1) for part in (style or "").split(";") if part.strip())
        return {name.strip(): value.strip() for name, value in pairs}

    def drawn(svg: bytes) -> list[dict[str, str]]:
        # Each marker's style as CSS computes it: the group's, overridden by its own.
        root = ET.fromstring(b'<svg xmlns:xlink="http://www.w3.org/1999/xlink">' + svg + b"</svg>")
        return [
            declarations(group.get("style")) | declarations(use.get("style"))
            for group in root.iter("g")
            for use in group.iter("use")
        ]

    def group(styles: list[str | None], own: str | None = None) -> bytes:
        opening = "<g" + (f' style="{own}"' if own else "") + ">\n"
        uses = "".join(
            f'  <use xlink:href="#m" x="{i}.5" y="1"'
            + (f' style="{style}"' if style else "")
            + "/>\n"
            for i, style in enumerate(styles)
        )
        return (opening + uses + "</g>").encode()

    blue = "fill: #0072b2; stroke: #0072b2"
    cases = [
        group([blue, blue, blue]),  # one style for all: hoisted
        group([blue, None, blue]),  # one marker without a style: it must not take blue
        group([blue, blue], own="stroke: #000000"),  # a group with a style of its own
        group([blue, "fill: #d55e00", blue]),  # one marker in another colour
        group(["fill: #0072b2; opacity: 0.5"] * 2),  # opacity is not inherited
    ]
    for svg in cases:
        compact = compact_svg(svg)
        assert drawn(compact) == drawn(svg), (svg, compact)
    assert compact_svg(cases[0]).count(b"style=") == 1  # the one that can be moved is


def test_command_line_help_describes_the_build_and_its_options(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from rodrigues_site.figures.__main__ import main

    with pytest.raises(SystemExit) as stop:
        main(["--help"])
    assert stop.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert text.startswith("usage: python -m rodrigues_site.figures [-h] --out OUT [--only NAME]")
    assert "Build the site's figures (SVG per palette + CSV) from the rodrigues library." in text
    for option in (
        "--out OUT output directory",
        "--only NAME build only this figure (repeatable)",
        "--key NAME=KEY build figure NAME as NAME.KEY.svg",
        "--previews also write NAME-light.png and NAME-dark.png",
        "--quiet print nothing on success",
    ):
        assert option in text, option


def test_text_colours_read_on_their_page_by_wcag() -> None:
    import colorsys

    from rodrigues_site.figures import style

    def luminance(colour: str) -> float:
        rgb = [int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)]
        lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
        return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]

    def wcag(a: str, b: str) -> float:
        hi, lo = sorted((luminance(a), luminance(b)), reverse=True)
        return (hi + 0.05) / (lo + 0.05)

    for colour in (*style.PALETTE, style.INK, "#000000", "#ffffff", "#777777"):
        assert style.relative_luminance(colour) == pytest.approx(luminance(colour), rel=1e-12)
        for page in style.BACKGROUNDS.values():
            assert style.contrast(colour, page) == pytest.approx(wcag(colour, page), rel=1e-12)
            assert style.contrast(page, colour) == pytest.approx(wcag(colour, page), rel=1e-12)
    for palette, page in style.BACKGROUNDS.items():
        for colour in style.PALETTE:
            text = style.legible(colour, palette)
            assert style.TEXT_COLOURS[palette][colour] == text
            assert text != colour.lower()  # never a line colour
            assert wcag(text, page) >= style.TEXT_CONTRAST, (palette, colour, text)
            # The same hue, lightness moved away from the page.
            h0, l0, _ = colorsys.rgb_to_hls(*(int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)))
            h1, l1, _ = colorsys.rgb_to_hls(*(int(text[i : i + 2], 16) / 255 for i in (1, 3, 5)))
            assert abs(h1 - h0) < 0.02, (palette, colour, text)
            assert (l1 < l0) if palette == "light" else (l1 > l0), (palette, colour, text)


def test_build_writes_what_render_computes(tmp_path: Path) -> None:
    import hashlib
    import json

    from rodrigues_site.figures.__main__ import main
    from rodrigues_site.figures.build import build, csv_bytes, render

    names = ["cancellation", "power-cycle"]
    built = build(tmp_path / "a", names)
    assert [b.name for b in built] == names
    manifest = json.loads((tmp_path / "a" / "manifest.json").read_text())
    assert manifest["failed"] == {}
    assert sorted(manifest["figures"]) == sorted(names)
    for b in built:
        _, data = render(b.name)
        assert b.csv.read_bytes() == csv_bytes(data)
        entry = manifest["figures"][b.name]
        for key, path in (("svg", b.svg), ("svg_dark", b.svg_dark), ("csv", b.csv)):
            assert entry[key] == path.name
            assert entry[f"{key}_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
        assert b.svg.read_bytes().startswith(b"<?xml")
        assert b.svg.read_bytes() != b.svg_dark.read_bytes()
    # The command line writes the same files.
    assert (
        main(["--out", str(tmp_path / "b"), "--quiet", "--only", names[0], "--only", names[1]])
        == 0
    )
    written = {p.name for b in built for p in (b.svg, b.svg_dark, b.csv)}
    assert {p.name for p in (tmp_path / "b").iterdir()} == {*written, "manifest.json"}
    for b in built:
        for path in (b.svg, b.svg_dark, b.csv):
            assert (tmp_path / "b" / path.name).read_bytes() == path.read_bytes()


def test_command_line_reports_a_failing_figure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    from rodrigues_site.figures import FIGURES
    from rodrigues_site.figures.__main__ import main

    def broken() -> Any:
        msg = "a broken figure"
        raise RuntimeError(msg)

    monkeypatch.setitem(FIGURES, "cancellation", broken)
    # One figure fails: the other is still written, the failure is reported, the status is 1.
    assert main(["--out", str(tmp_path), "--only", "cancellation", "--only", "power-cycle"]) == 1
    err = capsys.readouterr().err
    assert "1 figure(s) failed" in err
    assert "RuntimeError: a broken figure" in err
    assert err.rstrip().endswith("total, 1 figures")
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert sorted(manifest["figures"]) == ["power-cycle"]
    assert "RuntimeError: a broken figure" in manifest["failed"]["cancellation"]
    assert not (tmp_path / "cancellation.csv").exists()
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "--only NAME" in capsys.readouterr().out


def test_command_line_refuses_a_key_without_its_name_or_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from rodrigues_site.figures.__main__ import main

    for bad in ("power-cycle", "power-cycle=", "=abc"):
        with pytest.raises(SystemExit) as stop:
            main(["--out", str(tmp_path), "--key", bad])
        assert stop.value.code == 2
        assert f"error: --key must be NAME=KEY; got ['{bad}']" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing built


def test_command_line_reports_the_time_it_took(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import time

    from rodrigues_site.figures.__main__ import main

    start = time.perf_counter()
    assert main(["--out", str(tmp_path), "--only", "power-cycle"]) == 0
    wall = time.perf_counter() - start
    lines = capsys.readouterr().err.splitlines()
    figure, total = (float(line.split()[0]) for line in lines)
    assert lines[0].endswith("power-cycle.svg")
    assert lines[1].endswith("total, 1 figures")
    # Each line's seconds, to the 0.01 printed: the figure's within the whole run's, and the
    # whole run's within the time measured around the call.
    assert 0.0 < figure <= total + 0.005
    assert total <= wall + 0.005


def test_a_figure_with_a_bad_table_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    from rodrigues_site.figures import FIGURES, style
    from rodrigues_site.figures.build import render

    def ragged() -> Any:
        fig, _ = style.new_figure()
        return fig, {"x": [1.0, 2.0], "y": [3.0]}

    monkeypatch.setitem(FIGURES, "ragged", ragged)
    message = "figure 'ragged' returned columns of unequal or zero length: {'x': 2, 'y': 1}"
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        render("ragged")


def test_previews_show_each_palette_on_its_page(tmp_path: Path) -> None:
    import matplotlib.image
    from matplotlib.colors import to_rgb

    from rodrigues_site.figures import style
    from rodrigues_site.figures.build import build, render

    build(tmp_path, ["power-cycle"], previews=True)
    width, height = render("power-cycle")[0].get_size_inches()
    inks = {"light": style.INK, "dark": style.DARK_INK}
    for tag, background in style.BACKGROUNDS.items():
        image = matplotlib.image.imread(tmp_path / f"power-cycle-{tag}.png")[..., :3]
        # the page's own background around the drawing, opaque, at 100 dots per inch
        assert np.allclose(image[0, 0], to_rgb(background), atol=1 / 255)
        assert image.shape[:2] == (round(100 * height), round(100 * width))
        # and text in the palette's ink somewhere on it
        assert np.isclose(image, to_rgb(inks[tag]), atol=2 / 255).all(axis=-1).any(), tag


def test_a_one_row_table_is_a_table(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from rodrigues_site.figures import FIGURES, style
    from rodrigues_site.figures.build import build

    def one_point() -> Any:
        fig, ax = style.new_figure()
        ax.plot([1.0], [2.0], "o")
        return fig, {"x": [1.0], "y": [2.0]}

    monkeypatch.setitem(FIGURES, "one-point", one_point)
    (built,) = build(tmp_path, ["one-point"])
    assert built.csv.read_text().splitlines() == ["x,y", "1.0,2.0"]
