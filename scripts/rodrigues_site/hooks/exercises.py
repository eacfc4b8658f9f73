r"""MkDocs hook: exercises numbered by chapter, with their difficulty, and ``\exref`` links.

One job: the exercises. An exercise is a heading whose text starts with the word
``Exercise``, with a stable label as its id and a difficulty from 1 to 3::

    ## The cross-product matrix {data-chapter="cross-product-matrix.md"}

    ### Exercise (the commutator) {#ex-hat-commutator data-difficulty="2"}

* ``on_nav``: the exercises of every nav page are collected from the Markdown sources, in
  ``nav`` order, and numbered per chapter, ``chapter.index``. An exercise belongs to the chapter
  named by the ``data-chapter`` of the section (level-2 heading) it sits in, else to the
  chapter of its own page, numbered by ``site_rules.chapter_numbers`` (as the math hook does).
  The anchor is the label (``#ex-hat-commutator``), never the number.
* ``on_page_content``: each exercise heading gets ``Exercise 2.1`` in place of the word
  ``Exercise`` and a badge with its difficulty, and so does its entry in the table of
  contents; a section heading with ``data-chapter`` gets the chapter's number;
  ``\exref{ex-NAME}`` in the prose becomes a link "Exercise 2.1", on whatever page it is.

Warnings (so that ``mkdocs build --strict`` fails): an exercise without an ``ex-`` label or
without a difficulty 1, 2 or 3, a duplicate label, a ``data-chapter`` that names no numbered
page, an exercise on an unnumbered page outside such a section, an ``\exref`` to no exercise.
"""

from __future__ import annotations

import html
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority
from mkdocs.structure.files import Files
from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.structure.toc import AnchorLink
from mkdocs.utils import get_relative_url

from rodrigues_site.hooks.site_rules import FENCE_RE, chapter_numbers, sub_outside_code

log = logging.getLogger("mkdocs.plugins.rodrigues.exercises")

#: The difficulty scale, shown beside every exercise and explained on the exercises page.
LEVELS = {"1": "routine", "2": "standard", "3": "challenging"}

# A Markdown heading and its attribute list (attr_list), if any.
HEADING_RE = re.compile(r"^(#{2,6})[ \t]+(.*?)[ \t]*(?:\{:?([^}]*)\})?[ \t]*$", re.MULTILINE)
ID_ATTR_RE = re.compile(r"(?:^|\s)#([A-Za-z][\w.:-]*)")
KEY_ATTR_RE = re.compile(r"""(?:^|\s)([\w-]+)=(?:"([^"]*)"|'([^']*)'|(\S+))""")
LABEL_RE = re.compile(r"^ex-[a-z0-9]+(?:-[a-z0-9]+)*$")
EXREF_RE = re.compile(r"\\exref\{([^}]*)\}")
HEADING_HTML_RE = re.compile(
    r'<(h[2-6])\b(?P<attrs>[^>]*)\bid="(?P<id>[^"]*)"(?P<rest>[^>]*)>(?P<body>.*?)</\1>',
    re.DOTALL,
)
WORD_RE = re.compile(r"^(\s*)Exercise\b")


@dataclass
class Exercise:
    label: str
    number: str
    difficulty: str
    page_url: str
    src_uri: str


@dataclass
class State:
    exercises: dict[str, Exercise] = field(default_factory=dict)
    #: The chapter number each ``data-chapter`` section heading shows, by page and heading
    #: id when the heading gives one, else by page and heading text (the id is the toc's).
    sections: dict[tuple[str, str], str] = field(default_factory=dict)
    sections_by_title: dict[tuple[str, str], str] = field(default_factory=dict)
    chapters: dict[str, str | None] = field(default_factory=dict)


STATE = State()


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
    STATE.exercises.clear()
    STATE.sections.clear()
    STATE.sections_by_title.clear()
    STATE.chapters = chapter_numbers(nav)
    pages = {page.file.src_uri: page for page in nav.pages}
    counts: dict[str, int] = {}
    for uri, own_chapter in STATE.chapters.items():
        page = pages[uri]
        source = Path(page.file.abs_src_path or "").read_text(encoding="utf-8")
        section_chapter: str | None = None
        for match in HEADING_RE.finditer(FENCE_RE.sub("", source)):
            hashes, text, attr_text = match.groups()
            anchor, values = _attrs(attr_text)
            if len(hashes) == 2:
                section_chapter = None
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
                anchor, f"{chapter}.{counts[chapter]}", difficulty, page.url, uri
            )
    return nav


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


# Before plugins that copy page HTML (print-site saves each page for the print page).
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
            return (
                f'<{tag}{attrs} id="{anchor}" data-chapter-number="{chapter}">'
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


def _link_exrefs(text: str, page: Page) -> str:
    def link(match: re.Match[str]) -> str:
        label = match.group(1)
        exercise = STATE.exercises.get(label)
        if exercise is None:
            log.warning("%s: \\exref{%s}: no such exercise", page.file.src_uri, label)
            return '<span class="exref exref-missing">Exercise ??</span>'
        if exercise.page_url == page.url:
            href = "#" + label
        else:
            href = get_relative_url(exercise.page_url, page.url) + "#" + label
        return (
            f'<a class="exref" href="{href}" data-label="{label}">Exercise {exercise.number}</a>'
        )

    return sub_outside_code(EXREF_RE, link, text)
