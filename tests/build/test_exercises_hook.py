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

from helpers import Build, assert_build_fails, build_site

ROOT = Path(__file__).resolve().parents[2]
HOOK = ROOT / "scripts" / "hooks" / "exercises.py"

CONFIG = """\
site_name: hook test
site_url: http://127.0.0.1:8000/
use_directory_urls: false
strict: true
theme:
  name: mkdocs
markdown_extensions:
  - attr_list
  - toc:
      permalink: true
hooks:
  - {hook}
"""


def build(tmp_path: Path, pages: dict[str, str]) -> Build:
    return build_site(tmp_path, CONFIG.format(hook=HOOK.as_posix()), pages)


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


def test_duplicate_label_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["beta.md"] = GOOD["beta.md"].replace("ex-own", "ex-first-a")
    pages["index.md"] = GOOD["index.md"].replace("ex-own", "ex-first-a")
    assert_build_fails(
        build(tmp_path, pages), "exercises.md", "duplicate exercise label ex-first-a"
    )


def test_missing_label_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["exercises.md"] = GOOD["exercises.md"].replace(
        '{#ex-first-a data-difficulty="2"}', '{data-difficulty="2"}'
    )
    assert_build_fails(build(tmp_path, pages), "exercises.md", "(first of a)", "stable label")


def test_label_outside_the_ex_namespace_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["exercises.md"] = GOOD["exercises.md"].replace("#ex-first-a", "#first-a")
    assert_build_fails(build(tmp_path, pages), "exercises.md", "stable label")


def test_missing_difficulty_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["exercises.md"] = GOOD["exercises.md"].replace(
        '{#ex-first-a data-difficulty="2"}', '{#ex-first-a data-difficulty="4"}'
    )
    assert_build_fails(build(tmp_path, pages), "exercises.md", "ex-first-a", "data-difficulty")


def test_unknown_exref_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["alpha.md"] = GOOD["alpha.md"] + "\nSee \\exref{ex-nowhere}.\n"
    assert_build_fails(build(tmp_path, pages), "alpha.md", "ex-nowhere", "no such exercise")


def test_data_chapter_naming_no_chapter_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["exercises.md"] = GOOD["exercises.md"].replace('"alpha.md"', '"gamma.md"')
    assert_build_fails(build(tmp_path, pages), "exercises.md", "gamma.md")


def test_exercise_on_unnumbered_page_outside_a_chapter_section_fails(tmp_path: Path) -> None:
    pages = dict(GOOD)
    pages["exercises.md"] = GOOD["exercises.md"].replace(' {data-chapter="beta.md"}', "")
    assert_build_fails(build(tmp_path, pages), "exercises.md", "ex-first-b", "unnumbered page")
