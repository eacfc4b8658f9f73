"""The chapters' Jupyter notebooks: one per chapter with code, linked from it, zipped, and
each one run in a kernel of this environment prints what its page prints.

The exercises' notebook leaves the solutions out (the solutions book has them): it prints what
the page prints outside them, holds none of their code, numbers each exercise with its
difficulty, and its self-checks say "right" to answers worked out here without the library
and "not yet" to wrong ones.

The expected outputs come from the page itself, read the way ``test_examples.py`` reads it
(Sybil finds the ``pycon`` blocks, doctest's own parser splits them into examples), not from
the notebook generator: each code cell must be a run of the page's examples, in page order,
and show the output the page gives for the last of them. Every notebook runs in a fresh
kernel (nbclient, the ``python3`` kernel of ipykernel in this environment).
"""

from __future__ import annotations

import ast
import asyncio
import base64
import concurrent.futures
import doctest
import re
import sys
import time
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml
from sybil import Document
from sybil.parsers.markdown import CodeBlockParser

from helpers import PATIENCE

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
FOLDER = "notebooks"
ARCHIVE = "rodrigues-notebooks.zip"
FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS
#: A cell may run this long before it counts as hung (the slowest takes well under a second).
CELL_TIMEOUT = int(PATIENCE)
#: Kernels running at once.
PARALLEL = 4
#: The first line of an exercise's solution; the notebooks leave the solution out.
SOLUTION_OPENER = '??? success "Solution"'
#: The tag of the exercises notebook's self-check cells.
SELF_CHECK = "self-check"


def front_matter(text: str) -> dict[str, Any]:
    if not text.startswith("---\n"):
        return {}
    meta = yaml.safe_load(text[4 : text.index("\n---", 4)])
    return meta if isinstance(meta, dict) else {}


def nav_sources() -> list[str]:
    """The Markdown files of mkdocs.yml's nav, in order."""

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("", lambda loader, suffix, node: None)  # !ENV and the like
    config = yaml.load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"), Loader=Loader)
    out: list[str] = []

    def walk(item: Any) -> None:
        if isinstance(item, str) and item.endswith(".md"):
            out.append(item)
        elif isinstance(item, list | dict):
            for child in item.values() if isinstance(item, dict) else item:
                walk(child)

    walk(config["nav"])
    return out


def chapters_with_code() -> list[str]:
    """Numbered pages of the nav (no ``unnumbered: true``) holding a ```pycon block."""
    out = []
    for name in nav_sources():
        source = DOCS / name
        text = source.read_text(encoding="utf-8")
        if not front_matter(text).get("unnumbered") and "```pycon" in text:
            out.append(source.relative_to(DOCS).with_suffix("").as_posix())
    return out


CHAPTERS = chapters_with_code()


def page_examples(chapter: str) -> list[doctest.Example]:
    """The page's doctest examples in order; ``folded`` set on those of a folded block (a
    fence indented under a ``???`` line), ``solution`` on those of an exercise's solution."""
    path = DOCS / f"{chapter}.md"
    text = path.read_text(encoding="utf-8")
    document = Document(text, str(path))
    parser = doctest.DocTestParser()
    examples: list[doctest.Example] = []
    for region in CodeBlockParser("pycon")(document):
        above = text[: region.start].splitlines()
        fence = text[region.start :].splitlines()[0]
        indent = len(fence) - len(fence.lstrip())
        opener = next(
            (ln for ln in reversed(above) if ln.strip() and len(ln) - len(ln.lstrip()) < indent),
            "",
        )
        for example in parser.get_examples(region.parsed):
            example.folded = opener.lstrip().startswith("???")  # type: ignore[attr-defined]
            example.solution = opener.strip() == SOLUTION_OPENER  # type: ignore[attr-defined]
            examples.append(example)
    return examples


def code_lines(source: str) -> list[str]:
    """The statements' lines, comments and blank lines left out."""
    return [
        line.rstrip()
        for line in source.splitlines()
        if line.strip() and not line.strip().startswith("#")
    ]


def cell_output(cell: Any) -> tuple[str, str | None, str]:
    """(what the cell printed and showed, 'Type: message' of an error or None, stderr)."""
    shown, error, stderr = [], None, []
    for out in cell.outputs:
        if out.output_type == "stream":
            (stderr if out.name == "stderr" else shown).append(out.text)
        elif out.output_type == "execute_result":
            shown.append(out.data["text/plain"] + "\n")
        elif out.output_type == "error":
            error = f"{out.ename}: {out.evalue}\n"
    return "".join(shown), error, "".join(stderr)


@pytest.fixture(scope="module")
def folder(site_dir: Path) -> Path:
    return site_dir / FOLDER


@pytest.fixture(scope="module")
def site_url(site_dir: Path) -> str | None:
    """The site's public address (the first entry of its sitemap is its root), or None for a
    build without one, whose sitemap lists nothing."""
    found = re.search(r"<loc>([^<]+)</loc>", (site_dir / "sitemap.xml").read_text("utf-8"))
    return found.group(1) if found else None


def test_chapters_with_code_exist() -> None:
    """The list is derived from the pages: an empty one would test nothing."""
    assert len(CHAPTERS) >= 5, CHAPTERS


def test_one_notebook_per_chapter_with_code(folder: Path) -> None:
    built = sorted(p.stem for p in folder.glob("*.ipynb"))
    assert built == sorted(c.replace("/", "-") for c in CHAPTERS)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_chapter_links_its_notebook(site: Any, folder: Path, chapter: str) -> None:
    page = site.page(f"{chapter}.html")
    box = [e for e in page.article.iter() if "chapter-notebook" in e.classes()]
    assert len(box) == 1, f"{chapter}.html: {len(box)} notebook link boxes"
    targets = {}
    for link in box[0].find_all("a"):
        resolved, _ = site.resolve(page.name, link.attrs["href"])
        assert "download" in link.attrs, f"{link.attrs['href']} is not a download link"
        targets[resolved] = link.text()
    assert set(targets) == {f"{FOLDER}/{chapter.replace('/', '-')}.ipynb", f"{FOLDER}/{ARCHIVE}"}
    for target in targets:
        assert (site.path / target).is_file(), target
    # The box sits right under the title, where a reader looks for it.
    h1 = page.article.find_all("h1")[0]
    siblings = [c for c in h1.parent.children if not isinstance(c, str)]
    assert siblings[siblings.index(h1) + 1] is box[0]


def test_pages_without_code_have_no_notebook_link(site: Any) -> None:
    with_code = {f"{c}.html" for c in CHAPTERS}
    offenders = [
        name
        for name in site.names()
        if name not in with_code
        and name != "print_page.html"
        and site.page(name).article.find_all(cls="chapter-notebook")
    ]
    assert not offenders


def test_archive_holds_every_notebook_and_the_wheel(folder: Path) -> None:
    with zipfile.ZipFile(folder / ARCHIVE) as zf:
        assert zf.testzip() is None
        names = sorted(zf.namelist())
        served = sorted(p.name for p in folder.iterdir() if p.name != ARCHIVE)
        assert names == served
        for name in names:
            assert zf.read(name) == (folder / name).read_bytes(), name
    wheels = [n for n in names if n.endswith(".whl")]
    assert len(wheels) == 1, names
    with zipfile.ZipFile(folder / wheels[0]) as wheel:
        members = set(wheel.namelist())
    modules = {f"rodrigues/{p.name}" for p in (ROOT / "src" / "rodrigues").glob("*.py")}
    assert modules <= members, sorted(modules - members)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_notebook_is_valid_and_links_into_the_site(
    site: Any, folder: Path, site_url: str | None, chapter: str
) -> None:
    import nbformat

    path = folder / f"{chapter.replace('/', '-')}.ipynb"
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata["kernelspec"]["name"] == "python3"
    ids = [cell.id for cell in nb.cells]
    assert len(set(ids)) == len(ids)
    assert all(not cell.get("outputs") for cell in nb.cells if cell.cell_type == "code")
    markdown = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    leftovers = re.findall(r"\\(?:eqref|figref|label|restate|cross|vect)\b", markdown)
    assert not leftovers, f"site-only TeX left in the markdown cells: {sorted(set(leftovers))}"
    bad = []
    for url in re.findall(r"\]\(([^)\s]+)\)", markdown):
        if site_url is None or not url.startswith(site_url):
            # Without a public address a notebook links nothing of the site: a relative link
            # would be dead in a notebook that left it.
            if not re.match(r"https?://", url):
                bad.append(f"{url}: not an address a notebook alone can open")
            continue
        target, fragment = site.resolve(f"{chapter}.html", url)
        if target is None or not (site.path / target).is_file():
            bad.append(f"{url}: no such file")
        elif fragment and fragment not in site.page(target).ids:
            bad.append(f"{url}: no #{fragment} on {target}")
    assert not bad, "\n".join(bad)
    # The first code cell carries the wheel the site serves next to the notebook, byte for
    # byte, and installs it with its extra.
    setup = next(c for c in nb.cells if c.cell_type == "code").source
    tree = ast.parse(setup)
    assigned = {
        node.targets[0].id: node.value
        for node in tree.body
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name)
    }
    (wheel,) = folder.glob("*.whl")
    assert ast.literal_eval(assigned["WHEEL"]) == wheel.name
    (call,) = (
        node.value
        for node in tree.body
        if isinstance(node, ast.Expr)
        and getattr(node.value, "func", None) is not None
        and getattr(node.value.func, "id", "") == "install"  # type: ignore[attr-defined]
    )
    assert base64.b64decode(ast.literal_eval(call.args[0])) == wheel.read_bytes()
    wanted = ast.literal_eval(assigned["WANTED"])
    modules = list(wanted)
    extra = re.fullmatch(r"rodrigues\[(\w+)\]", wanted["rodrigues"])
    assert extra is not None, wanted["rodrigues"]
    from importlib import metadata

    assert extra.group(1) in (metadata.metadata("rodrigues").get_all("Provides-Extra") or [])
    from IPython.core.inputtransformer2 import TransformerManager

    # Every module the cells import is installed when missing (a reader has nothing else).
    available = {*modules, *sys.stdlib_module_names}
    imported = set()
    for cell in nb.cells:
        if cell.cell_type == "code":
            for node in ast.walk(ast.parse(TransformerManager().transform_cell(cell.source))):
                if isinstance(node, ast.Import):
                    imported |= {alias.name.split(".")[0] for alias in node.names}
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    imported.add(node.module.split(".")[0])
    assert imported <= available, f"the cells import {sorted(imported - available)}"


@dataclass
class Run:
    notebook: Any
    seconds: float


async def execute(path: Path, cwd: Path, slots: asyncio.Semaphore) -> Run:
    import nbformat
    from nbclient import NotebookClient
    from traitlets.config import Config

    async with slots:
        nb = nbformat.read(path, as_version=4)
        # Unix sockets rather than loopback TCP, which the kernel warns about on every start.
        sockets = cwd / path.stem
        sockets.mkdir()
        config = Config()
        config.KernelManager.transport = "ipc"
        config.KernelManager.ip = str(sockets / "kernel")
        client = NotebookClient(
            nb,
            config=config,
            kernel_name="python3",
            timeout=CELL_TIMEOUT,
            startup_timeout=CELL_TIMEOUT,  # a kernel starting on a busy machine, not hung
            # Errors are outputs, compared with the page's like any other output.
            allow_errors=True,
            resources={"metadata": {"path": str(cwd)}},
        )
        start = time.perf_counter()
        await client.async_execute()
        return Run(nb, time.perf_counter() - start)


@pytest.fixture(scope="module")
def runs(
    folder: Path, tmp_path_factory: pytest.TempPathFactory, request: pytest.FixtureRequest
) -> Iterator[dict[str, Run]]:
    """Every selected notebook run once, each in its own fresh kernel, several at a time (a
    kernel spends much of its start waiting: four at once take half the time of one by one)."""
    cwd = tmp_path_factory.mktemp("notebooks")
    # Only the chapters whose test was selected (-k) are run.
    chosen = [
        item.callspec.params["chapter"]
        for item in request.session.items
        if getattr(item, "originalname", "") == "test_notebook_prints_what_the_page_prints"
    ]
    with pytest.MonkeyPatch.context() as patch:
        # jupyter_core's own future default; without it, it warns about its old paths.
        patch.setenv("JUPYTER_PLATFORM_DIRS", "1")

        async def every() -> list[Run]:
            slots = asyncio.Semaphore(PARALLEL)
            return await asyncio.gather(
                *(execute(folder / f"{c.replace('/', '-')}.ipynb", cwd, slots) for c in chosen)
            )

        start = time.perf_counter()
        # In a thread of its own: the session's Playwright browser keeps an event loop
        # running in this one, where asyncio.run() refuses to start.
        with concurrent.futures.ThreadPoolExecutor(1) as pool:
            results = pool.submit(lambda: asyncio.run(every())).result()
        done = dict(zip(chosen, results, strict=True))
        wall = time.perf_counter() - start
    yield done
    lines = [f"{name:28s} {run.seconds:6.2f} s" for name, run in sorted(done.items())]
    lines.append(f"{'all, ' + str(PARALLEL) + ' at a time (wall)':28s} {wall:6.2f} s")
    sys.stderr.write("\n[notebooks] " + "\n[notebooks] ".join(lines) + "\n")


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_notebook_prints_what_the_page_prints(runs: dict[str, Run], chapter: str) -> None:
    nb = runs[chapter].notebook
    code = [c for c in nb.cells if c.cell_type == "code"]
    setup, cells = code[0], code[1:]
    from rodrigues import __version__

    assert cell_output(setup) == (f"rodrigues {__version__}\n", None, "")

    cells = [c for c in cells if SELF_CHECK not in c.metadata.get("tags", [])]
    examples = [e for e in page_examples(chapter) if not e.solution]  # type: ignore[attr-defined]
    checker = doctest.OutputChecker()
    failures = []
    position = 0
    for number, cell in enumerate(cells, start=1):
        wanted, taken, start = code_lines(cell.source), [], position
        while len(taken) < len(wanted) and position < len(examples):
            taken += code_lines(examples[position].source)
            position += 1
        where = f"{chapter} code cell {number} (after setup)"
        assert taken == wanted, f"{where} is not the page's next examples:\n{cell.source}"
        *before, last = examples[start:position]
        hidden = cell.metadata.get("jupyter", {})
        if hidden != ({"source_hidden": True, "outputs_hidden": True} if last.folded else {}):
            failures.append(f"{where}: folded on the page is {last.folded}, not {hidden}")
        # Jupyter shows the last statement's result only: the others must print nothing.
        loud = [e.source for e in before if e.want or e.exc_msg is not None]
        if loud:
            failures.append(f"{where} hides the output of {loud}")
        shown, error, stderr = cell_output(cell)
        if stderr:
            failures.append(f"{where} wrote to stderr:\n{stderr}")
        if last.exc_msg is not None:
            # doctest names a library's exception with its module; Jupyter by its class.
            expected = re.sub(r"^(?:\w+\.)+(?=\w+:)", "", last.exc_msg)
            if error is None or not checker.check_output(expected, error, FLAGS):
                failures.append(f"{where}: expected {expected!r}, raised {error!r}")
        elif error is not None:
            failures.append(f"{where} raised {error!r}")
        elif not checker.check_output(last.want, shown, FLAGS):
            failures.append(f"{where}: the page shows\n{last.want}the notebook\n{shown}")
    assert position == len(examples), f"{chapter}: examples missing from the notebook"
    assert not failures, "\n\n".join(failures)


# ---------------------------------------------------------------------------------------
# The exercises notebook

EXERCISES = "exercises"
#: For each exercise with a self-check, its answer worked out without the library, in the
#: notebook's names (numpy, math, mpmath at 40 digits, scipy's expm, and the helpers below).
ANSWERS = {
    "ex-ode-coordinates": "np.array([np.cos(1.33) + 2 * np.sin(1.33), np.sin(1.33) - 2 * np.cos(1.33), 0.5])",
    "ex-angle-rate": "np.array([np.cos(1.6), np.sin(1.6)])",
    "ex-euler-steps": "np.linalg.norm(np.linalg.matrix_power(np.eye(3) + _K(0.3, -0.4, 1.2) / 100, 100) - _expm(_K(0.3, -0.4, 1.2)), 2)",
    "ex-varying-axis": "-0.5",
    "ex-hat-commutator": "np.cross([1.0, 2.0, -0.5], [0.3, -1.0, 2.0])",
    "ex-partial-sums-orthogonality": "np.linalg.norm(_S(_K(0, 0, 2.0), 8).T @ _S(_K(0, 0, 2.0), 8) - np.eye(3), 2)",
    "ex-euler-half-turn": "next(N for N in range(1, 60) if abs(sum((1j * math.pi) ** k / math.factorial(k) for k in range(N)) + 1) < 1e-10)",
    "ex-cube-cayley-hamilton": "[1.0, 0.0, 1.0, 0.0]",
    "ex-every-power": "(-1, 0)",
    "ex-trace": "1 + 2 * np.cos(1.3)",
    "ex-vector-form": "(lambda n, v: v * np.cos(1.3) + np.cross(n, v) * np.sin(1.3) + n * (n @ v) * (1 - np.cos(1.3)))(np.array([2.0, -1.0, 2.0]) / 3, np.array([0.5, 0.1, -0.7]))",
    "ex-half-turn": "(lambda n: 2 * np.outer(n, n) - np.eye(3))(np.array([2.0, -1.0, 2.0]) / 3)",
    "ex-chordal-distance": "2 * math.sqrt(2) * math.sin(0.25)",
    "ex-first-two-errors": "math.hypot(1 - math.cos(2.5), 2.5 - math.sin(2.5))",
    "ex-terms-from-bound": "next(N for N in range(1, 40) if 1 / math.factorial(N) <= 1e-12)",
    "ex-linear-growth": "(_terms(40.0, 2.0**-52) - _terms(20.0, 2.0**-52)) / 20",
    "ex-naive-series-limit": "max(p for p in range(1, 41) if 2.0**-52 * math.exp(p) / math.sqrt(2 * math.pi * p) <= 1e-8)",
    "ex-coefficient-no-cancellation": "float((1 - mpmath.cos(mpmath.mpf(1e-5))) / mpmath.mpf(1e-5) ** 2)",
    "ex-principal-log": "(lambda w: w * (1 - 2 * math.pi / np.linalg.norm(w)))(np.array([3.0, -4.0, 1.0]))",
    "ex-axis-symmetric-part": "np.array([2.0, -1.0, 2.0]) / 3",
}
#: Wrong answers a student might give, beyond a plain wrong number.
PLAUSIBLE = {
    # The formula as written, which cancels.
    "ex-coefficient-no-cancellation": "(1 - np.cos(1e-5)) / 1e-10",
    # The axis from the skew part, good to four digits only.
    "ex-axis-symmetric-part": "(lambda R: vee(R - R.T) / (2 * np.sin(np.pi - 1e-12)))(exp((np.pi - 1e-12) * np.array([2.0, -1.0, 2.0]) / 3))",
}
HELPERS = """\
import math
import mpmath
from scipy.linalg import expm as _expm

mpmath.mp.dps = 40


def _K(x, y, z):
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _S(A, N):
    return sum(np.linalg.matrix_power(A, k) / math.factorial(k) for k in range(N))


def _terms(phi, tau):
    # 1 + the last N whose remainder |e^(i phi) - sum_(k<N) (i phi)^k/k!| exceeds tau.
    with mpmath.workdps(60):
        z = mpmath.mpc(0, phi)
        e = mpmath.exp(z)
        partial, term, last = mpmath.mpc(0), mpmath.mpc(1), 0
        for n in range(400):
            if abs(e - partial) > tau:
                last = n
            partial += term
            term *= z / (n + 1)
        return last + 1"""


def exercises_notebook(folder: Path) -> Any:
    import nbformat

    return nbformat.read(folder / f"{EXERCISES}.ipynb", as_version=4)


def self_check_labels(nb: Any) -> list[tuple[int, str]]:
    """(cell index, exercise label) of each self-check, the label read from the link of the
    exercise's text cell before it."""
    out, label = [], None
    for index, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown":
            found = re.search(r'^#+ <a id="(ex-[a-z0-9-]+)"></a>', cell.source)
            label = found.group(1) if found else label
        elif "answer = ..." in cell.source and SELF_CHECK in cell.metadata.get("tags", []):
            assert label is not None, cell.source
            out.append((index, label))
    return out


def test_exercises_notebook_numbers_each_exercise_and_runs_no_solution(
    site: Any, folder: Path
) -> None:
    nb = exercises_notebook(folder)
    markdown = [c.source for c in nb.cells if c.cell_type == "markdown"]
    for heading in site.page("exercises.html").article.find_all("h3"):
        if "exercise" not in heading.classes():
            continue
        number, level = heading.attrs["data-number"], heading.attrs["data-difficulty"]
        text = " ".join(heading.text().split())
        title = re.match(rf"Exercise {re.escape(number)} (\(.*\)) [●○]", text)
        assert title is not None, text
        label = heading.attrs["id"]
        wanted = f'### <a id="{label}"></a>Exercise {number} {title.group(1)}, difficulty {level}'
        assert any(cell.startswith(wanted) for cell in markdown), wanted
    # The difficulty legend comes with the sentence that announces it.
    legend = next(c for c in markdown if "Each exercise carries one of three levels" in c)
    assert all(f"**{n}, {name}**" in legend for n, name in
               (("1", "routine"), ("2", "standard"), ("3", "challenging")))  # fmt: skip
    solutions = [e for e in page_examples(EXERCISES) if e.solution]  # type: ignore[attr-defined]
    assert len(solutions) >= 20
    code = {ln for c in nb.cells if c.cell_type == "code" for ln in code_lines(c.source)}
    ran = [ln for e in solutions for ln in code_lines(e.source) if ln in code and len(ln) > 12]
    assert not ran, f"solution code in the notebook: {ran[:5]}"
    assert not any("<summary>Solution</summary>" in c for c in markdown)


def test_self_checks_say_right_and_not_yet(folder: Path, tmp_path: Path) -> None:
    """Each self-check, run as built, with the answer worked out here, and with wrong ones."""
    import nbformat
    from nbformat.v4 import new_code_cell

    nb = exercises_notebook(folder)
    checks = self_check_labels(nb)
    assert len(checks) >= 12, f"only {len(checks)} self-checks"
    assert sorted(label for _, label in checks) == sorted(ANSWERS)
    runs: list[tuple[str, str, str]] = []  # (label, the answer given, the output wanted)
    cells = list(nb.cells)
    for index, label in reversed(checks):
        source = cells[index].source
        tries = [(ANSWERS[label], "right\n")]
        tries.append((f"np.asarray({ANSWERS[label]}, dtype=float) * 1.1 + 0.1", "not yet\n"))
        if label in PLAUSIBLE:
            tries.append((PLAUSIBLE[label], "not yet\n"))
        extra = []
        for answer, wanted in tries:
            extra.append(new_code_cell(source.replace("answer = ...", f"answer = {answer}", 1)))
            runs.append((label, answer, wanted))
        cells[index + 1 : index + 1] = extra
        runs.append((label, "...", "not yet: assign your answer to `answer` first\n"))
    first = next(i for i, c in enumerate(cells) if SELF_CHECK in c.metadata.get("tags", []))
    cells.insert(first, new_code_cell(HELPERS))
    nb.cells = cells
    path = tmp_path / "checks.ipynb"
    nbformat.write(nb, path)
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("JUPYTER_PLATFORM_DIRS", "1")
        with concurrent.futures.ThreadPoolExecutor(1) as pool:
            run = pool.submit(
                lambda: asyncio.run(execute(path, tmp_path, asyncio.Semaphore(1)))
            ).result()
    outputs: dict[str, list[tuple[str, str]]] = {}
    for cell in run.notebook.cells:
        found = re.match(r"answer = (.*?)(?:  # your answer)?\ncheck\(", cell.source)
        if cell.cell_type == "code" and found:
            shown, error, _ = cell_output(cell)
            assert error is None, (cell.source, error)
            outputs.setdefault(found.group(1), []).append(shown)
    problems = [
        f"{label}: answer {answer[:60]} gave {outputs.get(answer)!r}, not {wanted!r}"
        for label, answer, wanted in runs
        if wanted not in outputs.get(answer, [])
    ]
    assert not problems, "\n".join(problems)


# ---------------------------------------------------------------------------------------
# A notebook that left the site: downloaded alone into an empty folder, opened in a Python
# that has Jupyter's kernel and nothing else.

#: The chapter whose notebook is run alone (the one a reader's report failed on).
ALONE = "geometry"
#: The fresh kernel installs numpy and mpmath with pip: allow for the downloads.
ALONE_TIMEOUT = 600


def test_notebook_alone_runs_in_a_fresh_environment(
    folder: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import json
    import shutil
    import subprocess

    import nbformat
    from nbclient import NotebookClient
    from nbformat.v4 import new_code_cell

    from helpers import uv

    venv = tmp_path / "venv"
    # --seed: pip in the environment, as `python -m venv` gives it.
    subprocess.run(
        [uv(), "venv", "--quiet", "--seed", "--python", sys.executable, venv], check=True
    )
    python = venv / "bin" / "python"
    ipykernel = "ipykernel"
    subprocess.run([uv(), "pip", "install", "--quiet", "--python", python, ipykernel], check=True)
    alone = tmp_path / "downloads"
    alone.mkdir()
    shutil.copy(folder / f"{ALONE}.ipynb", alone)
    spec = tmp_path / "jupyter" / "kernels" / "fresh"
    spec.mkdir(parents=True)
    argv = [str(python), "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    kernel = {"argv": argv, "display_name": "fresh", "language": "python"}
    (spec / "kernel.json").write_text(json.dumps(kernel), encoding="utf-8")
    monkeypatch.setenv("JUPYTER_PATH", str(spec.parent.parent))
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")
    # Nothing of this checkout may leak into the kernel.
    monkeypatch.delenv("PYTHONPATH", raising=False)
    monkeypatch.delenv("VIRTUAL_ENV", raising=False)

    nb = nbformat.read(alone / f"{ALONE}.ipynb", as_version=4)
    probe = "import numpy, rodrigues\nprint(rodrigues.__file__)\nprint(numpy.__file__)"
    nb.cells.append(new_code_cell(probe))
    client = NotebookClient(
        nb,
        kernel_name="fresh",
        timeout=ALONE_TIMEOUT,
        allow_errors=False,
        resources={"metadata": {"path": str(alone)}},
    )
    # In a thread of its own, as above: the session's browser keeps a loop in this one.
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(lambda: asyncio.run(client.async_execute())).result()
    code = [c for c in nb.cells if c.cell_type == "code"]
    from rodrigues import __version__

    shown, error, _ = cell_output(code[0])
    assert error is None, error
    assert shown.endswith(f"rodrigues {__version__}\n"), shown
    library, numpy = cell_output(code[-1])[0].split()
    # Imported from the fresh environment, not from this checkout.
    assert Path(library).is_relative_to(venv), library
    assert Path(numpy).is_relative_to(venv), numpy
    # Installing left nothing beside the notebook.
    assert sorted(p.name for p in alone.iterdir()) == [f"{ALONE}.ipynb"]
