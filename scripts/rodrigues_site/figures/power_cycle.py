r"""Figure ``power-cycle``: the powers of $[\mathbf n]_\times$ go round a cycle of four.

Each multiplication by $[\mathbf n]_\times$ moves one step round the cycle
$[\mathbf n]_\times \to [\mathbf n]_\times^2 \to -[\mathbf n]_\times \to -[\mathbf n]_\times^2
\to [\mathbf n]_\times$. Where each power $k$ lands comes from
:func:`rodrigues.cross.power_coefficients` ($[\mathbf n]_\times^k = a\,[\mathbf n]_\times +
b\,[\mathbf n]_\times^2$); the data table also checks every coefficient pair against the
matrix power itself, computed with :func:`rodrigues.cross.hat` and repeated products.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from rodrigues.cross import hat, power_coefficients
from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register

#: The axis used to check the coefficients numerically (any unit vector would do).
AXIS = np.array([2.0, 3.0, 6.0]) / 7.0
#: The powers tabulated and placed on the cycle.
POWERS = range(1, 13)
#: Powers listed beside each node of the drawing.
SHOWN = 3

N = r"[\mathbf{n}]_\times"


def _expression(a: int, b: int) -> str:
    """The matrix $a[\\mathbf n]_\times + b[\\mathbf n]_\times^2$ as mathtext (one of a, b is 0)."""
    parts: list[str] = []
    for coefficient, matrix in ((a, N), (b, N + "^2")):
        if coefficient == 0:
            continue
        sign = "-" if coefficient < 0 else ("+" if parts else "")
        size = "" if abs(coefficient) == 1 else str(abs(coefficient))
        parts.append(f"{sign}{size}{matrix}")
    return "$" + " ".join(parts) + "$" if parts else "$0$"


@register("power-cycle")
def power_cycle() -> tuple[Figure, Table]:
    K = hat(AXIS)
    rows: dict[str, list[Any]] = {
        "k": [],
        "a": [],
        "b": [],
        "position": [],
        "max_abs_residual": [],
    }
    power = np.eye(3)
    for k in POWERS:
        power = power @ K
        a, b = power_coefficients(k)
        residual = np.abs(power - (a * K + b * (K @ K))).max()
        rows["k"].append(k)
        rows["a"].append(a)
        rows["b"].append(b)
        rows["position"].append(_expression(a, b).strip("$"))
        rows["max_abs_residual"].append(float(residual))

    # The period of the cycle, read off the library's coefficients (the drawing has 4 places).
    pairs = list(zip(rows["a"], rows["b"], strict=True))
    period = next(
        p
        for p in range(1, len(pairs))
        if all(pairs[i] == pairs[i + p] for i in range(len(pairs) - p))
    )
    if period != 4:
        msg = f"power_coefficients must have period 4 for this drawing; found {period}"
        raise ValueError(msg)

    fig, ax = style.new_figure(height=4.6)
    ax.set_axis_off()
    ax.set_aspect("equal")
    ax.set_xlim(-3.3, 3.3)
    ax.set_ylim(-2.05, 2.05)

    # The four places of the cycle, clockwise from the top, in the order k = 1, 2, 3, 4.
    radius_x, radius_y = 1.75, 1.3
    places = [(0.0, radius_y), (radius_x, 0.0), (0.0, -radius_y), (-radius_x, 0.0)]
    colours = [style.BLUE, style.ORANGE, style.BLUE, style.ORANGE]
    first = list(POWERS)[:4]
    for (x, y), k, colour in zip(places, first, colours, strict=True):
        a, b = rows["a"][k - 1], rows["b"][k - 1]
        box = FancyBboxPatch(
            (x - 0.62, y - 0.3),
            1.24,
            0.6,
            boxstyle="round,pad=0.06,rounding_size=0.18",
            facecolor="none",
            edgecolor=colour,
            linewidth=2.2,
        )
        ax.add_patch(box)
        ax.text(x, y, _expression(int(a), int(b)), ha="center", va="center", fontsize=17)
        same = [str(j) for j in POWERS if rows["position"][j - 1] == rows["position"][k - 1]]
        listed = r"$k = " + ", ".join(same[:SHOWN]) + r", \dots$"
        dy = 0.52 if y >= 0 else -0.52
        if y == 0:
            ax.text(x, y - 0.55, listed, ha="center", va="top", fontsize=12)
        else:
            ax.text(x, y + dy, listed, ha="center", va="bottom" if dy > 0 else "top", fontsize=12)

    # Arrows: each step multiplies by [n]x once more.
    for i in range(4):
        (x0, y0), (x1, y1) = places[i], places[(i + 1) % 4]
        arrow = FancyArrowPatch(
            (x0 + 0.55 * np.sign(x1 - x0), y0 + 0.38 * np.sign(y1 - y0)),
            (x1 - 0.7 * np.sign(x1 - x0), y1 - 0.36 * np.sign(y1 - y0)),
            connectionstyle="arc3,rad=-0.28",
            arrowstyle="-|>,head_length=7,head_width=4",
            color=style.INK,
            linewidth=1.6,
            mutation_scale=1.6,
        )
        ax.add_patch(arrow)
    # The identity, k = 0, enters the cycle and is never reached again.
    ix, iy = -2.75, radius_y
    ax.add_patch(
        FancyBboxPatch(
            (ix - 0.3, iy - 0.3),
            0.6,
            0.6,
            boxstyle="round,pad=0.06,rounding_size=0.18",
            facecolor="none",
            edgecolor=style.GREEN,
            linewidth=2.2,
        )
    )
    ax.text(ix, iy, "$I$", ha="center", va="center", fontsize=17)
    ax.text(ix, iy + 0.52, "$k = 0$", ha="center", va="bottom", fontsize=12)
    ax.add_patch(
        FancyArrowPatch(
            (ix + 0.4, iy),
            (-0.72, iy),
            arrowstyle="-|>,head_length=7,head_width=4",
            color=style.INK,
            linewidth=1.6,
            mutation_scale=1.6,
        )
    )
    mid = r"$\times\,[\mathbf{n}]_\times$"
    ax.text(0.0, 0.0, mid, ha="center", va="center", fontsize=15, color=style.INK)
    ax.text(
        0.0,
        -0.36,
        "one step per power",
        ha="center",
        va="center",
        fontsize=11.5,
        color=style.INK,
    )
    ax.text(
        3.25,
        1.95,
        r"$[\mathbf{n}]_\times^k = a\,[\mathbf{n}]_\times + b\,[\mathbf{n}]_\times^2\;(k \geq 1)$",
        ha="right",
        va="top",
        fontsize=13,
    )
    ax.text(
        -3.25,
        -1.95,
        rf"$[\mathbf{{n}}]_\times^{{k+{period}}} = [\mathbf{{n}}]_\times^{{k}}\;(k \geq 1)$",
        ha="left",
        va="bottom",
        fontsize=13,
    )
    return fig, rows
