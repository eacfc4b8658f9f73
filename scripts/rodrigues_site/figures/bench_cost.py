r"""Figure ``bench-cost``: the cost per vector of exp and log against the batch size, with scipy's.

Drawn from ``docs/data/bench.json``, the results that ``make bench`` commits (the build never
times anything, so the figure is the same on every build until the next benchmark run): CPU
time per vector of [`exp()`][rodrigues.closed_form.exp] and per matrix of
[`log()`][rodrigues.inverse.log] at each batch size N (N = 1 is one vector or one matrix
without a batch dimension), and of ``scipy.spatial.transform.Rotation`` measured in the same
run, both axes logarithmic, and of the least numpy kernel
(``scripts/rodrigues_site/bench/kernels.py``: the work every numpy exp or log does whatever
its formula), timed in turns with both. Only the ratios between
the lines carry over to another machine.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from rodrigues_site.figures import style
from rodrigues_site.figures.registry import Table, register
from rodrigues_site.paths import ROOT

#: The committed benchmark results.
DATA = ROOT / "docs" / "data" / "bench.json"


def load(path: Path = DATA) -> dict[str, Any]:
    """The benchmark results written by ``python -m rodrigues_site.bench --output``."""
    results: dict[str, Any] = json.loads(path.read_text())
    return results


@register("bench-cost")
def bench_cost() -> tuple[Figure, Table]:
    results = load()
    speed = results["speed"]
    sizes = sorted({row["n"] for row in speed})
    cost = {(row["function"], row["n"]): row for row in speed}
    data: dict[str, list[Any]] = {"n": sizes}
    for function in ("exp", "log"):
        for who in ("ours", "scipy", "least"):
            data[f"{function}_{who}_ns"] = [cost[(function, n)][f"{who}_ns"] for n in sizes]
        data[f"{function}_ratio"] = [cost[(function, n)]["ratio"] for n in sizes]

    fig, ax = style.new_figure()
    lines = (
        ("exp_ours_ns", "exp, rodrigues", style.BLUE, "-", "o"),
        ("exp_scipy_ns", "exp, scipy", style.BLUE, "--", "s"),
        ("log_ours_ns", "log, rodrigues", style.VERMILION, "-", "D"),
        ("log_scipy_ns", "log, scipy", style.VERMILION, "--", "^"),
        ("exp_least_ns", "exp, least numpy kernel", style.BLUE, ":", None),
        ("log_least_ns", "log, least numpy kernel", style.VERMILION, ":", None),
    )
    for column, label, colour, dash, marker in lines:
        ax.loglog(
            sizes,
            data[column],
            linestyle=dash,
            linewidth=2.0,
            marker=marker,
            markersize=5,
            color=colour,
            label=label,
        )
    ax.set_xlabel(r"batch size $N$ (vectors or matrices per call)")
    ax.set_ylabel("CPU time per item (ns)")
    ax.set_xlim(sizes[0] / 2, sizes[-1] * 2)
    ax.legend(loc="upper right")
    return fig, data
