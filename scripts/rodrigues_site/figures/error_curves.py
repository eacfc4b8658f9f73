r"""The drawing shared by the figures of the series' error (``error-vs-angle``,
``truncation-vs-terms``), and the columns of their tables.

Each curve is drawn three ways in one colour: the exact truncation error (solid), its first
neglected term $\phi^N/N!$ (dashed, thinner) and the error of the series summed in float64
(hollow markers); one legend above the axes names the three ways in the ink.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from rodrigues_site.figures import style
from rodrigues_site.figures.measure import FLOOR

__all__ = ["BOUND_LINE", "ERROR_COLUMNS", "draw", "legend_of_kinds", "record", "table"]

#: How the bound $\phi^N/N!$ is drawn: dashed and thinner than the exact error.
BOUND_LINE: dict[str, Any] = {"linestyle": (0, (4, 2.5)), "linewidth": 1.4}


#: The columns of the table of every error figure, after the two that say where a point is.
ERROR_COLUMNS = ("truncation_error_spectral", "lagrange_bound", "float64_summed_error_spectral")


def table(*coordinates: str) -> dict[str, list[float]]:
    """The empty table of an error figure: its ``coordinates`` columns, then ERROR_COLUMNS."""
    return {name: [] for name in (*coordinates, *ERROR_COLUMNS)}


def record(
    data: dict[str, list[float]], coordinates: dict[str, list[float]], errors: tuple[Any, ...]
) -> None:
    """Append one curve to the table: where its points are, and its exact error, bound and
    float64 errors (arrays, in the order of ERROR_COLUMNS)."""
    for name, values in coordinates.items():
        data[name] += values
    for name, array in zip(ERROR_COLUMNS, errors, strict=True):
        data[name] += array.tolist()


def draw(
    plot: Callable[..., Any],
    curve: tuple[Any, Any, Any],
    measured: tuple[Any, Any],
    colour: str,
    label: str,
) -> None:
    """One curve, drawn by ``plot``: ``curve`` is x, the exact error and the bound there,
    ``measured`` the x and the errors of the float64 sums (a zero drawn at the floor)."""
    x, exact, bound = curve
    plot(x, exact, color=colour, label=label)
    plot(x, bound, color=colour, **BOUND_LINE)
    at, errors = measured
    style.points(plot, at, np.maximum(errors, FLOOR), colour, hollow=1.2)


def legend_of_kinds(fig: Figure, bound_label: str) -> None:
    """The legend of the three ways a curve is drawn, above the axes."""
    kinds = [
        Line2D([], [], color=style.INK, label="exact error"),
        Line2D([], [], color=style.INK, **BOUND_LINE, label=bound_label),
        Line2D(
            [],
            [],
            color=style.INK,
            linestyle="none",
            marker="o",
            markerfacecolor="none",
            label="float64 sum",
        ),
    ]
    fig.legend(handles=kinds, loc="outside upper center", ncols=3)
