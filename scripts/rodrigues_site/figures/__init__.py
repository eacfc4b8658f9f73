r"""The figures of the rodrigues site, computed by the library.

Build them all (two SVGs, one per palette's ink, and a CSV per figure) into a directory::

    uv run python -m rodrigues_site.figures --out DIR

``--only NAME`` (repeatable) builds some of them, ``--previews`` also writes PNG previews of
each figure on the light and the dark page background (``NAME-light.png``, ``NAME-dark.png``)
for looking at them. Run it from the repository root. The MkDocs hook
``scripts/rodrigues_site/hooks/figures.py`` runs the same command during ``mkdocs build``/``serve`` and puts
the result on the site under ``figures/``.

Every figure is one function ``() -> (Figure, data)`` in a module of this package named after
it (figure ``power-cycle`` in ``power_cycle.py``), registered by the decorator
``@register("power-cycle")``: importing this package imports every module in it, and that is
the whole list. Its name is also listed in ``labels.yml`` with the page that shows it. A
figure computes everything it shows with the library; the only numbers typed in a figure
module are its inputs (the angles, the axis, the numbers of terms plotted).
"""

from __future__ import annotations

import importlib
import pkgutil

from rodrigues_site.figures.registry import FIGURES, FigureFunction, Table, register

__all__ = ["FIGURES", "FigureFunction", "Table", "register"]

# Registration is the list: every module of the package is imported, and the figure modules
# among them register their figures (the others are the style and the shared helpers).
for _module in pkgutil.iter_modules(__path__):
    if not _module.name.startswith("_"):
        importlib.import_module(f"{__name__}.{_module.name}")
