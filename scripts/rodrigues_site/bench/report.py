"""The results as Markdown tables (what the bench prints, and the snippet the site's page
includes) and as JSON (``docs/data/bench.json``, which the page's figure draws)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from rodrigues import _guarantees as guarantees


def _cell(value: float | None, fmt: str) -> str:
    # None is a NaN read back from the JSON file: a quantity not measured.
    if value is None or math.isnan(value):
        return "n/a"
    # An error of 2|omega| (the axis with the wrong sign) is some 10^16 eps: in e-notation.
    return f"{value:.2g}" if abs(value) >= 1e6 else fmt.format(value)


def markdown_table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["| " + " | ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)) + " |"]
    # The first column left-aligned, the numbers right-aligned.
    rules = ["-" * (widths[0] + 2)] + ["-" * (w + 1) + ":" for w in widths[1:]]
    lines.append("|" + "|".join(rules) + "|")
    for r in rows:
        cells = [r[0].ljust(widths[0])] + [
            c.rjust(w) for c, w in zip(r[1:], widths[1:], strict=True)
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render(results: dict[str, Any]) -> str:
    """The results as Markdown: a line on the run, then the speed, half-turn, memory and
    accuracy tables (what the bench prints, and the snippet the site's page includes)."""
    out: list[str] = []
    m = results["machine"]
    out.append(
        f"Measured {results['date']}; rodrigues {results['versions']['rodrigues']}, numpy "
        f"{results['versions']['numpy']}, scipy {results['versions']['scipy']}, python "
        f"{results['versions']['python']}; {m['cpus']} cpus, load average "
        f"{m['load_average_start']:.1f} -> {m['load_average_end']:.1f}; "
        f"{results['settings']['repeats']} repeats, "
        f"{results['settings']['samples_per_regime']} samples per regime"
    )
    out.append("")
    speed = {(r["function"], r["n"]): r for r in results["speed"]}
    rows = []
    for n in guarantees.BATCH_SIZES:
        e, g = speed[("exp", n)], speed[("log", n)]
        rows.append(
            [
                "1 (one vector)" if n == 1 else f"{n:,}",
                f"{e['ours_ns']:,.0f}",
                f"{e['scipy_ns']:,.0f}",
                f"{e['ratio']:.2f}",
                f"{g['ours_ns']:,.0f}",
                f"{g['scipy_ns']:,.0f}",
                f"{g['ratio']:.2f}",
            ]
        )
    out.append("CPU time per vector (exp) or matrix (log), ns; ratio ours / scipy")
    out.append("")
    out.append(
        markdown_table(
            ["N", "exp ours", "exp scipy", "ratio", "log ours", "log scipy", "ratio"], rows
        )
    )
    out.append("")
    rows = [
        [
            f"{r['function']}, N = {r['n']:,}",
            f"{r['numpy_calls']:,}",
            f"{r['floor_ns']:,.0f}",
            f"{r['scipy_vs_floor']:.2f}",
            f"{r['least_ns']:,.0f}",
            f"{r['scipy_vs_least']:.2f}",
            f"{r['ours_vs_least']:.2f}",
            _cell(r["plain_vs_scipy"], "{:.2f}"),
        ]
        for r in results["floor"]
    ]
    out.append(
        "the numpy floor, ns per item: the calls' floor (as many one-element float64 adds as "
        "the numpy calls one call makes, plus one tan (exp) or long double arctan2 (log) of each "
        "item) and the least kernel (the norm, one tan and one pass per entry for exp; the skew "
        "part, the trace, one float64 arctan2 and one pass per component for log), timed in "
        "turns with ours and scipy; plain/scipy: Rodrigues' formula in 22 numpy calls, "
        "without exp's careful diagonal and guards, against scipy"
    )
    out.append("")
    out.append(
        markdown_table(
            [
                "call",
                "numpy calls",
                "calls' floor",
                "scipy/calls' floor",
                "least kernel",
                "scipy/least",
                "ours/least",
                "plain/scipy",
            ],
            rows,
        )
    )
    out.append("")
    rows = [
        [
            f"{r['case']}, N = {r['n']:,}",
            f"{r['ours_ns']:,.0f}",
            f"{r['scipy_ns']:,.0f}",
            f"{r['ratio']:.2f}",
            f"{r['ours_vs_ordinary']:.2f}",
        ]
        for r in results["half_turn"]
    ]
    out.append("log at half turns, ns per matrix")
    out.append("")
    out.append(markdown_table(["case", "ours", "scipy", "ours/scipy", "ours/ordinary"], rows))
    out.append("")
    if "near_half_turn" in results:
        rows = [
            [
                f"{r['case']}, N = {r['n']:,}",
                f"{r['ours_ns']:,.0f}",
                f"{r['scipy_ns']:,.0f}",
                f"{r['ratio']:.2f}",
                f"{r['ours_vs_ordinary']:.2f}",
                f"{r['exact_per_million']:g}" if "exact_per_million" in r else "-",
            ]
            for r in results["near_half_turn"]
        ]
        out.append("log near half turns as scipy makes them, ns per matrix")
        out.append("")
        header = ["case", "ours", "scipy", "ours/scipy", "ours/ordinary", "exact fallback / 1e6"]
        out.append(markdown_table(header, rows))
        out.append("")
    rows = [
        [
            f"{r['function']}, N = {r['n']:,}",
            _cell(r["ours"], "{:.2f}"),
            _cell(r["scipy"], "{:.2f}"),
        ]
        for r in results["memory"]
    ]
    out.append("peak extra memory of a batched call / its output")
    out.append("")
    out.append(markdown_table(["call", "ours", "scipy"], rows))
    out.append("")
    rows = [
        [
            f"{r['quantity']}, {r['regime']}",
            _cell(r["ours_eps"], "{:.3f}"),
            _cell(r["scipy_eps"], "{:.3f}"),
            _cell(r["bound_eps"], "{:.1f}"),
        ]
        for r in results["accuracy"]
    ]
    out.append("largest error, eps")
    out.append("")
    out.append(markdown_table(["quantity, regime", "ours", "scipy", "bound"], rows))
    out.append("")
    out.append(
        "The long double screens were within "
        + ", ".join(f"{v:.3f} eps ({k})" for k, v in results["settings"]["screen_gap"].items())
        + " of mpmath on the samples re-measured"
    )
    return "\n".join(out) + "\n"


def _no_nan(value: Any) -> Any:
    """NaN (a quantity not measured) as JSON null, everywhere in nested dicts and lists."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _no_nan(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_no_nan(v) for v in value]
    return value


def write(results: dict[str, Any], output: Path) -> Path:
    """Write the results to ``output`` as JSON (NaN as null) and their tables beside it, as
    ``NAME-tables.txt``; return the tables' path."""
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(json.dumps(_no_nan(results), indent=1, allow_nan=False) + "\n")
    tables = output.with_name(output.stem + "-tables.txt")
    tables.write_text(render(results))
    return tables
