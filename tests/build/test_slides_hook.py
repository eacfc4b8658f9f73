r"""The slides hook (scripts/rodrigues_site/hooks/slides.py): which parts of a page become slides.

A page marks its slides itself: the line ``<!-- slide -->`` right before a display equation
or a figure. These tests hold the hook to that contract:

* ``read_markers`` on Markdown: the marker's line goes whole (the Markdown is what it would
  be without it), a marker in fenced code is text, and anything that looks like a marker but
  marks nothing raises an error naming the page, the line and the marker.
* A tiny project built with the real math, exercises, teaching and slides hooks: the deck
  shows the marked equations and no other, each with its page's number; the chapter's page
  is byte for byte the page built from the same Markdown without the markers; the chapter
  links its lecture's deck under its title; a malformed marker fails ``mkdocs build
  --strict`` with a warning naming the page and the marker.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from helpers import Build, assert_build_fails, build_site, mkdocs_config
from rodrigues_site.hooks import slides

ROOT = Path(__file__).resolve().parents[2]
HOOKS = [
    ROOT / "scripts" / "hooks" / f"{name}.py"
    for name in ("katex", "exercises", "teaching", "slides")
]

pytestmark = pytest.mark.skipif(
    not (ROOT / "node_modules" / "reveal.js").is_dir(), reason="node_modules missing: npm ci"
)

CONFIG = mkdocs_config(
    HOOKS,
    [
        "attr_list",
        "md_in_html",
        "tables",
        {"toc": {"permalink": True}},
        {"pymdownx.arithmatex": {"generic": True}},
        "pymdownx.superfences",
    ],
    extra={"polyfills": ["assets/javascripts/iframe-worker-shim.js"]},
)

CHAPTER = r"""
    # Alpha

    **Gives:** after this chapter you can

    - turn a vector about an axis.

    ## Turning a vector

    The first paragraph, the speaker's notes.

    <!-- slide -->
    $$
    R = I + \sin\phi\, K + (1 - \cos\phi)\, K^2
    \label{eq:alpha-turn}
    $$

    A step the slides leave out:

    $$
    K^3 = -K
    \label{eq:alpha-cube}
    $$

    and the marker is text in code:

    ```text
    <!-- slide -->
    ```

    <!-- slide -->
    $$
    \operatorname{tr} R = 1 + 2\cos\phi
    \label{eq:alpha-trace}
    $$
    """

EXERCISES = """
    # Exercises

    ## Alpha {data-chapter="alpha.md"}

    ### Exercise (turn) {#ex-turn data-difficulty="1"}

    Turn it.
    """

TEACHING = """
    ---
    unnumbered: true
    ---
    # Teaching

    <!-- teaching:plan short -->
    """

DATA = """
    objectives:
      alpha.md:
        - {match: turn a vector, exercises: [ex-turn]}
    plans:
      - id: short
        title: Short
        summary: One lecture.
        lectures:
          - title: Turning
            parts:
              - {page: alpha.md, section: Turning a vector, minutes: 80}
            in_class: []
            assign: [ex-turn]
    """


def build(tmp_path: Path, chapter: str = CHAPTER, **extra: str) -> Build:
    pages = {
        "alpha.md": chapter,
        "exercises.md": EXERCISES,
        "teaching.md": TEACHING,
        "data/teaching.yml": DATA,
        **extra,
    }
    nav = ["alpha.md", "exercises.md", "teaching.md", *(n for n in extra if n.endswith(".md"))]
    env = {"RODRIGUES_KATEX_CACHE": str(tmp_path / "katex-cache"), "SOURCE_DATE_EPOCH": "1"}
    return build_site(tmp_path / "project", CONFIG, pages, nav=nav, env=env)


# ---------------------------------------------------------------------------------------
# The markers in Markdown


def test_a_marker_line_goes_whole_and_names_what_it_marks() -> None:
    text = "Before.\n\n<!-- slide -->\n$$\nx\n\\label{eq:a}\n$$\n\n  <!-- slide -->\n"
    text += '  <figure markdown="span" id="fig-b">\n  </figure>\n'
    stripped, marked = slides.read_markers(text, "docs/x.md")
    assert marked == ["eq:a", "fig-b"]
    expected = "Before.\n\n$$\nx\n\\label{eq:a}\n$$\n\n"
    expected += '  <figure markdown="span" id="fig-b">\n  </figure>\n'
    assert stripped == expected


def test_a_marker_in_fenced_code_is_text() -> None:
    text = "```markdown\n<!-- slide -->\n$$\nx\n\\label{eq:a}\n$$\n```\n"
    assert slides.read_markers(text, "docs/x.md") == (text, [])


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (
            "<!-- slides -->\n$$\nx\n\\label{eq:a}\n$$\n",
            "malformed slide marker '<!-- slides -->'",
        ),
        ("<!-- slide: big -->\n$$\nx\n\\label{eq:a}\n$$\n", "malformed slide marker"),
        ("<!-- slide -->\nA paragraph.\n", "stands before 'A paragraph.'"),
        ("<!-- slide -->\n$$\n\\restate{eq:a}\n$$\n", "without a \\label"),
        ("<!-- slide -->\n<figure>\n</figure>\n", 'without id="fig-..."'),
        ("<!-- slide -->\n$$\nx\n\\label{eq:a}\n$$\n" * 2, "eq:a is marked twice"),
    ],
)
def test_a_marker_that_marks_nothing_is_an_error(text: str, needle: str) -> None:
    with pytest.raises(slides.MarkerError) as caught:
        slides.read_markers("Text.\n\n" + text, "docs/x.md")
    assert "docs/x.md, line 3" in str(caught.value) or "marked twice" in needle
    assert needle in str(caught.value)


# ---------------------------------------------------------------------------------------
# A built project


def deck_equations(result: Build) -> list[tuple[str, str]]:
    """(anchor, number) of every equation on the deck's slides."""
    deck = result.page("slides/short-lecture-1.html")
    return re.findall(r'class="deck-equation" data-source="([^"]+)" data-number="([^"]+)"', deck)


def test_the_deck_shows_the_marked_equations_only(tmp_path: Path) -> None:
    result = build(tmp_path)
    assert result.returncode == 0, result.log
    page = result.page("alpha.html")
    numbers = dict(re.findall(r'class="equation" id="(eq-[^"]+)" data-label="[^"]+" '
                              r'data-number="([^"]+)"', page))  # fmt: skip
    assert list(numbers) == ["eq-alpha-turn", "eq-alpha-cube", "eq-alpha-trace"]
    assert deck_equations(result) == [
        ("eq-alpha-turn", numbers["eq-alpha-turn"]),
        ("eq-alpha-trace", numbers["eq-alpha-trace"]),
    ]


def test_markers_leave_the_page_as_it_is_without_them(tmp_path: Path) -> None:
    marked = build(tmp_path / "marked")
    plain = build(tmp_path / "plain", CHAPTER.replace("    <!-- slide -->\n    $$", "    $$"))
    assert marked.returncode == 0, marked.log
    assert plain.returncode == 0, plain.log
    assert CHAPTER.count("<!-- slide -->") == 3  # two markers, one in code
    assert marked.page("alpha.html") == plain.page("alpha.html")
    assert "&lt;!-- slide --&gt;" in marked.page("alpha.html")  # the one in code stays
    assert deck_equations(plain) == []


def test_the_chapter_links_its_lecture_deck_under_its_title(tmp_path: Path) -> None:
    result = build(tmp_path)
    assert result.returncode == 0, result.log
    line = re.search(r'</h1>(?:<p class="chapter-[a-z]+">.*?</p>)*?'
                     r'<p class="chapter-slides">(.*?)</p>', result.page("alpha.html"))  # fmt: skip
    assert line, "no line of slides under the chapter's title"
    assert re.findall(r'href="([^"]+)"', line[1]) == ["slides/short-lecture-1.html"]
    assert "lecture 1 of short" in line[1]
    assert "chapter-slides" not in result.page("exercises.html")


def test_a_malformed_marker_fails_the_build_naming_page_and_marker(tmp_path: Path) -> None:
    broken = CHAPTER.replace(
        "    <!-- slide -->\n    $$\n    \\operatorname",
        "    <!-- slides -->\n    $$\n    \\operatorname",
    )
    result = build(tmp_path, broken, **{"beta.md": "# Beta\n\n<!-- slide -->\nText.\n"})
    assert_build_fails(
        result, "docs/alpha.md", "line 30", "malformed slide marker", "<!-- slides -->"
    )
    assert_build_fails(result, "docs/beta.md", "line 3", "<!-- slide -->", "stands before 'Text.'")
