"""Command line: ``uv run python -m rodrigues_site.figures --out DIR [--only NAME]... [--previews]``.

``--key NAME=KEY`` (repeatable, instead of ``--only``) is the MkDocs hook's: it builds those
figures into its content-addressed cache (see :func:`rodrigues_site.figures.build.build`).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m rodrigues_site.figures",
        description="Build the site's figures (SVG per palette + CSV) from the rodrigues library.",
    )
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--only", action="append", metavar="NAME", help="build only this figure (repeatable)"
    )
    parser.add_argument(
        "--key",
        action="append",
        metavar="NAME=KEY",
        help="build figure NAME as NAME.KEY.svg, ... into the hook's cache (repeatable)",
    )
    parser.add_argument(
        "--previews",
        action="store_true",
        help="also write NAME-light.png and NAME-dark.png (each palette's drawing on its page)",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    from rodrigues_site.figures import FIGURES
    from rodrigues_site.figures.build import FigureBuildError, build

    keys = None
    if args.key:
        pairs = [item.partition("=") for item in args.key]
        if any(not name or not key for name, _, key in pairs):
            parser.error(f"--key must be NAME=KEY; got {args.key}")
        keys = {name: key for name, _, key in pairs}
    wanted = [*(args.only or []), *(keys or [])]
    unknown = sorted(set(wanted) - set(FIGURES))
    if unknown:
        parser.error(
            f"--only and --key must name registered figures; unknown: {', '.join(unknown)}"
        )
    status = 0
    try:
        built = build(args.out, args.only, keys=keys, previews=args.previews)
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
