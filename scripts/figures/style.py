r"""The one style every figure of the site uses.

Figures are shown as ``<img>`` in the content column, about 6.4 in wide at 100 %, on a white
page (light palette) or on ``#1e2129`` (dark palette). An ``<img>`` cannot be restyled by the
page's CSS, so the SVG itself must read on both backgrounds:

* the background is transparent;
* text, axes, ticks and grid are one neutral grey (:data:`INK`) whose contrast is the same,
  about 4:1, against white and against ``#1e2129``;
* data colours are the Okabe-Ito colour-blind-safe palette without its black and its yellow
  (black vanishes on the dark page, yellow on the light one); every remaining colour has a
  contrast of at least 2:1 on both backgrounds, and lines are drawn thick enough (>= 2 px)
  and told apart by marker or dash as well as by colour;
* labels are at least 11 pt at a 6.4 in width, so they stay legible when a phone scales the
  figure down to the width of its screen.

The SVG output is deterministic: ``svg.hashsalt`` fixes the ids matplotlib derives for clip
paths and glyphs, the metadata has no date, and text is written as paths (``svg.fonttype``
``"path"``) so the drawing does not depend on the reader's fonts.

Every page that shows a figure downloads its SVG, so :func:`compact_svg` trims what matplotlib
writes without changing the drawing: coordinates to 0.01 pt (matplotlib writes 0.000001 pt;
a figure is 460.8 pt wide), path data without the spaces and line breaks between commands,
the style shared by every marker of a data series written once on their group instead of on
each of them, and no indentation. The CSV beside each figure keeps the data at full precision.
"""

from __future__ import annotations

import functools
import io
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import matplotlib as mpl

mpl.use("Agg")

import matplotlib.pyplot as plt
from cycler import cycler
from matplotlib import mathtext
from matplotlib.figure import Figure

__all__ = [
    "BLUE",
    "DARK_BACKGROUND",
    "FIGSIZE",
    "GREEN",
    "INK",
    "INK_FAINT",
    "LIGHT_BACKGROUND",
    "ORANGE",
    "PALETTE",
    "PURPLE",
    "RCPARAMS",
    "SKY",
    "VERMILION",
    "WIDTH",
    "blank_figure",
    "compact_svg",
    "cycle",
    "new_figure",
    "svg_bytes",
    "write_png_previews",
]

#: Okabe-Ito colours (Okabe and Ito, "Color Universal Design", 2008), in the order used.
BLUE = "#0072B2"
ORANGE = "#E69F00"
GREEN = "#009E73"
VERMILION = "#D55E00"
PURPLE = "#CC79A7"
SKY = "#56B4E9"
PALETTE = (BLUE, ORANGE, GREEN, VERMILION, PURPLE, SKY)

#: Text, axes and ticks: a grey with the same contrast (about 4:1) on both page backgrounds.
INK = "#808080"
#: Grid lines and reference shapes drawn behind the data.
INK_FAINT = "#80808060"

#: The page backgrounds of the site's two palettes (used for previews only).
LIGHT_BACKGROUND = "#ffffff"
DARK_BACKGROUND = "#1e2129"

#: Width of every figure in inches: the width of the content column.
WIDTH = 6.4
FIGSIZE = (WIDTH, 4.2)

#: The software name written in each SVG's metadata (no version: rebuilds stay identical).
CREATOR = "rodrigues scripts/figures (matplotlib)"

RCPARAMS: dict[str, Any] = {
    "figure.figsize": FIGSIZE,
    "figure.dpi": 100,
    "figure.facecolor": "none",
    "figure.edgecolor": "none",
    "figure.constrained_layout.use": True,
    "savefig.facecolor": "none",
    "savefig.edgecolor": "none",
    "savefig.transparent": True,
    "axes.facecolor": "none",
    "axes.edgecolor": INK,
    "axes.labelcolor": INK,
    "axes.titlecolor": INK,
    "axes.linewidth": 1.0,
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": cycler(color=list(PALETTE)),
    "axes.labelsize": 14,
    "axes.titlesize": 14,
    "grid.color": INK,
    "grid.alpha": 0.25,
    "grid.linewidth": 0.8,
    "xtick.color": INK,
    "ytick.color": INK,
    "xtick.labelcolor": INK,
    "ytick.labelcolor": INK,
    "xtick.labelsize": 12.5,
    "ytick.labelsize": 12.5,
    "legend.fontsize": 12,
    "legend.frameon": False,
    "legend.labelcolor": INK,
    "text.color": INK,
    "font.size": 13,
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "cm",
    "lines.linewidth": 2.2,
    "lines.markersize": 6,
    "patch.edgecolor": INK,
    "svg.fonttype": "path",
    "svg.hashsalt": "rodrigues-figures",
    "svg.image_inline": True,
    "path.simplify": True,
    "image.cmap": "cividis",
}


def _share_mathtext_layouts() -> bool:
    """Let every renderer reuse the layout of a math string parsed by any other one.

    Matplotlib caches parsed math text per parser, in a cache of 50 entries, and every
    renderer (one for the layout pass, one for drawing, per figure) has its own parser: the
    site's figures, with about 110 distinct strings (log-axis tick labels are math text),
    parse each one four times, and parsing is about half of the time spent writing SVG.
    The layout of a string depends only on its arguments and the parser's output type, so
    one cache keyed on those gives identical drawings (the tests compare rebuilds byte for
    byte) at a quarter of the parsing. Only the private method ``_parse_cached`` is
    replaced; if a matplotlib version does not have it as an ``lru_cache``, nothing is done.
    """
    parser = mathtext.MathTextParser
    current = parser.__dict__.get("_parse_cached")
    if getattr(current, "_rodrigues_shared", False):
        return True
    inner: Callable[..., Any] | None = getattr(current, "__wrapped__", None)
    if inner is None or not hasattr(current, "cache_info"):
        return False
    parse = inner

    @functools.lru_cache(maxsize=1024)
    def shared(output_type: str, s: str, dpi: float, prop: Any, *rest: Any) -> Any:
        return parse(_PARSERS[output_type], s, dpi, prop, *rest)

    def parse_cached(self: Any, s: str, dpi: float, prop: Any, *rest: Any) -> Any:
        _PARSERS.setdefault(self._output_type, self)
        return shared(self._output_type, s, dpi, prop, *rest)

    parse_cached._rodrigues_shared = True  # type: ignore[attr-defined]
    _ORIGINAL["_parse_cached"] = current
    parser._parse_cached = parse_cached  # type: ignore[method-assign]
    return True


#: One parser per output type, the one whose method parses for all (see above).
_PARSERS: dict[str, Any] = {}
#: Matplotlib's own method, replaced (kept for the test that the drawings are unchanged).
_ORIGINAL: dict[str, Any] = {}
#: Whether the math-text layouts are shared (False only on an unexpected matplotlib).
SHARED_MATHTEXT = _share_mathtext_layouts()


def cycle(i: int) -> str:
    """The ``i``-th palette colour, wrapping around."""
    return PALETTE[i % len(PALETTE)]


def new_figure(
    nrows: int = 1,
    ncols: int = 1,
    *,
    height: float = FIGSIZE[1],
    subplot_kw: dict[str, Any] | None = None,
    **kwargs: Any,
) -> tuple[Figure, Any]:
    """A figure of the site's width in the site's style, with its axes."""
    with mpl.rc_context(RCPARAMS):
        fig, axes = plt.subplots(
            nrows, ncols, figsize=(WIDTH, height), subplot_kw=subplot_kw, **kwargs
        )
    # Detach from pyplot's registry: figures are saved by the builder, never shown.
    plt.close(fig)
    return fig, axes


def blank_figure(height: float = FIGSIZE[1]) -> Figure:
    """A figure of the site's width in the site's style, without axes (add them yourself)."""
    with mpl.rc_context(RCPARAMS):
        fig = plt.figure(figsize=(WIDTH, height))
    plt.close(fig)
    return fig


def svg_bytes(fig: Figure) -> bytes:
    """The figure as SVG bytes, identical on every rebuild of the same figure."""
    buf = io.BytesIO()
    with mpl.rc_context(RCPARAMS):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": CREATOR})
    return compact_svg(buf.getvalue())


#: Decimal places kept in coordinates, in pt (1/72 in): 0.01 pt is 0.0002 in.
DECIMALS = 2
_PATH_TOKEN_RE = re.compile(rb"[A-Za-z]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_PATH_RE = re.compile(rb' d="([^"]*)"')
_COORDINATE_RE = re.compile(rb' (x|y|width|height)="([-+]?\d*\.\d+)"')
_TRANSLATE_RE = re.compile(rb"translate\(([^)]*)\)")
#: A group holding nothing but ``<use>`` elements (the markers of one data series).
_USE_GROUP_RE = re.compile(rb"(<g\b[^>]*)(>\n)((?:[ \t]*<use\b[^>]*/>\n)+)([ \t]*</g>)")
_STYLE_RE = re.compile(rb' style="([^"]*)"')
#: Properties that an SVG element passes on to its children: on a group, the same as on
#: each child. (``opacity`` is not one: on a group it would blend overlapping markers.)
_INHERITED = {
    b"fill",
    b"fill-opacity",
    b"fill-rule",
    b"stroke",
    b"stroke-dasharray",
    b"stroke-dashoffset",
    b"stroke-linecap",
    b"stroke-linejoin",
    b"stroke-miterlimit",
    b"stroke-opacity",
    b"stroke-width",
}


def _number(token: bytes) -> bytes:
    text = f"{round(float(token), DECIMALS):.{DECIMALS}f}".rstrip("0").rstrip(".")
    return b"0" if text in ("", "-0") else text.encode()


def _path_data(d: bytes) -> bytes:
    out: list[bytes] = []
    after_number = False
    for token in _PATH_TOKEN_RE.findall(d):
        if token[:1].isalpha():
            out.append(token)
            after_number = False
            continue
        number = _number(token)
        if after_number and not number.startswith(b"-"):
            out.append(b" ")
        out.append(number)
        after_number = True
    return b"".join(out)


def _hoist_marker_style(match: re.Match[bytes]) -> bytes:
    opening, close_angle, uses, closing = match.groups()
    styles = {m.group(1) for m in _STYLE_RE.finditer(uses)}
    count = uses.count(b"<use")
    if (
        len(styles) != 1
        or len(_STYLE_RE.findall(uses)) != count
        or _STYLE_RE.search(opening) is not None
    ):
        return match.group(0)
    style = styles.pop()
    names = {part.split(b":")[0].strip() for part in style.split(b";") if part.strip()}
    if not names <= _INHERITED:
        return match.group(0)
    uses = _STYLE_RE.sub(b"", uses)
    return opening + b' style="' + style + b'"' + close_angle + uses + closing


def compact_svg(svg: bytes) -> bytes:
    """Matplotlib's SVG, smaller and drawn the same (see the module's docstring)."""
    svg = _PATH_RE.sub(lambda m: b' d="' + _path_data(m.group(1)) + b'"', svg)
    svg = _COORDINATE_RE.sub(lambda m: b" " + m.group(1) + b'="' + _number(m.group(2)) + b'"', svg)
    svg = _TRANSLATE_RE.sub(
        lambda m: (
            b"translate("
            + b" ".join(_number(v) for v in re.split(rb"[\s,]+", m.group(1).strip()))
            + b")"
        ),
        svg,
    )
    svg = _USE_GROUP_RE.sub(_hoist_marker_style, svg)
    return re.sub(rb"\n[ \t]+<", b"\n<", svg)


def _png_on(fig: Figure, background: str, path: Path, dpi: int) -> None:
    with mpl.rc_context(RCPARAMS):
        fig.savefig(path, format="png", dpi=dpi, transparent=False, facecolor=background)


def write_png_previews(fig: Figure, stem: Path, dpi: int = 100) -> Iterator[Path]:
    """Write ``STEM-light.png`` and ``STEM-dark.png``: the figure on both page backgrounds."""
    for tag, background in (("light", LIGHT_BACKGROUND), ("dark", DARK_BACKGROUND)):
        path = stem.with_name(f"{stem.name}-{tag}.png")
        _png_on(fig, background, path, dpi)
        yield path
