"""Unit tests of the rules the hooks share (scripts/rodrigues_site/hooks/site_rules.py)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path
from types import ModuleType, SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def rules() -> ModuleType:
    return importlib.import_module("rodrigues_site.hooks.site_rules")


def test_substitution_leaves_code_as_written(rules: ModuleType) -> None:
    ref = re.compile(r"\\ref\{(\w+)\}")
    text = (
        r"<p>see \ref{a}, <code>\ref{b}</code> and <CODE>\ref{c}</CODE></p>"
        r"<pre class='x'><code>\ref{d}</code> \ref{e}</pre>\ref{f}"
    )
    out = rules.sub_outside_code(ref, lambda m: m.group(1).upper(), text)
    assert out == (
        r"<p>see A, <code>\ref{b}</code> and <CODE>\ref{c}</CODE></p>"
        r"<pre class='x'><code>\ref{d}</code> \ref{e}</pre>F"
    )


def test_fences_are_removed_with_what_they_hold(rules: ModuleType) -> None:
    source = "a\n```python\n$$x$$\n```\nb\n  ~~~~\n$$y$$\n  ~~~~\nc\n"
    assert rules.FENCE_RE.sub("", source) == "a\n\nb\n\nc\n"


def test_chapter_numbers_follow_the_nav(rules: ModuleType, tmp_path: Path) -> None:
    sources = {
        "index.md": "---\nunnumbered: true\n---\n# Home\n",
        "one.md": "# One\n",
        "two.md": "---\nchapter: A\n---\n# Appendix\n",
        "three.md": "# Three\n",
    }
    pages = []
    for name, text in sources.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
        file = SimpleNamespace(abs_src_path=str(tmp_path / name), generated_by=None, src_uri=name)
        pages.append(SimpleNamespace(file=file))
    printed = SimpleNamespace(abs_src_path=None, generated_by="print-site", src_uri="print.md")
    pages.insert(2, SimpleNamespace(file=printed))
    numbers = rules.chapter_numbers(SimpleNamespace(pages=pages))
    # The override names its chapter and still takes its place in the count.
    assert numbers == {"index.md": None, "one.md": "1", "two.md": "A", "three.md": "3"}


def test_page_source_is_the_file_of_a_docs_page_only(rules: ModuleType, tmp_path: Path) -> None:
    (tmp_path / "one.md").write_text("# One\n\nText é.\n", encoding="utf-8")

    def page(path: str | None, generated_by: str | None = None) -> SimpleNamespace:
        return SimpleNamespace(file=SimpleNamespace(abs_src_path=path, generated_by=generated_by))

    assert rules.page_source(page(str(tmp_path / "one.md"))) == "# One\n\nText é.\n"
    # A page a plugin made: no file, or a file that is not its source.
    assert rules.page_source(page(None, "print-site")) is None
    assert rules.page_source(page(str(tmp_path / "one.md"), "print-site")) is None
    assert rules.page_source(page(str(tmp_path / "missing.md"))) is None


@pytest.mark.parametrize(
    ("url", "href"),
    [
        ("convergence.html", "notebooks/convergence.ipynb"),
        ("api/cross.html", "../notebooks/convergence.ipynb"),
        ("convergence/", "../notebooks/convergence.ipynb"),
        ("", "notebooks/convergence.ipynb"),
    ],
)
def test_download_link_is_relative_to_the_page(rules: ModuleType, url: str, href: str) -> None:
    link = rules.download_link(SimpleNamespace(url=url), "notebooks/convergence.ipynb", "Get it")
    assert link == f'<a href="{href}" download>Get it</a>'
