r"""A Jupyter notebook for each chapter with code, built from the chapter's Markdown source.

A notebook holds, in page order, the chapter's title, every heading with the opening of its
section (the first paragraph, and the display and paragraph after it when it leads into a
display), and every ``pycon`` doctest session of the page as code cells, each session
cut into one cell per printed result (so that a cell shows what the page shows after it),
with the paragraph that introduces the session before it. A paragraph that opens with a bold
title (an exercise's statement) is kept before the code that belongs to it. Links, equation
and figure references point at the site (``\eqref{eq:x}`` becomes a link "(8.2)"), math
stays TeX for Jupyter to render, the site's own macros (``\cross``) are expanded. What the
page folds (a proof) the notebook folds: its text in ``<details>``, its code cells hidden.

An exercise (a heading labelled ``{#ex-...}`` that :class:`Links` numbers) is one text cell:
"Exercise 8.1 (title), difficulty 2", its statement, its hint folded, and links to it and to
its solution on the site. When the site has a solutions book for it, the solution is left out,
text and code: "Run all" computes no answer. An exercise with a computable answer then gets a
self-check (:mod:`rodrigues_site.self_checks`): the student assigns ``answer`` and a cell says
"right" or "not yet".

The first code cell installs what the kernel lacks, then imports the library: the library's
own wheel, which the cell carries base64-encoded (``rodrigues`` is not on PyPI, and a notebook
downloaded alone has no site to fetch it from), with its ``reference`` extra and the
dependencies pip takes from the package index; and each other package the chapter's examples
import that the kernel lacks (SciPy, which two chapters compare with). When pip cannot
install them, the cell stops with the exact command to run.

Links point at the site only when the build has its public address (``site_url``): without
one, a reference keeps its number as plain text, since a relative link would be dead in a
notebook that left the site.

The notebooks are written by :mod:`nbformat` with fixed cell ids and no execution counts or
timestamps, so that two builds give the same bytes; :func:`archive` zips them with fixed
dates. Used by ``scripts/rodrigues_site/hooks/notebooks.py`` at build time, and by the tests.
"""

from __future__ import annotations

import ast
import base64
import io
import posixpath
import re
import string
import sys
import textwrap
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from rodrigues_site.labels import EQREF_RE, LABEL_RE, REFERENCE_RES, RESTATE_RE
from rodrigues_site.labels import anchor as target_anchor
from rodrigues_site.paths import ROOT
from rodrigues_site.self_checks import CHECK_SOURCE, CHECKS, TAG

#: Where the site's TeX macros are defined, once for KaTeX.
KATEX_SERVER = ROOT / "scripts" / "rodrigues_site" / "hooks" / "katex_server.js"
#: The site folder of the notebooks, the wheel and the archive.
SITE_DIR = "notebooks"
ARCHIVE = "rodrigues-notebooks.zip"
#: The library's extra that the first cell installs too (mpmath: the exercises use it).
EXTRA = "reference"
#: A doctest that raises: the cell carries the tag nbclient honours and Jupyter shows.
RAISES = "raises-exception"
#: The date stamped on every member of the archive (zip cannot store none).
ZIP_DATE = (2026, 1, 1, 0, 0, 0)

FENCE_OPEN_RE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,})[ \t]*(?P<lang>[\w-]*)")
HEADING_RE = re.compile(
    r"^(?P<hashes>#{1,6})[ \t]+(?P<title>.*?)[ \t]*(?:\{(?P<attrs>[^}]*)\})?[ \t]*$"
)
HEADING_ID_RE = re.compile(r"(?:^|\s)#([A-Za-z][\w.:-]*)")
EXERCISE_WORD_RE = re.compile(r"^Exercise\b")
LIST_RE = re.compile(r"^([-*+]|\d+\.)[ \t]")
#: The folded blocks of an exercise (``??? tip "Hint"``, ``??? success "Solution"``).
HINT = "Hint"
SOLUTION = "Solution"
MACRO_RE = re.compile(r'^\s*"(?P<name>\\\\[A-Za-z]+)":\s*"(?P<body>(?:[^"\\]|\\.)*)",?\s*$')
# [text][rodrigues.module.name]: a mkdocstrings cross-reference.
AUTOREF_RE = re.compile(r"\[(?P<text>[^\]]+)\]\[(?P<id>[^\]]*)\]")
# [text](target): an inline link (no nested brackets in the site's prose).
LINK_RE = re.compile(r"\[(?P<text>[^\]]+)\]\((?P<target>[^)\s]+)\)")
ATTR_LIST_RE = re.compile(r"[ \t]*\{[ \t]*[#.:][^}]*\}")
FOOTNOTE_RE = re.compile(r"\[\^[^\]]+\]")
# Blocks that are not prose: HTML, admonition titles, tables, lists, quotes.
NOT_PROSE_RE = re.compile(r"^(<|!!!|\?\?\?|\||[-*+][ \t]|\d+\.[ \t]|>|\[\^)")
BOLD_LEAD_RE = re.compile(r"^\*\*[^*]+\*\*")
# An admonition's first line; ??? makes it a folded one (pymdownx.details).
ADMONITION_RE = re.compile(r'^(?P<marker>\?\?\?\+?|!!!)[ \t]+[\w-]+(?:[ \t]+"(?P<title>[^"]*)")?')
# A paragraph that ends a sentence (and so may end a section's short text).
SENTENCE_END_RE = re.compile(r"[.!?][)*_\s]*$")
#: At most this many blocks of a section's opening make its short text.
SHORT_TEXT_BLOCKS = 4
#: How a reference reads in a notebook, by kind: its number, and where the label is
#: unknown, some words (None: the reference as written).
REFERENCE_TEXT: dict[str, tuple[str, str | None]] = {
    "equation": ("({})", None),
    "figure": ("Figure {}", "the figure"),
    "exercise": ("Exercise {}", "the exercise"),
}


@dataclass(frozen=True)
class Links:
    """Where the page's references point: the site's address and its numbered targets."""

    site_url: str
    #: label (``eq:x``) -> (number, page URL); the anchor is ``#eq-x``.
    equations: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    #: figure id (``fig-x``) -> (number, page URL).
    figures: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    #: mkdocstrings identifier (``rodrigues.cross.hat``) -> page URL; the anchor is the id.
    api: Mapping[str, str] = field(default_factory=dict)
    #: exercise label (``ex-x``) -> (number, difficulty, page URL); the anchor is the label.
    exercises: Mapping[str, tuple[str, str, str]] = field(default_factory=dict)
    #: exercise label -> the URL of the solutions book that holds its solution.
    solutions: Mapping[str, str] = field(default_factory=dict)

    def url(self, page_url: str, anchor: str = "") -> str | None:
        """The page's public address, or None when the build has none (no link then)."""
        if not self.site_url:
            return None
        base = self.site_url if self.site_url.endswith("/") else self.site_url + "/"
        return base + page_url + (f"#{anchor}" if anchor else "")


@dataclass(frozen=True)
class Chapter:
    """A page as the notebook needs it."""

    src_uri: str  # convergence.md
    url: str  # convergence.html
    title: str  # the H1 as the site shows it, number included: "8. Convergence"
    markdown: str  # the source, front matter removed
    #: the ids of the page's headings below the H1, in page order (from the page's TOC).
    anchors: tuple[str, ...] = ()

    @property
    def stem(self) -> str:
        return posixpath.splitext(self.src_uri)[0].replace("/", "-")


@dataclass(frozen=True)
class Wheel:
    """The wheel the first cell carries and installs when the kernel lacks the library."""

    filename: str
    data: bytes


@dataclass
class Block:
    """A chunk of the page: a heading, a paragraph, a code fence or anything else."""

    kind: str  # "heading", "prose", "math" (a display), "pycon", "other"
    indent: int
    lines: list[str]
    level: int = 0
    anchor: str = ""  # a heading's id, from its attribute list

    @property
    def text(self) -> str:
        return textwrap.dedent("\n".join(self.lines)).strip("\n")


def folded(all_blocks: list[Block]) -> list[str | None]:
    """For each block, the title of the folded admonition (``??? success "Solution"``) it
    sits in, or None: what the page folds, the notebook folds too."""
    out: list[str | None] = []
    stack: list[tuple[int, str | None]] = []  # (indent, title if folded) of open admonitions
    for block in all_blocks:
        while stack and stack[-1][0] >= block.indent:
            stack.pop()
        out.append(next((title for _, title in reversed(stack) if title is not None), None))
        found = ADMONITION_RE.match(block.text) if block.kind == "other" else None
        if found:
            is_folded = found["marker"].startswith("???")
            stack.append((block.indent, (found["title"] or "Details") if is_folded else None))
    return out


def has_code(markdown: str) -> bool:
    """Whether the page holds a ``pycon`` session (so it gets a notebook)."""
    return any(b.kind == "pycon" for b in blocks(markdown))


def blocks(markdown: str) -> list[Block]:
    """The page cut into blocks at blank lines, a fenced block kept whole."""
    lines = markdown.splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
            continue
        indent = len(line) - len(line.lstrip())
        fence = FENCE_OPEN_RE.match(line)
        if fence:
            close = re.compile(rf"^{re.escape(fence['indent'])}{re.escape(fence['fence'])}[ \t]*$")
            j = i + 1
            while j < len(lines) and not close.match(lines[j]):
                j += 1
            body = lines[i + 1 : j]
            kind = "pycon" if fence["lang"] == "pycon" else "other"
            out.append(Block(kind, indent, [ln[indent:] for ln in body]))
            i = j + 1
            continue
        heading = HEADING_RE.match(line)
        if heading and indent == 0:
            found = HEADING_ID_RE.search(heading["attrs"] or "")
            anchor = found.group(1) if found else ""
            out.append(Block("heading", 0, [heading["title"]], len(heading["hashes"]), anchor))
            i += 1
            continue
        j = i
        while j < len(lines) and lines[j].strip() and not FENCE_OPEN_RE.match(lines[j]):
            j += 1
        chunk = lines[i:j]
        first = line.lstrip()
        kind = (
            "math" if first.startswith("$$") else "other" if NOT_PROSE_RE.match(first) else "prose"
        )
        out.append(Block(kind, indent, chunk))
        i = j
    return out


# ---------------------------------------------------------------------------------------
# Code cells


@dataclass
class Cell:
    """A code cell: the statements of a session up to and including one printed result."""

    source: str
    raises: bool = False


def session_cells(session: str) -> list[Cell]:
    """A doctest session cut after each example that prints something.

    Only the last statement of a cell shows its result in Jupyter, and a doctest example
    with no expected output printed nothing, so a cell that ends at each printed result shows
    exactly that result. Comment lines of the session stay in the cells.
    """
    cells: list[Cell] = []
    source: list[str] = []
    lines = textwrap.dedent(session).splitlines()
    in_code = False
    want: list[str] = []

    def close() -> None:
        if source:
            raises = bool(want) and want[0].startswith("Traceback (most recent call last)")
            cells.append(Cell("\n".join(source).rstrip("\n"), raises))
        source.clear()
        want.clear()

    for line in lines:
        stripped = line.strip()
        if line.startswith(">>>"):
            if want:
                close()
            source.append(line[4:] if len(line) > 3 else "")
            in_code = True
        elif in_code and (line.startswith("... ") or line.rstrip() == "..."):
            source.append(line[4:])
        elif stripped:
            want.append(line)
            in_code = False
        else:  # a blank line ends the expected output
            in_code = False
    close()
    return cells


# ---------------------------------------------------------------------------------------
# Prose


def macros(path: Path = KATEX_SERVER) -> dict[str, str]:
    r"""The site's TeX macros, read from the KaTeX server's table (``"\\cross": "..."``)."""
    out: dict[str, str] = {}
    inside = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if "MACROS" in line and "{" in line:
            inside = True
            continue
        if inside and line.strip().startswith("}"):
            break
        found = MACRO_RE.match(line) if inside else None
        if found:
            # The file holds JavaScript string literals: \\ is one backslash.
            out[found["name"].replace("\\\\", "\\")] = found["body"].replace("\\\\", "\\")
    return out


def expand_macros(tex: str, table: Mapping[str, str]) -> str:
    """Replace each one-argument macro of ``table`` by its body (``#1`` the braced argument)."""
    for name, body in table.items():
        pattern = re.compile(re.escape(name) + r"(?![A-Za-z])\s*")
        start = 0
        while (found := pattern.search(tex, start)) is not None:
            at = found.end()
            if "#1" not in body:
                tex = tex[: found.start()] + body + tex[at:]
                start = found.start() + len(body)
                continue
            if at >= len(tex) or tex[at] != "{":
                start = at
                continue
            depth, end = 0, at
            for end in range(at, len(tex)):
                depth += {"{": 1, "}": -1}.get(tex[end], 0)
                if depth == 0:
                    break
            argument = tex[at + 1 : end]
            replaced = body.replace("#1", argument)
            tex = tex[: found.start()] + replaced + tex[end + 1 :]
            start = found.start()  # the argument may hold the macro again
    return tex


def prose(text: str, chapter: Chapter, links: Links, table: Mapping[str, str]) -> str:
    """A paragraph of the page as notebook Markdown: references made links to the site."""

    def linked(text: str, url: str | None) -> str:
        return f"[{text}]({url})" if url else text

    targets: dict[str, Mapping[str, tuple[str, ...]]] = {
        "equation": links.equations,
        "figure": links.figures,
        "exercise": links.exercises,
    }

    def reference(kind: str) -> Callable[[re.Match[str]], str]:
        numbered = targets[kind]
        shown, unknown = REFERENCE_TEXT[kind]

        def sub(m: re.Match[str]) -> str:
            found = numbered.get(m["label"])
            if found is None:
                return m.group(0) if unknown is None else unknown
            # The number first, the page's URL last (an exercise has its difficulty between).
            url = links.url(found[-1], target_anchor(kind, m["label"]))
            return linked(shown.format(found[0]), url)

        return sub

    def autoref(m: re.Match[str]) -> str:
        page = links.api.get(m["id"])
        return linked(m["text"], links.url(page, m["id"]) if page else None)

    def link(m: re.Match[str]) -> str:
        target = m["target"]
        if re.match(r"^[a-z]+:", target):
            return m.group(0)
        path, _, anchor = target.partition("#")
        if path:
            base = posixpath.dirname(chapter.src_uri)
            path = posixpath.normpath(posixpath.join(base, path))
            path = re.sub(r"\.md$", ".html", path)
        else:
            path = chapter.url
        return linked(m["text"], links.url(path, anchor))

    text = ATTR_LIST_RE.sub("", text)
    text = FOOTNOTE_RE.sub("", text)
    for kind, pattern in REFERENCE_RES.items():
        text = pattern.sub(reference(kind), text)
    text = AUTOREF_RE.sub(autoref, text)
    text = LINK_RE.sub(link, text)
    return expand_macros(text, table)


def display(tex: str, links: Links, table: Mapping[str, str]) -> str:
    r"""A display of the page for Jupyter: ``\label`` and ``\restate`` become the number's tag."""

    def tag(m: re.Match[str]) -> str:
        found = links.equations.get(m["label"])
        return f"\\tag{{{found[0]}}}" if found else ""

    def number(m: re.Match[str]) -> str:
        found = links.equations.get(m["label"])
        return f"\\text{{({found[0]})}}" if found else m.group(0)

    tex = EQREF_RE.sub(number, RESTATE_RE.sub(tag, LABEL_RE.sub(tag, tex)))
    return expand_macros(tex, table)


def section_text(all_blocks: list[Block], heading: int) -> list[int]:
    """The blocks that open the section under ``all_blocks[heading]``: its first paragraph,
    and when that ends on a display (``... is``), the display and the paragraph after it."""
    out: list[int] = []
    for index in range(heading + 1, min(heading + 1 + SHORT_TEXT_BLOCKS, len(all_blocks))):
        block = all_blocks[index]
        if block.kind not in ("prose", "math") or (not out and block.kind == "math"):
            break
        out.append(index)
        if block.kind == "prose" and SENTENCE_END_RE.search(block.text):
            break
    return out


# ---------------------------------------------------------------------------------------
# The notebook


def imported_modules(sources: list[str]) -> set[str]:
    """The top-level modules that the code ``sources`` import (``scipy`` for ``scipy.linalg``)."""
    found: set[str] = set()
    for source in sources:
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Import):
                found |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                found.add(node.module.split(".")[0])
    return found


#: The first cell; ``$name`` fields are filled in by :func:`setup_source`.
SETUP_CELL = string.Template(
    """\
$header
import base64
import importlib
import importlib.util
import pathlib
import shlex
import subprocess
import sys
import tempfile

WHEEL = "$filename"
WANTED = {$wanted}


def install(wheel: str) -> None:
    missing = [module for module in WANTED if importlib.util.find_spec(module) is None]
    if not missing:
        return
    saved = pathlib.Path(tempfile.mkdtemp()) / WHEEL
    saved.write_bytes(base64.b64decode(wheel))
    specs = [
        f"{WANTED[module]} @ {saved.as_uri()}" if module == "rodrigues" else WANTED[module]
        for module in missing
    ]
    command = [sys.executable, "-m", "pip", "install", "--quiet", *specs]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    importlib.invalidate_caches()
    if done.returncode == 0:
        return
    # The wheel is kept beside the notebook, for the command below.
    kept = pathlib.Path.cwd() / WHEEL
    kept.write_bytes(saved.read_bytes())
    by_hand = [
        f"{kept.name}[$extra]" if module == "rodrigues" else WANTED[module] for module in missing
    ]
    print((done.stdout + done.stderr).strip()[-2000:], file=sys.stderr)
    raise RuntimeError(
        f"pip could not install {', '.join(missing)} into {sys.executable}. In a terminal, "
        f"in the folder {kept.parent}, with network access, run\\n\\n    "
        + shlex.join([sys.executable, "-m", "pip", "install", *by_hand])
        + "\\n\\n(if it says there is no module named pip, first run "
        + shlex.join([sys.executable, "-m", "ensurepip"])
        + "), then restart the kernel and run this cell again."
    )


install("$data")

import rodrigues

print("rodrigues", rodrigues.__version__)"""
)


def setup_source(wheel: Wheel, others: list[str]) -> str:
    """The first cell: install what is missing (the library from the wheel it carries, and
    the packages ``others`` that the cells import, by their PyPI names), then import it. Each
    is looked up on its own: a Python may have the library but not mpmath, say."""
    wanted = [f'"rodrigues": "rodrigues[{EXTRA}]"']
    wanted += [f'"{name}": "{name}"' for name in sorted(others)]
    named = "".join(f", and {name}" for name in sorted(others) if name not in ("numpy", "mpmath"))
    header = (
        "Run this cell first. It installs what this Python lacks, then imports the library: "
        "rodrigues from its wheel, which this cell carries base64-encoded in the call "
        "install(...) below (the notebook needs no other file), with numpy and mpmath (for "
        f"the high-precision checks){named}, by pip from the package index. If pip cannot "
        "install them (no network, or no pip in this Python), the cell stops and prints the "
        "command to run in a terminal: run it, restart the kernel and run this cell again."
    )
    return SETUP_CELL.substitute(
        header="\n".join("# " + line for line in textwrap.wrap(header, 86)),
        filename=wheel.filename,
        wanted=", ".join(wanted),
        extra=EXTRA,
        data=base64.b64encode(wheel.data).decode("ascii"),
    )


def notebook(chapter: Chapter, links: Links, wheel: Wheel) -> nbformat.NotebookNode:
    """The chapter's notebook (not executed)."""
    table = macros()
    page_link = links.url(chapter.url)
    named = f"[{chapter.title}]({page_link})" if page_link else f"*{chapter.title}*"
    intro = (
        f"# {chapter.title}\n\n"
        f"The examples of the chapter {named} of *Rodrigues' "
        "formula, from the exponential*, with the first lines of each section. Run the "
        "cells in order: each one builds on the ones before, as on the page, and prints "
        "what the page prints.\n\n"
        "Text CC BY 4.0, code MIT, the rodrigues authors."
    )
    cells: list[nbformat.NotebookNode] = []
    all_blocks = blocks(chapter.markdown)
    fold = folded(all_blocks)
    anchors = iter(chapter.anchors)
    shown: set[int] = set()
    lead: int | None = None  # the last paragraph seen, to introduce a session
    statement: int | None = None  # the last bold-led paragraph at the top level

    left_out: set[int] = set()  # the blocks of solutions that a solutions book holds
    checking = False  # whether the self-checks' helper cell is in the notebook yet

    def text(index: int, *, unfolded: bool = False) -> str:
        shown.add(index)
        block = all_blocks[index]
        if block.kind == "math":
            out = display(block.text, links, table)
        else:
            out = prose(block.text, chapter, links, table)
            after = all_blocks[index + 1] if index + 1 < len(all_blocks) else None
            if (
                out.rstrip().endswith(":")
                and after is not None
                and after.kind == "other"
                and after.indent == block.indent
                and LIST_RE.match(after.text)
            ):
                # A list that the paragraph announces (the difficulty levels) comes with it.
                shown.add(index + 1)
                out += "\n\n" + prose(after.text, chapter, links, table)
        title = fold[index]
        if title is None or unfolded:
            return out
        return f"<details><summary>{title}</summary>\n\n{out}\n\n</details>"

    def exercise_cells(index: int, label: str) -> list[nbformat.NotebookNode]:
        nonlocal checking
        number, difficulty, page = links.exercises[label]
        rest = EXERCISE_WORD_RE.sub("", all_blocks[index].text, count=1)
        title = prose(f"Exercise {number}{rest}, difficulty {difficulty}", chapter, links, table)
        # The label as the heading's anchor: the notebook's own, with or without a site.
        parts = [f'{"#" * all_blocks[index].level} <a id="{label}"></a>{title}']
        hint: list[str] = []
        book = links.solutions.get(label)
        after = index + 1
        while after < len(all_blocks) and all_blocks[after].kind != "heading":
            block, where = all_blocks[after], fold[after]
            if where is None and block.indent == 0 and block.kind in ("prose", "math"):
                parts.append(text(after))
            elif where == HINT and block.kind in ("prose", "math"):
                hint.append(text(after, unfolded=True))
            elif where == SOLUTION and book is not None:
                left_out.add(after)
            after += 1
        if hint:
            body = "\n\n".join(hint)
            parts.append(f"<details><summary>{HINT}</summary>\n\n{body}\n\n</details>")
        exercise_url, solution_url = links.url(page, label), links.url(book or page, label)
        site = [f"[This exercise on the site]({exercise_url})"] if exercise_url else []
        if book is not None and solution_url:
            site.append(f"[its solution]({solution_url})")
        if site:
            parts.append(" · ".join(site))
        out = [new_markdown_cell("\n\n".join(parts))]
        check = next((c for c in CHECKS if c.label == label), None)
        if check is None or book is None:
            return out
        tagged = {"tags": [TAG]}
        if not checking:
            checking = True
            out.append(new_code_cell(CHECK_SOURCE, metadata=tagged))
        ask = prose(check.ask, chapter, links, table)
        out.append(
            new_markdown_cell(
                f"**Self-check.** Assign to `answer` {ask}, then run the cell. It prints "
                f"“right” when your answer agrees with the library's value {check.tolerance()}, "
                "and “not yet” otherwise; it never shows the value."
            )
        )
        source = (
            "answer = ...  # your answer\n"
            f"check(answer, {check.expected}, rtol={check.rtol!r}, atol={check.atol!r})"
        )
        out.append(new_code_cell(source, metadata=tagged))
        return out

    for index, block in enumerate(all_blocks):
        if index in left_out:
            continue
        if block.kind == "heading" and block.anchor in links.exercises:
            lead, statement = None, None
            next(anchors, "")
            cells += exercise_cells(index, block.anchor)
        elif block.kind == "heading":
            lead, statement = None, None
            parts = []
            if block.level == 1:
                parts.append(intro)
            else:
                title = prose(block.text, chapter, links, table)
                parts.append(f"{'#' * block.level} {title}")
            parts += [text(i) for i in section_text(all_blocks, index)]
            if block.level > 1:
                target = links.url(chapter.url, next(anchors, ""))
                if target:
                    parts.append(f"[This section on the site]({target})")
            cells.append(new_markdown_cell("\n\n".join(parts)))
        elif block.kind == "prose":
            lead = index
            if block.indent == 0 and BOLD_LEAD_RE.match(block.text):
                statement = index
        elif block.kind == "pycon":
            intro_text = [text(i) for i in (statement, lead) if i is not None and i not in shown]
            if intro_text:
                cells.append(new_markdown_cell("\n\n".join(intro_text)))
            for cell in session_cells(block.text):
                metadata: dict[str, object] = {"tags": [RAISES]} if cell.raises else {}
                if fold[index] is not None:
                    # Folded, input and output, in JupyterLab and Notebook 7.
                    metadata["jupyter"] = {"source_hidden": True, "outputs_hidden": True}
                cells.append(new_code_cell(cell.source, metadata=metadata))
            lead = None
    code = [cell.source for cell in cells if cell.cell_type == "code"]
    others = imported_modules(code) - {"rodrigues", *sys.stdlib_module_names}
    cells.insert(1, new_code_cell(setup_source(wheel, sorted(others))))
    for number, node in enumerate(cells):
        # Fixed ids (nbformat would draw random ones): the same bytes on every build.
        node["id"] = f"{chapter.stem}-{number:03d}"[-64:]
    nb: nbformat.NotebookNode = new_notebook(cells=cells)
    nb.metadata = {
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
        "language_info": {"name": "python"},
    }
    nbformat.validate(nb)
    return nb


def dumps(nb: nbformat.NotebookNode) -> bytes:
    """The notebook file's bytes (nbformat's JSON, keys sorted, a final newline)."""
    text: str = nbformat.writes(nb)
    return (text + "\n").encode("utf-8")


def archive(members: Mapping[str, bytes]) -> bytes:
    """A zip of ``members`` (name -> bytes) in name order with fixed dates and modes."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, members[name])
    return buffer.getvalue()
