"""Write every registered figure as ``NAME.svg``, ``NAME-dark.svg`` and ``NAME.csv``.

The entry point is ``uv run python -m rodrigues_site.figures --out DIR`` (see ``__main__.py``).
Besides the figures it writes ``manifest.json``: under ``"figures"``, for each figure built
its files and their SHA-256; under ``"failed"``, for each figure whose function raised, the
error. A failing figure does not stop the others from being written. With ``--key NAME=KEY``
it writes into the MkDocs hook's cache instead: see :func:`build`.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import secrets
import time
import traceback
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from rodrigues_site.figures import FIGURES, Table, style

__all__ = [
    "Built",
    "FigureBuildError",
    "build",
    "csv_bytes",
    "render",
    "write_atomic",
    "write_figure",
]

MANIFEST = "manifest.json"


class FigureBuildError(RuntimeError):
    """Some figures could not be built (the others were written)."""

    def __init__(self, failed: Mapping[str, str], built: list[Built]) -> None:
        self.failed = dict(failed)
        self.built = built
        lines = "\n".join(f"{name}:\n{error}" for name, error in self.failed.items())
        super().__init__(f"{len(self.failed)} figure(s) failed:\n{lines}")


@dataclass(frozen=True)
class Built:
    """One figure written to disk."""

    name: str
    #: The drawing in the light palette's ink, and in the dark palette's.
    svg: Path
    svg_dark: Path
    csv: Path
    seconds: float


def render(name: str) -> tuple[Figure, Table]:
    """Compute the figure called ``name`` in the site's style; return it with its data."""
    if name not in FIGURES:
        known = ", ".join(sorted(FIGURES))
        msg = f"name must be one of the registered figures ({known}); got {name!r}"
        raise ValueError(msg)
    # Every artist reads its defaults from rcParams when it is created: the whole figure
    # function runs inside the style, not only the call that makes the axes.
    with mpl.rc_context(style.RCPARAMS):
        fig, data = FIGURES[name]()
    _check_table(name, data)
    return fig, data


def _check_table(name: str, data: object) -> None:
    if not isinstance(data, Mapping) or not data:
        msg = f"figure {name!r} must return its data as a non-empty mapping of columns"
        raise TypeError(msg)
    lengths = {column: len(values) for column, values in data.items()}
    if len(set(lengths.values())) != 1 or 0 in lengths.values():
        msg = f"figure {name!r} returned columns of unequal or zero length: {lengths}"
        raise ValueError(msg)


def _cell(value: Any) -> str:
    if isinstance(value, (str, bool, np.bool_)):
        return str(value)
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    number = float(value)
    if math.isnan(number):
        return "nan"
    # repr is the shortest string that reads back to the same float64: exact and stable.
    return repr(number)


def csv_bytes(data: Table) -> bytes:
    """The table as CSV (header row, then one row per point), with exact float64 values."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    columns: list[Sequence[Any]] = [list(values) for values in data.values()]
    writer.writerow(list(data.keys()))
    for row in zip(*columns, strict=True):
        writer.writerow([_cell(value) for value in row])
    return buf.getvalue().encode("utf-8")


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that a reader sees the old file or the whole new one.

    The bytes go to a temporary file in the same directory, which then replaces ``path``
    (``os.replace`` is atomic within a file system); a write that fails removes its
    temporary file, and one killed outright leaves only a hidden ``.NAME.*.tmp``.
    """
    temporary = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
    # os.open, not tempfile: the file gets the permissions the umask gives, not 0600.
    descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(data)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def write_figure(out: Path, stem: str, light: bytes, dark: bytes, table: bytes) -> dict[str, str]:
    """Write ``STEM.svg``, ``STEM-dark.svg`` and ``STEM.csv``; return their manifest entry."""
    files = {"svg": f"{stem}.svg", "svg_dark": f"{stem}-dark.svg", "csv": f"{stem}.csv"}
    entry = dict(files)
    for kind, data in (("svg", light), ("svg_dark", dark), ("csv", table)):
        write_atomic(out / files[kind], data)
        entry[f"{kind}_sha256"] = hashlib.sha256(data).hexdigest()
    return entry


def build(
    out: Path,
    names: Iterable[str] | None = None,
    *,
    keys: Mapping[str, str] | None = None,
    previews: bool = False,
) -> list[Built]:
    """Write ``NAME.svg``, ``NAME-dark.svg`` and ``NAME.csv`` for each figure into ``out``.

    ``out`` is created if needed. ``NAME-dark.svg`` is the drawing of ``NAME.svg`` in the
    dark palette's ink (see :mod:`rodrigues_site.figures.style`). Every file is written whole or
    not at all (:func:`write_atomic`).

    With ``keys`` (figure name -> key, the figures to build), ``out`` is a content-addressed
    cache (the MkDocs hook's): each figure is written as ``NAME.KEY.svg``,
    ``NAME.KEY-dark.svg`` and ``NAME.KEY.csv``, then its entry ``NAME.KEY.json`` (written
    last, so that it names only complete files), and no ``manifest.json``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    wanted = list(FIGURES) if names is None else list(names)
    if keys is not None:
        wanted = list(keys)
    built: list[Built] = []
    figures: dict[str, dict[str, str]] = {}
    failed: dict[str, str] = {}
    for name in wanted:
        start = time.perf_counter()
        try:
            fig, data = render(name)
        except Exception:  # noqa: BLE001 - reported per figure; the others still build
            failed[name] = traceback.format_exc(limit=-3)
            continue
        stem = name if keys is None else f"{name}.{keys[name]}"
        variants = style.palette_variants(style.svg_bytes(fig))
        entry = write_figure(out, stem, variants["light"], variants["dark"], csv_bytes(data))
        if keys is not None:
            write_atomic(out / f"{stem}.json", _json_bytes(entry))
        if previews:
            with style.palette("dark"):
                dark, _ = render(name)
            list(style.write_png_previews({"light": fig, "dark": dark}, out / name))
        svg, svg_dark, table = (out / entry[kind] for kind in ("svg", "svg_dark", "csv"))
        built.append(Built(name, svg, svg_dark, table, time.perf_counter() - start))
        figures[name] = entry
    if keys is None:
        write_atomic(out / MANIFEST, _json_bytes({"figures": figures, "failed": failed}))
    if failed:
        raise FigureBuildError(failed, built)
    return built


def _json_bytes(data: Mapping[str, Any]) -> bytes:
    return (json.dumps(data, indent=2, sort_keys=True) + "\n").encode()
