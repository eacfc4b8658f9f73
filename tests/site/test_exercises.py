"""The exercises as built: numbers, anchors, difficulty, hints, solutions, stable numbers.

Every exercise heading has an ``ex-`` anchor, a number ``chapter.index`` whose chapter is the
number of the chapter its section names and whose indices run 1, 2, ... in page order, a
difficulty badge from 1 to 3, a folded hint and a link to its solution before the next
exercise. The solutions are in a book of their own, ``solutions.html``: every solution of the
source under its exercise's label, linked back to the exercise, and none of them in the search
index. Every ``\\exref`` link shows the number of its target. The numbers published with this
version are listed below: a change of any of them must be deliberate (update the list and say
so in CHANGELOG.md), since instructors cite them.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from exercise_texts import BOOK, after_each_exercise, book_solutions, distinctive, plain
from helpers import shingles, words

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "docs" / "exercises.md"
PAGE = "exercises.html"

#: The numbers this version publishes, by label.
PUBLISHED = {
    "ex-ode-coordinates": "1.1",
    "ex-ode-uniqueness": "1.2",
    "ex-axis-height": "1.3",
    "ex-angle-rate": "1.4",
    "ex-group-law": "1.5",
    "ex-euler-steps": "1.6",
    "ex-hat-commutator": "2.1",
    "ex-conjugate-axis": "2.2",
    "ex-hat-vee": "2.3",
    "ex-axis-angle-zero": "2.4",
    "ex-hat-kernel-rank": "2.5",
    "ex-exp-is-rotation": "3.1",
    "ex-series-tail": "3.2",
    "ex-series-even-odd": "3.3",
    "ex-euler-parity-split": "4.1",
    "ex-euler-quarter-turns": "4.2",
    "ex-cube-cayley-hamilton": "5.1",
    "ex-every-power": "5.2",
    "ex-trace": "6.1",
    "ex-vector-form": "6.2",
    "ex-half-turn": "6.3",
    "ex-regrouped-seven": "6.4",
    "ex-chordal-distance": "7.1",
    "ex-geometry-split": "7.2",
    "ex-geometry-complex-plane": "7.3",
    "ex-first-two-errors": "8.1",
    "ex-terms-from-bound": "8.2",
    "ex-linear-growth": "8.3",
    "ex-partial-sums-orthogonality": "8.4",
    "ex-euler-half-turn": "8.5",
    "ex-naive-series-limit": "9.1",
    "ex-coefficient-no-cancellation": "9.2",
    "ex-scaling-squaring": "9.3",
    "ex-threshold-cost": "9.4",
    "ex-principal-log": "10.1",
    "ex-axis-symmetric-part": "10.2",
    "ex-varying-axis": "10.3",
    "ex-angle-atan2": "10.4",
    "ex-nearest-rotation": "10.5",
    "ex-original-referee": "12.1",
}
#: Exercises that moved to another chapter, by their old number: the page says where they went.
MOVED = {
    "1.7": "ex-varying-axis",
    "3.2": "ex-partial-sums-orthogonality",
    "4.1": "ex-euler-half-turn",
}
LEVEL_NAMES = {"1": "routine", "2": "standard", "3": "challenging"}


def exercise_headings(site: Any) -> list[Any]:
    return [h for h in site.page(PAGE).article.find_all("h3") if "exercise" in h.classes()]


def test_every_exercise_heading_is_numbered_with_anchor_and_difficulty(site: Any) -> None:
    source_headings = re.findall(r"^### Exercise\b.*$", SOURCE.read_text("utf-8"), re.MULTILINE)
    headings = exercise_headings(site)
    assert len(headings) == len(source_headings) >= 24
    for h in headings:
        label, number = h.attrs.get("id", ""), h.attrs.get("data-number", "")
        assert re.fullmatch(r"ex-[a-z0-9]+(-[a-z0-9]+)*", label), label
        assert re.fullmatch(r"[1-9][0-9]*\.[1-9][0-9]*", number), (label, number)
        text = " ".join(h.text().split())
        assert text.startswith(f"Exercise {number} ("), text
        badges = h.find_all("span", "exercise-difficulty")
        assert len(badges) == 1, f"{label}: no difficulty badge"
        level = badges[0].attrs.get("data-difficulty")
        assert level in LEVEL_NAMES, (label, level)
        assert f"difficulty {level} of 3, {LEVEL_NAMES[level]}" in badges[0].text()
        assert "●" * int(level) + "○" * (3 - int(level)) in badges[0].text()
        links = [a.attrs.get("href") for a in h.find_all("a")]
        assert f"#{label}" in links, f"{label}: no permalink"


def test_numbers_follow_the_chapters_in_page_order(site: Any) -> None:
    """Each section names a chapter page; its exercises are numbered in that chapter."""
    sections = re.findall(
        r'^## .*\{data-chapter="([^"]+)"\}$', SOURCE.read_text("utf-8"), flags=re.MULTILINE
    )
    assert sections, "no section of exercises.md names its chapter"
    chapter_of = {}
    for md in sections:
        title = site.page(md.replace(".md", ".html")).article.find_all("h1")[0]
        spans = title.find_all("span", "chapter-number")
        chapter_of[md] = spans[0].text().strip()
    numbers = [s.attrs["data-chapter-number"] for s in site.page(PAGE).article.find_all("h2")
               if "data-chapter-number" in s.attrs]  # fmt: skip
    assert numbers == [chapter_of[md] for md in sections]
    counts: dict[str, int] = {}
    current = None
    for e in site.page(PAGE).article.iter():
        if e.tag == "h2" and "data-chapter-number" in e.attrs:
            current = e.attrs["data-chapter-number"]
        elif e.tag == "h3" and "exercise" in e.classes():
            assert current is not None
            counts[current] = counts.get(current, 0) + 1
            assert e.attrs["data-number"] == f"{current}.{counts[current]}"
    assert counts.get("1", 0) >= 3, "chapter 1 needs its exercises"


def test_published_numbers_do_not_move(site: Any) -> None:
    built = {h.attrs["id"]: h.attrs["data-number"] for h in exercise_headings(site)}
    assert built == PUBLISHED, (
        "exercise numbers changed: if on purpose, update PUBLISHED and CHANGELOG.md"
    )


def source_plain(markdown: str) -> str:
    """The Markdown of a solution as :func:`plain` sees it built: no math, no references."""
    text = re.sub(r"\$\$.*?\$\$|\$[^$]*\$", " ", markdown, flags=re.DOTALL)
    text = re.sub(r"\\(?:eqref|exref)\{[^}]*\}", " ", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)  # a link's target is not shown
    text = re.sub(r"^[ \t]*(?:\d+\.|[-*])[ \t]", " ", text, flags=re.MULTILINE)  # list markers
    return re.sub(r"^[ \t]*```\w*$", " ", text, flags=re.MULTILINE)


def source_solutions() -> dict[str, str]:
    """Each exercise's solution block in the source (the lines indented under its first
    line), by label: an exercise runs from its heading to the next heading."""
    found = {}
    parts = re.split(r"^(#{2,3} .*)$", SOURCE.read_text("utf-8"), flags=re.MULTILINE)
    for heading, body in zip(parts[1::2], parts[2::2], strict=True):
        label = re.search(r"\{#(ex-[a-z0-9-]+)", heading)
        block = re.search(
            r'^\?\?\? success "Solution"\n((?:[ \t]*\n|    .*\n)*)', body, re.MULTILINE
        )
        if heading.startswith("### Exercise") and label and block:
            found[label[1]] = block[1]
    return found


def test_every_exercise_has_a_folded_hint_and_a_link_to_its_solution(site: Any) -> None:
    after = after_each_exercise(site, PAGE, "exercise")
    assert set(PUBLISHED) <= set(after), "an exercise lost its heading"
    for label, elements in after.items():
        details = [e for e in elements if e.tag == "details"]
        summaries = [" ".join(d.find_all("summary")[0].text().split()) for d in details]
        assert summaries == ["Hint"], f"{label}: folded blocks {summaries}, not one hint"
        assert "open" not in details[0].attrs, f"{label}: the hint is open"
        assert len(words(plain(details[0]))) > 4, f"{label}: the hint is empty"
        links = [
            a for e in elements if "exercise-solution-link" in e.classes() for a in e.find_all("a")
        ]
        assert [a.text() for a in links] == ["Solution"], label
        assert site.resolve(PAGE, links[0].attrs["href"]) == (BOOK, label)


def test_solutions_book_holds_every_solution(site: Any) -> None:
    """Each solution of the source is in the book, under its exercise's number and title,
    word for word, with a link back to its exercise."""
    sources = source_solutions()
    exercises = {
        h.attrs["id"]: re.sub(r"\s*[●○].*$", "", " ".join(plain(h).split()))
        for h in exercise_headings(site)
    }
    assert list(sources) == list(exercises), "every exercise needs one solution in the source"
    book = book_solutions(site)
    assert list(book) == list(exercises), f"{BOOK} has the solutions {list(book)}"
    after = after_each_exercise(site, BOOK, "exercise-solution")
    for heading in site.page(BOOK).article.find_all("h3"):
        label = heading.attrs["id"]
        text = " ".join(plain(heading).split())
        assert text == f"Solution to {exercises[label]}", (label, text)
        back = [a for e in after[label] for a in e.find_all("a", "exref")]
        assert back, f"{BOOK}#{label}: no link back to the exercise"
        assert site.resolve(BOOK, back[0].attrs["href"]) == (PAGE, label)
        missing = shingles(source_plain(sources[label]), 5) - shingles(plain(book[label]), 5)
        assert not missing, f"{BOOK}#{label} lacks the source's {sorted(missing)[:3]}"


def test_equations_of_solutions_move_to_the_book_and_old_links_still_land(site: Any) -> None:
    """A display labelled in a solution is shown, numbered, in the book; a link to its old
    anchor on the exercises page lands at its exercise, beside the link to the solution."""
    labels = re.findall(r"\\label\{eq:([^}]+)\}", "".join(source_solutions().values()))
    assert labels, "no solution has a labelled display: this test checks nothing"
    book, page = site.page(BOOK), site.page(PAGE)
    for label in labels:
        anchor = f"eq-{label}"
        shown = book.ids.get(anchor)
        assert shown is not None, f"{BOOK} lacks #{anchor}"
        assert "equation" in shown.classes()
        assert "data-number" in shown.attrs
        old = page.ids.get(anchor)
        assert old is not None, f"{PAGE}#{anchor} no longer lands"
        assert old.parent is not None
        assert "exercise-solution-link" in old.parent.classes()


def test_search_index_holds_no_solution(site: Any, site_dir: Path) -> None:
    index = json.loads((site_dir / "search" / "search_index.json").read_text("utf-8"))
    indexed: set[tuple[str, ...]] = set()
    for doc in index["docs"]:
        indexed |= shingles(re.sub(r"<[^>]+>", " ", doc["title"] + " " + doc["text"]))
    leaks = {label: sorted(runs & indexed)[:2] for label, runs in distinctive(site).items()}
    assert not {k: v for k, v in leaks.items() if v}, f"solutions in the search index: {leaks}"
    # The book itself is found, by its opening.
    assert any(doc["location"] == BOOK for doc in index["docs"])


def test_the_page_says_where_the_moved_exercises_went(site: Any) -> None:
    note = next(p for p in site.page(PAGE).article.find_all("p")
                if p.attrs.get("id") == "moved-exercises")  # fmt: skip
    text = " ".join(note.text().split())
    for old, label in MOVED.items():
        assert PUBLISHED[label] != old, (label, "did not move")
        assert f"Exercise {old} is now Exercise {PUBLISHED[label]}" in text, (old, text)
    links = [a.attrs["data-label"] for a in note.find_all("a", "exref")]
    assert links == list(MOVED.values())


def test_exercise_references_show_the_target_number(site: Any) -> None:
    numbers = {h.attrs["id"]: h.attrs["data-number"] for h in exercise_headings(site)}
    found = 0
    for name in site.names():
        for a in site.page(name).root.find_all("a", "exref"):
            found += 1
            target, fragment = site.resolve(name, a.attrs["href"])
            label = a.attrs["data-label"]
            if name != "print_page.html":
                assert (target, fragment) == (PAGE, label), (name, a.attrs["href"])
            assert a.text() == f"Exercise {numbers[label]}", (name, label, a.text())
    assert found >= 4


def test_table_of_contents_shows_the_numbers(site: Any) -> None:
    root = site.page(PAGE).root
    toc = {
        a.attrs["href"][1:]: " ".join(a.text().split())
        for a in root.find_all("a", "md-nav__link")
        if a.attrs.get("href", "").startswith("#ex-")
    }
    for label, number in PUBLISHED.items():
        assert toc.get(label, "").startswith(f"Exercise {number} ("), (label, toc.get(label))
