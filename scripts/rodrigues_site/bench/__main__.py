"""``python -m rodrigues_site.bench [--quick] [--output FILE]``: every job, then the tables."""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

import rodrigues
from rodrigues_site import bench
from rodrigues_site.bench.accuracy import SCREEN_GAP, accuracy_rows
from rodrigues_site.bench.floor import floor_rows
from rodrigues_site.bench.half_turns import half_turn_rows, near_half_turn_rows
from rodrigues_site.bench.memory import memory_rows
from rodrigues_site.bench.report import render, write
from rodrigues_site.bench.speed import speed_rows
from rodrigues_site.bench.timing import progress


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m rodrigues_site.bench", description=(bench.__doc__ or "").splitlines()[0]
    )
    parser.add_argument("--quick", action="store_true", help="fewer samples and repeats")
    parser.add_argument("--output", type=Path, help="also write the results as JSON here")
    args = parser.parse_args(argv)
    repeats = 3 if args.quick else 7
    samples = 3000 if args.quick else 100_000
    k = 12 if args.quick else 40
    import mpmath
    import scipy

    load_start = os.getloadavg()[0]
    results: dict[str, Any] = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "versions": {
            "rodrigues": rodrigues.__version__,
            "python": sys.version.split()[0],
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "mpmath": mpmath.__version__,
        },
    }
    results["speed"] = speed_rows(args.quick, repeats)
    results["floor"] = floor_rows(results["speed"], repeats)
    results["half_turn"] = half_turn_rows(repeats)
    results["near_half_turn"] = near_half_turn_rows(repeats, 10**5 if args.quick else 10**6)
    results["memory"] = memory_rows()
    results["accuracy"] = accuracy_rows(samples, k)
    results["machine"] = {
        "cpus": os.cpu_count(),
        "platform": platform.platform(),
        "processor": platform.machine(),
        "longdouble_mantissa_bits": int(np.finfo(np.longdouble).nmant) + 1,
        "load_average_start": load_start,
        "load_average_end": os.getloadavg()[0],
    }
    results["settings"] = {
        "quick": args.quick,
        "repeats": repeats,
        "samples_per_regime": samples,
        "worst_remeasured_in_mpmath": k,
        "timer": "time.process_time, median of interleaved repeats",
        "screen_gap": SCREEN_GAP,
    }
    print(render(results))
    if args.output is not None:
        tables = write(results, args.output)
        progress(f"wrote {args.output} and {tables}")


if __name__ == "__main__":
    main()
