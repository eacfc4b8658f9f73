"""The forms a built page would take under each lighter way of showing its math.

``python -m rodrigues_site.page_weight SITE --forms`` measures each page beside these forms
of it, in the same run, so that a choice between them is made on numbers (the performance
page's "Page weight" section reports them):

* ``mathml``: KaTeX's HTML layer (the part drawn for the eye) removed, its MathML shown and
  drawn by the browser instead;
* ``nomath``: every formula removed, the floor that no way of drawing the math goes below;
* ``blocked``: the page as built, its rendering held until the whole document is parsed
  (``<link rel="expect" blocking="render">``), so Chromium draws no partial page.

Each is a text transformation of the built HTML, written beside the page as
``NAME--FORM.html``; none is a page of the site.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator

#: Where a formula, and KaTeX's HTML layer of it, start in a built page.
FORMULA_RE = re.compile(r'<span class="katex(?:-display)?">')
HTML_LAYER_RE = re.compile(r'<span class="katex-html"')
SPAN_TAG_RE = re.compile(r"<span\b|</span>")
#: KaTeX's stylesheet hides the MathML visually (clipped to a pixel); shown instead.
SHOW_MATHML = (
    "<style>.katex .katex-mathml{position:static;clip:auto;width:auto;height:auto;"
    "overflow:visible;padding:0}</style>"
)
END_ID = "page-form-parsed"


def spans(html: str, start: re.Pattern[str]) -> Iterator[tuple[int, int]]:
    """The (start, end) of each outermost ``<span>`` element whose start tag ``start`` finds.

    KaTeX's output nests only spans inside these (its MathML and SVG hold no span), so
    counting span tags finds each element's end.
    """
    end = 0
    for match in start.finditer(html):
        if match.start() < end:
            continue  # inside the element found last (a formula in a display)
        depth = 0
        for tag in SPAN_TAG_RE.finditer(html, match.start()):
            depth += -1 if tag.group() == "</span>" else 1
            if depth == 0:
                end = tag.end()
                yield match.start(), end
                break
        else:
            raise ValueError(f"a <span> opened at character {match.start()} is never closed")


def without(html: str, start: re.Pattern[str]) -> str:
    """``html`` with every outermost span element that ``start`` finds removed."""
    parts, last = [], 0
    for a, b in spans(html, start):
        parts.append(html[last:a])
        last = b
    return "".join(parts) + html[last:]


def inserted(html: str, text: str, before: str, last: bool = False) -> str:
    """``html`` with ``text`` just before its first (or ``last``) ``before``, which it must have."""
    at = html.rfind(before) if last else html.find(before)
    if at < 0:
        raise ValueError(f"the page has no {before}: not a page of a built site")
    return html[:at] + text + html[at:]


def mathml(html: str) -> str:
    return inserted(without(html, HTML_LAYER_RE), SHOW_MATHML, "</head>")


def nomath(html: str) -> str:
    return without(html, FORMULA_RE)


def blocked(html: str) -> str:
    expect = f'<link rel="expect" href="#{END_ID}" blocking="render">'
    html = inserted(html, expect, "</head>")
    return inserted(html, f'<span id="{END_ID}" hidden></span>', "</body>", last=True)


FORMS: dict[str, Callable[[str], str]] = {"mathml": mathml, "nomath": nomath, "blocked": blocked}


def form_name(page: str, form: str) -> str:
    """``convergence.html`` in the form ``mathml``: ``convergence--mathml.html``."""
    return f"{page.removesuffix('.html')}--{form}.html"
