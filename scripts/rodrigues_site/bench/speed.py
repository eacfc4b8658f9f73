"""exp and log against scipy at every batch size, with the comparison kernels timed in turns."""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from rodrigues import _guarantees as guarantees
from rodrigues import exp, log
from rodrigues_site.bench.kernels import check_comparators, floor_exp, floor_log, plain_exp
from rodrigues_site.bench.timing import each, per_item_times, progress, scipy_exp, scipy_log


def speed_rows(quick: bool, repeats: int) -> list[dict[str, Any]]:
    """exp and log against scipy at every batch size of guarantees.BATCH_SIZES."""
    check_comparators()
    rng = np.random.default_rng(1)
    rows: list[dict[str, Any]] = []
    budget = 10**3 if quick else 10**4  # items per timed call group
    for n in guarantees.BATCH_SIZES:
        w = rng.normal(size=(max(n, 100), 3))
        r = exp(w)
        calls = max(1, budget // max(n, 100))
        if n == 1:
            # One vector (one matrix) a call, 100 different ones in turn: log takes one of
            # three branches by angle, and a single input would time one branch only.
            ws, rs = [v.copy() for v in w[:100]], [m.copy() for m in r[:100]]
            cases = {
                "exp": {
                    "ours": each(exp, ws),
                    "scipy": each(scipy_exp, ws),
                    "least": each(floor_exp, ws),
                    "plain": each(plain_exp, ws),
                },
                "log": {
                    "ours": each(log, rs),
                    "scipy": each(scipy_log, rs),
                    "least": each(floor_log, rs),
                },
            }
            items = 100
        else:
            wn, rn = w[:n], r[:n]
            cases = {
                "exp": {
                    "ours": partial(exp, wn),
                    "scipy": partial(scipy_exp, wn),
                    "least": partial(floor_exp, wn),
                    "plain": partial(plain_exp, wn),
                },
                "log": {
                    "ours": partial(log, rn),
                    "scipy": partial(scipy_log, rn),
                    "least": partial(floor_log, rn),
                },
            }
            items = n
        for function, funcs in cases.items():
            progress(f"speed: {function}, N = {n:,}")
            t = per_item_times(funcs, items, repeats, calls)
            row = {"function": function, "n": n}
            row.update({f"{who}_ns": ns for who, ns in t.items()})
            row["ratio"] = t["ours"] / t["scipy"]
            row["scipy_vs_least"] = t["scipy"] / t["least"]
            if "plain" in t:
                row["plain_vs_scipy"] = t["plain"] / t["scipy"]
            rows.append(row)
    return rows
