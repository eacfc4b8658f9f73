"""Every ```pycon session on the site's pages runs, and prints what the page says it prints.

The pages' code examples are doctest sessions in fenced blocks marked ``pycon``. Sybil finds
them and runs them with the doctest machinery; the blocks of one page share one namespace, in
page order, the way a reader typing along would run them. One test per page; a failure names
the file and the line of the example and shows doctest's expected/got report. These tests
need no build and no browser.
"""

from __future__ import annotations

import doctest
from collections.abc import Iterable
from pathlib import Path

import pytest
from sybil import Document, Region, Sybil
from sybil.evaluators.doctest import DocTestEvaluator
from sybil.example import Example, SybilFailure
from sybil.parsers.abstract.doctest import DocTestStringParser
from sybil.parsers.markdown import CodeBlockParser

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
#: The same doctest flags as the docstring examples (pyproject's doctest_optionflags).
FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS


def not_a_session(example: Example) -> str:
    return (
        "a ```pycon block must be a doctest session starting with '>>> '; "
        f"this one starts with {example.parsed.lstrip()[:40]!r}"
    )


class PyconParser:
    """Fenced ```pycon blocks, each parsed as doctest examples (one per ``>>>`` prompt)."""

    def __init__(self) -> None:
        self.blocks = CodeBlockParser("pycon", evaluator=not_a_session)
        self.doctests = DocTestStringParser(DocTestEvaluator(FLAGS))

    def __call__(self, document: Document) -> Iterable[Region]:
        for region in self.blocks(document):
            source = region.parsed
            if not source.lstrip().startswith(">>>"):
                yield region  # evaluated by not_a_session: the page has a malformed block
                continue
            for example in self.doctests(source, document.path):
                example.adjust(region, source)
                yield example


SYBIL = Sybil(parsers=[PyconParser()])


def pages_with_examples() -> list[Path]:
    pages = sorted(DOCS.rglob("*.md"))
    return [p for p in pages if "```pycon" in p.read_text(encoding="utf-8")]


def test_pages_have_examples() -> None:
    """The parser finds the sessions (a renamed fence would otherwise silently test nothing)."""
    pages = pages_with_examples()
    assert pages, "no docs/*.md page holds a ```pycon block"
    for page in pages:
        fences = page.read_text(encoding="utf-8").count("```pycon")
        found = {e.line for e in SYBIL.parse(page)}
        assert found, f"{page.relative_to(ROOT)}: {fences} ```pycon blocks but no example parsed"


@pytest.mark.parametrize(
    "source", pages_with_examples(), ids=lambda p: p.relative_to(DOCS).as_posix()
)
def test_page_examples(source: Path) -> None:
    page = source
    document = SYBIL.parse(page)
    failures: list[str] = []
    count = 0
    for example in document:
        count += 1
        try:
            example.evaluate()
        except SybilFailure as failure:
            failures.append(f"{page.relative_to(ROOT)}, line {example.line}:\n{failure.result}")
        except Exception as error:  # an exception doctest did not expect  # noqa: BLE001
            failures.append(
                f"{page.relative_to(ROOT)}, line {example.line}: {type(error).__name__}: {error}"
            )
    assert count, f"{page.relative_to(ROOT)}: no example found"
    if failures:
        pytest.fail(
            f"{len(failures)} of {count} examples failed:\n\n" + "\n\n".join(failures),
            pytrace=False,
        )
