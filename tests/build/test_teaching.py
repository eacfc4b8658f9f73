r"""The teaching plan (``docs/data/teaching.yml``) against the chapters and the exercises.

* Every objective a chapter lists (its "**Gives:** after this chapter you can" bullets) has an
  entry in the data file, and at least one exercise of the chapter's own section practises
  it.
* No exercise references a later chapter: each ``\eqref``, ``\exref`` and ``\figref`` of an
  exercise under chapter $k$, statement, hint and solution, names a label of a chapter up to
  $k$, of the appendix, or of a chapter that a chapter up to $k$ declares under "**Needs:**"
  (chapter 1 borrows chapters 2 and 3); an exercise or a solution's display is never
  borrowed. Put back where they were, the three exercises moved in this version fail it.
* No paragraph of prose is in two exercises: each statement, hint and solution is its own.
* Each lecture takes 90 minutes of sections that exist; it assigns only exercises of chapters
  taught by then, and for each objective it claims an exercise that practises it; the
  two-week module assigns every exercise once.

No build is needed: the pages are read from ``docs/`` with the hooks' own patterns, the
chapter numbers from the nav with ``site_rules.chapter_numbers``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest
import yaml

from helpers import nav_files
from rodrigues_site.hooks import exercises as exercises_hook
from rodrigues_site.hooks import teaching
from rodrigues_site.hooks.site_rules import FENCE_RE, chapter_numbers

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
REF_RE = re.compile(r"\\(eqref|exref|figref)\{([^}]*)\}")
LABEL_RE = re.compile(r"\\label\{(eq:[^}]*)\}")


def nav_uris() -> list[str]:
    """The nav's pages in order, from mkdocs.yml (its tags, which the nav never uses, ignored)."""

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("", lambda loader, suffix, node: None)
    config = yaml.load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"), Loader=Loader)
    return nav_files(config["nav"])


@pytest.fixture(scope="module")
def numbers() -> dict[str, str | None]:
    pages = [
        SimpleNamespace(file=SimpleNamespace(src_uri=uri, abs_src_path=str(DOCS / uri),
                                             generated_by=None))
        for uri in nav_uris()
    ]  # fmt: skip
    return chapter_numbers(SimpleNamespace(pages=pages))  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def data() -> dict[str, Any]:
    return teaching.load(DOCS)


@dataclass
class Exercise:
    label: str
    chapter_page: str
    text: str


def exercises_of(source: str) -> list[Exercise]:
    """The exercises of exercises.md, each with its section's chapter page and its text."""
    heads = list(exercises_hook.HEADING_RE.finditer(source))
    out: list[Exercise] = []
    section: str | None = None
    for i, head in enumerate(heads):
        hashes, text, attrs = head.groups()
        anchor, values = exercises_hook._attrs(attrs)
        if len(hashes) == 2:
            section = values.get("data-chapter")
        if not exercises_hook.WORD_RE.match(text) or anchor is None:
            continue
        end = heads[i + 1].start() if i + 1 < len(heads) else len(source)
        assert section is not None, f"exercise {anchor} is in no chapter's section"
        out.append(Exercise(anchor, section, source[head.start() : end]))
    return out


@pytest.fixture(scope="module")
def exercises() -> list[Exercise]:
    return exercises_of((DOCS / "exercises.md").read_text(encoding="utf-8"))


def chapter_key(number: str | None) -> float:
    """A chapter number in reading order; the appendix ("A") may be used by every chapter."""
    if number is None:
        return float("inf")
    return float(number) if number.isdigit() else 0.0


def label_chapters(
    exercises: list[Exercise], numbers: dict[str, str | None]
) -> tuple[dict[str, str | None], dict[str, str]]:
    """The chapter of every equation, figure and exercise label of the site, and its page.

    A label of the exercises page counts as a label of its exercise's chapter.
    """
    published = yaml.safe_load((ROOT / "labels.yml").read_text(encoding="utf-8"))["pages"]
    pages: dict[str, str] = {}
    for page, kinds in published.items():
        for kind in ("equations", "figures"):
            for label in kinds.get(kind) or []:
                pages[label] = page
    for exercise in exercises:
        pages[exercise.label] = exercise.chapter_page
        for label in LABEL_RE.findall(FENCE_RE.sub("", exercise.text)):
            pages[label] = exercise.chapter_page
    return {label: numbers.get(page) for label, page in pages.items()}, pages


def test_every_objective_has_an_exercise_of_its_chapter(
    data: dict[str, Any], exercises: list[Exercise]
) -> None:
    listed = data["objectives"]
    where = {e.label: e.chapter_page for e in exercises}
    chapters = [
        uri for uri in nav_uris()
        if teaching.objectives_of((DOCS / uri).read_text(encoding="utf-8"))
    ]  # fmt: skip
    assert len(chapters) >= 11, chapters
    assert set(listed) == set(chapters), "teaching.yml lists the objectives of other pages"
    problems: list[str] = []
    for uri in chapters:
        bullets = teaching.objectives_of((DOCS / uri).read_text(encoding="utf-8"))
        matched, found = teaching.match_objectives(uri, bullets, listed[uri])
        problems += found
        for text, labels in matched:
            unknown = [label for label in labels if label not in where]
            if unknown:
                problems.append(f"{uri}: {text!r}: no such exercise {unknown}")
            if labels and not any(where.get(label) == uri for label in labels):
                problems.append(f"{uri}: {text!r}: no exercise of the chapter practises it")
    assert not problems, "\n".join(problems)


def test_objectives_are_read_from_the_gives_list() -> None:
    source = (
        '!!! info "What this chapter needs and gives"\n\n'
        "    **Needs:** nothing.\n\n"
        "    **Gives:** after this chapter you can\n\n"
        "    - do one thing;\n"
        "    - do another thing, which takes\n"
        "      two lines.\n\n"
        "## A section\n\n- not an objective\n"
    )
    assert teaching.objectives_of(source) == [
        "do one thing",
        "do another thing, which takes two lines",
    ]
    _, problems = teaching.match_objectives(
        "x.md",
        teaching.objectives_of(source),
        [{"match": "thing", "exercises": ["ex-a"]}],
    )
    assert len(problems) == 3, problems  # "thing" matches both; so neither bullet is covered


NEEDS_RE = re.compile(r"\*\*Needs:\*\*(.*?)\*\*Gives:\*\*", re.DOTALL)
PAGE_LINK_RE = re.compile(r"\]\(([a-z0-9-]+\.md)")


def needs_of(source: str) -> set[str]:
    """The pages that a chapter's "**Needs:**" paragraph links: what it declares it borrows."""
    found = NEEDS_RE.search(source)
    return set(PAGE_LINK_RE.findall(found.group(1))) if found else set()


def borrowed_by(numbers: dict[str, str | None]) -> dict[str, float]:
    """For each page, the first chapter that declares it needs that page."""
    first: dict[str, float] = {}
    for uri, number in numbers.items():
        if number is None:
            continue
        for needed in needs_of((DOCS / uri).read_text(encoding="utf-8")):
            first[needed] = min(first.get(needed, float("inf")), chapter_key(number))
    return first


def late_references(exercises: list[Exercise], numbers: dict[str, str | None]) -> list[str]:
    """Each label an exercise cites that its chapter's reader has not met yet.

    A label of a later chapter is allowed where a chapter up to the exercise's own declares
    that chapter under "**Needs:**" (chapter 1 borrows the cross-product matrix and the series
    of chapters 2 and 3, and says so).
    """
    chapters, pages = label_chapters(exercises, numbers)
    borrowed = borrowed_by(numbers)
    # Only a chapter's own facts are borrowed, never an exercise or a display of a solution.
    chapter_labels = {label for label in pages if not label.startswith("ex-")} - {
        label for e in exercises for label in LABEL_RE.findall(e.text)
    }
    late: list[str] = []
    for exercise in exercises:
        own = numbers[exercise.chapter_page]
        for kind, label in REF_RE.findall(FENCE_RE.sub("", exercise.text)):
            assert label in chapters, f"{exercise.label}: \\{kind}{{{label}}} names no label"
            seen = chapter_key(chapters[label])
            if label in chapter_labels:
                seen = min(seen, borrowed.get(pages[label], float("inf")))
            if seen > chapter_key(own):
                late.append(f"{exercise.label} (chapter {own}) uses {label} (chapter "
                            f"{chapters[label]})")  # fmt: skip
    return late


def test_no_exercise_references_a_later_chapter(
    exercises: list[Exercise], numbers: dict[str, str | None]
) -> None:
    late = late_references(exercises, numbers)
    assert not late, "exercises that need a later chapter:\n" + "\n".join(late)


def test_the_later_chapter_check_can_fail(
    exercises: list[Exercise], numbers: dict[str, str | None]
) -> None:
    """Put back where they were, Exercises 1.7, 3.2 and 4.1 of version 0.1.0.dev0 fail it."""
    before = {
        "ex-varying-axis": "rotations-as-exponentials.md",
        "ex-partial-sums-orthogonality": "exponential-series.md",
        "ex-euler-half-turn": "euler-formula.md",
    }
    old = [Exercise(e.label, before.get(e.label, e.chapter_page), e.text) for e in exercises]
    flagged = {line.split()[0] for line in late_references(old, numbers)}
    assert flagged == set(before)


def shared_paragraphs(exercises: list[Exercise]) -> list[str]:
    """Each paragraph of prose (60 characters or more, outside code) found in two exercises.

    Every exercise's statement, hint and solution are its own: a paragraph in two of them was
    copied, as the hint of Exercise 3.2 had kept one of the exercise that moved to a later chapter,
    with that exercise's eigenvalues.
    """
    seen: dict[str, str] = {}
    shared: list[str] = []
    for exercise in exercises:
        for block in re.split(r"\n\s*\n", FENCE_RE.sub("", exercise.text)):
            paragraph = " ".join(block.split())
            if len(paragraph) < 60 or paragraph.startswith(("#", "???", "```")):
                continue
            first = seen.setdefault(paragraph, exercise.label)
            if first != exercise.label:
                shared.append(f"{first} and {exercise.label}: {paragraph[:80]}...")
    return shared


def test_no_two_exercises_share_a_paragraph(exercises: list[Exercise]) -> None:
    shared = shared_paragraphs(exercises)
    assert not shared, "paragraphs in two exercises:\n" + "\n".join(shared)


def test_the_shared_paragraph_check_can_fail(exercises: list[Exercise]) -> None:
    """The hint paragraph that Exercise 3.2 had kept of ex-partial-sums-orthogonality is found."""
    by_label = {e.label: e for e in exercises}
    source = by_label["ex-partial-sums-orthogonality"].text
    hint = source[source.index('??? tip "Hint"') :].split("\n\n")[1]
    tail = by_label["ex-series-tail"]
    planted = [
        Exercise(e.label, e.chapter_page, e.text + "\n\n" + hint) if e is tail else e
        for e in exercises
    ]
    shared = shared_paragraphs(planted)
    assert [line.split(":")[0] for line in shared] == [
        "ex-series-tail and ex-partial-sums-orthogonality"
    ], shared


def plans(data: dict[str, Any]) -> dict[str, list[dict[str, Any]]]:
    return {str(plan["id"]): plan["lectures"] for plan in data["plans"]}


def test_the_plans_have_their_lectures(data: dict[str, Any]) -> None:
    lectures = plans(data)
    assert list(lectures) == ["module", "derivation", "numerics"]
    assert 5 <= len(lectures["module"]) <= 7
    assert 2 <= len(lectures["derivation"]) <= 4
    assert 2 <= len(lectures["numerics"]) <= 4


def test_every_lecture_takes_ninety_minutes_of_existing_sections(data: dict[str, Any]) -> None:
    problems: list[str] = []
    for plan, lectures in plans(data).items():
        for i, lecture in enumerate(lectures, start=1):
            minutes = [int(part["minutes"]) for part in lecture["parts"]]
            if sum(minutes) != 90 or min(minutes) <= 0:
                problems.append(f"{plan} lecture {i}: {minutes} minutes")
            for part in lecture["parts"]:
                if "activity" in part:
                    continue
                headings = teaching.headings_of((DOCS / part["page"]).read_text("utf-8"))
                if teaching.squash(part["section"]) not in headings:
                    problems.append(
                        f"{plan} lecture {i}: no {part['section']!r} on {part['page']}"
                    )
    assert not problems, "\n".join(problems)


def test_lectures_assign_what_they_have_taught(
    data: dict[str, Any], exercises: list[Exercise], numbers: dict[str, str | None]
) -> None:
    """Only exercises of chapters taught so far, and one for every objective claimed."""
    where = {e.label: e.chapter_page for e in exercises}
    objectives = {
        uri: teaching.match_objectives(
            uri, teaching.objectives_of((DOCS / uri).read_text("utf-8")), entries
        )[0]
        for uri, entries in data["objectives"].items()
    }
    problems: list[str] = []
    for plan, lectures in plans(data).items():
        known: set[str] = set()
        for i, lecture in enumerate(lectures, start=1):
            pages = [part["page"] for part in lecture["parts"] if "page" in part]
            taught = {part["page"] for part in lecture["parts"]
                      if "page" in part and not part.get("recap")}  # fmt: skip
            known |= set(pages)
            given = set(lecture.get("in_class") or []) | set(lecture.get("assign") or [])
            latest = max(chapter_key(numbers.get(uri)) for uri in known)
            for label in sorted(given):
                if label not in where:
                    problems.append(f"{plan} lecture {i}: no exercise {label}")
                elif chapter_key(numbers[where[label]]) > latest:
                    problems.append(f"{plan} lecture {i}: {label} needs a chapter not taught")
            for uri in sorted(taught):
                for text, labels in objectives.get(uri, []):
                    if not given & set(labels):
                        problems.append(f"{plan} lecture {i}: nothing practises {text!r}")
    assert not problems, "\n".join(problems)


def test_the_module_assigns_every_exercise_once(
    data: dict[str, Any], exercises: list[Exercise]
) -> None:
    given = [
        label
        for lecture in plans(data)["module"]
        for label in [*(lecture.get("in_class") or []), *(lecture.get("assign") or [])]
    ]
    assert sorted(given) == sorted(e.label for e in exercises)
