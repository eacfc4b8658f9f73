r"""MkDocs hook: exercises numbered by chapter, with their difficulty, and ``\exref`` links.

One job: the exercises. An exercise is a heading whose text starts with the word
``Exercise``, with a stable label as its id and a difficulty from 1 to 3::

    ## The cross-product matrix {data-chapter="cross-product-matrix.md"}

    ### Exercise (the commutator) {#ex-hat-commutator data-difficulty="2"}

* ``on_nav``: the exercises of every nav page are collected from the Markdown sources, in
  ``nav`` order, and numbered per chapter, ``chapter.index``. An exercise belongs to the chapter
  named by the ``data-chapter`` of the section (level-2 heading) it sits in, else to the
  chapter of its own page, numbered by ``site_rules.chapter_numbers`` (as the math hook does).
  The anchor is the label (``#ex-hat-commutator``), never the number. The exercises go into
  the registry of labels (:mod:`rodrigues_site.labels`), which every hook reads.
* ``on_page_content``: each exercise heading gets ``Exercise 2.1`` in place of the word
  ``Exercise`` and a badge with its difficulty, and so does its entry in the table of
  contents; a section heading with ``data-chapter`` gets the chapter's number;
  ``\exref{ex-NAME}`` in the prose becomes a link "Exercise 2.1", on whatever page it is.

A nav page whose front matter says ``solutions_of: exercises.md`` is the solutions book of
that page. Then each exercise there keeps its statement and its folded ``??? tip "Hint"``
block, and its ``??? success "Solution"`` block leaves the page (``on_page_markdown``): in its
place a link "Solution" goes to the solutions book, which gets every solution, under the
heading "Solution to Exercise 2.1 (...)" with the exercise's label as its id, a link back to
the exercise, and the solution's text; its headings are marked ``data-search-exclude``
(Material's search leaves their sections out, so no search preview gives an answer away). A
display labelled inside a solution is published on the solutions book (its page in the
registry of labels is moved there); its old anchor on the exercises page stays, at the
exercise's link to the solution. Each chapter section names its chapter's page
(``data-chapter-page``), for the print of the section as that chapter's problem sheet.

Warnings (so that ``mkdocs build --strict`` fails): an exercise without an ``ex-`` label or
without a difficulty 1, 2 or 3, a duplicate label, a ``data-chapter`` that names no numbered
page, an exercise on an unnumbered page outside such a section, an ``\exref`` to no exercise
(once, naming every page that uses it);
with a solutions book, an exercise without a hint or a solution, and a ``solutions_of`` that
names no page with exercises.
"""

from __future__ import annotations

import html
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

from mkdocs.plugins import event_priority
from mkdocs.structure.files import Files
from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.structure.toc import AnchorLink
from mkdocs.utils import get_relative_url
from mkdocs.utils.meta import get_data

from rodrigues_site.hooks import katex
from rodrigues_site.hooks.site_rules import FENCE_RE, page_source
from rodrigues_site.labels import EXERCISE_LABEL_RE as LABEL_RE
from rodrigues_site.labels import LABEL_RE as EQUATION_LABEL_RE
from rodrigues_site.labels import REGISTRY, Target
from rodrigues_site.labels import anchor as target_anchor

log = logging.getLogger("mkdocs.plugins.rodrigues.exercises")

#: The difficulty scale, shown beside every exercise and explained on the exercises page.
LEVELS = {"1": "routine", "2": "standard", "3": "challenging"}

# A Markdown heading and its attribute list (attr_list), if any.
HEADING_RE = re.compile(r"^(#{2,6})[ \t]+(.*?)[ \t]*(?:\{:?([^}]*)\})?[ \t]*$", re.MULTILINE)
ID_ATTR_RE = re.compile(r"(?:^|\s)#([A-Za-z][\w.:-]*)")
KEY_ATTR_RE = re.compile(r"""(?:^|\s)([\w-]+)=(?:"([^"]*)"|'([^']*)'|(\S+))""")
HEADING_HTML_RE = re.compile(
    r'<(h[2-6])\b(?P<attrs>[^>]*)\bid="(?P<id>[^"]*)"(?P<rest>[^>]*)>(?P<body>.*?)</\1>',
    re.DOTALL,
)
WORD_RE = re.compile(r"^(\s*)Exercise\b")
# The folded blocks of an exercise (pymdownx.details), at the top level of the page.
HINT_RE = re.compile(r'^\?\?\?\+?[ \t]+tip[ \t]+"Hint"[ \t]*$')
SOLUTION_RE = re.compile(r'^\?\?\?\+?[ \t]+success[ \t]+"Solution"[ \t]*$')
TOP_FENCE_RE = re.compile(r"^(`{3,}|~{3,})")
#: The front matter key of a solutions book: the page whose solutions it holds.
SOLUTIONS_OF = "solutions_of"


@dataclass
class Exercise(Target):
    """An exercise, in the registry of labels (:mod:`rodrigues_site.labels`)."""

    difficulty: str = ""
    #: The heading's text after the word ``Exercise``: `` (the commutator)``.
    title: str = ""
    #: The chapter section's heading line in the source (``## ... {data-chapter=...}``).
    section: str = ""


@dataclass
class Block:
    """An exercise's folded hint or solution in a page's Markdown: lines ``start:end``."""

    label: str
    kind: str  # "hint" or "solution"
    start: int
    end: int
    #: The block's Markdown without its first line and its indentation.
    body: str


@dataclass
class State:
    #: The chapter number each ``data-chapter`` section heading shows, by page and heading
    #: id when the heading gives one, else by page and heading text (the id is the toc's).
    sections: dict[tuple[str, str], str] = field(default_factory=dict)
    sections_by_title: dict[tuple[str, str], str] = field(default_factory=dict)
    chapters: dict[str, str | None] = field(default_factory=dict)
    #: The URL of each chapter's page, by chapter number.
    chapter_urls: dict[str, str] = field(default_factory=dict)
    #: The solutions book of a page (``src_uri`` -> the book's page), and its reverse.
    books: dict[str, Page] = field(default_factory=dict)
    books_of: dict[str, str] = field(default_factory=dict)
    #: Each exercise's solution (Markdown), by label, for the pages that have a book.
    solutions: dict[str, str] = field(default_factory=dict)
    #: The equation anchors that moved from a page to its book, by exercise label.
    moved: dict[str, list[str]] = field(default_factory=dict)

    @property
    def exercises(self) -> dict[str, Exercise]:
        """The site's exercises by label: the registry's (:mod:`rodrigues_site.labels`)."""
        # Only this hook puts exercises there, and only as Exercise.
        return cast("dict[str, Exercise]", REGISTRY.targets["exercise"])


STATE = State()


def folded_blocks(markdown: str) -> list[Block]:
    """The hint and solution blocks of the exercises of ``markdown``, in page order.

    A block is a ``??? tip "Hint"`` or ``??? success "Solution"`` line at the top level, below
    an exercise heading and before the next heading, with the lines indented under it.
    """
    lines = markdown.splitlines()
    out: list[Block] = []
    label: str | None = None
    fence: str | None = None
    i = 0
    while i < len(lines):
        line = lines[i]
        opened = TOP_FENCE_RE.match(line)
        if fence is not None:
            fence = None if line.startswith(fence) and not line[len(fence) :].strip() else fence
            i += 1
            continue
        if opened:
            fence = opened.group(1)
            i += 1
            continue
        heading = HEADING_RE.match(line)
        if heading:
            anchor, _ = _attrs(heading.group(3))
            label = anchor if WORD_RE.match(heading.group(2)) else None
            i += 1
            continue
        kind = "hint" if HINT_RE.match(line) else "solution" if SOLUTION_RE.match(line) else None
        if kind is None or label is None:
            i += 1
            continue
        end = i + 1
        while end < len(lines) and (not lines[end].strip() or lines[end].startswith("    ")):
            end += 1
        while end > i + 1 and not lines[end - 1].strip():
            end -= 1  # the blank lines after the block belong to the page
        body = "\n".join(ln[4:] for ln in lines[i + 1 : end]).strip("\n")
        out.append(Block(label, kind, i, end, body))
        i = end
    return out


def _attrs(text: str | None) -> tuple[str | None, dict[str, str]]:
    text = text or ""
    found = ID_ATTR_RE.search(text)
    values = {
        m.group(1): next(g for g in m.groups()[1:] if g is not None)
        for m in KEY_ATTR_RE.finditer(text)
    }
    return (found.group(1) if found else None), values


def _squash(text: str) -> str:
    """The text with every run of white space made one space, for comparing titles."""
    return " ".join(text.split())


def on_nav(nav: Navigation, config: Any, files: Files) -> Navigation:
    """Number every exercise of the site, so that ``\\exref`` works across pages."""
    STATE.sections.clear()
    STATE.sections_by_title.clear()
    STATE.chapters = REGISTRY.start(nav)
    pages = {page.file.src_uri: page for page in nav.pages}
    STATE.chapter_urls = {n: pages[u].url for u, n in STATE.chapters.items() if n is not None}
    counts: dict[str, int] = {}
    for uri, own_chapter in STATE.chapters.items():
        page = pages[uri]
        source = Path(page.file.abs_src_path or "").read_text(encoding="utf-8")
        section_chapter: str | None = None
        section_line = ""
        for match in HEADING_RE.finditer(FENCE_RE.sub("", source)):
            hashes, text, attr_text = match.groups()
            anchor, values = _attrs(attr_text)
            if len(hashes) == 2:
                section_chapter = None
                section_line = match.group(0) if "data-chapter" in values else ""
                target = values.get("data-chapter")
                if target is not None:
                    section_chapter = STATE.chapters.get(target)
                    if section_chapter is None:
                        log.warning(
                            '%s: data-chapter="%s" names no numbered page of the nav', uri, target
                        )
                    elif anchor is not None:
                        STATE.sections[(uri, anchor)] = section_chapter
                    else:
                        STATE.sections_by_title[(uri, _squash(text))] = section_chapter
            if not WORD_RE.match(text):
                continue
            if anchor is None or not LABEL_RE.match(anchor):
                log.warning(
                    "%s: exercise heading %r needs a stable label {#ex-name ...} "
                    "(lower case, digits and hyphens)",
                    uri,
                    _squash(text),
                )
                continue
            difficulty = values.get("data-difficulty", "")
            if difficulty not in LEVELS:
                log.warning(
                    '%s: exercise %s needs data-difficulty="1", "2" or "3"; got %r',
                    uri,
                    anchor,
                    difficulty or None,
                )
            if anchor in STATE.exercises:
                log.warning(
                    "%s: duplicate exercise label %s (already used in %s)",
                    uri,
                    anchor,
                    STATE.exercises[anchor].src_uri,
                )
                continue
            chapter = section_chapter or own_chapter
            if chapter is None:
                log.warning(
                    "%s: exercise %s is on an unnumbered page outside a section with "
                    "data-chapter, so it has no chapter to be numbered in",
                    uri,
                    anchor,
                )
                continue
            counts[chapter] = counts.get(chapter, 0) + 1
            STATE.exercises[anchor] = Exercise(
                anchor,
                f"{chapter}.{counts[chapter]}",
                page.url,
                uri,
                difficulty=difficulty,
                title=WORD_RE.sub("", text, count=1),
                section=section_line,
            )
    _collect_books(pages)
    return nav


def _collect_books(pages: dict[str, Page]) -> None:
    """Find the solutions books, take each solution of their pages, move its equations."""
    STATE.books.clear()
    STATE.books_of.clear()
    STATE.solutions.clear()
    STATE.moved.clear()
    for uri, page in pages.items():
        source = page_source(page)
        target = get_data(source)[1].get(SOLUTIONS_OF) if source is not None else None
        if target is None:
            continue
        if not any(e.src_uri == target for e in STATE.exercises.values()):
            log.warning(
                "%s: %s: %s names no page of the nav with exercises", uri, SOLUTIONS_OF, target
            )
            continue
        STATE.books[target] = page
        STATE.books_of[uri] = target
    for target, book in STATE.books.items():
        markdown, _ = get_data(page_source(pages[target]) or "")
        blocks = folded_blocks(markdown)
        found = {(b.label, b.kind) for b in blocks}
        for exercise in (e for e in STATE.exercises.values() if e.src_uri == target):
            for kind, line in (("hint", '??? tip "Hint"'), ("solution", '??? success "Solution"')):
                if (exercise.label, kind) not in found:
                    log.warning(
                        "%s: exercise %s has no %s block (%s)", target, exercise.label, kind, line
                    )
            _register_section(book.file.src_uri, exercise)
        for block in blocks:
            if block.kind != "solution" or block.label in STATE.solutions:
                continue
            STATE.solutions[block.label] = block.body
            for display in katex.SOURCE_DISPLAY_RE.finditer(FENCE_RE.sub("", block.body)):
                for label in EQUATION_LABEL_RE.findall(display.group(1)):
                    equation = REGISTRY.targets["equation"].get(label)
                    # Every \eqref links to the page the display is shown on.
                    if equation is not None and equation.src_uri == target:
                        equation.page_url = book.url
                        moved = target_anchor("equation", label)
                        STATE.moved.setdefault(block.label, []).append(moved)


def _register_section(book_uri: str, exercise: Exercise) -> None:
    """The book repeats the exercise's chapter section, numbered like the original."""
    found = HEADING_RE.match(exercise.section)
    if found is None:
        return
    anchor, _ = _attrs(found.group(3))
    chapter = exercise.number.split(".")[0]
    if anchor is not None:
        STATE.sections[(book_uri, anchor)] = chapter
    else:
        STATE.sections_by_title[(book_uri, _squash(found.group(2)))] = chapter


def on_page_markdown(markdown: str, page: Page, config: Any, files: Files) -> str:
    """Take the solutions out of a page that has a book; write the book's solutions."""
    uri = page.file.src_uri
    if uri in STATE.books:
        return _link_solutions(markdown, page, STATE.books[uri])
    if uri in STATE.books_of:
        return markdown.rstrip("\n") + "\n\n" + _book(STATE.books_of[uri]) + "\n"
    return markdown


def _link_solutions(markdown: str, page: Page, book: Page) -> str:
    lines = markdown.splitlines()
    href = get_relative_url(book.url, page.url)
    for block in reversed(folded_blocks(markdown)):
        if block.kind != "solution":
            continue
        exercise = STATE.exercises.get(block.label)
        number = exercise.number if exercise is not None else "??"
        # Old links to an equation of the solution land here, one click from it.
        anchors = "".join(f'<span id="{a}"></span>' for a in STATE.moved.get(block.label, []))
        title = f"The solution of Exercise {number}, in the solutions book"
        link = f'<a href="{href}#{block.label}" title="{title}">Solution</a>'
        lines[block.start : block.end] = [f'<p class="exercise-solution-link">{anchors}{link}</p>']
    return "\n".join(lines)


def _book(target: str) -> str:
    """The Markdown of every solution of ``target``'s exercises, under its chapter section."""
    parts: list[str] = []
    section = None
    for exercise in (e for e in STATE.exercises.values() if e.src_uri == target):
        if exercise.section != section and exercise.section:
            parts.append(_excluded(exercise.section))
        section = exercise.section
        # No search preview shows a solution: the search hook (search_math.py) cuts every
        # element marked data-search-exclude out whole, nested equations included.
        parts.append(
            f"### Solution to Exercise {exercise.number}{exercise.title} "
            f"{{#{exercise.label} .exercise-solution data-search-exclude}}"
        )
        parts.append(f"Back to \\exref{{{exercise.label}}}, its statement and hint.")
        parts.append(
            '<div class="exercise-solution-text" data-search-exclude markdown>\n\n'
            f"{STATE.solutions.get(exercise.label, '')}\n\n</div>"
        )
    return "\n\n".join(parts)


def _excluded(heading: str) -> str:
    """A heading line of the source with ``data-search-exclude`` added to its attributes."""
    if heading.rstrip().endswith("}"):
        return heading.rstrip()[:-1].rstrip() + " data-search-exclude}"
    return heading.rstrip() + " {data-search-exclude}"


def badge(difficulty: str) -> str:
    """The difficulty badge of an exercise: filled dots for the level, and its name."""
    level = int(difficulty) if difficulty in LEVELS else 0
    dots = "\u25cf" * level + "\u25cb" * (len(LEVELS) - level)
    name = LEVELS.get(difficulty, "?")
    return (
        f'<span class="exercise-difficulty" data-difficulty="{difficulty}" '
        f'title="Difficulty {level} of {len(LEVELS)}: {name}">'
        f'<span class="exercise-dots" aria-hidden="true">{dots}</span> '
        f'<span class="exercise-level">difficulty {level} of {len(LEVELS)}, {name}</span>'
        "</span>"
    )


# Early among the page hooks, so that later ones see the finished HTML.
@event_priority(55)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    """Number the page's exercises and chapter sections, and link ``\\exref``."""
    where = page.file.src_uri
    own = [e for e in STATE.exercises.values() if e.src_uri == where]
    titles: dict[str, str] = {}
    seen: set[str] = set()

    def heading(match: re.Match[str]) -> str:
        tag, anchor, body = match.group(1), match.group("id"), match.group("body")
        exercise = STATE.exercises.get(anchor)
        if exercise is not None and exercise.src_uri == where:
            seen.add(anchor)
            numbered = WORD_RE.sub(
                rf'\1<span class="exercise-number">Exercise {exercise.number}</span>',
                body,
                count=1,
            )
            # The badge goes before the permalink that the toc extension appends.
            link = numbered.rfind('<a class="headerlink"')
            cut = link if link >= 0 else len(numbered)
            body = numbered[:cut].rstrip() + " " + badge(exercise.difficulty) + numbered[cut:]
            titles[anchor] = _plain(numbered[:cut])
            attrs = match.group("attrs") + match.group("rest")
            attrs = re.sub(r'\sdata-difficulty="[^"]*"', "", attrs)
            return (
                f'<{tag}{attrs} id="{anchor}" class="exercise" data-number="{exercise.number}" '
                f'data-difficulty="{exercise.difficulty}">{body}</{tag}>'
            )
        chapter = STATE.sections.get((where, anchor))
        if chapter is None and tag == "h2":
            chapter = STATE.sections_by_title.get((where, _plain(body)))
        if chapter is not None:
            attrs = re.sub(
                r'\sdata-chapter="[^"]*"', "", match.group("attrs") + match.group("rest")
            )
            titles[anchor] = f"{chapter} {_plain(body)}"
            # The chapter's page, for the print of the section as its problem sheet.
            own = STATE.chapter_urls.get(chapter)
            url = get_relative_url(own, page.url) if own is not None else ""
            return (
                f'<{tag}{attrs} id="{anchor}" data-chapter-number="{chapter}" '
                f'data-chapter-page="{url}">'
                f'<span class="chapter-number">{chapter}</span> {body}</{tag}>'
            )
        return match.group(0)

    text = HEADING_HTML_RE.sub(heading, html_text)
    for exercise in own:
        if exercise.label not in seen:
            log.warning("%s: exercise %s is not a heading of the page", where, exercise.label)
    _retitle(page.toc, titles)
    return _link_exrefs(text, page)


def _plain(fragment: str) -> str:
    """The text of an HTML fragment, without its tags and the toc's permalink."""
    fragment = re.sub(r'<a class="headerlink".*?</a>', "", fragment, flags=re.DOTALL)
    return _squash(html.unescape(re.sub(r"<[^>]+>", "", fragment)))


def _retitle(items: Any, titles: dict[str, str]) -> None:
    for item in items:
        if isinstance(item, AnchorLink) and item.id in titles:
            item.title = titles[item.id]
        _retitle(item.children, titles)


#: A reference to an exercise, found and not found.
EXREF_LINK = '<a class="exref" href="{href}" data-label="{label}">Exercise {number}</a>'
EXREF_MISSING = '<span class="exref exref-missing">Exercise ??</span>'


def _link_exrefs(text: str, page: Page) -> str:
    return REGISTRY.link("exercise", text, page, found=EXREF_LINK, missing=EXREF_MISSING)
