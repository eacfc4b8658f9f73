"""MkDocs hook: a Jupyter notebook for each chapter with code, and a link to it on the page.

One job: the notebooks (made by ``scripts/rodrigues_site/notebooks.py`` from the chapter's Markdown).

* ``on_page_content`` (after the math and figure hooks): the API reference's anchors are
  collected from its HTML, for the notebooks' links (the numbers of equations, figures and
  exercises come from the registry of labels, :mod:`rodrigues_site.labels`); a numbered
  chapter whose source holds a ``pycon`` session gets, below its H1, links to its notebook
  and to the archive of all of them.
* ``on_post_build``: the library's wheel is built (hatchling, the project's build backend,
  which stamps a fixed date), then each chapter's notebook, and the zip of all notebooks with
  the wheel; all under ``notebooks/`` in the site.

A failed wheel build is a warning, so that ``mkdocs build --strict`` fails on it.
"""

from __future__ import annotations

import importlib
import logging
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority
from mkdocs.structure.files import Files
from mkdocs.structure.pages import Page
from mkdocs.structure.toc import AnchorLink
from mkdocs.utils.meta import get_data

from rodrigues_site import notebooks
from rodrigues_site.hooks import exercises
from rodrigues_site.hooks.site_rules import download_link, page_source
from rodrigues_site.labels import REGISTRY
from rodrigues_site.paths import ROOT

log = logging.getLogger("mkdocs.plugins.rodrigues.notebooks")

API_ID_RE = re.compile(r'\bid="(rodrigues(?:\.[A-Za-z_][A-Za-z0-9_]*)+)"')
H1_END_RE = re.compile(r"</h1>")


@dataclass
class State:
    api: dict[str, str] = field(default_factory=dict)
    chapters: list[notebooks.Chapter] = field(default_factory=list)


STATE = State()


def on_pre_build(config: Any) -> None:
    global STATE  # noqa: PLW0603 (each build, `mkdocs serve` rebuilds included, starts afresh)
    STATE = State()
    # `mkdocs serve` rebuilds in the same process: take the generator as it is now.
    importlib.reload(notebooks)


def _anchors(toc: Any) -> list[str]:
    out: list[str] = []

    def walk(items: list[AnchorLink]) -> None:
        for item in items:
            if item.level > 1:
                out.append(item.id)
            walk(item.children)

    walk(list(toc))
    return out


@event_priority(-50)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    if page.file.src_uri.startswith("api/"):
        for identifier in API_ID_RE.findall(html_text):
            STATE.api.setdefault(identifier, page.url)
    number = page.meta.get("chapter_number")
    source = None if number is None else page_source(page)
    if source is None:
        return html_text
    markdown, _ = get_data(source)
    if not notebooks.has_code(markdown):
        return html_text
    chapter = notebooks.Chapter(
        src_uri=page.file.src_uri,
        url=page.url,
        title=f"{number}. {page.title}",
        markdown=markdown,
        anchors=tuple(_anchors(page.toc)),
    )
    STATE.chapters.append(chapter)
    own = download_link(
        page,
        f"{notebooks.SITE_DIR}/{chapter.stem}.ipynb",
        "Download this chapter as a Jupyter notebook",
    )
    every = download_link(
        page, f"{notebooks.SITE_DIR}/{notebooks.ARCHIVE}", "all chapters' notebooks (zip)"
    )
    links = f'<p class="chapter-notebook">{own} · {every}</p>'
    text, count = H1_END_RE.subn(lambda m: m.group(0) + links, html_text, count=1)
    if count != 1:
        log.warning("%s: no <h1> to put the notebook's link under", page.file.src_uri)
    return text


def build_wheel(out: Path) -> Path:
    """The library's wheel, by the build backend's own PEP 517 hook, in a fresh interpreter."""
    code = "import sys, hatchling.build as b; print(b.build_wheel(sys.argv[1]))"
    proc = subprocess.run(
        [sys.executable, "-c", code, str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr.strip().splitlines()[-1] if proc.stderr else "failed")
    return out / proc.stdout.strip().splitlines()[-1]


def on_post_build(config: Any) -> None:
    if not STATE.chapters:
        return
    site = Path(config["site_dir"]) / notebooks.SITE_DIR
    site.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        try:
            built = build_wheel(Path(scratch))
        except (RuntimeError, OSError, subprocess.SubprocessError) as error:
            log.warning("the wheel for the notebooks did not build: %s", error)
            return
        wheel_bytes = built.read_bytes()
    wheel = notebooks.Wheel(filename=built.name, data=wheel_bytes)
    # The exercises' numbers and solutions books, as the exercises hook gave them.
    numbered = exercises.STATE.exercises
    books = exercises.STATE.books
    links = notebooks.Links(
        site_url=config["site_url"] or "",
        equations=REGISTRY.numbers("equation"),
        figures=REGISTRY.numbers("figure"),
        api=STATE.api,
        exercises={k: (e.number, e.difficulty, e.page_url) for k, e in numbered.items()},
        solutions={k: books[e.src_uri].url for k, e in numbered.items() if e.src_uri in books},
    )
    members = {built.name: wheel_bytes}
    for chapter in STATE.chapters:
        name = f"{chapter.stem}.ipynb"
        members[name] = notebooks.dumps(notebooks.notebook(chapter, links, wheel))
    for name, data in members.items():
        (site / name).write_bytes(data)
    (site / notebooks.ARCHIVE).write_bytes(notebooks.archive(members))
    log.info("notebooks: %d chapters, with %s", len(STATE.chapters), built.name)
