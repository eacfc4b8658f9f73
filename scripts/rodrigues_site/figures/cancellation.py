r"""Figure ``cancellation``: $1 - \cos\phi$ loses its digits for small $\phi$; $2\sin^2(\phi/2)$ keeps them.

Both formulas are evaluated the way a program would, in float64 with numpy, for $\phi$ from
$10^{-10}$ to $1$, and compared with $1 - \cos\phi$ of the same float64 $\phi$ computed by
mpmath at 40 significant digits (the reference is data, not a formula under test). The
subtraction $1 - \cos\phi$ cancels: $\cos\phi$, just below 1, is rounded to within
$\varepsilon/4$, which is a relative error of up to $\varepsilon/(2\phi^2)$ in the small
difference $\phi^2/2$, and below $\phi \approx 10^{-8}$ the computed $\cos\phi$ is exactly 1, so the result is 0
(relative error 1). The half-angle form \eqref{eq:half-angle} has no subtraction and stays
within a few $\varepsilon$.
"""

from __future__ import annotations

import mpmath
import numpy as np
from matplotlib.figure import Figure

from rodrigues_site.figures import style
from rodrigues_site.figures.measure import relative_errors
from rodrigues_site.figures.registry import Table, register

#: The angles: 301 points, log-spaced from 1e-10 to 1.
ANGLES = np.logspace(-10.0, 0.0, 301)
#: Digits of the reference.
DIGITS = 40


@register("cancellation")
def cancellation() -> tuple[Figure, Table]:
    eps = float(np.finfo(np.float64).eps)
    naive = 1.0 - np.cos(ANGLES)
    half_angle = 2.0 * np.sin(ANGLES / 2.0) ** 2
    with mpmath.workdps(DIGITS):
        reference = [2 * mpmath.sin(mpmath.mpf(float(phi)) / 2) ** 2 for phi in ANGLES]
        naive_error = relative_errors(naive, reference)
        half_angle_error = relative_errors(half_angle, reference)
        reference_float = np.array([float(r) for r in reference])
    data = {
        "phi": ANGLES,
        "one_minus_cos_reference": reference_float,
        "one_minus_cos_float64": naive,
        "two_sin_squared_half_float64": half_angle,
        "relative_error_one_minus_cos": naive_error,
        "relative_error_two_sin_squared_half": half_angle_error,
    }

    fig, ax = style.new_figure()
    style.points(
        ax.loglog, ANGLES, naive_error, style.VERMILION, size=3.5, label=r"$1 - \cos\phi$"
    )
    # Errors of exactly zero (a correctly rounded result equal to the reference) cannot sit
    # on a log axis; they do not occur here since the reference is not a float64 number.
    label = r"$2\sin^2(\phi/2)$"
    style.points(
        ax.loglog, ANGLES, half_angle_error, style.BLUE, marker="s", size=3.5, label=label
    )
    guide = eps / (2 * ANGLES**2)
    shown = guide <= 2.0
    ax.loglog(
        ANGLES[shown],
        guide[shown],
        linestyle="--",
        linewidth=1.4,
        color=style.INK,
        label=r"$\varepsilon/(2\phi^2)$",
    )
    ax.axhline(eps, linestyle=":", linewidth=1.4, color=style.INK)
    ax.text(1.5e-10, eps * 1.8, r"$\varepsilon = 2^{-52}$", fontsize=12, va="bottom")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel("relative error in float64")
    ax.set_ylim(1e-19, 10.0)
    ax.set_xlim(ANGLES[0] / 1.5, ANGLES[-1] * 1.5)
    ax.legend(loc="upper right")
    return fig, data
