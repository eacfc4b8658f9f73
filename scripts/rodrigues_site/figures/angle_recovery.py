r"""Figure ``angle-recovery``: recovering $\phi$ from $R$ by $\arccos$ loses half the digits near 0 and $\pi$.

The rotation $R$ = :func:`rodrigues.closed_form.exp` of $\phi\mathbf n$ is computed in float64
for angles near 0 (left, $\phi$ from $10^{-10}$ to 1) and near $\pi$ (right,
$\pi - \phi$ from $10^{-10}$ to 1), and its angle is recovered two ways: the textbook
$\arccos((\operatorname{tr} R - 1)/2)$ with numpy, and the $\operatorname{atan2}$ form that
:func:`rodrigues.inverse.log` uses \eqref{eq:log-angle}. The error is relative to the
angle of that same float64 matrix computed at 40 digits by
:func:`rodrigues.reference.log_reference`. The slope of $\arccos$ is infinite at $\pm 1$,
so the rounding of the trace (about $\varepsilon$) becomes an angle error of about
$\sqrt{\varepsilon}$; $\operatorname{atan2}$ of the sine (from the skew part) and the
cosine (from the trace) has no such point.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from rodrigues.closed_form import exp
from rodrigues.cross import axis_angle
from rodrigues.inverse import log
from rodrigues_site.figures import style
from rodrigues_site.figures.measure import AXIS, FLOOR, reference_angles, relative_errors
from rodrigues_site.figures.registry import Table, register

#: Distances from the two delicate angles: 0 (left panel) and pi (right panel).
DISTANCES = np.logspace(-10.0, 0.0, 41)


def _recover(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[Any]]:
    R = exp(angles[:, None] * AXIS)
    trace = np.trace(R, axis1=-2, axis2=-1)
    # The textbook formula, clipped because rounding can push the cosine just past +-1.
    by_arccos = np.arccos(np.clip((trace - 1.0) / 2.0, -1.0, 1.0))
    by_log = axis_angle(log(R))[1]
    reference = reference_angles(R)
    return by_arccos, np.asarray(by_log), reference


@register("angle-recovery")
def angle_recovery() -> tuple[Figure, Table]:
    data: dict[str, list[object]] = {
        "near": [],
        "distance": [],
        "phi": [],
        "reference_angle": [],
        "arccos_angle": [],
        "log_angle": [],
        "arccos_relative_error": [],
        "log_relative_error": [],
    }
    fig, axes = style.new_figure(1, 2, height=4.0, sharey=True)
    for ax, near in zip(axes, ("0", "pi"), strict=True):
        angles = DISTANCES.copy() if near == "0" else np.pi - DISTANCES
        by_arccos, by_log, reference = _recover(angles)
        arccos_error = relative_errors(by_arccos, reference)
        log_error = relative_errors(by_log, reference)
        by_trace = np.maximum(arccos_error, FLOOR)
        label = r"$\arccos((\mathrm{tr}\,R - 1)/2)$"
        style.points(ax.loglog, DISTANCES, by_trace, style.VERMILION, size=4, label=label)
        by_atan2 = np.maximum(log_error, FLOOR)
        label = "rodrigues.log (atan2)"
        style.points(ax.loglog, DISTANCES, by_atan2, style.BLUE, marker="s", size=3.5, label=label)
        eps = float(np.finfo(np.float64).eps)
        ax.axhline(eps, color=style.INK, linestyle=":", linewidth=1.2)
        ax.set_xlabel(r"$\phi$" if near == "0" else r"$\pi - \phi$")
        ax.set_title(r"near $\phi = 0$" if near == "0" else r"near $\phi = \pi$", fontsize=13)
        data["near"] += [near] * len(angles)
        data["distance"] += DISTANCES.tolist()
        data["phi"] += angles.tolist()
        data["reference_angle"] += [float(r) for r in reference]
        data["arccos_angle"] += by_arccos.tolist()
        data["log_angle"] += by_log.tolist()
        data["arccos_relative_error"] += arccos_error.tolist()
        data["log_relative_error"] += log_error.tolist()
    axes[0].set_ylabel(r"$|\hat\phi - \phi|\,/\,\phi$")
    axes[0].text(
        1.5e-10, 2.0 * float(np.finfo(np.float64).eps), r"$\varepsilon$", fontsize=13, va="bottom"
    )
    axes[0].set_ylim(1e-18, 10.0)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig, data
