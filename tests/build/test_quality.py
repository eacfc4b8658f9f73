"""The project's own quality gates, as tests: lint, format, types, spelling and docstrings.

Each tool test runs one tool the way CI would and fails with that tool's output, so a failure
reads exactly like running the tool by hand. The tools come from the project's lint group.
The docstring tests read the library's source, which ruff's default rules leave unchecked.
"""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import tomllib

from helpers import tool
from rodrigues_site import test_suite

ROOT = Path(__file__).resolve().parents[2]

CODE = ["src", "scripts", "tests"]
PROSE = ["docs", "README.md", "CONTRIBUTING.md", "src"]
LIBRARY = sorted((ROOT / "src" / "rodrigues").glob("*.py"))


def run(args: list[str], env: dict[str, str] | None = None) -> None:
    """Run a tool from the project root; fail with its output when it reports anything."""
    proc = subprocess.run(
        args,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=False,
    )
    passes(proc)


def passes(proc: subprocess.CompletedProcess[str]) -> None:
    """Fail with a tool's output when it reported anything."""
    if proc.returncode != 0:
        command = " ".join([Path(proc.args[0]).name, *proc.args[1:]])
        output = (proc.stdout + proc.stderr).strip()
        pytest.fail(f"`{command}` failed (exit {proc.returncode}):\n{output}", pytrace=False)


#: The two slowest commands, started when collection ends so that they run beside the tests
#: before theirs (tests/build/conftest.py); each test checks its own command's result.
BACKGROUND = {
    "test_mypy_strict": lambda: [tool("mypy"), "--no-incremental"],
    "test_the_parts_of_make_test_collect_every_folder_of_tests": lambda: [
        sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider",
        *test_suite.PARTS[-1].paths,
    ],
}  # fmt: skip


def paths(names: list[str]) -> list[str]:
    """The paths that exist (a checkout may lack README.md while it is being written)."""
    return [n for n in names if (ROOT / n).exists()]


def test_ruff_check() -> None:
    run([tool("ruff"), "check", "--no-cache", *paths(CODE)])


def test_ruff_format() -> None:
    # The whole tree, as `ruff format --check .` sees it: the Python sessions of the pages and
    # of the README (ruff formats the pycon and python blocks of Markdown) as well as the code.
    run([tool("ruff"), "format", "--check", "--no-cache", "."])


def test_mypy_strict(background_run: subprocess.CompletedProcess[str]) -> None:
    # One run over src/ and scripts/ (pyproject.toml's files), strict, from one import root.
    passes(background_run)


#: The pairs of places sharing six or more lines that issue 24 counted (its target: 12).
DUPLICATES_COUNTED = 29
#: The count when this test last went down: a change that adds a pair fails here; one
#: that removes pairs lowers it.
DUPLICATES_CEILING = 11
DUPLICATES_LINE_RE = re.compile(r"^(?:(?P<count>\d+) pairs? of places|no duplicates)")


def test_duplicated_code_is_counted(build_report: list[str]) -> None:
    # The developers' `duplicates` command, where it is installed (it is not a dependency).
    command = shutil.which("duplicates")
    if command is None:
        pytest.skip("the `duplicates` command is not on PATH: nothing counts duplicated code")
    proc = subprocess.run(
        [command, "--repo", str(ROOT), "--most", "200", "--seconds", "120"],
        capture_output=True,
        text=True,
        check=False,
        timeout=180,
    )
    output = proc.stdout.strip()
    found = DUPLICATES_LINE_RE.match(output)
    assert found is not None, output
    assert "incomplete:" not in output, output
    count = int(found.group("count") or 0)
    build_report.append(
        f"duplicated code: {count} pairs of places share 6 or more lines of the same shape "
        f"(issue 24 counted {DUPLICATES_COUNTED}, target 12; `duplicates --most 200` lists them)"
    )
    assert count <= DUPLICATES_CEILING, output


def sys_path_edits(folders: list[Path]) -> list[str]:
    """Each line of a Python file under ``folders`` that edits ``sys.path``, as file:line.

    An edit is a call of one of its list methods (``sys.path.insert(...)``), or ``sys.path``
    or a slice of it assigned to (``sys.path[:0] = ...``, ``sys.path += ...``).
    """

    def is_sys_path(node: ast.AST) -> bool:
        return (
            isinstance(node, ast.Attribute)
            and node.attr == "path"
            and isinstance(node.value, ast.Name)
            and node.value.id == "sys"
        )

    found = []
    for folder in folders:
        for path in sorted(folder.rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                edited = (
                    isinstance(node, ast.Call)
                    and isinstance(node.func, ast.Attribute)
                    and node.func.attr in {"insert", "append", "extend", "remove", "pop"}
                    and is_sys_path(node.func.value)
                ) or (
                    isinstance(node, (ast.Assign, ast.AugAssign))
                    and any(
                        is_sys_path(t) or (isinstance(t, ast.Subscript) and is_sys_path(t.value))
                        for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
                    )
                )
                if edited:
                    found.append(f"{path.relative_to(folder.parent)}:{node.lineno}")
    return found


def test_one_import_root(tmp_path: Path) -> None:
    # scripts/ and tests/ import the build code as the installed package rodrigues_site: a
    # sys.path edit would make a second import root that a reader cannot follow.
    assert sys_path_edits([ROOT / "scripts", ROOT / "tests"]) == []
    folder = tmp_path / "edits"
    folder.mkdir()
    for edit in ("sys.path.insert(0, here)", "sys.path[:0] = [here]", "sys.path += [here]"):
        (folder / "edit.py").write_text(f"import sys\nprint(sys.path == [])\n{edit}\n")
        assert sys_path_edits([folder]) == ["edits/edit.py:3"], edit


def test_codespell() -> None:
    run([tool("codespell"), *paths(PROSE)])


def docstring_lines(path: Path) -> Iterator[tuple[int, str]]:
    """Number and text of every source line of a docstring (or attribute docstring) in a file."""
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    for node in ast.walk(ast.parse(text)):
        if (
            isinstance(node, ast.Expr)
            and isinstance(node.value, ast.Constant)
            and isinstance(node.value.value, str)
        ):
            for number in range(node.lineno, (node.end_lineno or node.lineno) + 1):
                yield number, lines[number - 1]


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: p.name)
def test_docstring_lines_within_the_line_limit(path: Path) -> None:
    # help() shows docstrings as written: a line past ruff's limit wraps in a terminal.
    with (ROOT / "pyproject.toml").open("rb") as fh:
        limit = tomllib.load(fh)["tool"]["ruff"]["line-length"]
    long = [
        f"{path.name}:{n}: {len(line)} characters"
        for n, line in docstring_lines(path)
        if len(line) > limit
    ]
    if long:
        pytest.fail(
            f"docstring lines over the limit of {limit}:\n" + "\n".join(long), pytrace=False
        )


# A cross-reference whose link text is code and whose target is spelled out again, such as
# [`exp()`][rodrigues.closed_form.exp]; the short forms are [`exp`][] and [`rodrigues.exp`][].
LONG_CROSSREF = re.compile(r"\[`[^`\]]+`\]\[[^\]]+\]")


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: p.name)
def test_docstring_crossrefs_in_the_short_form(path: Path) -> None:
    found = [
        f"{path.name}:{n}: {m.group(0)}"
        for n, line in docstring_lines(path)
        for m in LONG_CROSSREF.finditer(line)
    ]
    if found:
        pytest.fail(
            "write [`name`][] for a name in the module's scope and [`rodrigues.name`][] (or "
            "the full path) otherwise; mkdocstrings' scoped_crossrefs resolves both:\n"
            + "\n".join(found),
            pytrace=False,
        )


def test_the_parts_of_make_test_collect_every_folder_of_tests(
    background_run: subprocess.CompletedProcess[str],
) -> None:
    """`make test` runs tests/site, tests/build and the rest in processes of their own:
    between them they collect each folder of tests/, and none twice.

    The rest is pytest's configured testpaths with the other two ignored; pytest's default
    `norecursedirs` holds "build", which once left tests/build out of every run that collected
    `tests` as a whole (the list in pyproject.toml leaves it out)."""
    proc = background_run
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    *named, _rest = test_suite.PARTS
    assert [part.paths for part in named] == [(test_suite.SITE_TESTS,), (test_suite.BUILD_TESTS,)]
    alone = {"site", "build"}
    folders = {
        line.split("/")[1] for line in proc.stdout.splitlines() if line.startswith("tests/")
    }
    expected = {
        p.name for p in (ROOT / "tests").iterdir() if p.is_dir() and any(p.glob("test_*.py"))
    }
    assert not folders & alone, f"collected twice: {sorted(folders & alone)}"
    assert expected - alone <= folders, (
        f"in no part of `make test`: {sorted(expected - alone - folders)}"
    )
    assert {"library", "build", "site"} <= expected
    assert any(line.startswith("src/") for line in proc.stdout.splitlines()), "no doctests"
    assert any(line.startswith("README.md") for line in proc.stdout.splitlines())
