r"""Figure ``euler-partial-sums``: the partial sums of $e^{i\phi}$ walk to the unit circle.

Each term $(i\phi)^k/k!$ of Euler's series is a quarter turn from the one before, so the
partial sums $E_N(\phi) = \sum_{k<N} (i\phi)^k/k!$ (:func:`rodrigues.series.euler_partial_sums`;
the page calls them $E_N$, keeping $S_N$ for the matrix partial sums) trace a polygonal spiral
that closes in on $e^{i\phi}$. The gap $|e^{i\phi} - E_N|$ left after the last step drawn is
annotated together with :func:`rodrigues.error.truncation_error`, the spectral-norm error
$\|e^{\phi[\mathbf n]_\times} - S_N\|_2$ of the matrix series with the same number of terms:
the two are the same number, \eqref{eq:truncation-error}.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from rodrigues import series
from rodrigues.error import truncation_error
from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register

#: The angle of the drawing (large enough for the spiral to be seen, in radians).
ANGLE = 2.0
#: The number of terms of the last partial sum drawn.
TERMS = 5
#: Partial sums drawn faintly after the last one, to show where the walk goes on.
MORE = 10


@register("euler-partial-sums")
def euler_partial_sums() -> tuple[Figure, Table]:
    sums = series.euler_partial_sums(ANGLE, TERMS + MORE)
    target = complex(np.exp(1j * ANGLE))
    terms = np.arange(TERMS + MORE + 1)
    gaps = np.abs(target - sums)
    matrix_error = np.array(
        [float(truncation_error(ANGLE, int(n), norm="spectral")) for n in terms]
    )
    data = {
        "phi": np.full(terms.shape, ANGLE),
        "terms": terms,
        "re_E_N": sums.real,
        "im_E_N": sums.imag,
        "abs_exp_i_phi_minus_E_N": gaps,
        "matrix_truncation_error_spectral": matrix_error,
    }

    fig, (ax, side) = style.new_figure(1, 2, height=4.6, width_ratios=(1.75, 1.0))
    side.set_axis_off()
    ax.set_aspect("equal")
    circle = np.exp(1j * np.linspace(0.0, 2.0 * np.pi, 361))
    ax.plot(circle.real, circle.imag, color=style.INK, linewidth=1.2, alpha=0.6)
    ax.axhline(0.0, color=style.INK, linewidth=0.8, alpha=0.5)
    ax.axvline(0.0, color=style.INK, linewidth=0.8, alpha=0.5)
    ax.grid(False)

    main, rest = sums[: TERMS + 1], sums[TERMS:]
    ax.plot(rest.real, rest.imag, color=style.BLUE, linewidth=1.0, alpha=0.5)
    ax.plot(main.real, main.imag, color=style.BLUE, marker="o", markersize=6)
    for n in range(1, TERMS + 1):
        z = main[n]
        # Put each label beyond its vertex, away from the point the spiral closes in on.
        away = z - target
        offset = 0.2 * away / abs(away)
        ax.annotate(
            f"$E_{{{n}}}$",
            (z.real, z.imag),
            xytext=(z.real + offset.real, z.imag + offset.imag),
            ha="center",
            va="center",
            fontsize=13,
            color=style.INK,  # text in the ink: 7:1 on its page in either palette
        )

    # E_0 = 0, the empty sum: below the first step, right of the imaginary axis.
    ax.annotate(
        "$E_0 = 0$",
        (0.0, 0.0),
        xytext=(0.05, -0.17),
        ha="left",
        va="center",
        fontsize=13,
        color=style.INK,
    )
    ax.plot(
        [target.real], [target.imag], marker="*", markersize=11, color=style.VERMILION, zorder=1
    )
    ax.annotate(
        r"$e^{i\phi}$",
        (target.real, target.imag),
        xytext=(target.real - 0.38, target.imag - 0.05),
        ha="center",
        va="center",
        fontsize=15,
        color=style.text_colour(style.VERMILION),
    )
    last = main[TERMS]
    ax.annotate(
        "",
        xy=(target.real, target.imag),
        xytext=(last.real, last.imag),
        arrowprops={
            "arrowstyle": "|-|,widthA=0.35,widthB=0.35",
            "color": style.VERMILION,
            "linewidth": 2.6,
            "shrinkA": 0,
            "shrinkB": 0,
        },
    )
    gap = matrix_error[TERMS]
    side.text(
        0.0,
        0.5,
        (
            f"after $N = {TERMS}$ terms:\n"
            rf"$|e^{{i\phi}} - E_{{{TERMS}}}| = {gaps[TERMS]:.4f}$" + "\n"
            rf"$\|e^{{\phi[\mathbf{{n}}]_\times}} - S_{{{TERMS}}}\|_2 = {gap:.4f}$"
        ),
        ha="left",
        va="center",
        fontsize=13,
        linespacing=1.8,
        transform=side.transAxes,
        color=style.text_colour(style.VERMILION),
    )
    side.text(
        0.0,
        0.9,
        rf"$\phi = {ANGLE:g}$",
        ha="left",
        va="top",
        fontsize=15,
        transform=side.transAxes,
    )
    ax.set_xlim(-1.45, 1.45)
    ax.set_ylim(-1.3, 2.35)
    ax.set_xlabel(r"$\mathrm{Re}$")
    ax.set_ylabel(r"$\mathrm{Im}$")
    return fig, data
