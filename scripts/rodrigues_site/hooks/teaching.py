r"""MkDocs hook: the lecture plans and the objectives of the teaching page.

One job: ``docs/teaching.md``. Its plans and its table of objectives come from one data file,
``docs/data/teaching.yml``, which the tests read too:

* ``objectives``: for each chapter, one entry per bullet of the chapter's list "**Gives:**
  after this chapter you can", with the exercises that practise it. The bullet's text stays
  on the chapter page (the one place it is written); the entry names it by a phrase, ``match``,
  found in that bullet alone.
* ``plans``: the two-week module and the shorter paths, lecture by lecture: the sections
  taught (a page and a heading as written there) and the activities, with their minutes; the
  exercises worked in class and those assigned.

``on_nav`` reads the file, the chapter numbers and the chapters' objectives;
``on_page_markdown`` replaces, on the teaching page, each line ``<!-- teaching:plan ID -->``
by that plan's lectures and the line ``<!-- teaching:objectives -->`` by every chapter's
objectives with their exercises. Exercises are written ``\exref{ex-...}``, so the exercises
hook gives them their numbers and links; a lecture's objectives are those of the chapters it
teaches (a section marked ``recap: true`` is revised, not taught).

Warnings (so that ``mkdocs build --strict`` fails): a ``match`` found in no bullet or in
several, a bullet that no entry matches, an objective without exercises, a section that is no
heading of its page, a marker that names no plan, a plan that no marker shows.
"""

from __future__ import annotations

import html
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

# The toc extension's own slugify (MkDocs' default), so that links match the headings' ids.
from markdown.extensions.toc import slugify, unique  # type: ignore[import-untyped]
from mkdocs.structure.files import Files
from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.utils import get_relative_url
from mkdocs.utils.meta import get_data

from rodrigues_site import notebooks
from rodrigues_site.hooks.site_rules import FENCE_RE, download_link
from rodrigues_site.labels import REGISTRY

log = logging.getLogger("mkdocs.plugins.rodrigues.teaching")

#: The page this hook writes into, and its data file (both relative to ``docs/``).
PAGE = "teaching.md"
DATA = "data/teaching.yml"

#: The line that opens a chapter's list of objectives, and one bullet of that list.
GIVES_RE = re.compile(r"^([ \t]*)\*\*Gives:\*\* after this chapter you can[ \t]*\n", re.MULTILINE)
MARKER_RE = re.compile(r"^<!-- teaching:(plan [a-z0-9-]+|objectives) -->[ \t]*$", re.MULTILINE)
HEADING_RE = re.compile(r"^(#{1,6})[ \t]+(.*?)[ \t]*(?:\{([^}]*)\})?[ \t]*$", re.MULTILINE)
ID_RE = re.compile(r"(?:^|\s)#([A-Za-z][\w.:-]*)")
H1_RE = re.compile(r"^#[ \t]+(.*?)[ \t]*$", re.MULTILINE)


def squash(text: str) -> str:
    """The text with every run of white space made one space."""
    return " ".join(text.split())


def objectives_of(source: str) -> list[str]:
    """The bullets of a page's list "**Gives:** after this chapter you can", as one-line text.

    Each bullet without its trailing ``;`` or ``.``; an empty list for a page without one.
    """
    found = GIVES_RE.search(source)
    if found is None:
        return []
    indent = found.group(1)
    items: list[str] = []
    for line in source[found.end() :].splitlines():
        if not line.strip():
            if items:
                break
            continue
        if line.startswith(indent + "- "):
            items.append(line[len(indent) + 2 :])
        elif items and line.startswith(indent + "  "):
            items[-1] += " " + line.strip()
        else:
            break
    return [squash(item).rstrip(";.") for item in items]


def headings_of(source: str) -> dict[str, tuple[str, str]]:
    """The section headings of a page (levels 2 to 6) by their squashed text: each as written,
    with the id the toc extension gives it (its slug, made unique in page order as the toc
    does: a section named like the page's title gets ``_1``)."""
    used: set[str] = set()
    out: dict[str, tuple[str, str]] = {}
    for m in HEADING_RE.finditer(FENCE_RE.sub("", source)):
        hashes, text, attrs = m.groups()
        explicit = ID_RE.search(attrs or "")
        if explicit:
            ident = explicit.group(1)
            used.add(ident)
        else:
            ident = unique(slugify(html.unescape(text.replace("`", "")), "-"), used)
        if len(hashes) > 1:
            out.setdefault(squash(text), (text, ident))
    return out


@dataclass
class Chapter:
    src_uri: str
    number: str | None
    title: str
    objectives: list[str]
    headings: dict[str, tuple[str, str]]
    notebook: bool


@dataclass
class State:
    data: dict[str, Any] = field(default_factory=dict)
    chapters: dict[str, Chapter] = field(default_factory=dict)
    #: For each chapter, the objective texts in page order with their exercise labels.
    matched: dict[str, list[tuple[str, list[str]]]] = field(default_factory=dict)


STATE = State()


def load(docs_dir: str | Path) -> dict[str, Any]:
    """The data file, as a mapping with ``objectives`` and ``plans``."""
    data = yaml.safe_load((Path(docs_dir) / DATA).read_text(encoding="utf-8")) or {}
    if not isinstance(data, dict):
        raise TypeError(f"{DATA} must hold a mapping; got {type(data).__name__}")
    return data


def match_objectives(
    uri: str, bullets: list[str], entries: list[dict[str, Any]]
) -> tuple[list[tuple[str, list[str]]], list[str]]:
    """Each bullet with the exercises of the one entry that matches it, and the problems."""
    problems: list[str] = []
    exercises: dict[int, list[str]] = {}
    for entry in entries:
        phrase = squash(str(entry.get("match", "")))
        hits = [i for i, text in enumerate(bullets) if phrase and phrase in text]
        if len(hits) != 1:
            problems.append(
                f"{DATA}: objective {phrase!r} of {uri} must match exactly one bullet of the "
                f"chapter's Gives list; it matches {len(hits)}"
            )
            continue
        labels = [str(label) for label in entry.get("exercises") or []]
        if not labels:
            problems.append(f"{DATA}: objective {phrase!r} of {uri} lists no exercise")
        if hits[0] in exercises:
            problems.append(f"{DATA}: two objectives of {uri} match {bullets[hits[0]]!r}")
        exercises[hits[0]] = labels
    for i, text in enumerate(bullets):
        if i not in exercises:
            problems.append(f"{uri}: objective {text!r} has no entry in {DATA}")
    return [(text, exercises.get(i, [])) for i, text in enumerate(bullets)], problems


def on_nav(nav: Navigation, config: Any, files: Files) -> Navigation:
    """Read the data file and the chapters, so that the page can be written."""
    STATE.chapters.clear()
    STATE.matched.clear()
    if files.get_file_from_path(PAGE) is None:
        STATE.data = {}
        return nav
    STATE.data = load(config["docs_dir"])
    numbers = REGISTRY.start(nav)
    for page in nav.pages:
        path = Path(page.file.abs_src_path or "")
        if page.file.generated_by or not path.is_file():
            continue
        markdown, _ = get_data(path.read_text(encoding="utf-8"))
        title = H1_RE.search(markdown)
        number = numbers.get(page.file.src_uri)
        STATE.chapters[page.file.src_uri] = Chapter(
            src_uri=page.file.src_uri,
            number=number,
            title=squash(title.group(1)) if title else page.file.src_uri,
            objectives=objectives_of(markdown),
            headings=headings_of(markdown),
            notebook=number is not None and notebooks.has_code(markdown),
        )
    listed = STATE.data.get("objectives") or {}
    for uri, chapter in STATE.chapters.items():
        if not chapter.objectives and uri not in listed:
            continue
        matched, problems = match_objectives(uri, chapter.objectives, listed.get(uri) or [])
        STATE.matched[uri] = matched
        for problem in problems:
            log.warning(problem)
    for uri in listed:
        if uri not in STATE.chapters:
            log.warning("%s: objectives of %s, which is no page of the nav", DATA, uri)
    return nav


def deck_name(plan: str, index: int) -> str:
    """The path in the site of a lecture's slides (written by the slides hook)."""
    return f"slides/{plan}-lecture-{index}.html"


def chapter_name(chapter: Chapter) -> str:
    return f"{chapter.number} {chapter.title}" if chapter.number else chapter.title


def exrefs(labels: list[str]) -> str:
    return ", ".join(f"\\exref{{{label}}}" for label in labels)


def lecture_markdown(plan: str, index: int, lecture: dict[str, Any], page: Page) -> str:
    """One lecture: its parts with minutes, objectives, exercises, notebooks and handouts."""
    rows: list[str] = []
    taught: list[str] = []
    total = 0
    shown: str | None = None
    for part in lecture.get("parts") or []:
        minutes = int(part.get("minutes", 0))
        total += minutes
        if "activity" in part:
            rows.append(f"| | Exercise: {part['activity']} | {minutes} |")
            shown = None
            continue
        uri, section = str(part.get("page")), squash(str(part.get("section")))
        chapter = STATE.chapters.get(uri)
        if chapter is None or section not in chapter.headings:
            log.warning("%s: plan %s, lecture %d: no section %r on %s", DATA, plan, index,
                        section, uri)  # fmt: skip
            continue
        heading, ident = chapter.headings[section]
        recap = " (revision)" if part.get("recap") else ""
        link = f"[{heading}]({uri}#{ident})"
        # The chapter is named on the first row of its run of sections only.
        name = chapter_name(chapter) if uri != shown else ""
        shown = uri
        rows.append(f"| {name} | {link}{recap} | {minutes} |")
        if not part.get("recap") and uri not in taught:
            taught.append(uri)
    rows.append(f"| | **Total** | **{total}** |")
    lines = [
        f"### Lecture {index}: {lecture['title']} {{#{plan}-lecture-{index}}}",
        "",
        "| Chapter | Section | Minutes |",
        "| --- | --- | ---: |",
        *rows,
        "",
    ]
    objectives = [f"- {text}" for uri in taught for text, _ in STATE.matched.get(uri, [])]
    if objectives:
        lines += ["**Objectives.** After this lecture a student can", "", *objectives, ""]
    if lecture.get("in_class"):
        lines += [f"**In class:** {exrefs(lecture['in_class'])}.", ""]
    if lecture.get("assign"):
        lines += [f"**Assign:** {exrefs(lecture['assign'])}.", ""]
    chapters = [STATE.chapters[uri] for uri in taught]
    books = [
        download_link(page, f"{notebooks.SITE_DIR}/{c.src_uri[:-3]}.ipynb", f"{c.src_uri[:-3]}.ipynb")
        for c in chapters
        if c.notebook
    ]  # fmt: skip
    if books:
        lines += [f"**Notebooks:** {', '.join(books)}.", ""]
    deck = get_relative_url(deck_name(plan, index), page.url)
    # Single quotes: the print page rewrites every double-quoted link to a page as an anchor.
    lines += [f"**Slides:** <a href='{deck}'>the lecture's deck</a> (press S for the notes).", ""]
    handouts = [f"`{c.src_uri[:-3]}.pdf`" for c in chapters if c.number]
    if handouts:
        where = "the chapters' PDFs, which `make pdf` writes beside their pages"
        lines += [f"**Handouts:** {', '.join(handouts)}, {where}.", ""]
    return "\n".join(lines)


def plan_markdown(plan: dict[str, Any], page: Page) -> str:
    ident = str(plan["id"])
    parts = [squash(str(plan.get("summary", ""))), ""]
    for index, lecture in enumerate(plan.get("lectures") or [], start=1):
        parts.append(lecture_markdown(ident, index, lecture, page))
    return "\n".join(parts)


def objectives_markdown() -> str:
    lines: list[str] = []
    for uri, matched in STATE.matched.items():
        chapter = STATE.chapters[uri]
        lines += [f"#### [{chapter_name(chapter)}]({uri}) {{#objectives-{uri[:-3]}}}", ""]
        lines += [f"- {text}: {exrefs(labels)}" for text, labels in matched]
        lines.append("")
    return "\n".join(lines)


def on_page_markdown(markdown: str, page: Page, config: Any, files: Files) -> str:
    """Write the plans and the objectives into the teaching page."""
    if page.file.src_uri != PAGE:
        return markdown
    plans = {str(p["id"]): p for p in STATE.data.get("plans") or []}
    shown: set[str] = set()

    def replace(match: re.Match[str]) -> str:
        what = match.group(1)
        if what == "objectives":
            return objectives_markdown()
        ident = what.split()[1]
        if ident not in plans:
            log.warning("%s: <!-- teaching:plan %s --> names no plan of %s", PAGE, ident, DATA)
            return ""
        shown.add(ident)
        return plan_markdown(plans[ident], page)

    text = MARKER_RE.sub(replace, markdown)
    for ident in plans.keys() - shown:
        log.warning("%s: plan %s of %s is shown nowhere", PAGE, ident, DATA)
    return text
