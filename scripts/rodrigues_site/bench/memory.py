"""The peak extra memory of a batched call of exp and log, ours and scipy's, as a multiple
of the output's size."""

from __future__ import annotations

import threading
import tracemalloc
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from rodrigues import exp, log
from rodrigues_site.bench.timing import progress, scipy_exp, scipy_log


def peak_extra(f: Callable[[], Any]) -> float:
    """tracemalloc peak during f() minus the size of its result, over the result's size.

    f runs in a new thread, so that no scratch an earlier call kept for its thread (should the
    library keep any) lowers the peak: it is that of a first call. NaN when the result
    itself was not traced (memory allocated outside Python's and numpy's allocators, which
    tracemalloc cannot see).
    """
    result: list[Any] = []
    worker = threading.Thread(target=lambda: result.append(f()))
    tracemalloc.start()
    tracemalloc.reset_peak()
    base, _ = tracemalloc.get_traced_memory()
    worker.start()
    worker.join()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    size: int = result[0].nbytes
    if peak - base < size:
        return float("nan")
    return (peak - base - size) / size


def memory_rows() -> list[dict[str, Any]]:
    """exp and log at N = 10^4 and 10^5, ours and scipy's."""
    rng = np.random.default_rng(3)
    rows = []
    for n in (10_000, 100_000):
        w = rng.normal(size=(n, 3))
        r = exp(w)
        progress(f"peak memory, N = {n:,}")
        for function, ours, theirs in (
            ("exp", partial(exp, w), partial(scipy_exp, w)),
            ("log", partial(log, r), partial(scipy_log, r)),
        ):
            rows.append(
                {
                    "function": function,
                    "n": n,
                    "ours": peak_extra(ours),
                    "scipy": peak_extra(theirs),
                }
            )
    return rows
