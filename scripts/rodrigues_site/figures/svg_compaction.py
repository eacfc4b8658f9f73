r"""SVG compaction: matplotlib's SVG, smaller and drawn the same.

Every page that shows a figure downloads its SVG, so :func:`compact_svg` trims what matplotlib
writes without changing the drawing: coordinates to 0.01 pt (matplotlib writes 0.000001 pt;
a figure is 460.8 pt wide), path data without the spaces and line breaks between commands,
the style shared by every marker of a data series written once on their group instead of on
each of them, and no indentation. The CSV beside each figure keeps the data at full precision.
"""

from __future__ import annotations

import re

__all__ = ["DECIMALS", "compact_svg"]

#: Decimal places kept in coordinates, in pt (1/72 in): 0.01 pt is 0.0002 in.
DECIMALS = 2

#: Where matplotlib writes coordinates: path data, positions and sizes, translations.
_PATH_RE = re.compile(rb' d="([^"]*)"')
_COORDINATE_RE = re.compile(rb' (x|y|width|height)="([-+]?\d*\.\d+)"')
_TRANSLATE_RE = re.compile(rb"translate\(([^)]*)\)")


def _number(token: bytes) -> bytes:
    text = f"{round(float(token), DECIMALS):.{DECIMALS}f}".rstrip("0").rstrip(".")
    return b"0" if text in ("", "-0") else text.encode()


#: A command letter or a number of SVG path data.
_PATH_TOKEN_RE = re.compile(rb"[A-Za-z]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _path_data(d: bytes) -> bytes:
    out: list[bytes] = []
    after_number = False
    for token in _PATH_TOKEN_RE.findall(d):
        if token[:1].isalpha():
            out.append(token)
            after_number = False
            continue
        number = _number(token)
        if after_number and not number.startswith(b"-"):
            out.append(b" ")
        out.append(number)
        after_number = True
    return b"".join(out)


#: A group holding nothing but ``<use>`` elements (the markers of one data series).
_USE_GROUP_RE = re.compile(rb"(<g\b[^>]*)(>\n)((?:[ \t]*<use\b[^>]*/>\n)+)([ \t]*</g>)")
_STYLE_RE = re.compile(rb' style="([^"]*)"')
#: Properties that an SVG element passes on to its children: on a group, the same as on
#: each child. (``opacity`` is not one: on a group it would blend overlapping markers.)
_INHERITED = {
    b"fill",
    b"fill-opacity",
    b"fill-rule",
    b"stroke",
    b"stroke-dasharray",
    b"stroke-dashoffset",
    b"stroke-linecap",
    b"stroke-linejoin",
    b"stroke-miterlimit",
    b"stroke-opacity",
    b"stroke-width",
}


def _hoist_marker_style(match: re.Match[bytes]) -> bytes:
    opening, close_angle, uses, closing = match.groups()
    styles = {m.group(1) for m in _STYLE_RE.finditer(uses)}
    count = uses.count(b"<use")
    if (
        len(styles) != 1
        or len(_STYLE_RE.findall(uses)) != count
        or _STYLE_RE.search(opening) is not None
    ):
        return match.group(0)
    style = styles.pop()
    names = {part.split(b":")[0].strip() for part in style.split(b";") if part.strip()}
    if not names <= _INHERITED:
        return match.group(0)
    uses = _STYLE_RE.sub(b"", uses)
    return opening + b' style="' + style + b'"' + close_angle + uses + closing


def compact_svg(svg: bytes) -> bytes:
    """Matplotlib's SVG, smaller and drawn the same (see the module's docstring)."""
    svg = _PATH_RE.sub(lambda m: b' d="' + _path_data(m.group(1)) + b'"', svg)
    svg = _COORDINATE_RE.sub(lambda m: b" " + m.group(1) + b'="' + _number(m.group(2)) + b'"', svg)
    svg = _TRANSLATE_RE.sub(
        lambda m: (
            b"translate("
            + b" ".join(_number(v) for v in re.split(rb"[\s,]+", m.group(1).strip()))
            + b")"
        ),
        svg,
    )
    svg = _USE_GROUP_RE.sub(_hoist_marker_style, svg)
    return re.sub(rb"\n[ \t]+<", b"\n<", svg)
