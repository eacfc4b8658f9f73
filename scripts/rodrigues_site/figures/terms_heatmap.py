r"""Figure ``terms-heatmap``: how many terms each angle needs.

The colour is $\log_{10}$ of the exact truncation error $\|e^{\phi[\mathbf n]_\times} -
S_N\|_2$ (:func:`rodrigues.error.truncation_error`) over the number of terms $N$
(horizontal) and the angle $\phi$ (vertical). The white staircase is :func:`rodrigues.error.terms_needed` with the tolerance
$\varepsilon = 2^{-52}$: the fewest terms whose truncation error is below float64's
resolution, \eqref{eq:terms-needed}; the thinner one is the same for $10^{-8}$. Right of the
staircase more terms change nothing in float64; left of it the series is not yet converged.
The staircase rises like $N \approx e\phi$: its slope in this picture is about $1/e$.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from rodrigues.error import terms_needed, truncation_error
from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register

#: The grid: angles from 0.25 to 40 radians in steps of 0.25, 1 to 150 terms.
ANGLES = np.linspace(0.0, 40.0, 161)[1:]
TERMS = np.arange(1, 151)  # phi = 40 needs 138 terms for float64 accuracy
#: The colour scale (log10 of the error) is clipped to this range.
LOW, HIGH = -20.0, 15.0
#: Tolerances whose terms_needed staircases are drawn (the first is float64's epsilon).
TOLERANCES = (float(np.finfo(np.float64).eps), 1e-8)


@register("terms-heatmap")
def terms_heatmap() -> tuple[Figure, Table]:
    every = truncation_error(ANGLES, int(TERMS[-1]), every=True)
    error = np.asarray(every, dtype=float)[:, TERMS]  # rows: angles, columns: terms
    with np.errstate(divide="ignore"):
        log_error = np.log10(error)
    needed = {tol: np.asarray(terms_needed(ANGLES, tol), dtype=int) for tol in TOLERANCES}

    fig, ax = style.new_figure(height=4.6)
    # One image pixel per grid point (an embedded PNG is far smaller than 20 000 SVG cells).
    half = (ANGLES[1] - ANGLES[0]) / 2.0
    image = ax.imshow(
        np.clip(log_error, LOW, HIGH),
        origin="lower",
        aspect="auto",
        interpolation="nearest",
        extent=(TERMS[0] - 0.5, TERMS[-1] + 0.5, ANGLES[0] - half, ANGLES[-1] + half),
        cmap="cividis",
        vmin=LOW,
        vmax=HIGH,
    )
    ax.grid(False)
    for tol, width in zip(TOLERANCES, (2.4, 1.3), strict=True):
        ax.step(needed[tol], ANGLES, where="mid", color="white", linewidth=width)
    eps_needed = needed[TOLERANCES[0]]
    middle = len(ANGLES) // 2
    ax.annotate(
        r"$N$ needed for $\varepsilon$",
        (float(eps_needed[middle]), ANGLES[middle]),
        xytext=(float(eps_needed[middle]) + 12.0, ANGLES[middle] - 12.0),
        color="white",
        fontsize=12,
        arrowprops={"arrowstyle": "-", "color": "white", "linewidth": 1.0},
    )
    late = 3 * len(ANGLES) // 4
    thin = float(needed[TOLERANCES[1]][late])
    ax.annotate(
        r"for $10^{-8}$",
        (thin, ANGLES[late]),
        xytext=(thin - 30.0, ANGLES[late] + 3.0),
        color="black",
        fontsize=12,
        ha="right",
        arrowprops={"arrowstyle": "-", "color": "black", "linewidth": 1.0},
    )
    bar = fig.colorbar(image, ax=ax, pad=0.02)
    bar.set_label(r"$\log_{10}\|e^{\phi[\mathbf{n}]_\times} - S_N\|_2$")
    bar.outline.set_edgecolor(style.INK)
    ax.set_xlabel(r"number of terms $N$")
    ax.set_ylabel(r"angle $\phi$")
    ax.set_ylim(0.0, ANGLES[-1])
    ax.set_xlim(TERMS[0] - 0.5, TERMS[-1] + 0.5)

    n_col, phi_col = np.meshgrid(TERMS, ANGLES)
    data = {
        "phi": phi_col.ravel(),
        "terms": n_col.ravel(),
        "truncation_error_spectral": error.ravel(),
        "terms_needed_eps": np.broadcast_to(eps_needed[:, None], phi_col.shape).ravel(),
        "terms_needed_1e-8": np.broadcast_to(
            needed[TOLERANCES[1]][:, None], phi_col.shape
        ).ravel(),
    }
    return fig, data
