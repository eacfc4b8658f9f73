r"""The one registry of the site's labels and numbers, filled once per build.

It holds the syntax of labels and references (what the Markdown writes) and, for the build
under way, the chapter number of every nav page and every equation, figure and exercise with
its number and page. Each hook fills in its own kind at ``on_nav``, from the Markdown
sources (the math hook the equations, the figure hook the figures, the exercise hook the
exercises, and moves the equations of a solution to the solutions book); every hook and the
notebook builder then read numbers from here, never from the HTML another hook wrote.

A reference to a label the registry does not hold (a renamed or deleted one) is not warned
about where it is met: each use is recorded, and at ``on_env``, once every page is rendered,
one warning per unknown label names every page that uses it, so that a renamed label fails
``mkdocs build --strict`` once, with one message, however many places use it.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass, field
from typing import Any

from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.utils import get_relative_url

from rodrigues_site.hooks.site_rules import chapter_numbers, sub_outside_code

log = logging.getLogger("mkdocs.plugins.rodrigues.labels")

#: An equation's label in a display, ``\label{eq:name}``.
LABEL_RE = re.compile(r"\\label\{(?P<label>eq:[A-Za-z0-9:_.-]+)\}")
#: A display that shows an equation of another place again, ``\restate{eq:name}``.
RESTATE_RE = re.compile(r"\\restate\{(?P<label>eq:[A-Za-z0-9:_.-]+)\}")
#: An exercise's label, the id of its heading (``{#ex-name ...}``).
EXERCISE_LABEL_RE = re.compile(r"^ex-[a-z0-9]+(?:-[a-z0-9]+)*$")
#: The kinds of numbered target, each with the command that refers to it.
KINDS = {"equation": r"\eqref", "figure": r"\figref", "exercise": r"\exref"}
#: The references in prose (and, for equations, in math): ``\eqref{label}`` and the others.
REFERENCE_RES = {
    kind: re.compile(re.escape(command) + r"\{(?P<label>[^}]*)\}")
    for kind, command in KINDS.items()
}
EQREF_RE = REFERENCE_RES["equation"]
FIGREF_RE = REFERENCE_RES["figure"]
EXREF_RE = REFERENCE_RES["exercise"]


def anchor(kind: str, label: str) -> str:
    """The HTML id of a target: an equation's label with ``eq:`` as ``eq-``, else the label."""
    if kind == "equation":
        return "eq-" + label.removeprefix("eq:").replace(":", "-")
    return label


@dataclass
class Target:
    """A numbered target: its label, its number and the page that shows it."""

    label: str
    number: str
    page_url: str
    src_uri: str


@dataclass
class Registry:
    """The labels and numbers of one build (see the module's docstring)."""

    nav: Navigation | None = None
    #: The chapter number of each nav page written in ``docs/`` (``None``: unnumbered).
    chapters: dict[str, str | None] = field(default_factory=dict)
    targets: dict[str, dict[str, Target]] = field(
        default_factory=lambda: {kind: {} for kind in KINDS}
    )
    #: (kind, label) -> (command, page) of every use of an unknown label, until reported.
    unknown: dict[tuple[str, str], list[tuple[str, str]]] = field(default_factory=dict)

    def start(self, nav: Navigation) -> dict[str, str | None]:
        """The chapter numbers of ``nav``; a new nav (a new build) empties the registry first."""
        if self.nav is not nav:
            self.nav = nav
            self.chapters = chapter_numbers(nav)
            self.targets = {kind: {} for kind in KINDS}
            self.unknown = {}
        return self.chapters

    def get(self, kind: str, label: str, where: str, command: str | None = None) -> Target | None:
        """The target ``label`` of ``kind``; ``None``, with the use recorded, if there is none."""
        found = self.targets[kind].get(label)
        if found is None:
            uses = self.unknown.setdefault((kind, label), [])
            uses.append((command or KINDS[kind], where))
        return found

    def numbers(self, kind: str) -> dict[str, tuple[str, str]]:
        """label -> (number, page URL) of every target of ``kind``."""
        return {t.label: (t.number, t.page_url) for t in self.targets[kind].values()}

    def report(self) -> None:
        """One warning per unknown label, naming every page that uses it."""
        for (kind, label), uses in self.unknown.items():
            pages = ", ".join(dict.fromkeys(where for _, where in uses))
            command = uses[0][0]
            count = f" ({len(uses)} uses)" if len(uses) > 1 else ""
            log.warning("%s: %s{%s}: no such %s%s", pages, command, label, kind, count)
        self.unknown = {}

    def href(self, kind: str, target: Target, page: Page) -> str:
        """The link from ``page`` to ``target``: its anchor alone on its own page."""
        href = "#" + anchor(kind, target.label)
        if target.page_url == page.url:
            return href
        up = get_relative_url(target.page_url, page.url)
        return ("" if up in (".", "./") else up) + href

    def link(self, kind: str, text: str, page: Page, *, found: str, missing: str) -> str:
        """``text`` with each reference to a ``kind`` outside code made ``found`` (formatted
        with the target's ``href`` from ``page``, ``label`` and ``number``), or ``missing`` when
        the label is unknown (the use recorded)."""

        def link(match: re.Match[str]) -> str:
            label = match.group("label").strip()
            target = self.get(kind, label, page.file.src_uri)
            if target is None:
                return missing
            href = self.href(kind, target, page)
            return found.format(href=href, label=label, number=target.number)

        return sub_outside_code(REFERENCE_RES[kind], link, text)


REGISTRY = Registry()


def on_env(env: Any, config: Any, files: Any) -> Any:
    """Report the unknown labels of the build, once every page's references are resolved."""
    REGISTRY.report()
    return env
