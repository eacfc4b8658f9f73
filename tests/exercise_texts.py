"""The exercises' texts as built, for the tests that look for solutions where none may be.

Importable as ``exercise_texts`` (pyproject.toml's pytest ``pythonpath`` puts ``tests/`` on
``sys.path``). A solution is recognised by its *distinctive* runs of words: runs of six words,
four of them words of prose, that the solutions book holds and no other page of the site does;
a copy of the solution anywhere (a search index, a PDF's text) brings them along.
"""

from __future__ import annotations

from typing import Any

from helpers import shingles

PAGE = "exercises.html"
BOOK = "solutions.html"


def plain(element: Any) -> str:
    """An element's text without its formulas and its links to equations and exercises,
    which the Markdown source writes as TeX and labels."""
    skip = {"katex", "equation", "eqref", "exref", "headerlink"}
    return "".join(
        c if isinstance(c, str) else "" if c.classes() & skip else plain(c)
        for c in element.children
    )


def after_each_exercise(site: Any, name: str, heading_class: str) -> dict[str, list[Any]]:
    """The elements between each exercise heading of a page and the next heading, by label."""
    out: dict[str, list[Any]] = {}
    current = None
    for e in site.page(name).article.iter():
        if e.tag in ("h1", "h2", "h3"):
            current = e.attrs["id"] if heading_class in e.classes() else None
            if current is not None:
                out[current] = []
        elif current is not None:
            out[current].append(e)
    return out


def book_solutions(site: Any) -> dict[str, Any]:
    """The text element of every solution of the book, by its exercise's label."""
    found = {}
    for label, elements in after_each_exercise(site, BOOK, "exercise-solution").items():
        texts = [e for e in elements if "exercise-solution-text" in e.classes()]
        assert len(texts) == 1, f"{BOOK}#{label}: {len(texts)} solution texts"
        found[label] = texts[0]
    return found


def distinctive(site: Any) -> dict[str, set[tuple[str, ...]]]:
    """Each solution's runs of words (four of them words of prose) found on no other page."""
    elsewhere: set[tuple[str, ...]] = set()
    for name in site.names():
        if name not in (BOOK, "print_page.html"):
            elsewhere |= shingles(plain(site.page(name).article))
    found = {
        label: {
            run
            for run in shingles(plain(text)) - elsewhere
            if sum(len(w) > 2 and w.isalpha() for w in run) >= 4
        }
        for label, text in book_solutions(site).items()
    }
    thin = [label for label, runs in found.items() if len(runs) < 3]
    assert not thin, f"solutions too short to recognise elsewhere: {thin}"
    return found
