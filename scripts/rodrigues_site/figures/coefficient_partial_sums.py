r"""Figure ``coefficient-partial-sums``: $s_N(\phi) \to \sin\phi$ and $c_N(\phi) \to 1 - \cos\phi$.

The two coefficients of the regrouped series \eqref{eq:regrouped}, $s_N$
(:func:`rodrigues.series.sin_series`, the odd powers $k < N$) and $c_N$
(:func:`rodrigues.series.one_minus_cos_series`, the even powers $2 \le k < N$), against the
angle, for several numbers of terms $N$, with their limits $\sin\phi$ and $1 - \cos\phi$
dashed. Each partial sum is a polynomial: it follows its limit up to an angle that grows
with $N$, then leaves for $\pm\infty$.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from rodrigues.series import one_minus_cos_series, sin_series
from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register

#: The numbers of terms, one curve each, and the angles.
TERMS = (4, 8, 12, 16, 20)
ANGLES = np.linspace(0.0, 3.0 * np.pi, 301)
#: The vertical range shown (the polynomials leave it, as they must).
LIMITS = ((-2.2, 2.2), (-1.2, 3.2))


@register("coefficient-partial-sums")
def coefficient_partial_sums() -> tuple[Figure, Table]:
    limit_s, limit_c = np.sin(ANGLES), 1.0 - np.cos(ANGLES)
    data: dict[str, list[float]] = {
        "terms": [],
        "phi": [],
        "s_N": [],
        "c_N": [],
        "sin_phi": [],
        "one_minus_cos_phi": [],
    }
    fig, (left, right) = style.new_figure(1, 2, height=4.0, sharex=True)
    for ax, limit in ((left, limit_s), (right, limit_c)):
        ax.plot(ANGLES, limit, color=style.INK, linestyle=(0, (4, 2.5)), linewidth=2.6)
    for i, n in enumerate(TERMS):
        s = np.asarray(sin_series(ANGLES, n), dtype=float)
        c = np.asarray(one_minus_cos_series(ANGLES, n), dtype=float)
        colour = style.cycle(i)
        left.plot(ANGLES, s, color=colour, label=f"$N = {n}$")
        right.plot(ANGLES, c, color=colour)
        data["terms"] += [n] * len(ANGLES)
        data["phi"] += ANGLES.tolist()
        data["s_N"] += s.tolist()
        data["c_N"] += c.tolist()
        data["sin_phi"] += limit_s.tolist()
        data["one_minus_cos_phi"] += limit_c.tolist()
    left.set_ylabel(r"$s_N(\phi)$")
    right.set_ylabel(r"$c_N(\phi)$")
    left.set_title(r"$s_N(\phi) \to \sin\phi$ (dashed)")
    right.set_title(r"$c_N(\phi) \to 1 - \cos\phi$ (dashed)")
    ticks = np.pi * np.arange(0, 4)
    for ax, (low, high) in zip((left, right), LIMITS, strict=True):
        ax.set_xlabel(r"angle $\phi$")
        ax.set_xticks(ticks, ["$0$", r"$\pi$", r"$2\pi$", r"$3\pi$"])
        ax.set_xlim(ANGLES[0], ANGLES[-1])
        ax.set_ylim(low, high)
    fig.legend(loc="outside lower center", ncols=len(TERMS))
    return fig, data
