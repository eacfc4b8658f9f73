r"""The notation page lists every symbol the site's formulas use, each with one meaning.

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
symbols of a row in inline math. The tests read the display equations and the inline math of
every page in ``docs/`` (the chapters, the exercises with their solutions, the appendix) and
the first column of those tables with the same tokenizer, and check that each symbol of a
formula is in some row, and that no symbol is in two rows (one meaning each).

A row's last column links where the symbol is defined: a display, by ``\eqref``, that holds
the row's symbols and comes no later than the first display of a chapter that uses them (or
a display of the appendix, which defines the tools of every chapter), or a section whose
formulas hold them.

One meaning on every page cannot be read off the symbols alone; what a test can read is a
page that gives a listed symbol a meaning in words: "let $N$ be the batch size", "where
$c_2$ is the sum of the minors", "$\varepsilon$ denotes ...", "write $h$ for ...". Each such
definition must agree with the symbol's row: at least one word of the meaning it gives is in
the row (which names any meaning local to one page, with the page). A meaning given without
such words ("two spins by $\varepsilon$ each") is beyond this test and is for the reader.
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
    cup cap forall exists equiv sim propto circ log iff Longrightarrow implies lvert rvert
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
#: The site's macro for a bold vector, read as the bold the pages write by hand.
VECT = re.compile(r"\\vect\s*\{\s*(\\[A-Za-z]+|[A-Za-z])\s*\}")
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
    tex = VECT.sub(
        lambda m: ("\\boldsymbol" if m.group(1).startswith("\\") else "\\mathbf") + m.group(1), tex
    )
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


FENCES = re.compile(r"^([ \t]*)(`{3,}|~{3,}).*?^\1\2[ \t]*$", re.DOTALL | re.MULTILINE)
DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.DOTALL)
CODE_SPAN = re.compile(r"`[^`\n]+`")


def prose_inline_math(markdown: str) -> list[str]:
    """The TeX of every ``$...$`` of a page outside displays, fenced code and code spans."""
    body = DISPLAY.sub(" ", FENCES.sub("", markdown))
    return inline_math(CODE_SPAN.sub(" ", body))


#: The math of a page, displays and inline (each formula as it is quoted in a failure).
MATH = {"display": (display_math, "{}"), "inline": (prose_inline_math, "${}$")}


@pytest.mark.parametrize("kind", list(MATH))
@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(DOCS)))
def test_every_symbol_of_the_math_is_on_the_notation_page(page: Path, kind: str) -> None:
    math_of, quoted = MATH[kind]
    listed = set().union(*(found for found, _ in notation_rows()))
    missing: dict[str, str] = {}
    for tex in math_of(page.read_text(encoding="utf-8")):
        for symbol in sorted(symbols(tex) - listed):
            missing.setdefault(symbol, " ".join(tex.split())[:90])
    assert not missing, f"{page.name}: symbols not on docs/notation.md:\n" + "\n".join(
        f"  {s}   in: {quoted.format(where)}" for s, where in missing.items()
    )


def test_inline_math_is_read_outside_code() -> None:
    page = "A $\\mathbf h$ and `$x$` in code,\n\n```python\ny = '$q$'\n```\n\n$$\nz\n$$\n"
    assert prose_inline_math(page) == ["\\mathbf h"]


# --- "Defined in": each row's link lands where its symbols are -------------------------------

EQREF = re.compile(r"\\eqref\{(eq:[^{}]+)\}")
EXREF = re.compile(r"\\exref\{(ex-[^{}]+)\}")
SECTION_LINK = re.compile(r"\]\(([a-z0-9/-]+\.md)#([a-z0-9-]+)\)")
LABEL = re.compile(r"\\label\{(eq:[^{}]+)\}")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*(?:\{[^{}]*\})?\s*$", re.MULTILINE)
APPENDIX = "appendix.md"


def chapter_order() -> list[str]:
    """The pages of ``nav`` in order (``mkdocs.yml``), as paths relative to ``docs/``."""
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8").split("\nnav:\n", 1)[1]
    nav = nav.split("\n\n", 1)[0]
    return re.findall(r"^\s*-\s+(?:[^:\n]+:\s+)?(\S+\.md)\s*$", nav, re.MULTILINE)


def displays_by_label() -> dict[str, tuple[str, str]]:
    """label -> (page, TeX of its display), for every labelled display of ``docs/``."""
    found = {}
    for page in pages():
        for tex in display_math(page.read_text(encoding="utf-8")):
            for label in LABEL.findall(tex):
                found[label] = (str(page.relative_to(DOCS)), tex)
    return found


def _slug(heading: str) -> str:
    text = re.sub(r"\$[^$]*\$|`", "", heading).lower()
    return re.sub(r"[\s]+", "-", re.sub(r"[^\w\s-]", "", text)).strip("-")


def section_math(page: str, anchor: str) -> list[str]:
    """The formulas (displays and inline) of the section of ``page`` whose anchor is given."""
    text = FENCES.sub("", (DOCS / page).read_text(encoding="utf-8"))
    heads = list(HEADING.finditer(text))
    for i, head in enumerate(heads):
        ids = (
            re.findall(r"#([A-Za-z0-9-]+)", head.group(0).split("{", 1)[-1])
            if "{" in (head.group(0))
            else []
        )
        if anchor in ids or _slug(head.group(2)) == anchor:
            level = len(head.group(1))
            end = next((h.start() for h in heads[i + 1 :] if len(h.group(1)) <= level), len(text))
            body = text[head.end() : end]
            return display_math(body) + prose_inline_math(body)
    return []


def defined_links(
    text: str | None = None,
) -> list[tuple[set[str], str, list[str], list[tuple[str, str]]]]:
    """(symbols, row, eq labels, (page, anchor) links) of each row with math in its first cell."""
    out = []
    for found, line in notation_rows(text):
        if not found:
            continue
        last = line.strip().strip("|").split("|")[-1]
        sections = SECTION_LINK.findall(last) + [("exercises.md", x) for x in EXREF.findall(last)]
        out.append((found, line, EQREF.findall(last), sections))
    return out


def _held(tex: str) -> set[str]:
    """The symbols of a formula, and the letters that carry an index there (sigma of sigma_1)."""
    bare = re.sub(rf"_(?:\{{[{INDEX}]+\}}|[{INDEX}])", " ", tex)
    return symbols(tex) | symbols(bare)


#: Chapter 1 states the result before the chapters that define its symbols: its displays
#: are not counted as first uses.
PREVIEW = "rotations-as-exponentials.md"


def link_faults(text: str | None = None) -> list[str]:
    """Rows whose "Defined" link misses their symbols, or lands after a chapter uses them."""
    labels = displays_by_label()
    order = [p for p in chapter_order() if p not in ("index.md", PREVIEW)]
    rank = {page: i for i, page in enumerate(order)}
    first: dict[str, str] = {}  # symbol -> the first page in nav order whose displays use it
    for page in order:
        for tex in display_math((DOCS / page).read_text(encoding="utf-8")):
            for symbol in symbols(tex):
                first.setdefault(symbol, page)
    faults = []
    for found, line, eqs, sections in defined_links(text):
        where = line[:70]
        if not eqs and not sections:
            faults.append(f"no link: {where}")
            continue
        targets: list[tuple[str, str, set[str]]] = []  # (name, page, symbols held)
        for label in eqs:
            if label not in labels:
                faults.append(f"unknown {label}: {where}")
                continue
            page, tex = labels[label]
            targets.append((label, page, _held(tex)))
        for page, anchor in sections:
            math = section_math(page, anchor)
            if not math:
                faults.append(f"no section {page}#{anchor}: {where}")
            targets.append((f"{page}#{anchor}", page, set().union(*map(_held, math))))
        local = "named where" in line
        for symbol in sorted(found):
            holding = [(name, page) for name, page, held in targets if symbol in held]
            if not holding:
                faults.append(f"{symbol} not in {[n for n, _, _ in targets]}: {where}")
            elif symbol in first and not local:
                early = [
                    name
                    for name, page in holding
                    if page in (APPENDIX, PREVIEW)
                    or rank.get(page, len(order)) <= rank[first[symbol]]
                ]
                if not early:
                    faults.append(
                        f"{holding[0][0]} is later than {first[symbol]}, which uses {symbol}:"
                        f" {where}"
                    )
    return faults


def test_each_defined_link_lands_on_its_symbols() -> None:
    faults = link_faults()
    assert not faults, "docs/notation.md:\n" + "\n".join(f"  {f}" for f in faults)


def test_a_link_that_misses_its_symbol_is_found() -> None:
    table = (
        "| Symbol | Meaning | Defined |\n|---|---|---|\n"
        "| $\\varepsilon$ | the machine epsilon | \\eqref{eq:half-angle} |\n"
        "| $N$ | a number of terms | \\eqref{eq:terms-needed} |\n"
        "| $\\phi$ | the angle | \\eqref{eq:axis-angle} |\n"
    )
    faults = link_faults(table)
    assert any("varepsilon" in f and "eq:half-angle" in f for f in faults)
    assert any(f.startswith("eq:terms-needed is later") for f in faults)
    assert not any("\\phi" in f for f in faults)


# --- One meaning: a definition in words agrees with the row ----------------------------------

#: "let $X$ be ...", "where $X$ is ...", "$X$ denotes ...", "write $X$ for ...".
DEFINITION = re.compile(
    r"\b[Ll]et\s+\$(?P<a>[^$]+)\$\s+be\s+(?P<pa>[^.;:,($]+)"
    r"|\b[Ww]here\s+\$(?P<b>[^$]+)\$\s+is\s+(?P<pb>(?:the|an?)\s[^.;:,($]+)"
    r"|\$(?P<c>[^$]+)\$\s+(?:denotes|stands for)\s+(?P<pc>[^.;:,($]+)"
    r"|\b[Ww]rite\s+\$(?P<d>[^$]+)\$\s+for\s+(?P<pd>[^.;:,($]+)"
)
STOP_WORDS = _words(
    """
    the and for with that this are its one all any not but has have from into where which
    whose when then than each every some more less most also only here there what named used
    """
)


def _meaning_words(text: str) -> set[str]:
    """The words of a meaning, cut to five letters (so "rotated" meets "rotation")."""
    text = re.sub(r"\$[^$]*\$|\\[a-z]+\{[^{}]*\}|\]\([^)]*\)", " ", text)
    return {w.lower()[:5] for w in re.findall(r"[A-Za-z]{3,}", text)} - {w[:5] for w in STOP_WORDS}


def second_meanings(page_text: str, table: str | None = None) -> list[str]:
    """Definitions in words, on one page, of a listed symbol with a meaning not in its row."""
    rows = notation_rows(table)
    body = CODE_SPAN.sub(" ", DISPLAY.sub(" ", FENCES.sub("", page_text)))
    faults = []
    for match in DEFINITION.finditer(body):
        tex = next(match.group(g) for g in "abcd" if match.group(g))
        phrase = next(match.group("p" + g) for g in "abcd" if match.group("p" + g))
        defined = symbols(re.split(r"=|\\in\b|\\[lg]e\b|<|>", tex)[0])
        if len(defined) != 1:
            continue
        (symbol,) = defined
        meanings = [
            line.strip().strip("|").split("|")[1] for found, line in rows if symbol in found
        ]
        if not meanings or any("named where" in m for m in meanings):
            continue
        said = _meaning_words(" ".join(phrase.split()[:6]))
        if said and not said & set().union(*map(_meaning_words, meanings)):
            faults.append(f"{symbol}: {' '.join(match.group(0).split())[:80]!r}")
    return faults


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(DOCS)))
def test_a_definition_in_words_agrees_with_the_notation_row(page: Path) -> None:
    faults = second_meanings(page.read_text(encoding="utf-8"))
    assert not faults, f"{page.name}: a second meaning, not in its row of docs/notation.md:\n" + (
        "\n".join(f"  {f}" for f in faults)
    )


def test_a_symbol_with_two_meanings_in_inline_math_is_found() -> None:
    page = (
        "# A page\n\nLet $\\varepsilon$ be the length of a short spin, and let $N$ be a\n"
        "number of terms. In a solution, where $c_2$ is the sum of the principal minors,\n"
        "```python\n# let $h$ be anything in code\n```\n"
    )
    faults = second_meanings(page)
    assert [f.split(":")[0] for f in faults] == ["\\varepsilon", "x_i"]
    # The same page with the meanings the rows give passes.
    agreed = page.replace("the length of a short spin", "the machine epsilon").replace(
        "the sum of the principal minors", "the second component of a vector"
    )
    assert second_meanings(agreed) == []
