"""The chapters' Jupyter notebooks: one per chapter with code, linked from it, zipped, and
each one run in a kernel of this environment prints what its page prints.

The expected outputs come from the page itself, read the way ``test_examples.py`` reads it
(Sybil finds the ``pycon`` blocks, doctest's own parser splits them into examples), not from
the notebook generator: each code cell must be a run of the page's examples, in page order,
and show the output the page gives for the last of them. Every notebook runs in a fresh
kernel (nbclient, the ``python3`` kernel of ipykernel in this environment).
"""

from __future__ import annotations

import ast
import asyncio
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
    fence indented under a ``???`` line, as solutions are)."""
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
def site_url(site_dir: Path) -> str:
    """The site's own address: the first entry of its sitemap is its root."""
    found = re.search(r"<loc>([^<]+)</loc>", (site_dir / "sitemap.xml").read_text("utf-8"))
    assert found is not None
    return found.group(1)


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
    site: Any, folder: Path, site_url: str, chapter: str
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
    for url in re.findall(r"\]\((" + re.escape(site_url) + r"[^)\s]*)\)", markdown):
        target, fragment = site.resolve(f"{chapter}.html", url)
        if target is None or not (site.path / target).is_file():
            bad.append(f"{url}: no such file")
        elif fragment and fragment not in site.page(target).ids:
            bad.append(f"{url}: no #{fragment} on {target}")
    assert not bad, "\n".join(bad)
    # The first code cell installs from the wheel the site serves next to the notebook, and
    # is IPython that compiles (the %pip line sits inside an if block).
    from IPython.core.inputtransformer2 import TransformerManager

    setup = next(c for c in nb.cells if c.cell_type == "code").source
    (wheel,) = (p.name for p in folder.glob("*.whl"))
    assert f'"{wheel}"' in setup
    assert f'"{site_url}{FOLDER}/{wheel}"' in setup
    python = TransformerManager().transform_cell(setup)
    assert "run_line_magic('pip', 'install --quiet {packages}')" in python, python
    tree = ast.parse(python)
    (wanted,) = (
        node.value
        for node in ast.walk(tree)
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "wanted"
    )
    assert isinstance(wanted, ast.Dict)
    modules = [ast.literal_eval(key) for key in wanted.keys if key is not None]
    # The library's own line: the wheel with an extra, installed by a direct reference.
    library = ast.unparse(wanted.values[modules.index("rodrigues")])
    extra = re.fullmatch(r"f'rodrigues\[(\w+)\] @ \{source\}'", library)
    assert extra is not None, library
    from importlib import metadata

    assert extra.group(1) in (metadata.metadata("rodrigues").get_all("Provides-Extra") or [])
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

    examples = page_examples(chapter)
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
