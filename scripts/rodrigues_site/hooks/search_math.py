r"""MkDocs hook: the search index reads like the page, and gives no solution away.

One job: what Material's search plugin indexes of each page, and so what a search result's
preview shows. The plugin indexes the text of a page's HTML, where

* KaTeX writes every formula as MathML (for screen readers, with the TeX as an annotation)
  and may add HTML for the eye: indexed as it stands, a formula reached the index three
  times over, run together ("ϕ[n]×…\phi\cross{\mathbf n}…ϕ[n]×"), and an index of the TeX
  alone showed readers macros such as ``\cross{\mathbf n}``. Here each formula is indexed
  once, as a plain rendering of its MathML: ``e^(π[n]×) = 2nnᵀ − I``, the symbols the page
  shows, written on one line, so that a search for ``sin`` or ``ϕ`` still finds it.
* an element marked ``data-search-exclude`` (Material's marker: the exercises' solutions)
  must be left out whole. Material's parser stops skipping at the first nested element of
  the same tag that closes (``tests/build/test_upstream.py`` shows it), so a solution's
  paragraphs after a nested ``div`` or ``details`` were indexed and shown in previews. Here
  such elements are removed, nesting respected, before the plugin reads the page; so are
  the folded solutions themselves (``??? success "Solution"``, the site's convention for
  them), marked or not.

The page itself is unchanged: MkDocs runs the ``page_context`` event, in which the search
plugin indexes ``page.content``, before it renders the page, so one handler of that event,
ahead of every plugin, hands them the text to index, and another, after them all, puts the
page's own back.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass, field
from html.parser import HTMLParser
from typing import Any

from mkdocs.plugins import CombinedEvent, event_priority
from mkdocs.structure.pages import Page

KATEX_OPEN = '<span class="katex">'
SPAN_TAG_RE = re.compile(r"<span\b|</span>")
MATH_RE = re.compile(r"<math\b.*?</math>", re.DOTALL)
#: An element Material's search is told to skip, and the tag it opens with.
EXCLUDED_RE = re.compile(r"<([a-zA-Z][a-zA-Z0-9]*)\b[^>]*\sdata-search-exclude\b[^>]*>")
#: A folded solution: pymdownx.details' ``??? success "Solution"``.
SOLUTION_RE = re.compile(
    r'<(details)\b[^>]*\bclass="[^"]*\bsuccess\b[^"]*"[^>]*>\s*<summary>\s*Solution\b'
)

#: Operators written with a space on each side, as a reader would type them.
SPACED = frozenset("=≈≠≡<>≤≥∈∉⊂⊆→←↦⇒⟹+−±∓")
#: Operators after which a sign is binary: closing brackets and postfix operators.
POSTFIX = frozenset(")]}|∣∥!′")
#: Elements whose plain rendering can end in an open ``_x`` or ``^x``.
SCRIPTED = frozenset(("msub", "msup", "msubsup", "munder", "mover", "munderover"))
#: A rendering that ends in a script written with ``_`` or ``^``, bracketed or not.
OPEN_SCRIPT_RE = re.compile(r"[_^](?:\([^()]*\)|[^\s()\[\]]+)$")
SUPERSCRIPTS = dict(zip("0123456789+−T", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻ᵀ", strict=True))
SUBSCRIPTS = dict(zip("0123456789", "₀₁₂₃₄₅₆₇₈₉", strict=True))


@dataclass
class Node:
    """A MathML element, or a text node when ``tag`` is empty."""

    tag: str
    attrs: dict[str, str] = field(default_factory=dict)
    children: list[Node] = field(default_factory=list)
    text: str = ""


class _MathMLTree(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.root = Node("#root")
        self.stack = [self.root]

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        node = Node(tag, {k: v or "" for k, v in attrs})
        self.stack[-1].children.append(node)
        if tag not in ("mspace", "none", "mprescripts"):  # MathML's empty elements
            self.stack.append(node)

    def handle_startendtag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.stack[-1].children.append(Node(tag, {k: v or "" for k, v in attrs}))

    def handle_endtag(self, tag: str) -> None:
        for depth in range(len(self.stack) - 1, 0, -1):
            if self.stack[depth].tag == tag:
                del self.stack[depth:]
                return

    def handle_data(self, data: str) -> None:
        self.stack[-1].children.append(Node("", text=data))


def _grouped(text: str) -> str:
    """``text`` as one operand of ``^``, ``_`` or ``/``: bracketed unless one symbol."""
    return text if len(text) <= 1 or text.isdigit() else f"({text})"


def _script(base: str, script: str, mark: str, small: dict[str, str]) -> str:
    base, script = base.strip(), script.strip()
    if script and all(c in small for c in script):
        return base + "".join(small[c] for c in script)
    return f"{base}{mark}{_grouped(script)}"


def _layout(tag: str, attrs: dict[str, str], parts: list[str]) -> str | None:
    """The plain rendering of a MathML layout element, from its children's; else ``None``."""
    n = len(parts)
    if tag == "mover" and n == 2 and attrs.get("accent") == "true":
        return parts[0] + parts[1]
    scripts = {
        ("msup", 2): ((1, "^"),),
        ("mover", 2): ((1, "^"),),
        ("msub", 2): ((1, "_"),),
        ("munder", 2): ((1, "_"),),
        ("msubsup", 3): ((1, "_"), (2, "^")),
        ("munderover", 3): ((1, "_"), (2, "^")),
    }.get((tag, n))
    if scripts is not None:
        out = parts[0]
        for i, mark in scripts:
            out = _script(out, parts[i], mark, SUPERSCRIPTS if mark == "^" else SUBSCRIPTS)
        return out
    if tag == "mfrac" and n == 2:
        return f"{_grouped(parts[0])}/{_grouped(parts[1])}"
    if tag == "msqrt":
        return f"√{_grouped(''.join(parts))}"
    if tag == "mroot" and n == 2:
        return f"{_script('', parts[1], '^', SUPERSCRIPTS)}√{_grouped(parts[0])}"
    return " " if tag == "mspace" else None


def _table(node: Node, kids: list[Node]) -> str:
    # An aligned block's cells are the halves of one line, and KaTeX sets a tag in a
    # full-width table beside the formula; a matrix's cells are its entries.
    spaced = "right left" in node.attrs.get("columnalign", "") or "width" in node.attrs
    rows = [[_plain(cell) for cell in row.children if cell.tag] for row in kids]
    return "; ".join((" " if spaced else ", ").join(c for c in row if c) for row in rows)


def _core(node: Node) -> Node:
    """The element a style or a one-child row wraps (``\\tfrac`` is a style around a fraction)."""
    while node.tag in ("mstyle", "mrow", "mpadded") and len(node.children) == 1:
        node = node.children[0]
    return node


def _row(kids: list[Node], parts: list[str]) -> str:
    """Children read left to right, spaced as a reader would type them."""
    out = ""
    for i, (kid, part) in enumerate(zip(kids, parts, strict=True)):
        before = kids[i - 1] if i > 0 else None
        after = kids[i + 1] if i + 1 < len(kids) else None
        binary = before is not None and (before.tag != "mo" or parts[i - 1] in POSTFIX)
        fraction = _core(kid).tag == "mfrac"
        joined = (before is not None and before.tag != "mo") or (
            after is not None and (after.tag != "mo" or _plain(after) in "([{")
        )
        if fraction and joined:
            out += f"({part})"  # (1/2)ϕ², not 1/2ϕ²
        elif kid.tag == "mo" and part in SPACED and binary:
            out += f" {part} "
        elif kid.tag == "mo" and part == ",":
            out += ", "
        elif part[:1].isalnum() and (
            OPEN_SCRIPT_RE.search(out)
            or (kid.tag == "mi" and len(part) > 1 and out[-1:].isalnum())
        ):
            out += " " + part  # n_i n_j and i sin ϕ, not n_in_j and isin ϕ
        else:
            out += part
    return out


def _plain(node: Node) -> str:
    """The plain rendering of one MathML node."""
    if not node.tag:
        # Function application (sin x) is a space; invisible times (2x) is nothing.
        return " " if node.text == "\u2061" else node.text.replace("\u2062", "").strip()
    if node.tag in ("annotation", "mphantom"):
        return ""
    kids = [
        c
        for c in node.children
        if c.tag not in ("annotation", "mphantom") and (c.tag or c.text.strip())
    ]
    if node.tag == "mtable":
        return _table(node, kids)
    parts = [_plain(c) for c in kids]
    laid_out = _layout(node.tag, node.attrs, parts)
    return laid_out if laid_out is not None else _row(kids, parts)


def mathml_text(mathml: str) -> str:
    """A plain, one-line rendering of a MathML formula: ``x^2``, ``(a+b)/2``, ``√x``."""
    parser = _MathMLTree()
    parser.feed(mathml)
    parser.close()
    return re.sub(r"\s+", " ", _plain(parser.root)).strip()


def _element_end(page_html: str, start: int, tag: str) -> int:
    """Where the element opened at ``start`` (a ``tag``) ends, nesting respected; -1 if never."""
    depth = 0
    for found in re.finditer(rf"<{tag}\b|</{tag}\s*>", page_html[start:], re.IGNORECASE):
        depth += -1 if found.group(0).startswith("</") else 1
        if depth == 0:
            return start + found.end()
    return -1


def without_excluded(page_html: str) -> str:
    """``page_html`` without its elements marked ``data-search-exclude`` and its solutions."""
    out: list[str] = []
    pos = 0
    while True:
        marks = (EXCLUDED_RE.search(page_html, pos), SOLUTION_RE.search(page_html, pos))
        found = [m for m in marks if m is not None]
        if not found:
            break
        first = min(found, key=lambda m: m.start())
        end = _element_end(page_html, first.start(), first.group(1))
        if end < 0:  # unclosed: everything after it is left out
            out.append(page_html[pos : first.start()])
            return "".join(out)
        out.append(page_html[pos : first.start()])
        pos = end
    out.append(page_html[pos:])
    return "".join(out)


def katex_as_text(page_html: str) -> str:
    """``page_html`` with every KaTeX formula replaced by its plain rendering (HTML-escaped).

    A formula is the ``<span class="katex">`` element and everything up to its matching
    ``</span>``; KaTeX's output has no other tags that could hold a span. A formula without
    MathML is dropped; an unclosed one ends the scan there.
    """
    out: list[str] = []
    pos = 0
    while (start := page_html.find(KATEX_OPEN, pos)) >= 0:
        depth = 0
        end = -1
        for tag in SPAN_TAG_RE.finditer(page_html, start):
            depth += 1 if tag.group(0) == "<span" else -1
            if depth == 0:
                end = tag.end()
                break
        if end < 0:
            break
        mathml = MATH_RE.search(page_html, start, end)
        out.append(page_html[pos:start])
        if mathml is not None:
            out.append(html.escape(mathml_text(mathml.group(0)), quote=False))
        pos = end
    out.append(page_html[pos:])
    return "".join(out)


def indexed_text(page_html: str) -> str:
    """What the search plugin is given of a page: no solutions, formulas as plain text."""
    return katex_as_text(without_excluded(page_html))


#: The pages' own content while the search plugin reads the indexed text, by page.
_CONTENT: dict[str, str] = {}


# Before every plugin's on_page_context: the search plugin indexes page.content there.
@event_priority(100)
def _index_text(context: Any, page: Page, config: Any, nav: Any) -> Any:
    if page.content is not None:
        _CONTENT[page.file.src_uri] = page.content
        page.content = indexed_text(page.content)
    return context


# After them, before the page is rendered: the page shows its own content.
@event_priority(-100)
def _restore_content(context: Any, page: Page, config: Any, nav: Any) -> Any:
    content = _CONTENT.pop(page.file.src_uri, None)
    if content is not None:
        page.content = content
    return context


on_page_context = CombinedEvent(_index_text, _restore_content)
