r"""MkDocs hook: a reveal.js slide deck for every lecture of the teaching plan, from the pages.

One job: the decks. For each lecture of ``docs/data/teaching.yml`` (read by the teaching
hook), ``slides/PLAN-lecture-N.html`` holds a title slide (the lecture, its chapters and
objectives), one slide per section taught with the section's marked equations as the page
renders them (the same numbers, each linking back to its anchor on the page) and the
section's opening paragraph as speaker notes, a slide for each of its marked figures (the SVG
of the reader's palette) and for each of its marked interactive figures, a slide of the
exercises by number, and a last slide "Before next time". An interactive figure's slide is
drawn by the scripts its page loads for it (read from the built page, so that a deck loads
them as the page does) with the site's stylesheet in the deck's palette; in print and in the
deck's PDF, the static figures that the page's printed caption names, and that caption,
stand for it. reveal.js comes from ``node_modules`` (the lock file's version) and is served
with the site under ``assets/reveal/``: nothing is loaded from elsewhere, and a deck opens
from the file system as well as from a server. The light and the dark theme follow the
reader's system palette; a phone held upright gets a narrow slide instead of the 16:9 one
scaled to a third, and turning it re-lays the deck out without a reload; ``?print-pdf`` lays
the deck out as 1280 x 720 pages, one a slide (``print_pdf`` prints it).

Which equations and figures become slides is written in the page: a line ``<!-- slide -->``
right before a display ``$$`` (with its ``\label``) or a ``<figure id="fig-...">``. The hook
removes the line before Markdown sees it, so the page is built exactly as without it.

* ``on_files``: reveal.js, its notes plugin and its two themes join the site's files.
* ``on_page_markdown`` (before the other hooks): the markers are read and removed.
* ``on_page_content`` (after the math, figure and exercise hooks): the sections of each page
  that a lecture teaches are kept, with their marked equations and figures and their first
  paragraph; a line under the chapter's title links the decks of the lectures that teach it.
* ``on_post_page``: the scripts and stylesheet a page loads for its interactive figures.
* ``on_post_build``: the decks are written.

Warnings (so that ``mkdocs build --strict`` fails): a reveal.js file missing from
``node_modules``, a section of a lecture that the page does not have, a malformed marker
(its page, line and text named), a marked equation or figure that the page does not show,
a marked interactive figure whose page loads no script for it or whose printed caption names
no static figure.
"""

from __future__ import annotations

import html
import logging
import posixpath
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File, Files
from mkdocs.structure.pages import Page

from rodrigues_site.hooks import exercises, teaching
from rodrigues_site.hooks.site_rules import FENCE_RE
from rodrigues_site.labels import REGISTRY
from rodrigues_site.paths import ROOT

log = logging.getLogger("mkdocs.plugins.rodrigues.slides")

REVEAL_DIST = ROOT / "node_modules" / "reveal.js" / "dist"
#: The site's copies of reveal.js (URI in the site -> file in ``dist/``).
ASSETS = {
    "assets/reveal/reset.css": "reset.css",
    "assets/reveal/reveal.css": "reveal.css",
    "assets/reveal/theme/white.css": "theme/white.css",
    "assets/reveal/theme/black.css": "theme/black.css",
    "assets/reveal/reveal.js": "reveal.js",
    "assets/reveal/plugin/notes.js": "plugin/notes.js",
}
KATEX_CSS = "assets/katex/katex.min.css"

#: The marker, exactly: a line of its own (indented as the block it marks).
MARKER = "<!-- slide -->"
#: Any comment that looks like a marker, well formed or not, with the line break after it.
MARKER_LIKE_RE = re.compile(r"^([ \t]*)<!--[ \t]*slides?\b(.*?)-->[ \t]*(?:\n|$)",
                            re.MULTILINE | re.IGNORECASE)  # fmt: skip
LABEL_RE = re.compile(r"\\label\{(eq:[^}]+)\}")
FIGURE_ID_RE = re.compile(r'^<figure\b[^>]*\bid="(fig-[^"]+)"')

H2_RE = re.compile(r'<h2\b[^>]*\bid="([^"]+)"[^>]*>')
H1_END_RE = re.compile(r"</h1>")
EQUATION_RE = re.compile(
    r'<div class="equation" id="(eq-[^"]+)" data-label="([^"]+)"[^>]*>.*?</div>',
    re.DOTALL,
)
# The page's copy, permalink and code buttons, and the number it repeats under a phone's
# narrow equation: the slide shows KaTeX's own tag and a link back instead.
TOOLS_RE = re.compile(r'<span class="equation-(?:tools|number-narrow)"[^>]*>.*?</span>', re.DOTALL)
PARAGRAPH_RE = re.compile(r"<p>(.*?)</p>", re.DOTALL)
FIGURE_RE = re.compile(r'<figure\b[^>]*\bid="(fig-[^"]+)"[^>]*>(.*?)</figure>', re.DOTALL)
IMG_RE = re.compile(r"<img\b[^>]*>")
#: An interactive figure as the page renders it: its opening tag's attributes and its body.
INTERACTIVE_RE = re.compile(
    r'<figure\b([^>]*\bdata-interactive="[^"]+"[^>]*)>(.*?)</figure>', re.DOTALL
)
#: The caption the page prints for an interactive figure (the live one follows it).
STATIC_CAPTION_RE = re.compile(
    r'<span class="ix-caption-static">(.*?)</span><span class="ix-caption-live">', re.DOTALL
)
FIGREF_RE = re.compile(r'<a class="figref" href="([^"]*)"')
#: The page's scripts of its interactive figures (however the page loads them).
SCRIPT_RE = re.compile(r'<script\b[^>]*\bsrc="([^"]*javascripts/interactive/[^"]*)"')
STYLE_RE = re.compile(r'<link\b[^>]*\bhref="([^"]*stylesheets/interactive[^"]*\.css)"')
ATTR_RE = re.compile(r'([\w-]+)="([^"]*)"')
HREF_RE = re.compile(r'href="([^"]*)"')
#: The chapter's objectives as the page renders them (math typeset), in page order.
GIVES_RE = re.compile(
    r"<strong>Gives:</strong> after this chapter you can</p>\s*<ul>(.*?)</ul>", re.DOTALL
)
ITEM_RE = re.compile(r"<li>(.*?)</li>", re.DOTALL)


class MarkerError(ValueError):
    """A slide marker that names nothing; the message gives the page, the line and why."""


def read_markers(markdown: str, where: str) -> tuple[str, list[str]]:
    """The page's Markdown without its slide markers, and what they mark, in page order.

    A marker is the line ``<!-- slide -->`` right before a display equation (its ``\\label``,
    ``eq:...``, is what it marks) or a ``<figure>`` (its ``id``, ``fig-...``). The marker's
    line is removed whole, so the Markdown is the page's as if it had never been written.
    Markers inside fenced code are text, and stay. Raises :class:`MarkerError` naming the page
    ``where``, the line and the marker for anything else that looks like one.
    """
    fences = [(m.start(), m.end()) for m in FENCE_RE.finditer(markdown)]
    marked: list[str] = []
    kept: list[str] = []
    last = 0
    for match in MARKER_LIKE_RE.finditer(markdown):
        if any(start <= match.start() < end for start, end in fences):
            continue
        line = markdown.count("\n", 0, match.start()) + 1
        text = match.group(0).strip()
        if text != MARKER:
            msg = f"{where}, line {line}: malformed slide marker {text!r}; write {MARKER!r}"
            raise MarkerError(msg)
        rest = markdown[match.end() :].lstrip("\n")
        block = rest.lstrip(" \t")
        found: str | None = None
        if block.startswith("$$"):
            end = block.find("$$", 2)
            labels = LABEL_RE.findall(block[2:end] if end > 0 else "")
            if len(labels) != 1:
                msg = (
                    f"{where}, line {line}: {MARKER} marks a display without a \\label "
                    "of its own (a \\restate is shown where its label is)"
                )
                raise MarkerError(msg)
            found = labels[0]
        elif block.startswith("<figure"):
            figure = FIGURE_ID_RE.match(block)
            if figure is None:
                msg = f'{where}, line {line}: {MARKER} marks a <figure> without id="fig-..."'
                raise MarkerError(msg)
            found = figure.group(1)
        else:
            after = block.split("\n", 1)[0][:60]
            msg = (
                f"{where}, line {line}: {MARKER} must stand right before a display equation "
                f"($$) or a <figure>; it stands before {after!r}"
            )
            raise MarkerError(msg)
        if found in marked:
            msg = f"{where}, line {line}: {found} is marked twice"
            raise MarkerError(msg)
        marked.append(found)
        kept.append(markdown[last : match.start()])
        last = match.end()
    kept.append(markdown[last:])
    return "".join(kept), marked


@dataclass
class Figure:
    anchor: str
    number: str
    alt: str
    light: str  # the SVGs of the two palettes, from the site's root
    dark: str


@dataclass
class Interactive:
    """An interactive figure of a page, and what its page prints in its place."""

    anchor: str
    number: str
    kind: str  # its data-interactive: which script draws it
    caption: str  # the caption the page prints, its links made to work from slides/
    statics: list[tuple[str, str]]  # the static figures that caption names: (page URL, id)


@dataclass
class Section:
    equations: list[tuple[str, str, str]]  # (anchor, number, HTML without the page's tools)
    notes: str
    #: Its marked figures, static and interactive, in page order.
    figures: list[Figure | Interactive] = field(default_factory=list)


@dataclass
class State:
    sections: dict[tuple[str, str], Section] = field(default_factory=dict)
    urls: dict[str, str] = field(default_factory=dict)
    #: For each page, what its markers mark (equation labels, figure ids), in page order.
    marked: dict[str, list[str]] = field(default_factory=dict)
    #: For each chapter, its objectives' HTML as its page shows them.
    objectives: dict[str, list[str]] = field(default_factory=dict)
    #: Every static figure of the site, by (page URL, id): an interactive figure's slide
    #: prints the ones its caption names.
    statics: dict[tuple[str, str], Figure] = field(default_factory=dict)
    #: For each page, the scripts and stylesheets (from the site's root) it loads for its
    #: interactive figures.
    scripts: dict[str, list[str]] = field(default_factory=dict)
    styles: dict[str, list[str]] = field(default_factory=dict)


STATE = State()


def on_files(files: Files, config: Any) -> Files:
    STATE.sections.clear()
    STATE.urls.clear()
    STATE.marked.clear()
    STATE.objectives.clear()
    STATE.statics.clear()
    STATE.scripts.clear()
    STATE.styles.clear()
    for uri, name in ASSETS.items():
        path = REVEAL_DIST / name
        if not path.is_file():
            log.warning("asset %s is missing (run `npm ci`)", path)
            continue
        files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files


def _taught() -> set[str]:
    return {
        str(part["page"])
        for plan in teaching.STATE.data.get("plans") or []
        for lecture in plan.get("lectures") or []
        for part in lecture.get("parts") or []
        if "page" in part
    }


def _relink(fragment: str, page_url: str) -> str:
    """The fragment's links made to work from ``slides/``: site pages one level up."""

    def fix(match: re.Match[str]) -> str:
        href = match.group(1)
        if href.startswith("#"):
            href = page_url + href
        elif re.match(r"^[a-z][a-z0-9+.-]*:", href):
            return match.group(0)
        return f'href="../{href}"'

    return HREF_RE.sub(fix, fragment)


def _figures(body: str) -> list[Figure]:
    """The section's figures with both palettes' SVGs (an interactive one has none)."""
    out: list[Figure] = []
    for match in FIGURE_RE.finditer(body):
        number = _number("figure", match.group(1))
        for img in IMG_RE.findall(match.group(2)):
            attrs = dict(ATTR_RE.findall(img))
            if number and "data-src-light" in attrs and "data-src-dark" in attrs:
                light, dark = attrs["data-src-light"], attrs["data-src-dark"]
                alt = attrs.get("alt", "")
                out.append(Figure(match.group(1), number, alt, light, dark))
                break
    return out


def _target(href: str, page_url: str) -> tuple[str, str]:
    """A link of page ``page_url`` as (page URL from the site's root, fragment)."""
    path, _, fragment = href.partition("#")
    if not path:
        return page_url, fragment
    return posixpath.normpath(posixpath.join(posixpath.dirname(page_url), path)), fragment


def _interactives(body: str, page_url: str) -> list[Interactive]:
    """The section's interactive figures, each with the caption and figures its page prints."""
    out: list[Interactive] = []
    for match in INTERACTIVE_RE.finditer(body):
        attrs = dict(ATTR_RE.findall(match.group(1)))
        number = _number("figure", attrs.get("id", ""))
        caption = STATIC_CAPTION_RE.search(match.group(2))
        if number is None or caption is None:
            continue
        statics = [_target(href, page_url) for href in FIGREF_RE.findall(caption.group(1))]
        out.append(
            Interactive(
                attrs["id"],
                number,
                attrs["data-interactive"],
                _relink(caption.group(1), page_url),
                list(dict.fromkeys(statics)),
            )
        )
    return out


def _number(kind: str, label: str) -> str | None:
    """The number of a labelled equation or figure, from the build's registry of labels."""
    target = REGISTRY.targets[kind].get(label)
    return None if target is None else target.number


def _equations(body: str) -> list[tuple[str, str, str, str]]:
    """The displays of a piece of a page as the math hook rendered them: (anchor, label,
    number, HTML), each number from the registry of labels, not from the HTML."""
    out = []
    for match in EQUATION_RE.finditer(body):
        number = _number("equation", match.group(2))
        if number is not None:
            out.append((match.group(1), match.group(2), number, match.group(0)))
    return out


def _copy(equation: str, anchor: str, number: str) -> str:
    """A page's equation for a slide: the page's anchor and label stay the page's own."""
    start = equation.index(">") + 1
    head = f'<div class="deck-equation" data-source="{anchor}" data-number="{number}">'
    return head + TOOLS_RE.sub("", equation[start:])


# Before the other hooks' Markdown events: none of them is to see a marker.
@event_priority(100)
def on_page_markdown(markdown: str, page: Page, config: Any, files: Files) -> str:
    """Read the page's slide markers and remove them, before any other hook sees the page."""
    try:
        text, marked = read_markers(markdown, f"docs/{page.file.src_uri}")
    except MarkerError as error:
        log.warning("%s", error)
        return MARKER_LIKE_RE.sub("", markdown)
    STATE.marked[page.file.src_uri] = marked
    return text


def lectures_of(uri: str) -> list[tuple[dict[str, Any], int, bool]]:
    """The lectures that show sections of page ``uri``: (plan, number, revision only)."""
    found = []
    for plan in teaching.STATE.data.get("plans") or []:
        for index, lecture in enumerate(plan.get("lectures") or [], start=1):
            parts = [p for p in lecture.get("parts") or [] if p.get("page") == uri]
            if parts:
                found.append((plan, index, all(p.get("recap") for p in parts)))
    return found


def deck_title(plan: dict[str, Any], index: int) -> str:
    """How a deck is named in links: "lecture 3 of the two-week module"."""
    return f"lecture {index} of {html.escape(str(plan['title']).lower())}"


def decks_line(uri: str, page_url: str) -> str:
    """The line under a chapter's title that links the decks of the lectures teaching it."""
    here = posixpath.dirname(page_url) or "."
    links = []
    for plan, index, recap in lectures_of(uri):
        target = posixpath.relpath(teaching.deck_name(str(plan["id"]), index), here)
        links.append(
            f'<a class="deck-link" href="{target}">{deck_title(plan, index)}</a>'
            + (" (revision)" if recap else "")
        )
    return f'<p class="chapter-slides">Slides: {" · ".join(links)}</p>' if links else ""


@event_priority(0)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    uri = page.file.src_uri
    for figure in _figures(html_text):
        STATE.statics[(page.url, figure.anchor)] = figure
    if uri not in _taught():
        return html_text
    STATE.urls[uri] = page.url
    marked = STATE.marked.get(uri, [])
    shown: set[str] = set()
    heads = list(H2_RE.finditer(html_text))
    for i, head in enumerate(heads):
        body = html_text[head.end() : heads[i + 1].start() if i + 1 < len(heads) else None]
        chosen = [e for e in _equations(body) if e[1] in marked]
        equations = [
            (anchor, number, _relink(_copy(tex, anchor, number), page.url))
            for anchor, _, number, tex in chosen
        ]
        figures = [f for f in _figures(body) if f.anchor in marked]
        live = [f for f in _interactives(body, page.url) if f.anchor in marked]
        shown |= {label for _, label, _, _ in chosen} | {f.anchor for f in figures + live}
        first = PARAGRAPH_RE.search(body)
        notes = _relink(first.group(1), page.url) if first else ""
        both: list[Figure | Interactive] = [*figures, *live]
        ordered = sorted(both, key=lambda f: marked.index(f.anchor))
        STATE.sections[(uri, head.group(1))] = Section(equations, notes, ordered)
    gives = GIVES_RE.search(html_text)
    if gives:
        STATE.objectives[uri] = [
            _relink(item.strip().rstrip(";."), page.url) for item in ITEM_RE.findall(gives[1])
        ]
    for item in marked:
        if item not in shown:
            log.warning(
                "docs/%s: %s marks %s, which the page shows in no section (or, for a figure, "
                "neither with a static SVG nor as an interactive figure with its printed caption)",
                uri,
                MARKER,
                item,
            )
    line = decks_line(uri, page.url)
    found = H1_END_RE.search(html_text)
    if found is None or not line:
        return html_text
    return html_text[: found.end()] + line + html_text[found.end() :]


def _slide(title: str, body: str, notes: str = "") -> str:
    aside = f'<aside class="notes">{notes}</aside>' if notes else ""
    return f"<section><h2>{title}</h2>{body}{aside}</section>"


def _exercise_links(labels: list[str]) -> str:
    links = []
    for label in labels:
        found = exercises.STATE.exercises.get(label)
        number = found.number if found else "??"
        links.append(
            f'<a class="exref" href="../exercises.html#{label}" data-label="{label}">'
            f"Exercise {number}</a>"
        )
    return ", ".join(links)


def _objectives(uri: str) -> list[str]:
    """A chapter's objectives as its page renders them, else as the teaching hook read them."""
    texts = [text for text, _ in teaching.STATE.matched.get(uri, [])]
    rendered = STATE.objectives.get(uri, [])
    return rendered if len(rendered) == len(texts) else [html.escape(t) for t in texts]


def _picture(figure: Figure) -> str:
    dark = f'<source srcset="../{figure.dark}" media="(prefers-color-scheme: dark)">'
    return f'<picture>{dark}<img src="../{figure.light}" alt="{figure.alt}"></picture>'


def _live(figure: Interactive, url: str) -> str:
    """An interactive figure's slide: the figure that its page's scripts draw (they find it
    as on the page, by its data-interactive), and for print and PDF, instead of it, the static
    figures and the caption the page prints."""
    link = (
        f'<a class="slide-figref" href="../{url}#{figure.anchor}">'
        f"Figure {figure.number} on the page</a>"
    )
    # data-prevent-swipe: a drag on the drawing or a slider turns the figure, not the slide.
    live = (
        f'<div class="md-typeset deck-live" data-prevent-swipe>'
        f'<figure class="interactive-figure" id="{figure.anchor}" '
        f'data-interactive="{figure.kind}" data-number="{figure.number}">'
        f"<figcaption>{link}</figcaption></figure></div>"
    )
    pictures = "".join(
        _picture(STATE.statics[target]) for target in figure.statics if target in STATE.statics
    )
    static = (
        f'<figure class="deck-static" data-number="{figure.number}">'
        f'<div class="deck-static-figures">{pictures}</div>'
        f"<figcaption>{figure.caption} (Figure {figure.number} on the page, "
        f'<a href="../{url}#{figure.anchor}">interactive there</a>.)</figcaption></figure>'
    )
    return live + static


def deck(plan: dict[str, Any], index: int) -> str:
    """The HTML of one lecture's deck."""
    lectures = plan.get("lectures") or []
    lecture = lectures[index - 1]
    title = f"Lecture {index}: {html.escape(str(lecture['title']))}"
    taught: list[str] = []
    slides: list[str] = []
    # The interactive figures' scripts and stylesheets, as their pages load them.
    scripts: list[str] = []
    styles: list[str] = []
    for part in lecture.get("parts") or []:
        if "page" not in part:
            continue
        uri = str(part["page"])
        chapter = teaching.STATE.chapters.get(uri)
        found = chapter.headings.get(teaching.squash(str(part["section"]))) if chapter else None
        heading, ident = found or ("", "")
        section = STATE.sections.get((uri, ident))
        if chapter is None or section is None:
            log.warning("slides: no section %r on %s", part.get("section"), uri)
            continue
        if not part.get("recap") and uri not in taught:
            taught.append(uri)
        url = STATE.urls[uri]
        name = html.escape(teaching.chapter_name(chapter))
        head = (
            f'<a class="slide-source" href="../{url}#{ident}">'
            f"{html.escape(heading.replace('`', ''))}</a>"
        )
        # A section without a marked equation has a slide of its title (and notes), unless
        # its figures' slides carry them.
        equations = section.equations or ([] if section.figures else [("", "", "")])
        # Two equations a slide at most, so that a 16:9 slide holds them at a readable size.
        for start in range(0, len(equations), 2):
            body = "".join(
                f'<div class="slide-equation">{tex}'
                f'<a class="slide-eqref" href="../{url}#{anchor}">({number}) on the page</a></div>'
                for anchor, number, tex in equations[start : start + 2]
                if anchor
            )
            slides.append(_slide(f"<small>{name}</small><br>{head}", body, section.notes))
        for figure in section.figures:
            if isinstance(figure, Interactive):
                body = _live(figure, url)
                slides.append(_slide(f"<small>{name}</small><br>{head}", body, section.notes))
                scripts += [s for s in STATE.scripts.get(uri, []) if s not in scripts]
                styles += [s for s in STATE.styles.get(uri, []) if s not in styles]
                continue
            picture = _picture(figure)
            caption = (
                f'<figcaption><a class="slide-figref" href="../{url}#{figure.anchor}">'
                f"Figure {figure.number} on the page</a></figcaption>"
            )
            body = f'<figure class="deck-figure" data-number="{figure.number}">'
            body += f"{picture}{caption}</figure>"
            slides.append(_slide(f"<small>{name}</small><br>{head}", body, section.notes))
    chapters = "".join(
        f"<li>{html.escape(teaching.chapter_name(teaching.STATE.chapters[uri]))}</li>"
        for uri in taught
    )
    objectives = "".join(f"<li>{text}</li>" for uri in taught for text in _objectives(uri))
    # The cover's own box, so that a phone's narrow slide can centre it in its page.
    opening = (
        f'<section><div class="deck-cover"><h2>{title}</h2>'
        f'<p class="slide-plan">{html.escape(str(plan["title"]))}</p><ul>{chapters}</ul>'
        "</div></section>"
    )
    goals = _slide("After this lecture you can", f'<ul class="slide-objectives">{objectives}</ul>')
    work = _slide(
        "Exercises",
        f"<p>In class: {_exercise_links(lecture.get('in_class') or [])}</p>"
        f"<p>Assigned: {_exercise_links(lecture.get('assign') or [])}</p>",
    )
    after = (
        f"<p>Next: Lecture {index + 1}, {html.escape(str(lectures[index]['title']))}</p>"
        if index < len(lectures)
        else "<p>This was the last lecture of the plan.</p>"
    )
    closing = _slide(
        "Before next time",
        f"<p>Work the assigned exercises: {_exercise_links(lecture.get('assign') or [])}</p>"
        + after,
    )
    body = "".join([opening, goals, *slides, work, closing])
    return TEMPLATE.format(
        title=title,
        name=deck_title(plan, index),
        slides=body,
        katex=KATEX_CSS,
        styles="".join(f'<link rel="stylesheet" href="../{html.escape(u)}">\n' for u in styles),
        scripts="".join(f'<script src="../{html.escape(u)}"></script>\n' for u in scripts),
    )


TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<meta name="rodrigues-deck" content="{name}">
<link rel="stylesheet" href="../assets/reveal/reset.css">
<link rel="stylesheet" href="../assets/reveal/reveal.css">
<link rel="stylesheet" href="../assets/reveal/theme/white.css" media="(prefers-color-scheme: light)">
<link rel="stylesheet" href="../assets/reveal/theme/black.css" media="(prefers-color-scheme: dark)">
<link rel="stylesheet" href="../{katex}">
{styles}
<style>
/* The light theme's links (#2a76dd, 4.4:1 on white) darkened to the site's 4.5:1 and more. */
@media (prefers-color-scheme: light) {{
  :root {{ --r-link-color: #1a5fb4; --r-link-color-hover: #124a8c; }}
}}
.reveal h2 {{ font-size: 1.3em; text-transform: none; }}
.reveal h2 small {{ font-size: 0.6em; opacity: 0.75; }}
.reveal .slide-equation {{ margin: 0.6em 0; font-size: 0.8em; }}
.reveal .slide-eqref {{ display: block; font-size: 0.5em; text-align: right; }}
.reveal ul {{ font-size: 0.8em; }}
.reveal .katex-display {{ margin: 0.3em 0; }}
.reveal .deck-figure img {{ max-height: 430px; margin: 0; }}
.reveal .deck-figure figcaption {{ font-size: 0.5em; }}
.reveal .deck-pdf {{ font-size: 0.5em; }}
/* A phone held upright: a narrow slide, and an equation wider than it shrunk (by the script
   below) or, past half size, scrolled sideways; its number is the link under it, as on the
   page's narrow equations (KaTeX's tag would sit on top of a wide formula). */
.deck-narrow .reveal {{ font-size: 30px; }}
.deck-narrow .reveal .katex-display .katex-tag {{ display: none; }}
.deck-narrow .reveal .slide-eqref {{ font-size: 0.6em; }}
.deck-narrow .reveal .deck-pdf {{ font-size: 0.8em; }}
.deck-narrow .reveal h2 {{ font-size: 1.2em; }}
.deck-narrow .reveal .slide-equation {{ font-size: 0.9em; }}
.deck-narrow .reveal .katex-display {{ overflow-x: auto; overflow-y: hidden; padding: 0.1em 0; }}
.deck-narrow .reveal .deck-figure img {{ max-width: 100%; max-height: 600px; }}
/* The title slide on a phone: a cover, set large and centred in its page (top-aligned, its
   few lines left most of the first screen empty). */
.deck-narrow .reveal .deck-cover {{
  display: flex; flex-direction: column; justify-content: center; height: 100%;
}}
.deck-narrow .reveal .deck-cover h2 {{ font-size: 1.8em; }}
.deck-narrow .reveal .deck-cover .slide-plan {{ font-size: 1.2em; }}
.deck-narrow .reveal .deck-cover ul {{
  font-size: 1.1em; margin: 0; padding: 0; display: block; text-align: center;
}}
.deck-narrow .reveal .deck-cover li {{ list-style: none; }}
/* The interactive figures: the site's own stylesheet, reading the theme's colours under the
   names it reads on the site (Material's, which a deck does not load). */
.reveal {{
  --md-default-bg-color: var(--r-background-color);
  --md-default-fg-color: var(--r-main-color);
  /* 66%, not Material's 54%: on the light theme's #222 ink, 54% gave 3.6:1 */
  --md-default-fg-color--light: color-mix(in srgb, var(--r-main-color) 66%, transparent);
  --md-default-fg-color--lighter: color-mix(in srgb, var(--r-main-color) 32%, transparent);
  --md-default-fg-color--lightest: color-mix(in srgb, var(--r-main-color) 7%, transparent);
  --md-accent-fg-color: var(--r-link-color);
  --md-text-font-family: var(--r-main-font);
}}
.reveal .deck-live {{ font-size: 0.42em; line-height: 1.35; text-align: left; }}
.reveal .deck-live figure {{ margin: 0; }}
.reveal .deck-live figcaption {{ text-align: left; }}
/* Wide, the drawings at the left; the controls, readout, key and link beside them. */
.reveal .deck-live .ix-body {{
  display: grid; grid-template-columns: minmax(0, 1fr) 25em; column-gap: 1.2em;
  align-items: start;
}}
.reveal .deck-live [data-interactive="partial-sums"] .ix-panels {{
  grid-column: 1; grid-row: 1 / span 4; flex-wrap: nowrap;
}}
.reveal .deck-live [data-interactive="partial-sums"] .ix-body > * {{ grid-column: 2; }}
.reveal .deck-live [data-interactive="partial-sums"] .ix-body > .ix-panels {{ grid-column: 1; }}
.reveal .deck-live [data-interactive="partial-sums"] .ix-controls {{
  order: 2; position: static; border: 0; padding: 0;
}}
.reveal .deck-live [data-interactive="partial-sums"] .ix-readout {{
  order: 3; grid-template-columns: 1fr; margin: 0;
}}
.reveal .deck-live [data-interactive="partial-sums"] .ix-key {{ order: 4; justify-content: start; }}
.reveal .deck-live [data-interactive="geometry"] .ix-body {{
  grid-template-columns: minmax(0, 1fr) 36em;
  grid-template-areas: "view controls" "view key" "view link";
  grid-template-rows: auto auto 1fr;
}}
.reveal .deck-live [data-interactive="geometry"] .ix-key {{ justify-content: start; }}
.reveal .deck-live [data-interactive="geometry"] .ix-view {{ position: static; }}
.reveal .deck-live [data-interactive="geometry"] .ix-controls {{
  grid-template-columns: 1fr 1fr; gap: 0.3em 0.6em;
}}
.reveal .deck-live [data-interactive="geometry"] .ix-readout {{ font-size: 0.9em; }}
.reveal .deck-live .ix-svg.ix-geometry {{ max-height: 400px; }}
.reveal .deck-live .ix-link {{ margin: 0.2em 0; }}
/* A phone held upright: one column, as on the page, scrolled inside the slide where it is
   taller than the slide. */
.deck-narrow .reveal .deck-live {{
  font-size: 0.7em; max-height: 560px; overflow-y: auto; box-sizing: border-box; padding: 0 0.5em;
}}
.deck-narrow .reveal .deck-live .ix-body {{ display: flex; }}
.deck-narrow .reveal .deck-live [data-interactive] .ix-panels {{ flex-wrap: wrap; }}
.deck-narrow .reveal .deck-live [data-interactive="geometry"] .ix-controls {{
  grid-template-columns: 1fr;
}}
.deck-narrow .reveal .deck-live .ix-svg.ix-geometry {{ max-height: 300px; }}
/* In print and in the PDF, what the page prints stands for the figure: the static figures
   its caption names, and that caption. */
.reveal .deck-static {{ display: none; margin: 0; }}
.reveal .deck-static-figures {{ display: flex; gap: 0.5em; justify-content: center; }}
.reveal .deck-static-figures img {{ max-height: 420px; max-width: 100%; margin: 0; }}
.reveal .deck-static figcaption {{ font-size: 0.45em; text-align: left; padding: 0 1em; }}
.deck-print .reveal .deck-live {{ display: none; }}
.deck-print .reveal .deck-static {{ display: block; }}
@media print {{
  .reveal .deck-live {{ display: none; }}
  .reveal .deck-static {{ display: block; }}
}}
</style>
</head>
<body>
<div class="reveal"><div class="slides">
{slides}
</div></div>
<script src="../assets/reveal/reveal.js"></script>
<script src="../assets/reveal/plugin/notes.js"></script>
<script>
// 16:9 slides of 1280 x 720. ?print-pdf lays them out as pages of exactly that size, one a
// slide. A phone held upright gets narrow, tall slides in the scroll view: the 16:9 slide
// would be scaled to a third of its size there, too small to read.
const print = /print-pdf/i.test(window.location.search);
document.documentElement.classList.toggle("deck-print", print);
// Turning the phone re-lays the deck out at once (no reload): reveal.js's scroll view comes
// on when the presentation is narrower than scrollActivationWidth, and goes when it is not.
const upright = window.matchMedia("(max-width: 600px) and (orientation: portrait)");
function layoutFor(narrow) {{
  document.documentElement.classList.toggle("deck-narrow", narrow);
  return {{
    width: narrow ? 480 : 1280,
    height: narrow ? 800 : 720,
    center: !narrow,
    scrollActivationWidth: narrow ? Infinity : 435,  // 435: reveal.js's own default
  }};
}}
const narrow = !print && upright.matches;
// The interactive figures' colours follow the reader's palette, as on the site's pages.
const darkScheme = window.matchMedia("(prefers-color-scheme: dark)");
function palette() {{
  document.body.setAttribute("data-md-color-scheme", darkScheme.matches ? "slate" : "default");
}}
palette();
darkScheme.addEventListener("change", palette);
// An equation wider than its slide, or so wide that its centred formula runs into its
// number at the right, is shrunk to fit, to half its size at most (beyond, a phone scrolls it
// sideways). Overflow is measured in the slide's own pixels, the formula beside its number as
// shown (reveal.js's scaling cancels out); measured again after each step, as a formula's
// struts and spacing do not shrink in proportion.
function shrink(display) {{
  const box = display.getBoundingClientRect().width;
  const parts = [...display.querySelectorAll(".katex-html > .katex-base")].map((e) =>
    e.getBoundingClientRect()
  );
  if (box === 0 || parts.length === 0) return 1;
  const formula = Math.max(...parts.map((r) => r.right)) - Math.min(...parts.map((r) => r.left));
  const tag = display.querySelector(".katex-html > .katex-tag");
  const number = tag ? tag.getBoundingClientRect().width : 0;
  return Math.min(display.clientWidth / display.scrollWidth, box / (formula + 2.6 * number));
}}
function fitEquations() {{
  for (const display of document.querySelectorAll(".reveal .katex-display")) {{
    let size = parseFloat(display.style.fontSize) || 1;
    for (let step = 0; step < 4 && size > 0.5; step++) {{
      const ratio = shrink(display);
      if (ratio >= 0.995) break;
      size = Math.max(size * ratio * 0.99, 0.5);
      display.style.fontSize = `${{size}}em`;
    }}
  }}
}}
Reveal.initialize({{
  ...layoutFor(narrow),
  hash: true,
  margin: print ? 0 : 0.04,
  scrollLayout: "compact",
  pdfMaxPagesPerSlide: 1,
  pdfSeparateFragments: false,
  plugins: [RevealNotes],
}}).then(fitEquations);
Reveal.on("slidechanged", fitEquations);
Reveal.on("resize", fitEquations);
document.fonts.ready.then(fitEquations);
// print_pdf waits for this mark: the pages are laid out and their equations fitted.
Reveal.on("pdf-ready", () => {{
  fitEquations();
  document.documentElement.dataset.deckPrint = "ready";
}});
upright.addEventListener("change", () => {{
  if (print) return;
  // Leaving the scroll view, reveal.js puts back the slides' HTML as it was when the view
  // began: the interactive figures would come back without their scripts' listeners, so
  // the live ones are put back in place of those copies.
  const live = [...document.querySelectorAll(".reveal .deck-live")];
  Reveal.configure(layoutFor(upright.matches));
  document.querySelectorAll(".reveal .deck-live").forEach((copy, i) => {{
    if (live[i] && copy !== live[i]) copy.replaceWith(live[i]);
  }});
  // Fitted again from their full size: the other layout has room for other sizes.
  for (const display of document.querySelectorAll(".reveal .katex-display")) {{
    display.style.fontSize = "";
  }}
  fitEquations();
}});
</script>
{scripts}
</body>
</html>
"""


def on_post_page(output: str, page: Page, config: Any) -> str:
    """Note the scripts a page with an interactive figure loads for it, from the site's root:
    a deck loads the same files, the same way, for the same figure."""
    if 'data-interactive="' in output:
        STATE.scripts[page.file.src_uri] = [
            _target(src, page.url)[0] for src in SCRIPT_RE.findall(output)
        ]
        STATE.styles[page.file.src_uri] = [
            _target(href, page.url)[0] for href in STYLE_RE.findall(output)
        ]
    return output


def _check_interactives() -> None:
    """Warn (so that --strict fails) where a deck could not show an interactive figure whole."""
    for (uri, _), section in STATE.sections.items():
        for figure in section.figures:
            if not isinstance(figure, Interactive):
                continue
            if not STATE.scripts.get(uri):
                log.warning(
                    "docs/%s: %s is marked for slides, but the page loads no script from "
                    "javascripts/interactive/ for a deck to load",
                    uri,
                    figure.anchor,
                )
            missing = [f"{u}#{i}" for u, i in figure.statics if (u, i) not in STATE.statics]
            if not figure.statics or missing:
                log.warning(
                    "docs/%s: %s is marked for slides, but its printed caption names no static "
                    "figure to print in its place (or one without its SVGs: %s)",
                    uri,
                    figure.anchor,
                    ", ".join(missing) or "none named",
                )


def on_post_build(config: Any) -> None:
    _check_interactives()
    site = Path(config["site_dir"])
    for plan in teaching.STATE.data.get("plans") or []:
        for index in range(1, len(plan.get("lectures") or []) + 1):
            target = site / teaching.deck_name(str(plan["id"]), index)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(deck(plan, index), encoding="utf-8")
