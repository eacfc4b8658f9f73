r"""Figure ``truncation-vs-terms``: the truncation error falls factorially with the terms kept.

For six angles, the exact truncation error $\|e^{\phi[\mathbf n]_\times} - S_N\|_2$ of the
series with $N$ terms (:func:`rodrigues.error.truncation_error`, solid), the Lagrange bound
$\phi^N/N!$ (:func:`rodrigues.error.lagrange_bound`, dashed), and, as markers, the error of
the series actually summed in float64 (:func:`rodrigues.series.expm_series` of
:func:`rodrigues.cross.hat`) measured against the 40-digit exponential of
:func:`rodrigues.reference.exp_reference`: it follows the truncation error down to the
rounding floor and stays there however many more terms are added.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from rodrigues.error import lagrange_bound, truncation_error
from rodrigues_site.figures import error_curves, style
from rodrigues_site.figures.measure import AXIS, summed_error
from rodrigues_site.figures.registry import Table, register

#: One curve per angle (radians).
ANGLES = (0.1, 1.0, np.pi / 2, np.pi, 2 * np.pi, 10.0)
ANGLE_LABELS = ("0.1", "1", r"\pi/2", r"\pi", r"2\pi", "10")
#: The numbers of terms on the horizontal axis.
TERMS = np.arange(1, 51)


@register("truncation-vs-terms")
def truncation_vs_terms() -> tuple[Figure, Table]:
    data = error_curves.table("phi", "terms")
    fig, ax = style.new_figure(height=4.6)
    angles = np.array(ANGLES)
    # One call per quantity for all six angles (every function broadcasts over phi): the
    # exact error for every N at once, the bound once per N (rows: angles).
    every = np.asarray(truncation_error(angles, int(TERMS[-1]), every=True))
    bounds = np.stack([np.asarray(lagrange_bound(angles, int(n))) for n in TERMS], 1)
    for i, (phi, label) in enumerate(zip(ANGLES, ANGLE_LABELS, strict=True)):
        colour = style.cycle(i)
        exact = every[i, TERMS].astype(float)
        bound = bounds[i].astype(float)
        measured = summed_error(phi * AXIS, TERMS)
        curve, measured_at = (TERMS, exact, bound), (TERMS[::2], measured[::2])
        error_curves.draw(ax.semilogy, curve, measured_at, colour, rf"$\phi = {label}$")
        where = {"phi": [float(phi)] * len(TERMS), "terms": TERMS.tolist()}
        error_curves.record(data, where, (exact, bound, measured))
    eps = float(np.finfo(np.float64).eps)
    ax.axhline(eps, color=style.INK, linestyle=":", linewidth=1.2)
    ax.text(2.0, eps * 2.0, r"$\varepsilon$", ha="left", va="bottom", fontsize=13)
    ax.set_ylim(1e-20, 1e5)
    ax.set_xlim(0, TERMS[-1] + 1)
    ax.set_xlabel(r"number of terms $N$")
    ax.set_ylabel(r"$\|e^{\phi[\mathbf{n}]_\times} - S_N\|_2$")
    ax.legend(loc="upper right", ncols=2)
    error_curves.legend_of_kinds(fig, r"bound $\phi^N/N!$")
    return fig, data
