r"""Figure ``float64-hump``: summing the series in float64 loses what its largest term carries.

For $\phi$ up to 40, the series is summed in float64 with enough terms that its truncation
error is below $\varepsilon$ (:func:`rodrigues.error.terms_needed`), and its error is measured
against :func:`rodrigues.reference.exp_reference`. The terms first grow, to about
$e^\phi/\sqrt{2\pi\phi}$ at $k \approx \phi$, then cancel; each rounding of that hump leaves an
error of about $\varepsilon$ times the largest term, the model
:func:`rodrigues.error.rounding_error_model` (dashed), \eqref{eq:rounding-model}. Three
remedies, all compositions of library calls, stay near $\varepsilon$:

* reduce the angle to $(-\pi, \pi]$ first (a rotation by $\phi$ and by $\phi - 2\pi m$ are
  the same matrix), then sum the series;
* scaling and squaring: sum the series for $A/2^s$ with $\|A/2^s\| \le 1$, then square the
  result $s$ times (numpy ``@``);
* Rodrigues' formula itself, :func:`rodrigues.closed_form.exp`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from rodrigues.closed_form import exp
from rodrigues.cross import hat
from rodrigues.error import lagrange_bound, rounding_error_model, terms_needed
from rodrigues.series import expm_series
from rodrigues_site.figures import style
from rodrigues_site.figures.measure import AXIS, FLOOR, matrix_error
from rodrigues_site.figures.registry import Table, register

#: The angles (radians).
ANGLES = np.linspace(0.25, 40.0, 160)
#: Terms summed for the scaled matrix (its norm is at most 1: 18 terms reach 1/18! < eps).
SCALED_TERMS = 18
#: The angle whose terms phi^k/k! the inset shows (the hump itself).
HUMP_ANGLE = 30.0
#: The largest k of the inset (its horizontal axis ends there).
HUMP_TERMS = 100


def _scaled_and_squared(omega: np.ndarray, phi: float) -> np.ndarray:
    # s halvings bring the angle to at most 1, where the series has no hump.
    s = max(0, int(np.ceil(np.log2(phi))))
    result = expm_series(hat(omega / 2.0**s), SCALED_TERMS)
    for _ in range(s):
        result = result @ result
    return np.asarray(result)


@register("float64-hump")
def float64_hump() -> tuple[Figure, Table]:
    eps = float(np.finfo(np.float64).eps)
    terms = np.asarray(terms_needed(ANGLES, eps), dtype=int)
    # The same rotations by angles in (-pi, pi]: phi - 2 pi m, m the nearest integer.
    reduced_angles = np.remainder(ANGLES + np.pi, 2.0 * np.pi) - np.pi
    reduced_terms = np.asarray(terms_needed(np.abs(reduced_angles), eps), dtype=int)
    naive, reduced, squared, closed, model = [], [], [], [], []
    for phi, n, phi_reduced, n_reduced in zip(
        ANGLES, terms, reduced_angles, reduced_terms, strict=True
    ):
        omega = phi * AXIS
        candidates = {
            "naive": expm_series(hat(omega), int(n)),
            "reduced": expm_series(hat(phi_reduced * AXIS), int(n_reduced)),
            "squared": _scaled_and_squared(omega, float(phi)),
            "closed": exp(omega),
        }
        errors = matrix_error(omega, list(candidates.values()))
        naive.append(errors[0])
        reduced.append(errors[1])
        squared.append(errors[2])
        closed.append(errors[3])
        model.append(float(rounding_error_model(phi, int(n))))
    # The terms phi^k/k! (the Lagrange bound's value at N = k) for the inset, k = 0, 1, ...,
    # HUMP_TERMS (the inset's range); the table's remaining rows are NaN. Each value costs k
    # steps, so the range is kept to what is drawn.
    powers = np.arange(len(ANGLES))
    hump = np.full(powers.shape, np.nan)
    hump[: HUMP_TERMS + 1] = [
        float(lagrange_bound(HUMP_ANGLE, int(k))) for k in range(HUMP_TERMS + 1)
    ]
    data: Table = {
        "phi": ANGLES,
        "terms": terms,
        "reduced_phi": reduced_angles,
        "reduced_terms": reduced_terms,
        "naive_series_error": naive,
        "rounding_error_model": model,
        "reduced_angle_series_error": reduced,
        "scaling_and_squaring_error": squared,
        "closed_form_exp_error": closed,
        "k": powers,
        f"term_phi{HUMP_ANGLE:g}_k": hump,
    }

    fig, ax = style.new_figure(height=4.6)
    ax.semilogy(
        ANGLES, np.maximum(naive, FLOOR), color=style.VERMILION, label="series summed in float64"
    )
    ax.semilogy(
        ANGLES,
        model,
        color=style.VERMILION,
        linestyle=(0, (4, 2.5)),
        linewidth=1.4,
        label=r"$\varepsilon \max_k \phi^k/k!$",
    )
    marks = slice(None, None, 4)
    shapes: tuple[tuple[list[float], str, dict[str, Any], str], ...] = (
        (reduced, style.BLUE, {"size": 5, "hollow": 1.3}, r"angle reduced to $(-\pi, \pi]$ first"),
        (squared, style.GREEN, {"marker": "s"}, "scaling and squaring"),
        (closed, style.ORANGE, {"marker": "^", "size": 5}, r"Rodrigues' formula, $\tt exp$"),
    )
    for method, colour, shape, label in shapes:
        floored = np.maximum(method, FLOOR)[marks]
        style.points(ax.semilogy, ANGLES[marks], floored, colour, label=label, **shape)
    ax.axhline(eps, color=style.INK, linestyle=":", linewidth=1.2)
    ax.text(ANGLES[-1], eps / 2.5, r"$\varepsilon$", ha="right", va="top", fontsize=13)
    ax.set_xlim(0.0, ANGLES[-1] + 0.5)
    ax.set_ylim(1e-18, 1e2)
    ax.set_xlabel(r"angle $\phi$")
    ax.set_ylabel(r"$\|\mathrm{computed} - e^{\phi[\mathbf{n}]_\times}\|_2$")
    ax.legend(loc="upper left")

    inset = ax.inset_axes((0.64, 0.33, 0.34, 0.24))
    inset.semilogy(powers, hump, color=style.VERMILION, linewidth=1.8)
    top = int(np.nanargmax(hump))
    inset.plot([top], [hump[top]], marker="o", color=style.VERMILION)
    inset.set_xlim(0, HUMP_TERMS)
    inset.set_xticks([0, 30, 60, 90])
    inset.set_ylim(1e-2, 1e15)
    inset.set_yticks([1e0, 1e12])
    inset.tick_params(labelsize=11)
    inset.set_xlabel("$k$", fontsize=12, labelpad=0)
    inset.set_title(rf"terms $\phi^k/k!$ at $\phi = {HUMP_ANGLE:g}$", fontsize=11.5)
    inset.grid(alpha=0.2)
    return fig, data
