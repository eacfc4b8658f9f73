"""Command line: ``uv run python -m scripts.figures --out DIR [--only NAME]... [--previews]``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m scripts.figures",
        description="Build the site's figures (SVG per palette + CSV) from the rodrigues library.",
    )
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--only", action="append", metavar="NAME", help="build only this figure (repeatable)"
    )
    parser.add_argument(
        "--previews",
        action="store_true",
        help="also write NAME-light.png and NAME-dark.png (each palette's drawing on its page)",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    from scripts.figures import FIGURES
    from scripts.figures.build import FigureBuildError, build

    if args.only:
        unknown = sorted(set(args.only) - set(FIGURES))
        if unknown:
            parser.error(f"--only must name registered figures; unknown: {', '.join(unknown)}")
    status = 0
    try:
        built = build(args.out, args.only, previews=args.previews)
    except FigureBuildError as exc:
        print(exc, file=sys.stderr)
        built, status = exc.built, 1
    if not args.quiet:
        for item in built:
            print(f"{item.seconds:7.2f} s  {item.svg}", file=sys.stderr)
        total = time.perf_counter() - start
        print(f"{total:7.2f} s  total, {len(built)} figures", file=sys.stderr)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
