"""Tests of scripts/rodrigues_site/page_weight.py on a tiny hand-made site, in Chromium.

What the tool reports for a page must be the size on disk of exactly the files the page
loads: its HTML, stylesheet, image, script, and the file the script fetches after load; not a
file that is only linked to.
"""

from __future__ import annotations

import gzip
import importlib
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from types import ModuleType

import pytest

from helpers import CHROMIUM, PATIENCE

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(not Path(CHROMIUM).is_file(), reason="no Chromium")

PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><title>t</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="style.css">
</head><body>
<p>Text.</p><img src="figure.svg" alt="a figure">
<a href="linked-only.bin">a download, not loaded</a>
<script src="app.js"></script>
</body></html>
"""
APP = """setTimeout(() => fetch("data/index.json").then((r) => r.json()), 100);\n"""


def run_tool(*args: str) -> subprocess.CompletedProcess[str]:
    """The script in its own process: Playwright's sync API cannot start inside a test
    session whose browser fixture (tests/site) already runs an event loop in this thread."""
    return subprocess.run(
        [sys.executable, "-m", "rodrigues_site.page_weight", *args],
        capture_output=True,
        text=True,
        timeout=PATIENCE,
        check=False,
    )


@pytest.fixture(scope="module")
def tool() -> ModuleType:
    return importlib.import_module("rodrigues_site.page_weight")


NOT_FOUND = (
    "<!doctype html><html><head><title>404</title><link rel='icon' href='data:,'>"
    "</head><body><h1>Not found</h1></body></html>"
)
#: Each page's files, of the two pages the tool is asked about.
LOADED = ["index.html", "style.css", "figure.svg", "app.js", "data/index.json"]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("weighed")
    (root / "data").mkdir()
    files = {
        "index.html": PAGE,
        "style.css": "p { color: #333; }\n" * 200,
        "figure.svg": '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">'
        + '<path d="M0 0L10 10"/>' * 300
        + "</svg>",
        "app.js": APP,
        "data/index.json": '{"docs": [' + ",".join(['"entry"'] * 500) + "]}",
        "linked-only.bin": "x" * 100_000,
        "other.html": PAGE.replace("figure.svg", "data:image/gif;base64,R0lGODlhAQABAAAAACw="),
        "404.html": NOT_FOUND,
    }
    for name, text in files.items():
        (root / name).write_text(text, encoding="utf-8")
    return root


# Two runs of the tool, each one Chromium session, serve every test (each run loads every
# page again: five runs took about twice as long and checked nothing more).
@pytest.fixture(scope="module")
def heavy_run(site: Path) -> subprocess.CompletedProcess[str]:
    """Two pages asked for (other.html excepted from a limit both pass), with index.html's
    responses listed, twice each, beside the 404 page as the baseline."""
    return run_tool(
        str(site), "--page", "index.html", "--page", "other.html", "--detail", "index.html",
        "--repeat", "2", "--max-mb", "0.001", "--except", "other.html",
    )  # fmt: skip


@pytest.fixture(scope="module")
def light_run(site: Path) -> subprocess.CompletedProcess[str]:
    """The 404 page asked for, and index.html, under a limit both pass."""
    return run_tool(str(site), "--page", "404.html", "--page", "index.html", "--max-mb", "1")


def timing_rows(stdout: str) -> tuple[str, dict[str, list[str]]]:
    """The timing table's heading, and its rows by page (the table follows the size table)."""
    heading, rows = stdout.split("\n\n")[2:4]
    return heading, {line.split()[0]: line.split() for line in rows.splitlines()[2:]}


def test_counts_exactly_what_the_page_loads(
    site: Path, heavy_run: subprocess.CompletedProcess[str]
) -> None:
    out = heavy_run.stdout
    rows = {
        line.split()[0]: line.split()
        for line in out.split("index.html: ")[-1].splitlines()[1:]
        if line.strip()
    }
    assert set(rows) - {"total"} == set(LOADED), out
    for name in LOADED:
        data = (site / name).read_bytes()
        assert int(rows[name][2]) == len(data), name
        assert int(rows[name][3]) == len(gzip.compress(data, compresslevel=6, mtime=0)), name
    total = sum((site / name).stat().st_size for name in LOADED)
    assert int(rows["total"][1]) == total
    sizes = {line.split()[0]: line.split() for line in out.split("\n\n")[1].splitlines()[2:]}
    assert sizes["index.html"][-2] == f"{total / 1e6:.3f}", out


def test_max_mb_fails_on_a_heavy_page_unless_excepted(
    heavy_run: subprocess.CompletedProcess[str], light_run: subprocess.CompletedProcess[str]
) -> None:
    assert heavy_run.returncode == 1, heavy_run.stderr
    # The standard error also reports each load as it ends; these are the pages over the limit.
    over = [line.split(":")[0] for line in heavy_run.stderr.splitlines() if " MB > " in line]
    assert over == ["index.html"], heavy_run.stderr
    assert light_run.returncode == 0, light_run.stderr


def test_refuses_a_folder_that_is_not_a_site(
    tool: ModuleType, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        tool.main([str(tmp_path)])
    assert exit_info.value.code == 2
    assert "SITE_DIR must be a built site" in capsys.readouterr().err


class StartTags(HTMLParser):
    """Counts the elements of a page as written (each start tag, void ones included)."""

    def __init__(self) -> None:
        super().__init__()
        self.count = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.count += 1


def elements_of(text: str) -> int:
    parser = StartTags()
    parser.feed(text)
    parser.close()
    return parser.count


def test_timings_and_elements_against_the_404_page(
    site: Path,
    heavy_run: subprocess.CompletedProcess[str],
    light_run: subprocess.CompletedProcess[str],
) -> None:
    """One run loads the pages and the 404 page; every ratio is the page's value over the
    404 page's, and the element count is the page's own (its scripts add none)."""
    heading, rows = timing_rows(heavy_run.stdout)
    assert "the median of 2 per page" in heading
    assert "against 404.html, measured in the same run" in heading
    assert set(rows) == {"index.html", "other.html"}, "the baseline is listed only if asked"
    _, megabytes, elements, interactive, load, paint, *ratios = rows["index.html"]
    x_mb, x_elements, x_interactive, x_load, x_paint = ratios
    assert megabytes == f"{sum((site / name).stat().st_size for name in LOADED) / 1e6:.3f}"
    assert int(elements) == elements_of((site / "index.html").read_text("utf-8"))
    assert 0 < float(interactive) <= float(load)
    assert float(paint) > 0
    base_elements = elements_of((site / "404.html").read_text("utf-8"))
    assert float(x_elements) == pytest.approx(int(elements) / base_elements, abs=0.006)
    for ratio in (x_mb, x_interactive, x_load, x_paint):
        assert float(ratio) > 0
    # The 404 page asked for, it is its own baseline: every ratio 1.
    assert light_run.returncode == 0, light_run.stderr
    heading, rows = timing_rows(light_run.stdout)
    assert "one load of 1 per page" in heading
    assert rows["404.html"][6:] == ["1.00"] * 5


def test_a_page_that_never_settles_is_named_and_the_rest_measured(
    site: Path, tmp_path: Path
) -> None:
    """A script that fetches forever keeps the network busy: the load is given up at the
    timeout with the page and the step named, the exit status is 1, other pages are measured."""
    site = Path(shutil.copytree(site, tmp_path / "site"))  # the module's site stays as it is
    (site / "busy.html").write_text(
        PAGE.replace(
            '<script src="app.js"></script>',
            "<script>setInterval(() => fetch('style.css?' + Math.random()), 100);</script>",
        ),
        encoding="utf-8",
    )
    done = run_tool(str(site), "--page", "busy.html", "--page", "index.html", "--timeout", "4")
    assert done.returncode == 1, done.stdout
    assert "busy.html: gave up after 4 s waiting for the network to be idle" in done.stderr
    assert "not measured: busy.html" in done.stderr
    timing = done.stdout.split("\n\n")[-1]
    rows = [line.split()[0] for line in timing.splitlines()[2:]]
    assert rows == ["index.html"], timing


def test_refuses_a_timeout_that_is_not_positive(
    tool: ModuleType, site: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        tool.main([str(site), "--timeout", "0"])
    assert exit_info.value.code == 2
    assert "--timeout must be a positive number of seconds; got 0" in capsys.readouterr().err


def test_forms_are_measured_beside_the_page_in_a_copy_of_the_site(site: Path) -> None:
    """``--forms``: each form of the page is loaded in the same run, named NAME--FORM.html,
    and set beside the page in the last table; the site itself gains no file."""
    before = sorted(p.name for p in site.rglob("*"))
    run = run_tool(str(site), "--page", "index.html", "--forms")
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in site.rglob("*")) == before
    _, rows = timing_rows(run.stdout)
    forms = ["mathml", "nomath", "blocked"]
    assert set(rows) == {"index.html", *(f"index--{form}.html" for form in forms)}, run.stdout
    heading, table = run.stdout.rstrip().split("\n\n")[-2:]
    assert heading.startswith("forms of each page: DOM-interactive / first paint")
    head, _, row = table.splitlines()
    assert head.split()[1:] == ["as", "built", *forms]
    cells = re.findall(r"(\d+\.\d\d) / (\d+\.\d\d)", row)
    assert row.split()[0] == "index.html"
    assert len(cells) == 4, row
    # Each cell is that page's row of the timing table, as ratios to the 404 page.
    names = ["index.html", *(f"index--{form}.html" for form in forms)]
    for (inter, paint), name in zip(cells, names, strict=True):
        assert (inter, paint) == (rows[name][8], rows[name][10]), (name, row)
