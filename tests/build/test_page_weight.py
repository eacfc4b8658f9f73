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
    assert "index.html" in done.stderr
    assert "other.html" not in done.stderr
    done = run_tool(str(site), "--max-mb", "1")
    assert done.returncode == 0, done.stderr


def test_refuses_a_folder_that_is_not_a_site(
    tool: ModuleType, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        tool.main([str(tmp_path)])
    assert exit_info.value.code == 2
    assert "SITE_DIR must be a built site" in capsys.readouterr().err
