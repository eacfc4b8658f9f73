r"""Unit tests of the exercises hook (scripts/rodrigues_site/hooks/exercises.py) on tiny MkDocs projects.

Each test writes a project of a few pages into ``tmp_path`` that uses the real hook file,
builds it with ``mkdocs build --strict`` in a subprocess, and checks the HTML (numbers per
chapter, anchors from labels, difficulty badges, ``\exref`` links across pages, the table of
contents) or, for broken input, that the build failed with a warning naming the page and
the label: a duplicate label, a missing label, a missing difficulty, an unknown ``\exref``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from helpers import Build, assert_build_fails, build_site, mkdocs_config

ROOT = Path(__file__).resolve().parents[2]
HOOK = ROOT / "scripts" / "hooks" / "exercises.py"

TOC = {"toc": {"permalink": True}}
CONFIG = mkdocs_config([HOOK], ["attr_list", TOC], site_url="http://127.0.0.1:8000/")
#: A solutions book needs the folded blocks (pymdownx.details) and Markdown in HTML.
BOOK_CONFIG = mkdocs_config(
    [HOOK],
    ["attr_list", "md_in_html", "pymdownx.details", TOC],
    site_url="http://127.0.0.1:8000/",
)


def build(tmp_path: Path, pages: dict[str, str], config: str = CONFIG) -> Build:
    return build_site(tmp_path, config, pages)


GOOD = {
    "index.md": r"""
        ---
        unnumbered: true
        ---
        # Home

        Start with \exref{ex-second-b}; then \exref{ex-own}. In code, `\exref{ex-own}` stays.
        """,
    "alpha.md": r"""
        # Alpha

        Text of chapter one.
        """,
    "beta.md": r"""
        # Beta

        Text of chapter two, and its own exercise.

        ### Exercise (on its own page) {#ex-own data-difficulty="3"}

        Do it.
        """,
    "exercises.md": r"""
        ---
        unnumbered: true
        ---
        # Exercises

        ## On Beta {data-chapter="beta.md"}

        ### Exercise (first of b) {#ex-first-b data-difficulty="1"}

        Text.

        ### Exercise (second of b) {#ex-second-b data-difficulty="2"}

        See \exref{ex-first-b}.

        ## On Alpha {data-chapter="alpha.md"}

        ### Exercise (first of a) {#ex-first-a data-difficulty="2"}

        Text.
        """,
}


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> Build:
    result = build(tmp_path_factory.mktemp("good"), GOOD)
    assert result.returncode == 0, result.log
    return result


def headings(page_html: str) -> dict[str, tuple[str, str]]:
    """label -> (number, difficulty) of the exercise headings of a page."""
    return {
        m.group(1): (m.group(2), m.group(3))
        for m in re.finditer(
            r'<h3[^>]* id="(ex-[^"]+)" class="exercise" data-number="([^"]+)" '
            r'data-difficulty="([^"]+)"',
            page_html,
        )
    }


def test_numbers_follow_the_named_chapter_in_order(good: Build) -> None:
    # beta is chapter 2 (index is unnumbered), alpha chapter 1; beta's own exercise comes
    # first in its chapter, because beta.md comes before exercises.md in the nav.
    assert headings(good.page("beta.html")) == {"ex-own": ("2.1", "3")}
    assert headings(good.page("exercises.html")) == {
        "ex-first-b": ("2.2", "1"),
        "ex-second-b": ("2.3", "2"),
        "ex-first-a": ("1.1", "2"),
    }


def test_heading_shows_number_badge_and_permalink(good: Build) -> None:
    page = good.page("exercises.html")
    heading = re.search(r'<h3[^>]* id="ex-second-b".*?</h3>', page, re.DOTALL)
    assert heading is not None
    text = heading.group(0)
    assert '<span class="exercise-number">Exercise 2.3</span> (second of b)' in text
    assert "●●○" in text
    assert "difficulty 2 of 3, standard" in text
    assert text.index("exercise-difficulty") < text.index('class="headerlink"')
    assert 'href="#ex-second-b"' in text
    # The section heading shows its chapter's number and keeps its id.
    assert re.search(r'<h2[^>]*id="on-beta"[^>]*><span class="chapter-number">2</span>', page)


def test_exref_links_across_pages_and_not_in_code(good: Build) -> None:
    home = good.page("index.html")
    assert (
        '<a class="exref" href="exercises.html#ex-second-b" data-label="ex-second-b">'
        "Exercise 2.3</a>"
    ) in home
    assert '<a class="exref" href="beta.html#ex-own" data-label="ex-own">Exercise 2.1</a>' in home
    assert "<code>\\exref{ex-own}</code>" in home
    same = good.page("exercises.html")
    assert 'href="#ex-first-b" data-label="ex-first-b">Exercise 2.2</a>' in same


def test_table_of_contents_shows_the_numbers(good: Build) -> None:
    # The mkdocs theme lists level-2 headings only; the site test checks exercises in
    # Material's table of contents.
    page = good.page("exercises.html")
    assert re.search(r'href="#on-alpha"[^>]*>\s*1 On Alpha<', page)
    assert re.search(r'href="#on-beta"[^>]*>\s*2 On Beta<', page)


#: Broken projects: GOOD with the edits (page, text, replacement), and what a warning names.
BROKEN = {
    "duplicate-label": (
        [("beta.md", "ex-own", "ex-first-a"), ("index.md", "ex-own", "ex-first-a")],
        ("exercises.md", "duplicate exercise label ex-first-a"),
    ),
    "missing-label": (
        [("exercises.md", '{#ex-first-a data-difficulty="2"}', '{data-difficulty="2"}')],
        ("exercises.md", "(first of a)", "stable label"),
    ),
    "label-outside-the-ex-namespace": (
        [("exercises.md", "#ex-first-a", "#first-a")],
        ("exercises.md", "stable label"),
    ),
    "bad-difficulty": (
        [("exercises.md", 'ex-first-a data-difficulty="2"', 'ex-first-a data-difficulty="4"')],
        ("exercises.md", "ex-first-a", "data-difficulty"),
    ),
    "unknown-exref": (
        [("alpha.md", "Text of chapter one.", "Text of chapter one. See \\exref{ex-nowhere}.")],
        ("alpha.md", "ex-nowhere", "no such exercise"),
    ),
    "data-chapter-naming-no-chapter": (
        [("exercises.md", '"alpha.md"', '"gamma.md"')],
        ("exercises.md", "gamma.md"),
    ),
    "exercise-on-unnumbered-page-outside-a-chapter-section": (
        [("exercises.md", ' {data-chapter="beta.md"}', "")],
        ("exercises.md", "ex-first-b", "unnumbered page"),
    ),
}


def edited(pages: dict[str, str], edits: list[tuple[str, str, str]]) -> dict[str, str]:
    """``pages`` with each (page, text, replacement) made; each text must be there."""
    out = dict(pages)
    for page, text, replacement in edits:
        assert text in out[page], (page, text)
        out[page] = out[page].replace(text, replacement)
    return out


@pytest.mark.parametrize(("edits", "needles"), list(BROKEN.values()), ids=list(BROKEN))
def test_broken_project_fails(
    tmp_path: Path, edits: list[tuple[str, str, str]], needles: tuple[str, ...]
) -> None:
    assert_build_fails(build(tmp_path, edited(GOOD, edits)), *needles)


BOOK_PAGES = {
    "index.md": """
        ---
        unnumbered: true
        ---
        # Home
        """,
    "alpha.md": GOOD["alpha.md"],
    "exercises.md": r"""
        ---
        unnumbered: true
        ---
        # Exercises

        ## On Alpha {data-chapter="alpha.md"}

        ### Exercise (first of a) {#ex-first-a data-difficulty="2"}

        Prove the first claim.

        ??? tip "Hint"

            Look at the first term.

        ??? success "Solution"

            The first term is zero, by the wandering heron argument.

            ```text
            ### Exercise (not a heading) {#ex-in-code data-difficulty="1"}
            ```

        ### Exercise (second of a) {#ex-second-a data-difficulty="1"}

        Compute the second number.

        ??? tip "Hint"

            Start from \exref{ex-first-a}.

        ??? success "Solution"

            It is seven, as the patient otter counts.
        """,
    "solutions.md": r"""
        ---
        unnumbered: true
        solutions_of: exercises.md
        ---
        # Solutions

        Every solution.
        """,
}


@pytest.fixture(scope="module")
def with_book(tmp_path_factory: pytest.TempPathFactory) -> Build:
    result = build(tmp_path_factory.mktemp("book"), BOOK_PAGES, BOOK_CONFIG)
    assert result.returncode == 0, result.log
    return result


def test_solutions_leave_the_exercises_page_for_the_book(with_book: Build) -> None:
    page = with_book.page("exercises.html")
    assert "heron" not in page
    assert "otter" not in page
    assert page.count('<details class="tip">') == 2
    for label in ("ex-first-a", "ex-second-a"):
        link = re.search(
            r'<p class="exercise-solution-link"><a href="([^"]+)"[^>]*>Solution</a>',
            page[page.index(f'id="{label}"') :],
        )
        assert link is not None, label
        assert link.group(1) == f"solutions.html#{label}", label
    book = with_book.page("solutions.html")
    assert "heron" in book
    assert "otter" in book
    # The code block of a solution is code: its heading-like line is no exercise.
    assert "### Exercise (not a heading)" in book
    for label, number, title in (
        ("ex-first-a", "1.1", "first of a"),
        ("ex-second-a", "1.2", "second of a"),
    ):
        heading = re.search(rf'<h3 [^>]*id="{label}"[^>]*>(.*?)</h3>', book, re.DOTALL)
        assert heading is not None, label
        assert "data-search-exclude" in heading.group(0)
        assert heading.group(1).startswith(f"Solution to Exercise {number} ({title})")
        back = f'<a class="exref" href="exercises.html#{label}" data-label="{label}">Exercise {number}</a>'
        assert back in book, label
    assert re.search(
        r'<h2[^>]*data-search-exclude[^>]*><span class="chapter-number">1</span> On Alpha', book
    )


def test_exercise_without_hint_fails_with_a_book(tmp_path: Path) -> None:
    pages = dict(BOOK_PAGES)
    pages["exercises.md"] = re.sub(
        r'\?\?\? tip "Hint"\s+Look at the first term\.\s+', "", BOOK_PAGES["exercises.md"]
    )
    assert pages["exercises.md"] != BOOK_PAGES["exercises.md"]
    result = build(tmp_path, pages, BOOK_CONFIG)
    assert_build_fails(result, "exercises.md", "ex-first-a", "no hint block")


def test_book_of_a_page_without_exercises_fails(tmp_path: Path) -> None:
    pages = edited(BOOK_PAGES, [("solutions.md", "exercises.md", "alpha.md")])
    result = build(tmp_path, pages, BOOK_CONFIG)
    assert_build_fails(result, "solutions.md", "alpha.md", "no page of the nav with exercises")
