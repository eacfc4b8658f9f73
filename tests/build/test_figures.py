r"""Tests of the figures (scripts/rodrigues_site/figures) and of their MkDocs hook (scripts/rodrigues_site/hooks/figures.py).

One build of every figure is shared by the whole module. The data behind each figure (its
CSV) is checked against the mathematics computed independently here: mpmath sums of the
series and its remainder, mpmath's own matrix exponential, scipy's rotations, numpy's matrix
powers; never against the figure code's own formulas. The hook is tested in-process for its
cache (with the builder replaced by a counter) and through small ``mkdocs build --strict``
projects for numbering, links and warnings.
"""

from __future__ import annotations

import colorsys
import csv
import hashlib
import importlib
import json
import logging
import math
import os
import re
import subprocess
import sys
import textwrap
import time
import xml.etree.ElementTree as ET
from pathlib import Path
from types import ModuleType
from typing import Any

import mpmath
import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[2]
import rodrigues.closed_form
import rodrigues.cross
import rodrigues.series
from helpers import mkdocs_config

EPS = float(np.finfo(np.float64).eps)
AXIS = np.array([2.0, 3.0, 6.0]) / 7.0  # the axis the error figures state they use
#: The built figures, as the repository's list of labels publishes them.
NAMES = set(yaml.safe_load((ROOT / "labels.yml").read_text(encoding="utf-8"))["figures"])
HOOK_PATH = ROOT / "scripts" / "hooks" / "figures.py"


# ---------------------------------------------------------------------------------------
# Fixtures


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every figure, built once into a temporary directory."""
    from rodrigues_site.figures.build import build

    out = tmp_path_factory.mktemp("figures")
    build(out)
    return out


def table(folder: Path, name: str) -> list[dict[str, str]]:
    with (folder / f"{name}.csv").open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def column(rows: list[dict[str, str]], key: str) -> np.ndarray:
    return np.array([float(row[key]) for row in rows])


def every(rows: list[Any], count: int) -> list[Any]:
    """About ``count`` rows spread over the table, first and last included."""
    step = max(1, (len(rows) - 1) // max(1, count - 1))
    return [*rows[::step], rows[-1]]


@pytest.fixture(scope="module")
def hook() -> ModuleType:
    return importlib.import_module("rodrigues_site.hooks.figures")


# ---------------------------------------------------------------------------------------
# Independent mathematics (mpmath)


def remainder(phi: float, terms: int) -> float:
    r"""$|\sum_{k \ge N} (i\phi)^k/k!|$, summed in mpmath with the digits the terms need."""
    x = abs(phi)
    # The terms reach about e^x before they cancel: carry that many digits more.
    digits = 40 + int(x / math.log(10)) + 5
    with mpmath.workdps(digits):
        z = mpmath.mpc(0, mpmath.mpf(x))
        term = z**terms / mpmath.factorial(terms)
        total = mpmath.mpc(0)
        k = terms
        while True:
            total += term
            k += 1
            term = term * z / k
            if k > x and abs(term) < abs(total) * mpmath.mpf(10) ** (-(digits - 5)):
                break
        return float(abs(total))


def lagrange(phi: float, terms: int) -> float:
    r"""$|\phi|^N/N!$ in mpmath, rounded once (lagrange_bound's docstring: to about one ulp)."""
    with mpmath.workdps(40):
        return float(abs(mpmath.mpf(phi)) ** terms / mpmath.factorial(terms))


def expm_mp(omega: np.ndarray) -> Any:
    """mpmath's own matrix exponential of the cross-product matrix (40 digits)."""
    with mpmath.workdps(40):
        x, y, z = (mpmath.mpf(float(c)) for c in omega)
        K = mpmath.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
        return mpmath.expm(K)


def float64_sum_error(omega: np.ndarray, terms: int) -> float:
    """Spectral norm of the float64 series sum minus the 40-digit exponential."""
    computed = rodrigues.series.expm_series(rodrigues.cross.hat(omega), terms)
    with mpmath.workdps(40):
        exact = expm_mp(omega)
        diff = np.array(
            [[float(computed[i, j] - exact[i, j]) for j in range(3)] for i in range(3)]
        )
    return float(np.linalg.norm(diff, 2))


# ---------------------------------------------------------------------------------------
# The build


def test_registry_has_the_published_names_each_in_its_module() -> None:
    from rodrigues_site.figures import FIGURES

    assert set(FIGURES) == NAMES, "labels.yml lists the registered figures, no more, no less"
    for name, function in FIGURES.items():
        # The hook finds a figure's module (its cache key) by this name, without importing.
        assert function.__module__ == f"rodrigues_site.figures.{name.replace('-', '_')}", name


def test_registry_refuses_a_second_figure_of_the_same_name() -> None:
    from rodrigues_site.figures import FIGURES, register

    first = FIGURES["power-cycle"]

    def impostor() -> Any:
        raise AssertionError("never drawn")

    second = re.escape(f"{impostor.__module__}.{impostor.__qualname__}")
    refused = (
        r"^figure name 'power-cycle' must be registered once; it is already registered by "
        rf"rodrigues_site\.figures\.power_cycle\.power_cycle, and {second} registers it again$"
    )
    with pytest.raises(ValueError, match=refused):
        register("power-cycle")(impostor)
    assert FIGURES["power-cycle"] is first  # the first one stays the figure


def test_every_figure_is_written_as_svg_and_csv(built: Path) -> None:
    manifest = json.loads((built / "manifest.json").read_text())
    assert manifest["failed"] == {}
    assert set(manifest["figures"]) == NAMES
    for name in NAMES:
        svg = (built / f"{name}.svg").read_bytes()
        root = ET.fromstring(svg)
        assert root.tag.endswith("svg"), name
        assert len(svg) > 10_000, name  # a real drawing, not an empty canvas
        rows = table(built, name)
        assert len(rows) >= 4, name
        assert all(value != "" for row in rows for value in row.values()), name


def test_svg_metadata_is_fixed(built: Path) -> None:
    for name in NAMES:
        text = (built / f"{name}.svg").read_text()
        assert "<dc:date>" not in text, name
        assert "rodrigues scripts/rodrigues_site/figures" in text, name


def test_rebuild_in_another_process_is_byte_identical(built: Path, tmp_path: Path) -> None:
    names = ["geometry-3d", "terms-heatmap", "power-cycle"]
    args = [sys.executable, "-m", "rodrigues_site.figures", "--out", str(tmp_path), "--quiet"]
    for name in names:
        args += ["--only", name]
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run(args, cwd=ROOT, env=env, check=True, timeout=300)
    for name in names:
        for ext in ("svg", "csv"):
            again = (tmp_path / f"{name}.{ext}").read_bytes()
            assert again == (built / f"{name}.{ext}").read_bytes(), f"{name}.{ext}"


def test_built_figures_are_compacted(built: Path) -> None:
    for name in NAMES:
        text = (built / f"{name}.svg").read_text()
        paths = " ".join(re.findall(r' d="([^"]*)"', text))
        assert paths, name
        assert not re.search(r"\d\.\d{3}", paths), f"{name}: coordinates not rounded"
        assert not re.search(r"\n[ \t]+<", text), f"{name}: indentation left"


def test_compact_svg_moves_only_inherited_marker_styles() -> None:
    from rodrigues_site.figures.svg_compaction import compact_svg

    def group(style: str) -> bytes:
        uses = "".join(
            f'  <use xlink:href="#m" x="{i}.123456" y="1" style="{style}"/>\n' for i in range(3)
        )
        return f'<g clip-path="url(#c)">\n{uses}</g>'.encode()

    moved = compact_svg(group("fill: #0072b2; stroke: #0072b2; stroke-width: 0.8"))
    assert moved.startswith(b'<g clip-path="url(#c)" style="fill: #0072b2; stroke: #0072b2;')
    assert moved.count(b"style=") == 1
    assert b'x="0.12"' in moved
    # Opacity on a group would blend overlapping markers as one: it stays on each marker.
    kept = compact_svg(group("fill: #0072b2; opacity: 0.5"))
    assert kept.count(b'style="fill: #0072b2; opacity: 0.5"') == 3
    # Markers in different styles are left alone too.
    mixed = group("fill: red").replace(b"fill: red", b"fill: blue", 1)
    assert compact_svg(mixed).count(b"style=") == 3


# ---------------------------------------------------------------------------------------
# The two palettes: contrast, and the dark twin of every figure

HEX_RE = re.compile(r"#[0-9a-fA-F]{6}\b")
#: A fill colour in a style attribute.
FILL_RE = re.compile(r"fill:\s*(#[0-9a-fA-F]{6})")
PAGES = {"light": "#ffffff", "dark": "#1e2129"}  # Material's default and slate backgrounds


def wcag_contrast(a: str, b: str) -> float:
    """WCAG 2.x contrast ratio, written out here from the definition (not the style's)."""

    def luminance(colour: str) -> float:
        rgb = [int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)]
        lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
        return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]

    hi, lo = sorted((luminance(a), luminance(b)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


def test_wcag_contrast_matches_published_values() -> None:
    from rodrigues_site.figures import style

    # Values printed by WCAG's own examples and common checkers.
    for a, b, expected in (
        ("#ffffff", "#000000", 21.0),
        ("#777777", "#ffffff", 4.48),
        ("#595959", "#ffffff", 7.0),
        ("#767676", "#ffffff", 4.54),
    ):
        assert wcag_contrast(a, b) == pytest.approx(expected, abs=0.01)
        assert style.contrast(a, b) == pytest.approx(expected, abs=0.01)
    assert style.BACKGROUNDS == PAGES


def text_fills(svg: bytes) -> list[str]:
    """The fill colour of every glyph and rule of every text element (``text_N`` groups)."""
    fills = []
    for element in ET.fromstring(svg).iter():
        if re.fullmatch(r"text_\d+", element.get("id", "")):
            for part in element.iter():
                fills += FILL_RE.findall(part.get("style", ""))
    return [f.lower() for f in fills]


def test_text_reads_on_its_page_in_both_palettes(built: Path) -> None:
    # WCAG 2 level AA for text: 4.5:1 against the page it is drawn on. The one exception is
    # text drawn over the heat map's raster (white or black, chosen against the colour map).
    checked = 0
    for name in NAMES:
        for palette, file in (("light", f"{name}.svg"), ("dark", f"{name}-dark.svg")):
            svg = (built / file).read_bytes()
            fills = text_fills(svg)
            assert fills, file
            for colour in set(fills):
                if colour in ("#ffffff", "#000000") and b"<image" in svg:
                    continue
                ratio = wcag_contrast(colour, PAGES[palette])
                assert ratio >= 4.5, (file, colour, round(ratio, 2))
                checked += 1
    assert checked >= 2 * len(NAMES) + 10  # the inks, and the coloured labels of two figures


def test_lines_keep_their_colours_and_read_in_both_palettes() -> None:
    from rodrigues_site.figures import style

    for colour in style.PALETTE:
        for background in PAGES.values():
            assert wcag_contrast(colour, background) >= 2.0, (colour, background)
    for palette, ink in style.INKS.items():
        assert wcag_contrast(ink, PAGES[palette]) >= 7.0, palette
    for palette, page in PAGES.items():
        for colour, text in style.TEXT_COLOURS[palette].items():
            assert wcag_contrast(text, page) >= 4.5, (palette, colour)
            assert text != colour.lower()  # never a line colour (the swap relies on it)
            # the same hue, to within the rounding of 8-bit channels
            hue = colorsys.rgb_to_hls(*(int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)))[0]
            got = colorsys.rgb_to_hls(*(int(text[i : i + 2], 16) / 255 for i in (1, 3, 5)))[0]
            assert min(abs(hue - got), 1 - abs(hue - got)) < 0.01, (palette, colour, text)


def test_every_figure_has_a_dark_twin_differing_only_in_colours(built: Path) -> None:
    from rodrigues_site.figures import style

    manifest = json.loads((built / "manifest.json").read_text())
    light_only = {style.INKS["light"], *style.TEXT_COLOURS["light"].values()}
    dark_only = {style.INKS["dark"], *style.TEXT_COLOURS["dark"].values()}
    for name in NAMES:
        entry = manifest["figures"][name]
        assert entry["svg_dark"] == f"{name}-dark.svg"
        light = (built / f"{name}.svg").read_text()
        dark = (built / f"{name}-dark.svg").read_text()
        assert hashlib.sha256(dark.encode()).hexdigest() == entry["svg_dark_sha256"]
        assert HEX_RE.sub("#", light) == HEX_RE.sub("#", dark), name
        used_light = {c.lower() for c in HEX_RE.findall(light)}
        used_dark = {c.lower() for c in HEX_RE.findall(dark)}
        assert style.INKS["light"] in used_light, name
        assert style.INKS["dark"] in used_dark, name
        assert not used_light & (dark_only - light_only), name
        assert not used_dark & (light_only - dark_only), name


def renamed_ids(svg: bytes) -> bytes:
    """The SVG with its ids renamed ``i0, i1, ...`` in order of definition.

    Matplotlib names a marker's definition by a hash of its path and style, so the same
    marker drawn in another colour gets another name; nothing else depends on the names.
    """
    names: dict[bytes, bytes] = {}
    for match in re.finditer(rb'\bid="([^"]+)"', svg):
        names.setdefault(match.group(1), b"i%d" % len(names))
    return re.sub(
        rb'(\bid="|href="#|url\(#)([^")]+)',
        lambda m: m.group(1) + names.get(m.group(2), m.group(2)),
        svg,
    )


def test_dark_twin_is_what_the_dark_palette_draws(built: Path) -> None:
    """The swap of colours gives each figure as drawn in the dark palette, byte for byte
    once the markers' hashed ids are renamed alike."""
    from rodrigues_site.figures import style
    from rodrigues_site.figures.build import render

    before = dict(style.RCPARAMS)
    for name in sorted(NAMES):
        with style.palette("dark"):
            assert style.INK == style.DARK_INK
            drawn = style.svg_bytes(render(name)[0])
        twin = (built / f"{name}-dark.svg").read_bytes()
        assert renamed_ids(drawn) == renamed_ids(twin), name
    assert style.INK == "#595959"
    assert before == style.RCPARAMS  # restored
    with pytest.raises(ValueError, match="name must be one of"), style.palette("sepia"):
        pass


# ---------------------------------------------------------------------------------------
# The drawing against its data: the curves as the figure object holds them before it is
# saved, against the columns of the CSV the build wrote.


def drawn(name: str, built: Path) -> tuple[list[tuple[np.ndarray, np.ndarray]], list[dict]]:
    """The data-coordinate lines of a fresh render, and the CSV of the build (checked to be
    the render's own table, so the drawing is compared with what readers download)."""
    import matplotlib.pyplot as plt

    from rodrigues_site.figures.build import csv_bytes, render

    fig, data = render(name)
    try:
        assert csv_bytes(data) == (built / f"{name}.csv").read_bytes()
        lines = [
            (np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
            for ax in fig.axes
            for line in ax.get_lines()
            if line.get_transform() == ax.transData
        ]
    finally:
        plt.close(fig)
    return lines, table(built, name)


def take_line(lines: list[Any], x: np.ndarray, y: np.ndarray, what: str) -> None:
    """Remove from ``lines`` the one plotted line whose points are exactly (x, y)."""
    for i, (lx, ly) in enumerate(lines):
        if lx.shape == x.shape and np.array_equal(lx, x) and np.array_equal(ly, y):
            del lines[i]
            return
    pytest.fail(f"no plotted line draws {what}")


def take_error_curves(
    lines: list[Any], group: list[dict[str, str]], x: str, step: int, what: str
) -> None:
    """Take from ``lines`` the three curves of one group of rows of an error figure's table,
    over its column ``x``: the exact error, the bound and the float64 sums (where measured,
    every ``step``-th, an error of zero drawn at the floor)."""
    from rodrigues_site.figures.measure import FLOOR

    at = column(group, x)
    take_line(lines, at, column(group, "truncation_error_spectral"), f"the error, {what}")
    take_line(lines, at, column(group, "lagrange_bound"), f"the bound, {what}")
    measured = column(group, "float64_summed_error_spectral")
    shown = ~np.isnan(measured)
    sums = np.maximum(measured[shown], FLOOR)[::step]
    take_line(lines, at[shown][::step], sums, f"the sums, {what}")


@pytest.mark.parametrize(
    ("name", "curve", "x", "step"),
    [("truncation-vs-terms", "phi", "terms", 2), ("error-vs-angle", "terms", "phi", 1)],
)
def test_error_figure_draws_its_data(
    built: Path, name: str, curve: str, x: str, step: int
) -> None:
    lines, rows = drawn(name, built)
    for value in sorted({row[curve] for row in rows}):
        group = [row for row in rows if row[curve] == value]
        take_error_curves(lines, group, x, step, f"{curve} = {value}")
    assert lines == [], "curves drawn that are not in the data"


def test_coefficient_partial_sums_draws_its_data(built: Path) -> None:
    lines, rows = drawn("coefficient-partial-sums", built)
    first = [row for row in rows if row["terms"] == rows[0]["terms"]]
    phi = column(first, "phi")
    take_line(lines, phi, column(first, "sin_phi"), "sin phi")
    take_line(lines, phi, column(first, "one_minus_cos_phi"), "1 - cos phi")
    for n in sorted({row["terms"] for row in rows}):
        group = [row for row in rows if row["terms"] == n]
        take_line(lines, column(group, "phi"), column(group, "s_N"), f"s_N, N={n}")
        take_line(lines, column(group, "phi"), column(group, "c_N"), f"c_N, N={n}")
    assert lines == [], "curves drawn that are not in the data"


def test_render_refuses_unknown_names() -> None:
    from rodrigues_site.figures.build import render

    with pytest.raises(ValueError, match="name must be one of the registered figures"):
        render("no-such-figure")


# ---------------------------------------------------------------------------------------
# The data behind each figure


def test_truncation_vs_terms_data(built: Path) -> None:
    rows = table(built, "truncation-vs-terms")
    angles = sorted({float(row["phi"]) for row in rows})
    assert angles == pytest.approx(sorted([0.1, 1.0, np.pi / 2, np.pi, 2 * np.pi, 10.0]))
    for row in every(rows, 25):
        phi, n = float(row["phi"]), int(row["terms"])
        exact = remainder(phi, n)
        if exact > 1e-300:
            assert float(row["truncation_error_spectral"]) == pytest.approx(exact, rel=EPS)
        bound = lagrange(phi, n)
        assert float(row["lagrange_bound"]) == pytest.approx(bound, rel=2 * EPS)
        assert float(row["truncation_error_spectral"]) <= bound * (1 + 2 * EPS)
    for row in every(rows, 8):
        phi, n = float(row["phi"]), int(row["terms"])
        measured = float64_sum_error(phi * AXIS, n)
        assert float(row["float64_summed_error_spectral"]) == pytest.approx(measured, rel=1e-6)
    # The float64 sum meets the rounding floor: with 50 terms at phi = 1 it is eps-sized,
    # far above the exact truncation error.
    last = next(r for r in rows if float(r["phi"]) == 1.0 and int(r["terms"]) == 50)
    assert 1e-17 < float(last["float64_summed_error_spectral"]) < 1e-14
    assert float(last["truncation_error_spectral"]) < 1e-60


def test_error_vs_angle_data(built: Path) -> None:
    rows = table(built, "error-vs-angle")
    assert {int(row["terms"]) for row in rows} == {2, 4, 8, 16, 32}
    for row in every(rows, 30):
        phi, n = float(row["phi"]), int(row["terms"])
        exact = remainder(phi, n)
        if exact > 1e-300:
            assert float(row["truncation_error_spectral"]) == pytest.approx(exact, rel=EPS)
        assert float(row["lagrange_bound"]) == pytest.approx(lagrange(phi, n), rel=2 * EPS)
    measured = [row for row in rows if row["float64_summed_error_spectral"] != "nan"]
    assert len(measured) >= 5 * 20
    for row in every(measured, 8):
        phi, n = float(row["phi"]), int(row["terms"])
        check = float64_sum_error(phi * AXIS, n)
        assert float(row["float64_summed_error_spectral"]) == pytest.approx(check, rel=1e-6)


def test_terms_heatmap_data(built: Path) -> None:
    rows = table(built, "terms-heatmap")
    for row in every(rows, 25):
        phi, n = float(row["phi"]), int(row["terms"])
        exact = remainder(phi, n)
        if exact > 1e-300:
            assert float(row["truncation_error_spectral"]) == pytest.approx(exact, rel=EPS)
    # The float64 staircase: N terms are within eps, N - 1 are not (checked in mpmath).
    by_phi = {float(row["phi"]): int(row["terms_needed_eps"]) for row in rows}
    for phi in every(sorted(by_phi), 6):
        n = by_phi[phi]
        assert remainder(phi, n) <= EPS < remainder(phi, n - 1)


def test_coefficient_partial_sums_data(built: Path) -> None:
    rows = table(built, "coefficient-partial-sums")
    for row in every(rows, 30):
        phi, n = float(row["phi"]), int(row["terms"])
        with mpmath.workdps(40):
            x = mpmath.mpf(phi)
            s = sum((-1) ** ((k - 1) // 2) * x**k / mpmath.factorial(k) for k in range(1, n, 2))
            c = sum((-1) ** (k // 2 + 1) * x**k / mpmath.factorial(k) for k in range(2, n, 2))
        # Recursive summation of N terms, each from a recurrence of k roundings, errs by at
        # most about 2 N eps times the sum of the terms' magnitudes (Higham, ch. 4).
        magnitudes = sum(abs(phi) ** k / math.factorial(k) for k in range(n))
        assert float(row["s_N"]) == pytest.approx(float(s), abs=2 * n * EPS * magnitudes)
        assert float(row["c_N"]) == pytest.approx(float(c), abs=2 * n * EPS * magnitudes)
        assert float(row["sin_phi"]) == pytest.approx(math.sin(phi), abs=1e-15)
        assert float(row["one_minus_cos_phi"]) == pytest.approx(1 - math.cos(phi), abs=1e-15)


def test_euler_partial_sums_data(built: Path) -> None:
    rows = table(built, "euler-partial-sums")
    phi = 2.0  # the angle the figure states
    for row in rows:
        n = int(row["terms"])
        with mpmath.workdps(30):
            partial = sum(
                (mpmath.mpc(0, phi) ** k / mpmath.factorial(k) for k in range(n)), mpmath.mpc(0)
            )
        assert float(row["re_E_N"]) == pytest.approx(float(partial.real), abs=1e-14)
        assert float(row["im_E_N"]) == pytest.approx(float(partial.imag), abs=1e-14)
        # The gap to e^{i phi} is the matrix series' spectral error (eq. truncation-error).
        gap, matrix = (
            float(row["abs_exp_i_phi_minus_E_N"]),
            float(row["matrix_truncation_error_spectral"]),
        )
        if n >= 1:
            assert matrix == pytest.approx(remainder(phi, n), rel=1e-12)
        if gap > 1e-12:
            assert gap == pytest.approx(matrix, rel=1e-9)
            check = float64_sum_error(phi * AXIS, n)
            assert matrix == pytest.approx(check, rel=1e-9)


def test_float64_hump_data(built: Path) -> None:
    rows = table(built, "float64-hump")
    phis = column(rows, "phi")
    assert phis.max() >= 39.0
    for row in every(rows, 10):
        phi, n = float(row["phi"]), int(row["terms"])
        assert remainder(phi, n) <= EPS  # enough terms that only rounding is left
        largest = max(float(mpmath.mpf(phi) ** k / mpmath.factorial(k)) for k in range(n))
        assert float(row["rounding_error_model"]) == pytest.approx(EPS * largest, rel=1e-9)
    for row in every(rows, 4):
        phi, n = float(row["phi"]), int(row["terms"])
        assert float(row["naive_series_error"]) == pytest.approx(
            float64_sum_error(phi * AXIS, n), rel=1e-6
        )
    # The inset's terms phi^k/k! at phi = 30 for k = 0..100 (its axis), and where the hump
    # peaks (k = 29 and 30); the rows beyond the inset are NaN.
    terms = column(rows, "term_phi30_k")
    shown = [row for row in rows if row["term_phi30_k"] != "nan"]
    assert [int(row["k"]) for row in shown] == list(range(101))
    for row in every(shown, 6):
        k = int(row["k"])
        exact = float(mpmath.mpf(30) ** k / mpmath.factorial(k))
        assert float(row["term_phi30_k"]) == pytest.approx(exact, rel=1e-13)
    assert int(np.nanargmax(terms)) in (29, 30)
    # The naive error rises past 1e-2 at phi = 40; the remedies stay near eps.
    assert float(rows[-1]["naive_series_error"]) > 1e-2
    for key in ("reduced_angle_series_error", "scaling_and_squaring_error"):
        assert column(rows, key).max() < 1e-13, key
    # Any float64 method errs by about eps * phi: the norm phi = |omega| is itself rounded.
    closed = column(rows, "closed_form_exp_error")
    assert np.all(closed < 4 * EPS * np.maximum(1.0, phis))
    # The reduction keeps the rotation: phi and its reduced angle differ by a multiple of 2 pi.
    turns = (phis - column(rows, "reduced_phi")) / (2 * np.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
    assert np.all(np.abs(column(rows, "reduced_phi")) <= np.pi)


def test_cancellation_data(built: Path) -> None:
    rows = table(built, "cancellation")
    phis = column(rows, "phi")
    assert phis.min() == pytest.approx(1e-10)
    assert phis.max() == pytest.approx(1.0)
    naive = column(rows, "one_minus_cos_float64")
    np.testing.assert_array_equal(naive, 1.0 - np.cos(phis))
    np.testing.assert_array_equal(
        column(rows, "two_sin_squared_half_float64"), 2.0 * np.sin(phis / 2.0) ** 2
    )
    for row in every(rows, 20):
        phi = float(row["phi"])
        with mpmath.workdps(60):
            exact = 1 - mpmath.cos(mpmath.mpf(phi))  # the direct formula, at 60 digits
            for key, value in (
                ("relative_error_one_minus_cos", "one_minus_cos_float64"),
                ("relative_error_two_sin_squared_half", "two_sin_squared_half_float64"),
            ):
                error = float(abs(mpmath.mpf(float(row[value])) - exact) / exact)
                assert float(row[key]) == pytest.approx(error, rel=1e-6, abs=1e-30)
            assert float(row["one_minus_cos_reference"]) == pytest.approx(float(exact), rel=1e-15)
    # Below about 1e-8 the subtraction returns 0: relative error exactly 1.
    tiny = phis < 1e-8
    assert np.all(naive[tiny] == 0.0)
    assert np.all(column(rows, "relative_error_one_minus_cos")[tiny] == 1.0)
    assert column(rows, "relative_error_two_sin_squared_half").max() < 2 * EPS


def test_bench_cost_data(built: Path) -> None:
    # The figure plots the committed benchmark results, every batch size, nothing else.
    import json

    from rodrigues import _guarantees

    results = json.loads((ROOT / "docs" / "data" / "bench.json").read_text())
    rows = table(built, "bench-cost")
    np.testing.assert_array_equal(column(rows, "n"), _guarantees.BATCH_SIZES)
    for entry in results["speed"]:
        i = _guarantees.BATCH_SIZES.index(entry["n"])
        for who in ("ours", "scipy", "least"):
            got = float(rows[i][f"{entry['function']}_{who}_ns"])
            assert got == pytest.approx(entry[f"{who}_ns"], rel=1e-12)
        assert entry["ratio"] == pytest.approx(entry["ours_ns"] / entry["scipy_ns"], rel=1e-12)
        assert entry["scipy_vs_least"] == pytest.approx(
            entry["scipy_ns"] / entry["least_ns"], rel=1e-12
        )


def test_angle_recovery_data(built: Path) -> None:
    rows = table(built, "angle-recovery")
    for near in ("0", "pi"):
        panel = [row for row in rows if row["near"] == near]
        phis = column(panel, "phi")
        # The reference is the angle of the float64 matrix: within a few eps of phi.
        np.testing.assert_allclose(column(panel, "reference_angle"), phis, rtol=8 * EPS)
        assert column(panel, "log_relative_error").max() < 8 * EPS
        # The same batch of matrices as the figure (one call), then the textbook recipe.
        R = rodrigues.closed_form.exp(phis[:, None] * AXIS)
        naive = np.arccos(np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
        np.testing.assert_array_equal(column(panel, "arccos_angle"), naive)
        np.testing.assert_allclose(
            column(panel, "log_angle"),
            np.linalg.norm(Rotation.from_matrix(R).as_rotvec(), axis=1),
            rtol=8 * EPS,
        )
    near_zero = [row for row in rows if row["near"] == "0" and float(row["phi"]) < 1e-8]
    assert near_zero
    assert all(float(row["arccos_relative_error"]) == 1.0 for row in near_zero)
    # Near pi the arccos recipe loses about half the digits.
    worst = max(float(row["arccos_relative_error"]) for row in rows if row["near"] == "pi")
    assert 1e-10 < worst < 1e-6


def test_geometry_3d_data(built: Path) -> None:
    rows = {row["vector"]: row for row in table(built, "geometry-3d")}

    def head(name: str) -> np.ndarray:
        return np.array([float(rows[name][f"head_{c}"]) for c in "xyz"])

    def tail(name: str) -> np.ndarray:
        return np.array([float(rows[name][f"tail_{c}"]) for c in "xyz"])

    n, v, turned = head("n"), head("v"), head("v_rotated")
    assert np.linalg.norm(n) == pytest.approx(1.0)
    # The rotation angle of the drawing: between v_perp and its turned copy.
    across, across_turned = head("v_perp") - tail("v_perp"), turned - tail("v_perp_rotated")
    angle = math.atan2(np.linalg.norm(np.cross(across, across_turned)), across @ across_turned)
    expected = Rotation.from_rotvec(angle * n).apply(v)
    np.testing.assert_allclose(turned, expected, atol=1e-15)
    np.testing.assert_allclose(head("v_parallel") + across, v, atol=1e-15)
    np.testing.assert_allclose(head("v_parallel"), n * (n @ v), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(across_turned), np.linalg.norm(across))
    # The three terms of the vector form, head to tail, end at v'.
    np.testing.assert_allclose(head("v_cos_phi"), v * math.cos(angle), atol=1e-15)
    np.testing.assert_allclose(
        head("n_cross_v_sin_phi") - tail("n_cross_v_sin_phi"),
        np.cross(n, v) * math.sin(angle),
        atol=1e-15,
    )
    np.testing.assert_allclose(head("n_n_dot_v_one_minus_cos_phi"), turned, atol=1e-15)


def test_power_cycle_data(built: Path) -> None:
    rows = table(built, "power-cycle")
    K = np.array([[0.0, -6.0, 3.0], [6.0, 0.0, -2.0], [-3.0, 2.0, 0.0]]) / 7.0  # [n]x, n=(2,3,6)/7
    for row in rows:
        k, a, b = int(row["k"]), int(row["a"]), int(row["b"])
        power = np.linalg.matrix_power(K, k)
        np.testing.assert_allclose(power, a * K + b * K @ K, atol=1e-14)
        assert float(row["max_abs_residual"]) < 1e-14
    by_k = {int(row["k"]): (row["a"], row["b"]) for row in rows}
    assert all(by_k[k] == by_k[k + 4] for k in by_k if k + 4 in by_k)  # period four
    assert [by_k[k] for k in (1, 2, 3, 4)] == [("1", "0"), ("0", "1"), ("-1", "0"), ("0", "-1")]


# ---------------------------------------------------------------------------------------
# The hook: cache


def _fake_builder(calls: list[dict[str, str]], fail: set[str] | None = None) -> Any:
    """A builder that keeps the real one's contract: files written whole, then the entry."""
    from rodrigues_site.figures.build import write_atomic, write_figure

    def run(root: Path, cache: Path, keys: dict[str, str]) -> subprocess.CompletedProcess[str]:
        calls.append(dict(keys))
        for name, key in keys.items():
            if name in (fail or set()):
                continue
            svg = f"<svg>{name} {key}</svg>".encode()
            entry = write_figure(cache, f"{name}.{key}", svg, svg, b"x\n1\n")
            write_atomic(cache / f"{name}.{key}.json", json.dumps(entry).encode())
        return subprocess.CompletedProcess([], 1 if fail else 0, "", "boom" if fail else "")

    return run


@pytest.fixture
def calls(hook: ModuleType, monkeypatch: pytest.MonkeyPatch) -> list[dict[str, str]]:
    """The figures each run of the builder was asked for: the hook runs a fake one."""
    asked: list[dict[str, str]] = []
    monkeypatch.setattr(hook, "run_builder", _fake_builder(asked))
    return asked


@pytest.fixture
def project(tmp_path: Path) -> Path:
    root = tmp_path / "project"
    (root / "src" / "rodrigues").mkdir(parents=True)
    (root / "scripts" / "rodrigues_site" / "figures").mkdir(parents=True)
    (root / "src" / "rodrigues" / "series.py").write_text("TERMS = 1\n")
    (root / "scripts" / "rodrigues_site" / "figures" / "style.py").write_text("INK = 'grey'\n")
    (root / "scripts" / "rodrigues_site" / "figures" / "demo.py").write_text("ANGLE = 1\n")
    (root / "scripts" / "rodrigues_site" / "figures" / "other_one.py").write_text("ANGLE = 2\n")
    (root / "labels.yml").write_text("figures:\n  - demo\n  - other-one\n")
    (root / "README.md").write_text("not an input\n")
    return root


def _cached(cache: Path) -> list[str]:
    return sorted(p.name for p in cache.iterdir())


def test_cache_builds_only_the_figures_whose_inputs_changed(
    hook: ModuleType,
    project: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    calls: list[dict[str, str]],
) -> None:
    cache = tmp_path / "cache"
    first = hook.ensure_built(project, cache)
    assert [sorted(c) for c in calls] == [["demo", "other-one"]]
    keys = hook.cache_keys(project)
    assert first["demo"]["svg"] == cache / f"demo.{keys['demo']}.svg"
    assert first["demo"]["svg_dark"] == cache / f"demo.{keys['demo']}-dark.svg"
    assert first["other-one"]["csv"].read_bytes() == b"x\n1\n"
    assert keys["demo"] != keys["other-one"]
    assert hook.ensure_built(project, cache) == first  # unchanged: a hit, nothing built
    assert len(calls) == 1

    (project / "README.md").write_text("still not an input\n")
    series = project / "src" / "rodrigues" / "series.py"
    os.utime(series, (time.time() + 10, time.time() + 10))  # a touch is not a change
    assert hook.ensure_built(project, cache) == first
    assert len(calls) == 1

    (project / "scripts" / "rodrigues_site" / "figures" / "demo.py").write_text(
        "ANGLE = 3\n"
    )  # one figure
    second = hook.ensure_built(project, cache)
    assert calls[-1].keys() == {"demo"}
    assert second["other-one"] == first["other-one"]
    assert second["demo"]["svg"] != first["demo"]["svg"]
    # The old key's files are gone, the current ones (4 per figure) are all that is left.
    assert not first["demo"]["svg"].exists()
    assert len(_cached(cache)) == 8

    changes = [
        (series, "TERMS = 2\n"),  # the library
        (
            project / "scripts" / "rodrigues_site" / "figures" / "style.py",
            "INK = 'gray'\n",
        ),  # the style
        (
            project / "scripts" / "rodrigues_site" / "figures" / "helper.py",
            "X = 1\n",
        ),  # a new shared module
    ]
    for path, text in changes:
        path.write_text(text)
        before = len(calls)
        assert hook.ensure_built(project, cache).keys() == {"demo", "other-one"}
        assert len(calls) == before + 1
        assert calls[-1].keys() == {"demo", "other-one"}, path

    real_version = hook.metadata.version
    monkeypatch.setattr(
        hook.metadata,
        "version",
        lambda name: "0.0-test" if name == "matplotlib" else real_version(name),
    )
    hook.ensure_built(project, cache)
    assert calls[-1].keys() == {"demo", "other-one"}


def test_cache_retries_only_the_figure_that_failed(
    hook: ModuleType,
    project: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    calls: list[dict[str, str]] = []
    monkeypatch.setattr(hook, "run_builder", _fake_builder(calls, fail={"other-one"}))
    cache = tmp_path / "cache"
    with caplog.at_level(logging.WARNING):
        built = hook.ensure_built(project, cache)
    assert built.keys() == {"demo"}  # what did build is published
    assert any("not built: other-one" in r.getMessage() for r in caplog.records)
    monkeypatch.setattr(hook, "run_builder", _fake_builder(calls))
    assert hook.ensure_built(project, cache).keys() == {"demo", "other-one"}
    assert calls[-1].keys() == {"other-one"}
    hook.ensure_built(project, cache)
    assert len(calls) == 2


def test_cache_write_never_shows_a_partial_file(
    hook: ModuleType, project: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rodrigues_site.figures import build

    cache = tmp_path / "cache"
    cache.mkdir()
    target = cache / "demo.svg"
    target.write_bytes(b"<svg>old</svg>")

    def interrupted(src: str, dst: str) -> None:
        raise KeyboardInterrupt  # Ctrl-C after the bytes, before the rename

    monkeypatch.setattr(build.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        build.write_atomic(target, b"<svg>new</svg>")
    monkeypatch.undo()
    assert target.read_bytes() == b"<svg>old</svg>"
    assert _cached(cache) == ["demo.svg"]  # and its temporary file was removed
    build.write_atomic(target, b"<svg>new</svg>")
    assert target.read_bytes() == b"<svg>new</svg>"
    umask = os.umask(0o22)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask  # as a plain write would make it

    # A builder killed outright (SIGKILL, power cut) halfway through a figure: the bytes
    # written so far are only in a hidden temporary file, and the entry was never written.
    keys = hook.cache_keys(project)
    stem = f"demo.{keys['demo']}"
    script = textwrap.dedent(
        f"""\
        import os
        from rodrigues_site.figures import build
        build.os.replace = lambda src, dst: os._exit(9)
        build.write_atomic(build.Path({str(cache)!r}) / "{stem}.svg", b"<svg")
        """
    )
    proc = subprocess.run([sys.executable, "-c", script], check=False, timeout=120)
    assert proc.returncode == 9
    left = [name for name in _cached(cache) if name != "demo.svg"]
    assert len(left) == 1
    assert left[0].startswith(f".{stem}.svg.")
    assert left[0].endswith(".tmp")
    assert hook.read_entry(cache, "demo", keys["demo"]) is None
    calls: list[dict[str, str]] = []
    monkeypatch.setattr(hook, "run_builder", _fake_builder(calls))
    built = hook.ensure_built(project, cache)
    assert calls[-1].keys() == {"demo", "other-one"}  # the dead write is not a hit
    assert built["demo"]["svg"].read_bytes().startswith(b"<svg>demo")


def test_cache_prunes_only_its_own_files(
    hook: ModuleType, project: Path, tmp_path: Path, calls: list[dict[str, str]]
) -> None:
    cache = tmp_path / "cache"
    current = hook.ensure_built(project, cache)
    keys = hook.cache_keys(project)
    old, now = "0" * 20, keys["demo"]
    (cache / hook.PYCACHE).mkdir()
    mine = ["mine.txt", "demo.svg", f"demo.{now}.svg.bak"]
    stale = [
        f"demo.{old}.svg",
        f"demo.{old}-dark.svg",
        f"gone.{now}.json",
        f".demo.{old}.csv.x.tmp",
    ]
    in_progress = f".demo.{now}.svg.abc.tmp"  # perhaps a build of the same inputs, running
    for name in [*mine, *stale, in_progress]:
        (cache / name).write_text("x")
    assert hook.ensure_built(project, cache) == current
    assert len(calls) == 1
    own = [p.name for paths in current.values() for p in paths.values()]
    entries = [f"{name}.{key}.json" for name, key in keys.items()]
    assert _cached(cache) == sorted([*own, *entries, hook.PYCACHE, *mine, in_progress])


def test_builder_keeps_its_bytecode_in_the_cache(
    hook: ModuleType, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: dict[str, Any] = {}

    def run(args: list[str], **kwargs: Any) -> subprocess.CompletedProcess[str]:
        seen.update(kwargs, args=args)
        return subprocess.CompletedProcess(args, 0, "", "")

    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    monkeypatch.setattr(hook.subprocess, "run", run)
    hook.run_builder(ROOT, tmp_path / "cache", {"power-cycle": "0" * 20})
    env = seen["env"]
    # Bytecode is written (so the next key does not compile matplotlib again), but under
    # the cache, never next to the sources that `mkdocs serve` watches.
    assert "PYTHONDONTWRITEBYTECODE" not in env
    assert env["PYTHONPYCACHEPREFIX"] == str(tmp_path / "cache" / hook.PYCACHE)
    assert seen["args"][1:4] == ["-m", "rodrigues_site.figures", "--out"]
    assert seen["args"][-2:] == ["--key", f"power-cycle={'0' * 20}"]


def test_builder_writes_the_cache_entries(tmp_path: Path, built: Path) -> None:
    key = "0123456789abcdef0123"
    args = [sys.executable, "-m", "rodrigues_site.figures", "--out", str(tmp_path), "--quiet"]
    subprocess.run([*args, "--key", f"power-cycle={key}"], cwd=ROOT, check=True, timeout=300)
    stem = f"power-cycle.{key}"
    entry = json.loads((tmp_path / f"{stem}.json").read_text())
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{stem}{end}" for end in (".svg", "-dark.svg", ".csv", ".json")
    )
    for kind, end in (("svg", ".svg"), ("svg_dark", "-dark.svg"), ("csv", ".csv")):
        assert entry[kind] == f"{stem}{end}"
        data = (tmp_path / entry[kind]).read_bytes()
        assert data == (built / f"power-cycle{end}").read_bytes()
        assert hashlib.sha256(data).hexdigest() == entry[f"{kind}_sha256"]


def test_cache_keys_of_the_repository(hook: ModuleType) -> None:
    keys = hook.cache_keys(ROOT)
    assert keys == hook.cache_keys(ROOT)
    assert sorted(keys) == sorted(NAMES)
    assert len(set(keys.values())) == len(keys)  # each figure's own module is in its key
    assert "src/rodrigues" in hook.KEY_SOURCES
    assert "scripts/rodrigues_site/figures" in hook.KEY_SOURCES
    assert "matplotlib" in hook.KEY_PACKAGES


# ---------------------------------------------------------------------------------------
# The hook in a real (small) MkDocs build


def figure(name: str, alt: str = "A plot of something", caption: str = "What it shows.") -> str:
    return textwrap.dedent(
        f"""\
        <figure markdown="span" id="fig-{name}">
          ![{alt}](figures/{name}.svg)
          <figcaption markdown="span">{caption}</figcaption>
        </figure>
        """
    )


def mkdocs_build(
    tmp_path: Path, built: Path, hook: ModuleType, pages: dict[str, str]
) -> tuple[int, str, Path]:
    """Build a site of ``pages`` with the figure hook, its cache pre-filled from ``built``."""
    docs = tmp_path / "docs"
    docs.mkdir()
    for name, text in pages.items():
        (docs / name).write_text(text, encoding="utf-8")
    config = mkdocs_config(
        [HOOK_PATH], ["attr_list", "md_in_html"], site_name="figure hook test", nav=list(pages)
    )
    (tmp_path / "mkdocs.yml").write_text(config)
    # The figures of this very repository, already built: the hook must find them cached.
    from rodrigues_site.figures.build import write_atomic, write_figure

    cache = tmp_path / "cache"
    cache.mkdir()
    for name, key in hook.cache_keys(ROOT).items():
        light, dark, data = (built / f"{name}{end}" for end in (".svg", "-dark.svg", ".csv"))
        entry = write_figure(
            cache, f"{name}.{key}", light.read_bytes(), dark.read_bytes(), data.read_bytes()
        )
        write_atomic(cache / f"{name}.{key}.json", json.dumps(entry).encode())
    env = dict(os.environ, RODRIGUES_FIGURE_CACHE=str(cache), NO_MKDOCS_2_WARNING="1")
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(tmp_path / "site")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    return proc.returncode, proc.stdout + proc.stderr, tmp_path / "site"


def test_hook_numbers_figures_and_links_references(
    tmp_path: Path, built: Path, hook: ModuleType
) -> None:
    pages = {
        "index.md": "---\nunnumbered: true\n---\n# Home\n\n"
        + figure("geometry-3d")
        + "\nSee \\figref{fig-error-vs-angle}.\n",
        "one.md": "# One\n\n"
        + figure("power-cycle")
        + "\n"
        + figure("geometry-3d")
        + "\nAs \\figref{fig-geometry-3d} shows; `\\figref{fig-in-code}` stays.\n",
        "two.md": "# Two\n\n"
        + figure("truncation-vs-terms")
        + "\n"
        + figure("error-vs-angle")
        + "\nBack to \\figref{fig-power-cycle} and \\figref{fig-error-vs-angle}.\n",
    }
    code, log, site = mkdocs_build(tmp_path, built, hook, pages)
    assert code == 0, log
    assert (site / "figures" / "terms-heatmap.svg").read_bytes() == (
        built / "terms-heatmap.svg"
    ).read_bytes()
    assert (site / "figures" / "terms-heatmap.csv").is_file()
    assert not (tmp_path / "docs" / "figures").exists()  # nothing written into docs/
    assert (site / "figures" / "power-cycle-dark.svg").read_bytes() == (
        built / "power-cycle-dark.svg"
    ).read_bytes()
    one = (site / "one.html").read_text()
    # One image, naming the drawing of each palette for docs/javascripts/figures.js.
    images = re.findall(r"<img\b[^>]*>", one)
    assert len(images) == 2, images
    shown = next(i for i in images if "power-cycle" in i)
    expected = {
        "one.html": [
            '<span class="figure-number">Figure 1.1:</span> What it shows.',
            '<span class="figure-number">Figure 1.2:</span>',
            '<a href="figures/power-cycle.svg" download>Download SVG</a>',
            '(<a href="figures/power-cycle-dark.svg" download>for dark backgrounds</a>)',
            '<a href="figures/power-cycle.csv" download>Download data (CSV)</a>',
            '<a class="figref" href="#fig-geometry-3d">Figure 1.2</a>',
            "\\figref{fig-in-code}",  # code is shown as written
        ],
        "two.html": [
            '<span class="figure-number">Figure 2.2:</span>',
            '<a class="figref" href="one.html#fig-power-cycle">Figure 1.1</a>',
            '<a class="figref" href="#fig-error-vs-angle">Figure 2.2</a>',
        ],
        # The home page shows a figure owned by chapter 1: it keeps its number there.
        "index.html": [
            '<span class="figure-number">Figure 1.2:</span>',
            '<a class="figref" href="two.html#fig-error-vs-angle">Figure 2.2</a>',
        ],
        "the image": [
            'src="figures/power-cycle.svg"',
            'data-src-light="figures/power-cycle.svg"',
            'data-src-dark="figures/power-cycle-dark.svg"',
        ],
    }
    for name, snippets in expected.items():
        text = shown if name == "the image" else (site / name).read_text()
        for snippet in snippets:
            assert snippet in text, (name, snippet)


def test_hook_warnings_fail_a_strict_build(tmp_path: Path, built: Path, hook: ModuleType) -> None:
    pages = {
        "a.md": "# A\n\nSee \\figref{fig-nowhere}.\n",
        "b.md": "# B\n\n" + figure("not-built"),
        "c.md": "# C\n\n" + figure("power-cycle", alt=" "),
        "d.md": "# D\n\n" + figure("cancellation") + figure("cancellation"),
        "e.md": "# E\n\n" + figure("geometry-3d").replace('id="fig-geometry-3d"', ""),
    }
    code, log, _ = mkdocs_build(tmp_path, built, hook, pages)
    assert code != 0
    for message in (
        "a.md: \\figref{fig-nowhere}: no such figure",
        "b.md: figure fig-not-built shows figures/not-built.svg, which was not built",
        "c.md: figure fig-power-cycle: the image needs alt text",
        "d.md: duplicate figure id fig-cancellation on one page",
        'e.md: a <figure> showing a built figure needs id="fig-..."',
    ):
        assert message in log, log
