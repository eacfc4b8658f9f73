r"""The one style every figure of the site uses.

Figures are shown as ``<img>`` in the content column, about 6.4 in wide at 100 %, on a white
page (light palette) or on ``#1e2129`` (dark palette). An ``<img>`` cannot be restyled by the
page's CSS, so the SVGs themselves must read on their backgrounds:

* the background is transparent;
* text, axes, ticks and grid are one neutral grey, the ink. No grey reads well on both
  backgrounds (the best one, ``#808080``, has about 4:1 against each, below the 4.5:1 that
  WCAG asks of text), so every figure is written twice: ``NAME.svg`` in the light palette's
  ink :data:`INK` (7:1 on white) and ``NAME-dark.svg`` in the dark palette's
  :data:`DARK_INK` (7:1 on ``#1e2129``), the same drawing with the ink's colour replaced
  (:func:`palette_variants`). The site shows the drawing of the palette in use (the figure
  hook names both on the ``<img>``, ``docs/javascripts/figures.js`` picks one);
* text in a data colour (a label in the colour of the arrow it names) is drawn in
  :func:`text_colour` of it: the same hue and saturation, darkened (light palette) or
  lightened (dark palette) until it has 4.5:1 on the page; lines keep the palette's colour;
* data colours are the Okabe-Ito colour-blind-safe palette without its black and its yellow
  (black vanishes on the dark page, yellow on the light one); every remaining colour has a
  contrast of at least 2:1 on both backgrounds, and lines are drawn thick enough (>= 2 px)
  and told apart by marker or dash as well as by colour;
* labels are at least 11 pt at a 6.4 in width, so they stay legible when a phone scales the
  figure down to the width of its screen.

The SVG output is deterministic: ``svg.hashsalt`` fixes the ids matplotlib derives for clip
paths and glyphs, the metadata has no date, and text is written as paths (``svg.fonttype``
``"path"``) so the drawing does not depend on the reader's fonts; it is then made smaller,
drawn the same, by :mod:`rodrigues_site.figures.svg_compaction`.
"""

from __future__ import annotations

import colorsys
import contextlib
import io
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib as mpl

mpl.use("Agg")

import matplotlib.pyplot as plt
from cycler import cycler
from matplotlib.figure import Figure

from rodrigues_site.figures import svg_compaction

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

__all__ = [
    "BACKGROUNDS",
    "BLUE",
    "DARK_BACKGROUND",
    "DARK_INK",
    "FIGSIZE",
    "GREEN",
    "INK",
    "INKS",
    "INK_FAINT",
    "LIGHT_BACKGROUND",
    "ORANGE",
    "PALETTE",
    "PURPLE",
    "RCPARAMS",
    "SKY",
    "TEXT_COLOURS",
    "TEXT_CONTRAST",
    "VERMILION",
    "WIDTH",
    "blank_figure",
    "contrast",
    "cycle",
    "legible",
    "new_figure",
    "palette",
    "palette_variants",
    "points",
    "relative_luminance",
    "svg_bytes",
    "text_colour",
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

#: Text, axes and ticks in the light palette: contrast 7.0:1 on white (WCAG's AAA level).
INK = "#595959"
#: The same in the dark palette (``NAME-dark.svg``): contrast 7.0:1 on ``#1e2129``.
DARK_INK = "#ababab"
#: The opacity of faint ink, as the two hex digits appended to it (0x60: 37.5%).
_FAINT = "60"
#: Grid lines and reference shapes drawn behind the data: the ink, 37.5% opaque.
INK_FAINT = INK + _FAINT

#: The page backgrounds of the site's two palettes.
LIGHT_BACKGROUND = "#ffffff"
DARK_BACKGROUND = "#1e2129"
BACKGROUNDS = {"light": LIGHT_BACKGROUND, "dark": DARK_BACKGROUND}
INKS = {"light": INK, "dark": DARK_INK}
#: The contrast that text must have on its page (WCAG 2 level AA, normal-size text).
TEXT_CONTRAST = 4.5


def _rgb(colour: str) -> tuple[float, float, float]:
    """The channels of ``#rrggbb`` in [0, 1]."""
    red, green, blue = (int(colour[i : i + 2], 16) / 255.0 for i in (1, 3, 5))
    return red, green, blue


def relative_luminance(colour: str) -> float:
    """WCAG 2's relative luminance of an sRGB ``#rrggbb`` colour."""
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in _rgb(colour)]
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]


def contrast(a: str, b: str) -> float:
    """WCAG 2's contrast ratio of two ``#rrggbb`` colours, from 1 to 21."""
    high, low = sorted((relative_luminance(a), relative_luminance(b)), reverse=True)
    return (high + 0.05) / (low + 0.05)


def legible(colour: str, palette: str) -> str:
    """``colour`` as text on ``palette``'s page: its hue and saturation, its lightness moved
    away from the background in steps of 1/200, at least one step (so that a text colour is
    never a line colour, which :func:`palette_variants` relies on) and until the contrast is
    at least 4.5:1."""
    background = BACKGROUNDS[palette]
    hue, lightness, saturation = colorsys.rgb_to_hls(*_rgb(colour))
    step = -0.005 if palette == "light" else 0.005
    candidate = colour.lower()
    while candidate == colour.lower() or contrast(candidate, background) < TEXT_CONTRAST:
        lightness = min(1.0, max(0.0, lightness + step))
        rgb = colorsys.hls_to_rgb(hue, lightness, saturation)
        candidate = "#" + "".join(f"{round(c * 255):02x}" for c in rgb)
    return candidate


#: Each data colour as text, per palette (most are changed on one page only).
TEXT_COLOURS = {palette: {c: legible(c, palette) for c in PALETTE} for palette in BACKGROUNDS}

#: The palette being drawn (see :func:`palette`).
_drawing = "light"


def text_colour(colour: str) -> str:
    """The colour to write text in that should read as ``colour`` (a palette colour or the
    ink), in the palette being drawn."""
    if colour in (INK, INK_FAINT):
        return colour
    return TEXT_COLOURS[_drawing][colour]


#: Width of every figure in inches: the width of the content column.
WIDTH = 6.4
FIGSIZE = (WIDTH, 4.2)

#: The software name written in each SVG's metadata (no version: rebuilds stay identical).
CREATOR = "rodrigues scripts/rodrigues_site/figures (matplotlib)"

RCPARAMS: dict[RcKeyType, Any] = {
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


@contextlib.contextmanager
def palette(name: str) -> Iterator[None]:
    """Draw in the colours of palette ``name`` ("light", the default, or "dark").

    Sets :data:`INK`, :data:`INK_FAINT`, the style's ink params and the colours
    :func:`text_colour` returns. Figures read them when they are drawn, so a figure rendered
    inside this context is that palette's drawing from the start. The site's dark SVGs are
    made by :func:`palette_variants` instead (cheaper, the same bytes: the tests compare
    the two); this context draws the dark previews.
    """
    global INK, INK_FAINT, _drawing
    if name not in BACKGROUNDS:
        msg = f"name must be one of {sorted(BACKGROUNDS)}; got {name!r}"
        raise ValueError(msg)
    saved = INK, INK_FAINT, _drawing, {k: v for k, v in RCPARAMS.items() if v == INK}
    INK, INK_FAINT, _drawing = INKS[name], INKS[name] + _FAINT, name
    RCPARAMS.update(dict.fromkeys(saved[3], INK))
    try:
        yield
    finally:
        INK, INK_FAINT, _drawing, params = saved
        RCPARAMS.update(params)


def points(
    plot: Callable[..., Any],
    x: Any,
    y: Any,
    colour: str,
    *,
    marker: str = "o",
    size: float = 4.5,
    hollow: float | None = None,
    label: str | None = None,
) -> None:
    """Markers without a line, drawn by ``plot`` (an axes' ``plot``, ``semilogy``,
    ``loglog``...); ``hollow`` is the edge width of an unfilled marker, else it is filled."""
    kwargs: dict[str, Any] = {"linestyle": "none", "marker": marker, "markersize": size}
    if hollow is not None:
        kwargs |= {"markerfacecolor": "none", "markeredgewidth": hollow}
    if label is not None:
        kwargs["label"] = label
    plot(x, y, color=colour, **kwargs)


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
    return svg_compaction.compact_svg(buf.getvalue())


#: A colour in a fill or stroke property, as matplotlib writes it into an SVG.
_COLOUR_PROPERTY_RE = re.compile(rb"((?:fill|stroke|color):\s*)(#[0-9a-fA-F]{6})\b")

#: The colours that differ between the palettes' drawings: light -> dark.
_TO_DARK = {INKS["light"]: INKS["dark"]} | {
    TEXT_COLOURS["light"][c]: TEXT_COLOURS["dark"][c] for c in PALETTE
}
# A colour swapped must mean one thing: neither a line colour nor a colour of the other palette.
if (len(_TO_DARK) != len(PALETTE) + 1) or set(_TO_DARK) & {
    c.lower() for c in (*PALETTE, *_TO_DARK.values(), "#000000", "#ffffff")
}:
    msg = f"the light palette's ink and text colours are not distinct: {_TO_DARK}"
    raise RuntimeError(msg)


def palette_variants(svg: bytes) -> dict[str, bytes]:
    """The light drawing and its dark twin: the ink and the text colours swapped, nothing else.

    Matplotlib writes every colour as ``#rrggbb`` in a ``style`` property (transparency goes
    into a separate ``-opacity`` property), so each is found exactly where it is used. The
    colours swapped are the light ink and the light text colours of :func:`text_colour`,
    which are used for nothing else; an embedded raster image (the heat map's) is base64,
    which has no ``#``.
    """

    def swap(match: re.Match[bytes]) -> bytes:
        colour = match.group(2).decode().lower()
        return match.group(1) + _TO_DARK.get(colour, colour).encode()

    return {"light": svg, "dark": _COLOUR_PROPERTY_RE.sub(swap, svg)}


def _png_on(fig: Figure, background: str, path: Path, dpi: int) -> None:
    with mpl.rc_context(RCPARAMS):
        fig.savefig(path, format="png", dpi=dpi, transparent=False, facecolor=background)


def write_png_previews(figures: dict[str, Figure], stem: Path, dpi: int = 100) -> Iterator[Path]:
    """Write ``STEM-light.png`` and ``STEM-dark.png``: each palette's drawing on its page.

    ``figures`` maps ``"light"`` and ``"dark"`` to the figure drawn in that palette's ink.
    """
    for tag, background in BACKGROUNDS.items():
        path = stem.with_name(f"{stem.name}-{tag}.png")
        _png_on(figures[tag], background, path, dpi)
        yield path
