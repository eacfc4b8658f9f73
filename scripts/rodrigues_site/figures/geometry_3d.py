r"""Figure ``geometry-3d``: what a rotation does to a vector, and the three terms of the formula.

Left: the vector $\mathbf v$ splits into $\mathbf v_\parallel = \mathbf n(\mathbf n\cdot\mathbf v)$
along the axis and $\mathbf v_\perp = \mathbf v - \mathbf v_\parallel$ across it
\eqref{eq:decompose}; the rotation leaves $\mathbf v_\parallel$ alone and turns
$\mathbf v_\perp$ by $\phi$ in the plane perpendicular to $\mathbf n$ \eqref{eq:rotate-plane}.
The circle is the orbit of $\mathbf v$ under rotations about $\mathbf n$, computed with
:func:`rodrigues.closed_form.rotate`, as is $\mathbf v'$.

Right: $\mathbf v'$ as the sum of the three terms of the vector form
\eqref{eq:rodrigues-vector}, $\mathbf v\cos\phi + (\mathbf n\times\mathbf v)\sin\phi +
\mathbf n(\mathbf n\cdot\mathbf v)(1-\cos\phi)$, drawn head to tail, with
$\mathbf n\times\mathbf v = [\mathbf n]_\times\mathbf v$ from :func:`rodrigues.cross.hat`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch
from mpl_toolkits.mplot3d import Axes3D, proj3d

from rodrigues.closed_form import rotate
from rodrigues.cross import hat
from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register

#: The drawing's inputs: a vertical unit axis, a vector, an angle of 120 degrees.
AXIS = np.array([0.0, 0.0, 1.0])
VECTOR = np.array([1.0, 0.0, 0.5])
ANGLE = 2.0 * np.pi / 3.0
#: The viewing direction of both panels (degrees).
ELEVATION, AZIMUTH = 24.0, 50.0
#: The heights the view box spans: the dashed axis is drawn through all of it.
Z_VIEW = (-0.45, 1.25)


class Arrow3D(FancyArrowPatch):
    """An arrow between two points of a 3D axes, projected when the axes is drawn."""

    def __init__(self, tail: Sequence[float], head: Sequence[float], **kwargs: Any) -> None:
        super().__init__((0.0, 0.0), (0.0, 0.0), **kwargs)
        self._points = np.array([tail, head], dtype=float)

    def do_3d_projection(self, renderer: Any = None) -> float:
        axes: Axes3D = self.axes
        xs, ys, zs = proj3d.proj_transform(*self._points.T, axes.M)
        self.set_positions((xs[0], ys[0]), (xs[1], ys[1]))
        return float(np.min(zs))


def _arrow(ax: Any, tail: Any, head: Any, colour: str, width: float = 2.4, **kw: Any) -> None:
    ax.add_artist(
        Arrow3D(
            tail,
            head,
            arrowstyle="-|>,head_length=8,head_width=3.5",
            color=colour,
            linewidth=width,
            shrinkA=0.0,
            shrinkB=0.0,
            **kw,
        )
    )


def _label(ax: Any, at: Any, text: str, size: float, colour: str) -> None:
    """``text`` at the point ``at``, in the text colour of ``colour``."""
    ax.text(*at, text, fontsize=size, color=style.text_colour(colour))


def _frame(ax: Any) -> None:
    ax.view_init(elev=ELEVATION, azim=AZIMUTH)
    ax.set_axis_off()
    ax.set_xlim(-1.0, 1.0)
    ax.set_ylim(-1.0, 1.0)
    ax.set_zlim(*Z_VIEW)
    ax.set_box_aspect((2.0, 2.0, 2.1), zoom=1.0)


@register("geometry-3d")
def geometry_3d() -> tuple[Figure, Table]:
    n, v = AXIS, VECTOR
    along = n * float(n @ v)
    across = v - along
    turned = rotate(ANGLE * n, v)
    turned_across = turned - along
    n_cross_v = hat(n) @ v
    term_cos = v * np.cos(ANGLE)
    term_sin = n_cross_v * np.sin(ANGLE)
    term_axis = n * float(n @ v) * (1.0 - np.cos(ANGLE))
    sweep = np.linspace(0.0, 2.0 * np.pi, 181)
    orbit = rotate(sweep[:, None] * n, v)
    arc = rotate(np.linspace(0.0, ANGLE, 61)[:, None] * n, 0.45 * across + along)

    zero = np.zeros(3)
    chain1 = term_cos
    chain2 = chain1 + term_sin
    chain3 = chain2 + term_axis
    vectors = {
        "n": (zero, n),
        "v": (zero, v),
        "v_parallel": (zero, along),
        "v_perp": (along, v),
        "v_rotated": (zero, turned),
        "v_perp_rotated": (along, turned),
        "v_cos_phi": (zero, chain1),
        "n_cross_v_sin_phi": (chain1, chain2),
        "n_n_dot_v_one_minus_cos_phi": (chain2, chain3),
    }
    data: dict[str, list[Any]] = {
        "vector": [],
        "tail_x": [],
        "tail_y": [],
        "tail_z": [],
        "head_x": [],
        "head_y": [],
        "head_z": [],
    }
    for name, (tail, head) in vectors.items():
        data["vector"].append(name)
        for axis_name, t, h in zip("xyz", tail, head, strict=True):
            data[f"tail_{axis_name}"].append(float(t))
            data[f"head_{axis_name}"].append(float(h))

    fig = style.blank_figure(height=3.0)
    # 3D axes fill their cell best without a layout engine.
    fig.set_layout_engine("none")
    left: Axes3D = fig.add_axes((-0.06, -0.2, 0.62, 1.25), projection="3d")
    right: Axes3D = fig.add_axes((0.44, -0.2, 0.62, 1.25), projection="3d")
    for ax in (left, right):
        _frame(ax)
        ax.plot([0, 0], [0, 0], Z_VIEW, color=style.INK, linestyle="--", linewidth=1.0)
        ax.plot(orbit[:, 0], orbit[:, 1], orbit[:, 2], color=style.INK, linewidth=0.9, alpha=0.6)
        _arrow(ax, zero, n, style.INK, width=2.0)
        _arrow(ax, zero, v, style.BLUE)
        _arrow(ax, zero, turned, style.VERMILION)
        _label(ax, v + np.array([0.0, -0.12, 0.06]), r"$\mathbf{v}$", 16, style.BLUE)
        _label(ax, turned + np.array([0.0, 0.08, 0.04]), r"$\mathbf{v}'$", 16, style.VERMILION)
    left.text(*(n + np.array([-0.05, 0.12, -0.05])), r"$\mathbf{n}$", fontsize=16)

    _arrow(left, zero, along, style.GREEN, width=2.2)
    _arrow(left, along, v, style.ORANGE, width=2.2)
    _arrow(left, along, turned, style.ORANGE, width=2.2, linestyle=(0, (3, 2)))
    # n x v = n x v_perp: v_perp turned a quarter turn in the plane P.
    _arrow(left, along, along + n_cross_v, style.SKY, width=1.8)
    _label(
        left,
        along + 0.75 * n_cross_v + np.array([0.0, 0.0, -0.22]),
        r"$\mathbf{n}\times\mathbf{v}$",
        13,
        style.SKY,
    )
    rim = orbit[int(0.62 * len(orbit))]
    left.text(*(rim + np.array([0.0, 0.0, -0.22])), "$P$", fontsize=14)
    left.plot(arc[:, 0], arc[:, 1], arc[:, 2], color=style.PURPLE, linewidth=1.8)
    mid_arc = arc[len(arc) // 2]
    # The angle and the parts of v, each in the colour of what it names.
    labels = (
        (along + 1.25 * (mid_arc - along) + [0.0, 0.0, -0.17], r"$\phi$", 16, style.PURPLE),
        (along * 0.45 + [0.1, -0.14, 0.0], r"$\mathbf{v}_\parallel$", 15, style.GREEN),
        (along + across * 0.5 + [0.0, 0.0, 0.08], r"$\mathbf{v}_\perp$", 15, style.ORANGE),
        (along + turned_across * 0.6 + [0.0, 0.0, 0.08], r"$\mathbf{v}_\perp'$", 15, style.ORANGE),
    )
    for at, text, size, colour in labels:
        _label(left, at, text, size, colour)

    _arrow(right, zero, chain1, style.GREEN, width=2.2)
    _arrow(right, chain1, chain2, style.ORANGE, width=2.2)
    _arrow(right, chain2, chain3, style.PURPLE, width=2.2)
    key = (
        (r"$\mathbf{v}\,\cos\phi$", style.GREEN),
        (r"$+\ (\mathbf{n}\times\mathbf{v})\,\sin\phi$", style.ORANGE),
        (r"$+\ \mathbf{n}\,(\mathbf{n}\cdot\mathbf{v})(1-\cos\phi)$", style.PURPLE),
        (r"$=\ \mathbf{v}'$", style.VERMILION),
    )
    for i, (text, colour) in enumerate(key):
        fig.text(
            0.985,
            0.97 - 0.085 * i,
            text,
            ha="right",
            va="top",
            fontsize=13,
            color=style.text_colour(colour),
        )
    fig.text(
        0.03,
        0.97,
        r"$\mathbf{v} = \mathbf{v}_\parallel + \mathbf{v}_\perp$",
        ha="left",
        va="top",
        fontsize=13,
    )
    fig.text(
        0.03,
        0.885,
        r"$\phi = 2\pi/3$",
        ha="left",
        va="top",
        fontsize=13,
        color=style.text_colour(style.PURPLE),
    )
    return fig, data
