"""Two clean builds of the same sources give the same site, byte for byte.

The session build is compared with a second ``mkdocs build --strict`` into a fresh
directory (started in the background when the first one ends, with a different ``PYTHONHASHSEED``,
so that output depending on the clock or on the order of a ``set`` shows up). Measured on
2026-12-14: the only difference was the print page of a print plugin (since replaced by
the book PDF), whose fuzzy matching of anchors iterated over a ``set``. Nothing is exempt: ``sitemap.xml``
carries dates only (builds straddling midnight are skipped, not failed) and
``sitemap.xml.gz`` is written with a fixed mtime by MkDocs.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import pytest

pytestmark = pytest.mark.slow


def digest(path: Path) -> dict[str, str]:
    return {
        p.relative_to(path).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(path.rglob("*"))
        if p.is_file()
    }


def show_difference(a: Path, b: Path, limit: int = 6) -> str:
    """The first differing lines (numbered), cheaply: difflib is far too slow on the print
    page's megabyte-long lines."""
    try:
        left = a.read_text(encoding="utf-8").splitlines()
        right = b.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError:
        return f"  (binary, {a.stat().st_size} vs {b.stat().st_size} bytes)"
    differing = [i for i, (x, y) in enumerate(zip(left, right, strict=False)) if x != y]
    lines = []
    for i in differing[:limit]:
        x, y = left[i], right[i]
        start = next((k for k, (p, q) in enumerate(zip(x, y, strict=False)) if p != q), 0)
        lo = max(0, start - 60)
        lines.append(f"    line {i + 1}: -{x[lo : start + 100]!r}")
        lines.append(f"    line {i + 1}: +{y[lo : start + 100]!r}")
    if len(left) != len(right):
        lines.append(f"    {len(left)} lines against {len(right)}")
    more = len(differing) - limit
    return "\n".join(lines) + (f"\n    ... {more} more differing lines" if more > 0 else "")


def test_two_builds_are_identical(built_site: Any, second_build: Any) -> None:
    first, second = built_site.path, second_build.path
    a, b = digest(first), digest(second)
    changed = sorted(name for name in a.keys() & b.keys() if a[name] != b[name])
    if changed == ["sitemap.xml"]:
        pytest.skip("the builds straddled midnight: only sitemap.xml's dates differ")
    only_first = sorted(a.keys() - b.keys())
    only_second = sorted(b.keys() - a.keys())
    report = [f"{name}:\n{show_difference(first / name, second / name)}" for name in changed]
    report += [f"{name}: only in the first build" for name in only_first]
    report += [f"{name}: only in the second build" for name in only_second]
    assert not report, (
        f"two builds of the same sources differ in {len(report)} of {len(a)} files "
        f"(first build {built_site.seconds:.0f} s, second {second_build.seconds:.0f} s):\n"
        + "\n".join(report)
    )
