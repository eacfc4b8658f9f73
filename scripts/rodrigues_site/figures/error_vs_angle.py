r"""Figure ``error-vs-angle``: for a fixed number of terms, the error grows like $\phi^N/N!$.

Log-log, for $N = 2, 4, 8, 16, 32$: the exact truncation error
(:func:`rodrigues.error.truncation_error`, solid) is a straight line of slope $N$ for small
$\phi$, where it equals its first neglected term $\phi^N/N!$ (:func:`rodrigues.error.lagrange_bound`,
dashed); the error of the series summed in float64 (markers, measured against
:func:`rodrigues.reference.exp_reference`) follows it until it meets the rounding floor
near $\varepsilon$, and rises with it at large $\phi$, where $N$ terms are far too few.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from rodrigues.error import lagrange_bound, truncation_error
from rodrigues_site.figures import error_curves, style
from rodrigues_site.figures.measure import AXIS, summed_error
from rodrigues_site.figures.registry import Table, register

#: The numbers of terms, one curve each.
TERMS = (2, 4, 8, 16, 32)
#: Angles of the curves; the float64 sums are measured at every sixth one.
ANGLES = np.logspace(-3.0, 2.0, 151)
MEASURED = slice(None, None, 6)


@register("error-vs-angle")
def error_vs_angle() -> tuple[Figure, Table]:
    data = error_curves.table("terms", "phi")
    fig, ax = style.new_figure(height=4.6)
    # The float64 sums, all numbers of terms at each measured angle: one high-precision
    # reference per angle (rows: angles, columns: TERMS).
    sums = np.array([summed_error(phi * AXIS, TERMS) for phi in ANGLES[MEASURED]])
    for i, n in enumerate(TERMS):
        colour = style.cycle(i)
        exact = np.asarray(truncation_error(ANGLES, n), dtype=float)
        bound = np.asarray(lagrange_bound(ANGLES, n), dtype=float)
        measured = np.full(ANGLES.shape, np.nan)
        measured[MEASURED] = sums[:, i]
        curve, measured_at = (ANGLES, exact, bound), (ANGLES[MEASURED], measured[MEASURED])
        error_curves.draw(ax.loglog, curve, measured_at, colour, f"$N = {n}$")
        where = {"terms": [n] * len(ANGLES), "phi": ANGLES.tolist()}
        error_curves.record(data, where, (exact, bound, measured))
    eps = float(np.finfo(np.float64).eps)
    ax.axhline(eps, color=style.INK, linestyle=":", linewidth=1.2)
    ax.text(ANGLES[0] * 1.2, eps * 2.0, r"$\varepsilon$", ha="left", va="bottom", fontsize=13)
    ax.set_ylim(1e-20, 1e6)
    ax.set_xlim(ANGLES[0], ANGLES[-1])
    ax.set_xlabel(r"angle $\phi$")
    ax.set_ylabel(r"$\|e^{\phi[\mathbf{n}]_\times} - S_N\|_2$")
    ax.legend(loc="upper left")
    error_curves.legend_of_kinds(fig, r"$\phi^N/N!$")
    return fig, data
