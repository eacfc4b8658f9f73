"""The registry of figures: one name (the file name under ``figures/`` on the site), one function.

A figure function takes no argument (it imports the library like any other code) and returns
``(figure, data)``: a matplotlib :class:`~matplotlib.figure.Figure` and the table it plots, as
a mapping from column name to a sequence of values, every column of the same length. The
builder writes the table as CSV next to the SVG, so a reader can reuse the numbers behind
each figure.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from matplotlib.figure import Figure
from numpy.typing import NDArray

__all__ = ["FIGURES", "FigureFunction", "Table", "register"]

#: The data behind a figure: column name -> values (numbers or strings), equal lengths.
Table = Mapping[str, Sequence[Any] | NDArray[Any]]
FigureFunction = Callable[[], tuple[Figure, Table]]

#: Every figure of the site, by name (in the order their modules are imported).
FIGURES: dict[str, FigureFunction] = {}


def register(name: str) -> Callable[[FigureFunction], FigureFunction]:
    """Record ``function`` as the figure called ``name`` (a file name without extension).

    A second figure of the same name is refused (a ``ValueError`` naming both functions):
    the name is the figure's file on the site, so two figures would overwrite each other.
    """

    def decorate(function: FigureFunction) -> FigureFunction:
        if name in FIGURES:
            first = FIGURES[name]
            msg = (
                f"figure name {name!r} must be registered once; it is already registered by "
                f"{first.__module__}.{first.__qualname__}, and "
                f"{function.__module__}.{function.__qualname__} registers it again"
            )
            raise ValueError(msg)
        FIGURES[name] = function
        return function

    return decorate
