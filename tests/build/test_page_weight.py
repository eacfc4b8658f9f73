"""Tests of scripts/rodrigues_site/page_weight.py on a tiny hand-made site, in Chromium.

What the tool reports for a page must be the size on disk of exactly the files the page
loads: its HTML, stylesheet, image, script, and the file the script fetches after load; not a
file that is only linked to.
"""

from __future__ import annotations

import gzip
import importlib
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from types import ModuleType

import pytest

from helpers import CHROMIUM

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
        timeout=300,
        check=False,
    )


@pytest.fixture(scope="module")
def tool() -> ModuleType:
    return importlib.import_module("rodrigues_site.page_weight")


@pytest.fixture
def site(tmp_path: Path) -> Path:
    (tmp_path / "data").mkdir()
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
    }
    for name, text in files.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    return tmp_path


def test_counts_exactly_what_the_page_loads(site: Path) -> None:
    loaded = ["index.html", "style.css", "figure.svg", "app.js", "data/index.json"]
    done = run_tool(str(site), "--page", "index.html", "--detail", "index.html")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    rows = {
        line.split()[0]: line.split()
        for line in out.split("index.html: ")[-1].splitlines()[1:]
        if line.strip()
    }
    assert set(rows) - {"total"} == set(loaded), out
    for name in loaded:
        data = (site / name).read_bytes()
        assert int(rows[name][2]) == len(data), name
        assert int(rows[name][3]) == len(gzip.compress(data, compresslevel=6, mtime=0)), name
    total = sum((site / name).stat().st_size for name in loaded)
    assert int(rows["total"][1]) == total
    assert f"{total / 1e6:.3f}" in out.split("\n\n")[1]


def test_max_mb_fails_on_a_heavy_page_unless_excepted(site: Path) -> None:
    done = run_tool(str(site), "--max-mb", "0.001", "--except", "other.html")
    assert done.returncode == 1, done.stderr
    # The standard error also reports each load as it ends; these are the pages over the limit.
    over = [line.split(":")[0] for line in done.stderr.splitlines() if " MB > " in line]
    assert over == ["index.html"], done.stderr
    done = run_tool(str(site), "--max-mb", "1")
    assert done.returncode == 0, done.stderr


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


def test_timings_and_elements_against_the_404_page(site: Path) -> None:
    """One run loads the pages and the 404 page; every ratio is the page's value over the
    404 page's, and the element count is the page's own (its scripts add none)."""
    (site / "404.html").write_text(
        "<!doctype html><html><head><title>404</title><link rel='icon' href='data:,'>"
        "</head><body><h1>Not found</h1></body></html>",
        encoding="utf-8",
    )
    done = run_tool(str(site), "--page", "index.html", "--repeat", "2")
    assert done.returncode == 0, done.stderr
    timing = done.stdout.split("\n\n")[-2:]
    assert "the median of 2 per page" in timing[0]
    assert "against 404.html, measured in the same run" in timing[0]
    rows = {line.split()[0]: line.split() for line in timing[1].splitlines()[2:]}
    assert set(rows) == {"index.html"}, "the baseline is measured but listed only if asked"
    _, megabytes, elements, interactive, load, paint, *ratios = rows["index.html"]
    x_mb, x_elements, x_interactive, x_load, x_paint = ratios
    loaded = ["index.html", "style.css", "figure.svg", "app.js", "data/index.json"]
    assert megabytes == f"{sum((site / name).stat().st_size for name in loaded) / 1e6:.3f}"
    assert int(elements) == elements_of((site / "index.html").read_text("utf-8"))
    assert 0 < float(interactive) <= float(load)
    assert float(paint) > 0
    base_elements = elements_of((site / "404.html").read_text("utf-8"))
    assert float(x_elements) == pytest.approx(int(elements) / base_elements, abs=0.006)
    for ratio in (x_mb, x_interactive, x_load, x_paint):
        assert float(ratio) > 0
    # The 404 page asked for, it is its own baseline: every ratio 1.
    done = run_tool(str(site), "--page", "404.html")
    assert done.returncode == 0, done.stderr
    row = done.stdout.split("\n\n")[-1].splitlines()[2].split()
    assert row[0] == "404.html"
    assert row[6:] == ["1.00"] * 5


def test_a_page_that_never_settles_is_named_and_the_rest_measured(site: Path) -> None:
    """A script that fetches forever keeps the network busy: the load is given up at the
    timeout with the page and the step named, the exit status is 1, other pages are measured."""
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
