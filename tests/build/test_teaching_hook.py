r"""The teaching hook (scripts/rodrigues_site/hooks/teaching.py) on a tiny MkDocs project.

One project of a chapter, its exercises, a teaching page and a data file is built with the
real teaching and exercises hooks: the page shows the lecture with its sections linked to
their headings, the minutes, the chapter's objectives and the exercises by number. A broken
data file (an objective that matches no bullet, a section that is no heading, a plan that no
marker shows, a marker that names no plan) fails ``mkdocs build --strict`` with warnings that
name what is wrong.
"""

from __future__ import annotations

from pathlib import Path

from helpers import Build, assert_build_fails, build_site, mkdocs_config

ROOT = Path(__file__).resolve().parents[2]
HOOKS = [ROOT / "scripts" / "hooks" / f"{name}.py" for name in ("exercises", "teaching")]

CONFIG = mkdocs_config(HOOKS, ["attr_list", "tables", {"toc": {"permalink": True}}])

CHAPTER = """
    # Alpha

    **Gives:** after this chapter you can

    - turn a vector about an axis;
    - read the angle off the
      trace.

    ## Turning a vector

    Text.

    ## The `trace`

    Text.
    """

EXERCISES = """
    # Exercises

    ## Alpha {data-chapter="alpha.md"}

    ### Exercise (turn) {#ex-turn data-difficulty="1"}

    Turn it.

    ### Exercise (trace) {#ex-trace data-difficulty="2"}

    Take the trace.
    """

TEACHING = """
    ---
    unnumbered: true
    ---
    # Teaching

    <!-- teaching:plan short -->

    ## Objectives

    <!-- teaching:objectives -->
    """

DATA = """
    objectives:
      alpha.md:
        - {match: turn a vector, exercises: [ex-turn]}
        - {match: "the angle off the trace", exercises: [ex-trace]}
    plans:
      - id: short
        title: Short
        summary: One lecture.
        lectures:
          - title: Turning
            parts:
              - {page: alpha.md, section: Turning a vector, minutes: 50}
              - {page: alpha.md, section: "The `trace`", minutes: 30}
              - {activity: the in-class exercise, minutes: 10}
            in_class: [ex-turn]
            assign: [ex-trace]
    """


def build(tmp_path: Path, data: str, teaching: str = TEACHING) -> Build:
    pages = {
        "alpha.md": CHAPTER,
        "exercises.md": EXERCISES,
        "teaching.md": teaching,
        "data/teaching.yml": data,
    }
    return build_site(tmp_path, CONFIG, pages, nav=["alpha.md", "exercises.md", "teaching.md"])


def test_the_page_shows_the_plan_and_the_objectives(tmp_path: Path) -> None:
    result = build(tmp_path, DATA)
    assert result.returncode == 0, result.log
    page = result.page("teaching.html")
    assert 'id="short-lecture-1"' in page
    assert 'href="alpha.html#turning-a-vector"' in page
    assert 'href="alpha.html#the-trace"' in page
    assert "<strong>90</strong>" in page
    for text in ("turn a vector about an axis", "read the angle off the trace"):
        assert page.count(text) == 2, text  # in the lecture and in the table of objectives
    assert ">Exercise 1.1</a>" in page
    assert ">Exercise 1.2</a>" in page
    assert "alpha.pdf" in page


def test_a_broken_plan_fails_the_build(tmp_path: Path) -> None:
    broken = (
        DATA.replace("match: turn a vector", "match: spin a vector")
        .replace("section: Turning a vector", "section: Spinning a vector")
        .rstrip()
        + "\n      - {id: other, title: Other, summary: Never shown., lectures: []}\n"
    )
    teaching = TEACHING + "\n    <!-- teaching:plan missing -->\n"
    result = build(tmp_path, broken, teaching)
    assert_build_fails(result, "spin a vector", "matches 0")
    assert_build_fails(result, "turn a vector about an axis", "has no entry")
    assert_build_fails(result, "no section", "Spinning a vector")
    assert_build_fails(result, "teaching:plan missing", "names no plan")
    assert_build_fails(result, "plan other", "shown nowhere")
