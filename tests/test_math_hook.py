r"""Unit tests of the math hook (scripts/hooks/katex.py) on tiny throwaway MkDocs projects.

Each test writes a project of two or three pages into ``tmp_path`` that uses the real hook
file, builds it with ``mkdocs build --strict`` in a subprocess (about a second), and checks
either the HTML it produced or, for broken input, that the build failed with a message naming
the page and the offending label or TeX.
"""

from __future__ import annotations

import html
import os
import re
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HOOK = ROOT / "scripts" / "hooks" / "katex.py"

pytestmark = pytest.mark.skipif(
    not (ROOT / "node_modules" / "katex").is_dir(), reason="node_modules/katex missing: npm ci"
)

CONFIG = """\
site_name: hook test
site_url: http://127.0.0.1:8000/
use_directory_urls: false
strict: true
theme:
  name: mkdocs
markdown_extensions:
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
hooks:
  - {hook}
extra:
  polyfills:
    - assets/javascripts/iframe-worker-shim.js
nav:
{nav}
"""


@dataclass
class Build:
    returncode: int
    log: str
    site: Path

    def page(self, name: str) -> str:
        return (self.site / name).read_text(encoding="utf-8")


def build(tmp_path: Path, pages: dict[str, str], nav: list[str] | None = None) -> Build:
    """Write the pages (name -> Markdown) and a config with ``nav`` (default: dict order),
    then run ``mkdocs build --strict``."""
    docs = tmp_path / "docs"
    docs.mkdir()
    for name, text in pages.items():
        (docs / name).write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    nav_yaml = "\n".join(f"  - {name}" for name in (nav or list(pages)))
    (tmp_path / "mkdocs.yml").write_text(
        CONFIG.format(hook=HOOK.as_posix(), nav=nav_yaml), encoding="utf-8"
    )
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        encoding="utf-8",
        env=env,
        check=False,
        timeout=120,
    )
    return Build(proc.returncode, proc.stdout + proc.stderr, site)


def assert_fails(result: Build, *needles: str) -> None:
    """The build failed, and one warning line names every needle (page, label, TeX)."""
    assert result.returncode != 0, f"the build should have failed; its log:\n{result.log}"
    lines = [line for line in result.log.splitlines() if "WARNING" in line or "ERROR" in line]
    matching = [line for line in lines if all(n in line for n in needles)]
    assert matching, f"no warning names all of {needles!r}; the warnings were:\n" + "\n".join(
        lines
    )


def equations(page_html: str) -> list[dict[str, str]]:
    """The numbered display equations of a page, in order, as their attributes."""
    found = []
    for match in re.finditer(r'<div class="equation"( [^>]*)>', page_html):
        attrs = dict(re.findall(r'(\w[\w-]*)="([^"]*)"', match.group(1)))
        if "id" in attrs:
            found.append(attrs)
    return found


def eqrefs(page_html: str) -> list[tuple[str, str, str]]:
    """The equation links of a page: (href, data-label, shown text)."""
    return [
        (html.unescape(href), label, text)
        for href, label, text in re.findall(
            r'<a class="eqref" href="([^"]*)" data-label="([^"]*)">([^<]*)</a>', page_html
        )
    ]


GOOD = {
    "index.md": r"""
        ---
        unnumbered: true
        ---
        # Home

        The formula, restated on an unnumbered page:

        $$
        \restate{eq:second-b}
        x = \cos\phi
        $$

        and cited, \eqref{eq:first-a}.
        """,
    # nav puts b before a: numbering follows nav, not file names.
    "b.md": r"""
        # Bee

        Inline $a^2$ and a display:

        $$
        e^{i\phi} = \cos\phi + i \sin\phi
        \label{eq:first-b}
        $$

        $$
        \begin{aligned}
        x &= \cos\phi \\
        {[n]} &= y
        \end{aligned}
        \label{eq:second-b}
        $$

        Back to \eqref{eq:first-b}; forward to \eqref{eq:first-a}. Inside math,
        $\eqref{eq:second-b}$ is text. In code, `\eqref{eq:first-b}` stays as written.
        """,
    "a.md": r"""
        # Ay

        $$
        y = \cross{\vect{\omega}}\,x
        \label{eq:first-a}
        $$

        See \eqref{eq:second-b} on the other page and \eqref{eq:first-a} here.
        """,
}


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> Build:
    result = build(tmp_path_factory.mktemp("good"), GOOD, nav=["index.md", "b.md", "a.md"])
    assert result.returncode == 0, f"the good project should build --strict:\n{result.log}"
    return result


def test_good_project_builds_cleanly(good: Build) -> None:
    warnings = [line for line in good.log.splitlines() if "WARNING" in line]
    assert not warnings, "\n".join(warnings)
    for name in ("index.html", "a.html", "b.html"):
        text = good.page(name)
        assert 'class="arithmatex"' not in text, f"{name}: math left unrendered"
        assert "katex-error" not in text, f"{name}: a KaTeX error was rendered"
        assert "\\label{" not in text.replace("data-tex=", ""), f"{name}: \\label left as text"


def test_equations_numbered_by_chapter_in_nav_order(good: Build) -> None:
    b = equations(good.page("b.html"))
    a = equations(good.page("a.html"))
    assert [(e["id"], e["data-label"], e["data-number"]) for e in b] == [
        ("eq-first-b", "eq:first-b", "1.1"),
        ("eq-second-b", "eq:second-b", "1.2"),
    ]
    assert [(e["id"], e["data-number"]) for e in a] == [("eq-first-a", "2.1")]
    # The number is typeset in the display (as a \tag), not only in an attribute.
    assert "(1.2)" in re.sub(r"<[^>]+>", "", good.page("b.html"))


def test_h1_gets_chapter_number(good: Build) -> None:
    assert re.search(r'<h1[^>]*><span class="chapter-number">1</span> Bee', good.page("b.html"))
    assert re.search(r'<h1[^>]*><span class="chapter-number">2</span> Ay', good.page("a.html"))
    assert "chapter-number" not in good.page("index.html"), "an unnumbered page got a number"


def test_eqref_links_within_and_across_pages(good: Build) -> None:
    assert eqrefs(good.page("b.html")) == [
        ("#eq-first-b", "eq:first-b", "(1.1)"),
        ("a.html#eq-first-a", "eq:first-a", "(2.1)"),
    ]
    assert eqrefs(good.page("a.html")) == [
        ("b.html#eq-second-b", "eq:second-b", "(1.2)"),
        ("#eq-first-a", "eq:first-a", "(2.1)"),
    ]
    assert eqrefs(good.page("index.html")) == [("a.html#eq-first-a", "eq:first-a", "(2.1)")]


def test_eqref_in_math_is_text_and_in_code_is_verbatim(good: Build) -> None:
    page = good.page("b.html")
    # $\eqref{eq:second-b}$ becomes the number as text inside KaTeX output.
    katex_spans = re.findall(r'<span class="katex">.*?</annotation>', page, re.DOTALL)
    assert any(r"\text{(1.2)}" in html.unescape(s) for s in katex_spans), (
        "the \\eqref inside inline math was not turned into the text (1.2)"
    )
    assert re.search(r"<code>\\eqref\{eq:first-b\}</code>", page), "\\eqref in code was changed"


def test_restate_shows_original_number_and_links_back(good: Build) -> None:
    page = good.page("index.html")
    match = re.search(
        r'<div class="equation equation-restated" data-label="eq:second-b">(.*?)</div>',
        page,
        re.DOTALL,
    )
    assert match, "the restated display is missing its equation-restated wrapper"
    body = match.group(1)
    assert 'href="b.html#eq-second-b"' in body
    assert "(1.2)" in re.sub(r"<[^>]+>", "", body)
    assert 'id="eq-second-b"' not in page, "a restatement must not duplicate the anchor"


def test_unknown_eqref_fails(tmp_path: Path) -> None:
    result = build(tmp_path, {"a.md": "# A\n\nSee \\eqref{eq:nowhere}.\n"})
    assert_fails(result, "a.md", "eq:nowhere")


def test_unknown_eqref_in_math_fails(tmp_path: Path) -> None:
    result = build(tmp_path, {"a.md": "# A\n\nSee $x = \\eqref{eq:nothere}$.\n"})
    assert_fails(result, "a.md", "eq:nothere")


def test_display_without_label_fails(tmp_path: Path) -> None:
    page = "# A\n\n$$\nx^2 + y^2 = z^2\n$$\n"
    result = build(tmp_path, {"a.md": page})
    assert_fails(result, "a.md", "x^2 + y^2 = z^2")


def test_display_with_two_labels_fails(tmp_path: Path) -> None:
    page = "# A\n\n$$\nx = 1 \\label{eq:one} \\label{eq:two}\n$$\n"
    result = build(tmp_path, {"a.md": page})
    assert_fails(result, "a.md", "exactly one")


def test_duplicate_label_fails(tmp_path: Path) -> None:
    pages = {
        "a.md": "# A\n\n$$\nx = 1 \\label{eq:twice}\n$$\n",
        "b.md": "# B\n\n$$\ny = 2 \\label{eq:twice}\n$$\n",
    }
    result = build(tmp_path, pages)
    assert_fails(result, "b.md", "eq:twice", "a.md")


def test_tex_error_fails(tmp_path: Path) -> None:
    page = "# A\n\nInline $\\frac{1}{$ breaks.\n\n$$\nx = \\notamacro{y} \\label{eq:bad}\n$$\n"
    result = build(tmp_path, {"a.md": page})
    assert_fails(result, "a.md", "\\notamacro")
    assert_fails(result, "a.md", "\\frac{1}{")


def test_restate_of_unknown_label_fails(tmp_path: Path) -> None:
    page = "# A\n\n$$\n\\restate{eq:ghost} x = 1\n$$\n"
    result = build(tmp_path, {"a.md": page})
    assert_fails(result, "a.md", "eq:ghost")


def test_label_on_unnumbered_page_fails(tmp_path: Path) -> None:
    page = "---\nunnumbered: true\n---\n# Home\n\n$$\nx = 1 \\label{eq:homeless}\n$$\n"
    result = build(tmp_path, {"index.md": page})
    assert_fails(result, "index.md", "eq:homeless")
