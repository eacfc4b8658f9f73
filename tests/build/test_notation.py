r"""The notation page lists every symbol the site's display equations use, each with one meaning.

A *symbol* here is what a reader has to look up: a single letter in its font (``x``,
``\mathbf n``, ``\boldsymbol\omega``, ``\mathbb R``), a Greek letter, a named function or
operator (``\sin``, ``\operatorname{tr}``), a site macro (``\cross``) or a norm sign
(``\|\cdot\|_F``). Layout commands (``\frac``, ``\left``, ``\quad``) and the signs of
ordinary arithmetic and order (``=``, ``\le``, ``\sum``, ``\int``, ``\infty``) are not symbols
in that sense and are skipped; the two sets are spelled out below. In a subscript, the letters
``i, j, k, l, m`` are indices, whatever they mean elsewhere: a letter whose whole subscript
is indices is a component or an entry (``n_1``, ``a_{ij}``: the symbol ``x_i``), and an
index in a longer subscript (``\sum_{i,j}``) is the symbol ``{}_i``. So the index ``i`` is a
different symbol from the imaginary unit ``i``.

The notation page (``docs/notation.md``) is a set of tables whose first column holds the
symbols of a row in inline math. The tests read the display equations of every page in
``docs/`` and the first column of those tables with the same tokenizer, and check that each
symbol of a display is in some row, and that no symbol is in two rows (one meaning each).
"""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
NOTATION = DOCS / "notation.md"


def _words(text: str) -> set[str]:
    return set(text.split())


#: Commands that arrange a formula and mean nothing by themselves.
LAYOUT = _words(
    """
    frac tfrac dfrac left right bigl bigr Bigl Bigr big Big biggl biggr quad qquad begin end
    text tag substack limits displaystyle label restate eqref phantom mathrm mathbf
    boldsymbol mathbb mathfrak operatorname operatorname* mathcal smallmatrix
    """
)
#: Ordinary arithmetic, order and logic, read the same in every book.
STANDARD = _words(
    """
    le ge lt gt ne neq approx to in infty pm mp sum int prod sqrt cdots dots ldots vdots
    ddots gtrsim lesssim leftrightarrow leftarrow rightarrow mapsto square min max lim ln
    exp sin cos tan arccos arcsin arctan det lfloor rfloor lceil rceil cdot mid colon subset
    cup cap forall exists equiv sim propto circ log iff Longrightarrow implies
    """
)
#: Subscripts made only of these are indices: a_{ij} is an entry, n_1 a component.
INDEX = "0123456789ijklm"
COMPONENT = "x_i"
INDEX_IN_SUBSCRIPT = "{}_i"
TRANSPOSE = "{}^T"
ENVIRONMENTS = re.compile(r"\\(begin|end)\{[a-z*]+\}")
TEXT_ARGS = re.compile(r"\\(?:text|label|restate|eqref|tag)\{[^{}]*\}")
OPERATOR = re.compile(r"\\operatorname\*?\{([^{}]*)\}")
FONT = re.compile(
    r"\\(mathbf|boldsymbol|mathbb|mathfrak|mathrm|mathcal)\s*(\{[^{}]*\}|\\[A-Za-z]+|[A-Za-z])"
)
TOKEN = re.compile(r"\\[A-Za-z]+|\\.|[A-Za-z]+|_\{|_|\^\{|\^|\{|\}|.", re.DOTALL)
SPACES = re.compile(r"\\[,;:! ]|~")
MULTI_LETTER = {"SO", "fl", "so", "atan", "vee", "diag", "tr", "Re", "Im", "arg"}


def display_math(markdown: str) -> list[str]:
    """The TeX of every ``$$ ... $$`` display of a page, fenced code left out."""
    fences = re.compile(r"^([ \t]*)(`{3,}|~{3,}).*?^\1\2[ \t]*$", re.DOTALL | re.MULTILINE)
    body = fences.sub("", markdown)
    return [m.group(1) for m in re.finditer(r"\$\$(.+?)\$\$", body, re.DOTALL)]


def inline_math(text: str) -> list[str]:
    return re.findall(r"(?<![\\$])\$([^$]+?)\$", text)


def _norm_symbol(tex: str, start: int) -> str:
    """The norm that opens at ``tex[start]`` (``\\|``): named by the subscript after its close."""
    depth, i = 0, start + 2
    while i < len(tex):
        if tex.startswith(r"\|", i):
            if depth == 0:
                sub = re.match(r"\s*_\s*(\{[^{}]*\}|[A-Za-z0-9])", tex[i + 2 :])
                return r"\|\cdot\|" + ("_" + sub.group(1).strip("{}") if sub else "")
            i += 2
            continue
        depth += {"{": 1, "}": -1}.get(tex[i], 0)
        i += 1
    return r"\|\cdot\|"


def symbols(tex: str) -> set[str]:
    """The symbols of one formula (see the module docstring)."""
    found: set[str] = set()
    tex = re.sub(r"\\[lr]?Vert", r"\\|", tex)
    tex = ENVIRONMENTS.sub(" ", tex)
    tex = TEXT_ARGS.sub(" ", tex)
    for name in OPERATOR.findall(tex):
        found.add(r"\operatorname{" + name.replace(r"\,", "").replace(" ", "") + "}")
    tex = OPERATOR.sub(" ", tex)
    # Norms first, named by their subscript; then the subscript is no longer the norm's.
    i = 0
    out = []
    while i < len(tex):
        if tex.startswith(r"\|", i):
            name = _norm_symbol(tex, i)
            found.add(name)
            out.append(" ")
            # skip to the closing \| and its subscript
            close = tex.find(r"\|", i + 2)
            j = close + 2 if close >= 0 else len(tex)
            sub = re.match(r"\s*_\s*(\{[^{}]*\}|[A-Za-z0-9])", tex[j:])
            inner = tex[i + 2 : close if close >= 0 else len(tex)]
            out.append(inner)
            i = j + (sub.end() if sub else 0)
            continue
        out.append(tex[i])
        i += 1
    tex = "".join(out)

    def font(match: re.Match[str]) -> str:
        kind, arg = match.group(1), match.group(2).strip("{}").strip()
        if kind == "mathrm" and len(arg) > 1:
            found.add(arg)
            return " "
        found.add(f"\\{kind}{{{arg}}}")
        return " "

    # A font command's letter keeps its subscripts: \mathbf n_1 is the bold n, index 1.
    tex = FONT.sub(font, tex)
    tex = SPACES.sub(" ", tex)
    # An index-only subscript: on a letter or a Greek letter it makes a component or entry
    # (one symbol, x_i); after anything else (a font's letter, a bracket) it is dropped.
    index = rf"_(?:\{{[{INDEX}]+\}}|[{INDEX}])"
    tex = re.sub(rf"(?<![\\A-Za-z])[A-Za-z]{index}", r" \\xcomponent ", tex)
    tex = re.sub(
        rf"\\([A-Za-z]+)({index})",
        lambda m: (
            " " + m.group(0).replace(m.group(2), "_{" + m.group(2)[1:].strip("{}") + ",}")
            if m.group(1) in STANDARD or m.group(1) in LAYOUT
            else r" \xcomponent "
        ),
        tex,
    )
    tex = re.sub(index, " ", tex)
    tex = re.sub(r"\^(?:\{T\}|T)(?![A-Za-z])", r" \\xtranspose ", tex)
    subscript_depth: list[int] = []  # brace depths at which a subscript group opened
    depth = 0
    pending_sub = False
    for token in TOKEN.findall(tex):
        if token.isspace() or token in "0123456789":
            pending_sub = False
            continue
        if token == "_{":
            subscript_depth.append(depth)
            depth += 1
            continue
        if token == "_":
            pending_sub = True
            continue
        if token in ("^{", "{"):
            depth += 1
            continue
        if token == "^":
            continue
        if token == "}":
            depth -= 1
            if subscript_depth and subscript_depth[-1] == depth:
                subscript_depth.pop()
            continue
        in_subscript = pending_sub or bool(subscript_depth)
        pending_sub = False
        if token in (r"\xcomponent", r"\xtranspose"):
            found.add(COMPONENT if token == r"\xcomponent" else TRANSPOSE)
            continue
        if token.startswith("\\"):
            name = token[1:]
            if name in LAYOUT or name in STANDARD or not name.isalpha():
                continue
            found.add(token)
            continue
        if token.isalpha():
            if token in MULTI_LETTER:
                found.add(token)
                continue
            for letter in token:  # "ab" in TeX is a times b
                found.add(INDEX_IN_SUBSCRIPT if in_subscript and letter in INDEX else letter)
    return found


def notation_rows(text: str | None = None) -> list[tuple[set[str], str]]:
    """(symbols, row text) for each row of the notation page's tables."""
    rows = []
    if text is None:
        text = NOTATION.read_text(encoding="utf-8")
    for line in text.splitlines():
        if not line.startswith("|") or set(line) <= set("|-: "):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not cells or cells[0].lower() in ("symbol", "symbols"):
            continue
        found: set[str] = set()
        for tex in inline_math(cells[0]):
            found |= symbols(tex)
        rows.append((found, line))
    return rows


def pages() -> list[Path]:
    return sorted(p for p in DOCS.rglob("*.md") if p != NOTATION)


def test_the_tokenizer_reads_fonts_norms_and_indices() -> None:
    found = symbols(
        r"\bigl\| e^{\phi\cross{\mathbf n}} - S_N \bigr\|_2 = \|A\|_F + a_{ij}"
        r" + \boldsymbol\omega + \operatorname{tr} R^T + \sum_{i,j} \frac{x^k}{k!} \label{eq:x}"
    )
    assert found == {
        r"\|\cdot\|_2",
        r"\|\cdot\|_F",
        "e",
        r"\phi",
        r"\cross",
        r"\mathbf{n}",
        "S",
        "N",
        "A",
        "x_i",
        r"\boldsymbol{\omega}",
        r"\operatorname{tr}",
        "R",
        "{}^T",
        "{}_i",
        "x",
        "k",
    }
    # The imaginary unit and an index are told apart by where they stand.
    assert symbols(r"e^{i\phi} = \sum_{i} a_i") == {"e", "i", r"\phi", "{}_i", "x_i"}


def given_twice(text: str | None = None) -> dict[str, list[str]]:
    """The symbols of the notation tables that stand in more than one row."""
    rows: dict[str, list[str]] = defaultdict(list)
    for found, line in notation_rows(text):
        for symbol in found:
            rows[symbol].append(line)
    return {s: lines for s, lines in rows.items() if len(lines) > 1}


def test_a_symbol_in_two_rows_is_found() -> None:
    table = (
        "| Symbol | Meaning |\n|---|---|\n| $c$ | cos phi |\n| $x$, $c$ | two |\n"
        "| $c_N$ | a partial sum |\n| $\\mathbf c$ | a vector |\n"
    )
    assert set(given_twice(table)) == {"c"}
    assert len(given_twice(table)["c"]) == 3


def test_the_notation_page_gives_each_symbol_one_meaning() -> None:
    twice = given_twice()
    assert not twice, "symbols in more than one row of docs/notation.md:\n" + "\n".join(
        f"  {s}:\n" + "\n".join(f"    {line[:100]}" for line in lines)
        for s, lines in twice.items()
    )


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(DOCS)))
def test_every_symbol_of_a_display_is_on_the_notation_page(page: Path) -> None:
    listed = set().union(*(found for found, _ in notation_rows()))
    missing: dict[str, str] = {}
    for tex in display_math(page.read_text(encoding="utf-8")):
        for symbol in sorted(symbols(tex) - listed):
            missing.setdefault(symbol, " ".join(tex.split())[:90])
    assert not missing, f"{page.name}: symbols not on docs/notation.md:\n" + "\n".join(
        f"  {s}   in: {where}" for s, where in missing.items()
    )
