r"""MkDocs hook: a reveal.js slide deck for every lecture of the teaching plan, from the pages.

One job: the decks. For each lecture of ``docs/data/teaching.yml`` (read by the teaching
hook), ``slides/PLAN-lecture-N.html`` holds a title slide (the lecture, its chapters and
objectives), one slide per section taught with the section's numbered equations as the page
renders them (the same numbers, each linking back to its anchor on the page) and the
section's opening paragraph as speaker notes, a slide for each of its figures (the SVG of
the reader's palette; an interactive figure by its static counterpart), a slide of the
exercises by number, and a last
slide "Before next time". reveal.js comes from ``node_modules`` (the lock file's version) and
is served with the site under ``assets/reveal/``: nothing is loaded from elsewhere, and a deck
opens from the file system as well as from a server. The light and the dark theme follow the
reader's system palette.

* ``on_files``: reveal.js, its notes plugin and its two themes join the site's files.
* ``on_page_content`` (after the math, figure and exercise hooks): the sections of each page
  that a lecture teaches are kept, with their equations and first paragraph.
* ``on_post_build``: the decks are written.

Warnings (so that ``mkdocs build --strict`` fails): a reveal.js file missing from
``node_modules``, a section of a lecture that the page does not have.
"""

from __future__ import annotations

import html
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File, Files
from mkdocs.structure.pages import Page

from rodrigues_site.hooks import exercises, teaching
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

H2_RE = re.compile(r'<h2\b[^>]*\bid="([^"]+)"[^>]*>')
EQUATION_RE = re.compile(
    r'<div class="equation" id="(eq-[^"]+)" data-label="[^"]+" data-number="([^"]+)">.*?</div>',
    re.DOTALL,
)
# The page's copy, permalink and code buttons, and the number it repeats under a phone's
# narrow equation: the slide shows KaTeX's own tag and a link back instead.
TOOLS_RE = re.compile(r'<span class="equation-(?:tools|number-narrow)"[^>]*>.*?</span>', re.DOTALL)
PARAGRAPH_RE = re.compile(r"<p>(.*?)</p>", re.DOTALL)
FIGURE_RE = re.compile(r'<figure\b[^>]*\bid="(fig-[^"]+)"[^>]*>(.*?)</figure>', re.DOTALL)
FIGURE_NUMBER_RE = re.compile(r'<span class="figure-number">Figure ([^:<]+):')
IMG_RE = re.compile(r"<img\b[^>]*>")
ATTR_RE = re.compile(r'([\w-]+)="([^"]*)"')
HREF_RE = re.compile(r'href="([^"]*)"')


@dataclass
class Figure:
    anchor: str
    number: str
    alt: str
    light: str  # the SVGs of the two palettes, from the site's root
    dark: str


@dataclass
class Section:
    equations: list[tuple[str, str, str]]  # (anchor, number, HTML without the page's tools)
    notes: str
    figures: list[Figure] = field(default_factory=list)


@dataclass
class State:
    sections: dict[tuple[str, str], Section] = field(default_factory=dict)
    urls: dict[str, str] = field(default_factory=dict)


STATE = State()


def on_files(files: Files, config: Any) -> Files:
    STATE.sections.clear()
    STATE.urls.clear()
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
    """The section's figures with both palettes' SVGs (an interactive one by its static SVG)."""
    out: list[Figure] = []
    for match in FIGURE_RE.finditer(body):
        number = FIGURE_NUMBER_RE.search(match.group(2))
        for img in IMG_RE.findall(match.group(2)):
            attrs = dict(ATTR_RE.findall(img))
            if number and "data-src-light" in attrs and "data-src-dark" in attrs:
                light, dark = attrs["data-src-light"], attrs["data-src-dark"]
                alt = attrs.get("alt", "")
                out.append(Figure(match.group(1), number.group(1).strip(), alt, light, dark))
                break
    return out


def _copy(equation: str, anchor: str) -> str:
    """A page's equation for a slide: the page's anchor and label stay the page's own."""
    start = equation.index(">") + 1
    number = re.search(r'data-number="([^"]+)"', equation[:start])
    head = f'<div class="deck-equation" data-source="{anchor}" data-number="{number.group(1) if number else ""}">'
    return head + TOOLS_RE.sub("", equation[start:])


@event_priority(0)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    uri = page.file.src_uri
    if uri not in _taught():
        return html_text
    STATE.urls[uri] = page.url
    heads = list(H2_RE.finditer(html_text))
    for i, head in enumerate(heads):
        body = html_text[head.end() : heads[i + 1].start() if i + 1 < len(heads) else None]
        equations = [
            (m.group(1), m.group(2), _relink(_copy(m.group(0), m.group(1)), page.url))
            for m in EQUATION_RE.finditer(body)
        ]
        first = PARAGRAPH_RE.search(body)
        notes = _relink(first.group(1), page.url) if first else ""
        STATE.sections[(uri, head.group(1))] = Section(equations, notes, _figures(body))
    return html_text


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


def deck(plan: dict[str, Any], index: int) -> str:
    """The HTML of one lecture's deck."""
    lectures = plan.get("lectures") or []
    lecture = lectures[index - 1]
    title = f"Lecture {index}: {html.escape(str(lecture['title']))}"
    taught: list[str] = []
    slides: list[str] = []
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
        equations = section.equations or [("", "", "")]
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
            dark = f'<source srcset="../{figure.dark}" media="(prefers-color-scheme: dark)">'
            picture = f'<picture>{dark}<img src="../{figure.light}" alt="{figure.alt}"></picture>'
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
    objectives = "".join(
        f"<li>{text}</li>" for uri in taught for text, _ in teaching.STATE.matched.get(uri, [])
    )
    opening = _slide(
        title,
        f'<p class="slide-plan">{html.escape(str(plan["title"]))}</p><ul>{chapters}</ul>',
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
    return TEMPLATE.format(title=title, slides=body, katex=KATEX_CSS)


TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<link rel="stylesheet" href="../assets/reveal/reset.css">
<link rel="stylesheet" href="../assets/reveal/reveal.css">
<link rel="stylesheet" href="../assets/reveal/theme/white.css" media="(prefers-color-scheme: light)">
<link rel="stylesheet" href="../assets/reveal/theme/black.css" media="(prefers-color-scheme: dark)">
<link rel="stylesheet" href="../{katex}">
<style>
.reveal h2 {{ font-size: 1.3em; text-transform: none; }}
.reveal h2 small {{ font-size: 0.6em; opacity: 0.75; }}
.reveal .slide-equation {{ margin: 0.6em 0; font-size: 0.8em; }}
.reveal .slide-eqref {{ display: block; font-size: 0.5em; text-align: right; }}
.reveal ul {{ font-size: 0.8em; }}
.reveal .katex-display {{ margin: 0.3em 0; }}
.reveal .deck-figure img {{ max-height: 430px; margin: 0; }}
.reveal .deck-figure figcaption {{ font-size: 0.5em; }}
</style>
</head>
<body>
<div class="reveal"><div class="slides">
{slides}
</div></div>
<script src="../assets/reveal/reveal.js"></script>
<script src="../assets/reveal/plugin/notes.js"></script>
<script>
Reveal.initialize({{ hash: true, width: 1280, height: 720, plugins: [RevealNotes] }});
</script>
</body>
</html>
"""


def on_post_build(config: Any) -> None:
    site = Path(config["site_dir"])
    for plan in teaching.STATE.data.get("plans") or []:
        for index in range(1, len(plan.get("lectures") or []) + 1):
            target = site / teaching.deck_name(str(plan["id"]), index)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(deck(plan, index), encoding="utf-8")
