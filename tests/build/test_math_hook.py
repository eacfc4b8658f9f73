r"""Unit tests of the math hook (scripts/rodrigues_site/hooks/katex.py) on tiny throwaway MkDocs projects.

Each test writes a project of two or three pages into ``tmp_path`` that uses the real hook
file, builds it with ``mkdocs build --strict`` in a subprocess (about a second), and checks
either the HTML it produced or, for broken input, that the build failed with a message naming
the page and the offending label or TeX. Each build has its own cache of rendered formulas
(``RODRIGUES_KATEX_CACHE``), so none of them reads or prunes the project's.

The cache itself is tested both ways: through builds (a build from a full cache gives the
same pages as one from an empty cache, without starting node) and in-process (a change of
TeX, display flag, KaTeX version or options misses). So is the search hook
(scripts/rodrigues_site/hooks/search_math.py), which indexes each formula as plain text and
leaves solutions and excluded blocks out of the index.
"""

from __future__ import annotations

import html
import importlib
import json
import re
import subprocess
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest

from helpers import Build, assert_build_fails, build_site, mkdocs_config

ROOT = Path(__file__).resolve().parents[2]
HOOK = ROOT / "scripts" / "hooks" / "katex.py"
SEARCH_HOOK = ROOT / "scripts" / "hooks" / "search_math.py"

pytestmark = pytest.mark.skipif(
    not (ROOT / "node_modules" / "katex").is_dir(), reason="node_modules/katex missing: npm ci"
)

#: The Markdown extensions and settings of every test project (the hooks vary).
EXTENSIONS = [{"pymdownx.arithmatex": {"generic": True}}, "pymdownx.superfences"]
SETTINGS = {
    "site_url": "http://127.0.0.1:8000/",
    "plugins": ["search"],
    "extra": {"polyfills": ["assets/javascripts/iframe-worker-shim.js"]},
}


def build(
    tmp_path: Path,
    pages: dict[str, str],
    nav: list[str] | None = None,
    *,
    cache: Path | None = None,
    hooks: tuple[Path, ...] = (HOOK,),
    theme: str = "mkdocs",
    verbose: bool = False,
    extensions: tuple[str, ...] = (),
) -> Build:
    """Build the pages (name -> Markdown) with ``nav`` (default: dict order) and the formula
    cache in ``cache`` (default: a new folder in ``tmp_path``)."""
    env = {
        "RODRIGUES_KATEX_CACHE": str(cache or tmp_path / "katex-cache"),
        # The mkdocs theme writes the build's date into every page: the same for all builds.
        "SOURCE_DATE_EPOCH": "1700000000",
    }
    config = mkdocs_config(hooks, [*EXTENSIONS, *extensions], theme={"name": theme}, **SETTINGS)
    return build_site(tmp_path, config, pages, nav, env=env, args=["--verbose"] if verbose else [])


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


#: One project, each page broken in its own way: one build serves every check below.
BROKEN = {
    "index.md": "---\nunnumbered: true\n---\n# Home\n\n$$\nx = 1 \\label{eq:homeless}\n$$\n",
    "eqref.md": "# A\n\nSee \\eqref{eq:nowhere}.\n",
    "in-math.md": "# A\n\nSee $x = \\eqref{eq:nothere}$.\n",
    "no-label.md": "# A\n\n$$\nx^2 + y^2 = z^2\n$$\n",
    "two-labels.md": "# A\n\n$$\nx = 1 \\label{eq:one} \\label{eq:two}\n$$\n",
    "first.md": "# A\n\n$$\nx = 1 \\label{eq:twice}\n$$\n",
    "second.md": "# B\n\n$$\ny = 2 \\label{eq:twice}\n$$\n",
    "tex.md": "# A\n\nInline $\\frac{1}{$ breaks.\n\n$$\nx = \\notamacro{y} \\label{eq:bad}\n$$\n",
    "restate.md": "# A\n\n$$\n\\restate{eq:ghost} x = 1\n$$\n",
}


@pytest.fixture(scope="module")
def broken(tmp_path_factory: pytest.TempPathFactory) -> Build:
    return build(tmp_path_factory.mktemp("broken"), BROKEN)


@pytest.mark.parametrize(
    "needles",
    [
        pytest.param(("eqref.md", "eq:nowhere"), id="unknown-eqref"),
        pytest.param(("in-math.md", "eq:nothere"), id="unknown-eqref-in-math"),
        pytest.param(("no-label.md", "x^2 + y^2 = z^2"), id="display-without-label"),
        pytest.param(("two-labels.md", "exactly one"), id="display-with-two-labels"),
        pytest.param(("second.md", "eq:twice", "first.md"), id="duplicate-label"),
        pytest.param(("tex.md", "\\notamacro"), id="tex-error-in-display"),
        pytest.param(("tex.md", "\\frac{1}{"), id="tex-error-inline"),
        pytest.param(("restate.md", "eq:ghost"), id="restate-of-unknown-label"),
        pytest.param(("index.md", "eq:homeless"), id="label-on-unnumbered-page"),
    ],
)
def test_broken_page_fails_naming_page_and_cause(broken: Build, needles: tuple[str, ...]) -> None:
    assert_build_fails(broken, *needles)


# ---------------------------------------------------------------------------------------
# The cache of rendered formulas


@pytest.fixture
def hook(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Any:
    """The math hook, with its cache in ``tmp_path / "cache"`` and a fresh state."""
    module = importlib.import_module("rodrigues_site.hooks.katex")
    monkeypatch.setattr(module, "CACHE_DIR", tmp_path / "cache")
    monkeypatch.setattr(module, "STATE", module.State())
    yield module
    module._close()


class Refusing:
    """A stand-in for the node renderer that records each request and renders nothing."""

    def __init__(self) -> None:
        self.requests: list[list[tuple[str, bool]]] = []

    def render(self, items: list[tuple[str, bool]]) -> list[dict[str, str]]:
        self.requests.append(list(items))
        return [{"error": "not rendered by the stand-in"} for _ in items]

    def close(self) -> None:
        pass


def pages_of(site: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(site.glob("*.html"))}


def test_build_from_full_cache_is_the_same_and_starts_no_node(tmp_path: Path) -> None:
    cache = tmp_path / "shared-cache"
    cold = build(tmp_path / "cold", GOOD, ["index.md", "b.md", "a.md"], cache=cache, verbose=True)
    assert cold.returncode == 0, cold.log
    assert re.search(r"KaTeX: 0 formulas from the cache, [1-9]\d* rendered", cold.log), cold.log
    stored = json.loads((cache / "renders.json").read_text(encoding="utf-8"))
    assert any(key.startswith("display:") for key in stored["renders"])
    assert any(key.startswith("inline:") for key in stored["renders"])

    warm = build(tmp_path / "warm", GOOD, ["index.md", "b.md", "a.md"], cache=cache, verbose=True)
    assert warm.returncode == 0, warm.log
    assert re.search(r"KaTeX: [1-9]\d* formulas from the cache, 0 rendered", warm.log), warm.log
    assert pages_of(warm.site) == pages_of(cold.site)
    # Nothing changed, so the cache file was not rewritten.
    assert "cache written" not in warm.log.split("KaTeX:")[-1].splitlines()[0]


def test_hit_gives_what_node_gave(hook: Any) -> None:
    items = [(r"\cross{\vect{\omega}}\,x", False), (r"e^{i\phi} = \cos\phi \tag{1.1}", True)]
    fresh = hook.render(items)
    assert all("html" in r for r in fresh), fresh
    assert hook.STATE.cache.save()
    hook._close()

    refusing = Refusing()
    hook.STATE.renderer = refusing
    assert hook.render(items) == fresh
    assert refusing.requests == []


def test_changed_tex_or_display_flag_misses(hook: Any) -> None:
    items = [(r"a^2 + b^2", False), (r"\frac{1}{2}", True)]
    hook.render(items)
    hook.STATE.cache.save()
    hook._close()

    refusing = Refusing()
    hook.STATE.renderer = refusing
    changed = [(r"a^2 + b^3", False), (r"\frac{1}{2}", False), (r"\frac{1}{2}", True)]
    results = hook.render(changed)
    # Only the two new (TeX, display) pairs are sent; the known display comes from the cache.
    assert refusing.requests == [changed[:2]]
    assert "html" in results[2]
    assert "error" in results[0]
    assert "error" in results[1]


def test_errors_are_not_cached(hook: Any) -> None:
    bad = [(r"\frac{1}{", False)]
    assert "error" in hook.render(bad)[0]
    hook.STATE.cache.save()
    hook._close()
    refusing = Refusing()
    hook.STATE.renderer = refusing
    hook.render(bad)
    assert refusing.requests == [bad], "a TeX error must be reported again on the next build"


def fake_root(tmp_path: Path) -> Path:
    """A copy of what the stamp reads: KaTeX's package.json and code, the server script."""
    root = tmp_path / "root"
    for part in (
        Path("node_modules/katex/package.json"),
        Path("node_modules/katex/dist/katex.js"),
        Path("scripts/rodrigues_site/hooks/katex_server.js"),
    ):
        (root / part).parent.mkdir(parents=True, exist_ok=True)
        (root / part).write_bytes((ROOT / part).read_bytes())
    return root


def test_stamp_follows_katex_version_and_options(tmp_path: Path, hook: Any) -> None:
    root = fake_root(tmp_path)
    stamp = hook.katex_stamp(root)
    assert hook.katex_stamp(root) == stamp
    package = root / "node_modules/katex/package.json"
    meta = json.loads(package.read_text(encoding="utf-8"))
    original_package = package.read_text(encoding="utf-8")
    package.write_text(json.dumps({**meta, "version": meta["version"] + "-other"}))
    assert hook.katex_stamp(root) != stamp, "a new KaTeX version must empty the cache"
    package.write_text(original_package, encoding="utf-8")
    assert hook.katex_stamp(root) == stamp

    server = root / "scripts/rodrigues_site/hooks/katex_server.js"
    original_server = server.read_text(encoding="utf-8")
    assert '"\\\\vect": "\\\\boldsymbol{#1}"' in original_server
    server.write_text(original_server.replace("\\\\boldsymbol{#1}", "\\\\mathbf{#1}"))
    assert hook.katex_stamp(root) != stamp, "a changed macro must empty the cache"
    server.write_text(original_server.replace('strict: "error"', 'strict: "warn"'))
    assert hook.katex_stamp(root) != stamp, "a changed option must empty the cache"


def test_other_stamp_misses_everything(tmp_path: Path, hook: Any) -> None:
    folder = tmp_path / "cache"
    cache = hook.RenderCache(folder, "stamp-one")
    cache.put("x", True, "<span>x</span>")
    assert cache.save()
    assert hook.RenderCache(folder, "stamp-one").get("x", True) == "<span>x</span>"
    assert hook.RenderCache(folder, "stamp-two").get("x", True) is None
    # Only what a build used is kept: a build that used nothing leaves an empty cache.
    unused = hook.RenderCache(folder, "stamp-one")
    assert unused.save()
    assert hook.RenderCache(folder, "stamp-one").get("x", True) is None


def test_unreadable_cache_is_ignored(tmp_path: Path, hook: Any) -> None:
    folder = tmp_path / "cache"
    folder.mkdir()
    (folder / "renders.json").write_text('{"stamp": "s", "renders": {"inline:x": ', "utf-8")
    cache = hook.RenderCache(folder, "s")
    assert cache.get("x", False) is None
    cache.put("x", False, "<b>x</b>")
    assert cache.save()
    assert hook.RenderCache(folder, "s").get("x", False) == "<b>x</b>"


# ---------------------------------------------------------------------------------------
# What the search index holds (scripts/rodrigues_site/hooks/search_math.py)

#: A TeX control word, as a preview must not show one.
TEX_MACRO_RE = re.compile(r"\\[A-Za-z]{2,}")


class TextOutsideFormulas(HTMLParser):
    """The text of a page outside its KaTeX formulas."""

    def __init__(self) -> None:
        super().__init__()
        self.chunks: list[str] = []
        self.depth = 0  # of spans inside the current formula (0: outside any)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "span" and (self.depth or ("class", "katex") in attrs):
            self.depth += 1

    def handle_endtag(self, tag: str) -> None:
        if tag == "span" and self.depth:
            self.depth -= 1

    def handle_data(self, data: str) -> None:
        if not self.depth:
            self.chunks.append(data)


def text_outside_formulas(page_html: str) -> str:
    parser = TextOutsideFormulas()
    parser.feed(page_html)
    parser.close()
    return "".join(parser.chunks)


def test_formulas_become_plain_text(good: Build) -> None:
    search = importlib.import_module("rodrigues_site.hooks.search_math")
    for name in ("index.html", "a.html", "b.html"):
        page = good.page(name)
        text = search.katex_as_text(page)
        assert '<span class="katex">' not in text, name
        assert "<math" not in text, name
        assert "katex-html" not in text, name
        prose = re.sub(r"<code>.*?</code>", "", text, flags=re.DOTALL)  # TeX shown as code
        assert not TEX_MACRO_RE.search(text_outside_formulas(prose)), name
        # The text around the formulas is untouched.
        first = page.index('<span class="katex">')
        assert text[:first] == page[:first], name
    text = search.katex_as_text(good.page("b.html"))
    assert "Inline a² and a display" in text
    assert "e^(iϕ) = cos ϕ + i sin ϕ" in text
    # An aligned block: its lines in order, with the equation's number.
    assert "x = cos ϕ; [n] = y (1.2)" in text
    assert "y = [ω]_× x (2.1)" in search.katex_as_text(good.page("a.html"))


@pytest.mark.parametrize(
    ("tex", "plain"),
    [
        (r"\frac{a+b}{2}", "(a + b)/2"),
        (r"\tfrac12\phi^2", "(1/2)ϕ²"),
        (r"\sqrt{2\pi N}", "√(2πN)"),
        (r"\sum_{k=0}^{N-1} x_k", "∑_(k = 0)^(N − 1) x_k"),
        (r"n_i n_j = -1", "n_i n_j = −1"),
        (r"\mathbf n\mathbf n^T - I", "nnᵀ − I"),
        (r"2^{-52} \approx 2.2 \times 10^{-16}", "2⁻⁵² ≈ 2.2×10⁻¹⁶"),
        (r"\begin{pmatrix} 1 & 0 \\ 0 & 1 \end{pmatrix}", "(1, 0; 0, 1)"),
        (r"\sin^2(\phi/2)", "sin²(ϕ/2)"),
    ],
)
def test_plain_rendering_of_mathml(tex: str, plain: str) -> None:
    """KaTeX's MathML of ``tex`` (rendered by node here) reads as ``plain``."""
    search = importlib.import_module("rodrigues_site.hooks.search_math")
    script = (
        "const k = require('katex'); process.stdout.write(k.renderToString("
        f"{json.dumps(tex)}, {{output: 'mathml', throwOnError: true}}))"
    )
    done = subprocess.run(
        ["node", "-e", script], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert search.mathml_text(done.stdout) == plain


SOLUTIONS = r"""
    # Exercises

    Before the exercise.

    ## An exercise

    Show that the spin returns.

    ??? success "Solution"
        The answer is fortytwo.

        <div markdown>
        A nested block, inner.
        </div>

        And after the nested block, stillhidden.

    <div data-search-exclude markdown>
    Excluded outerword.

    <div markdown>
    Excluded innerword.
    </div>

    Excluded afterinner, with $\phi$.
    </div>

    After the solutions, keptword.
    """


def test_search_index_holds_formulas_once_as_text_and_no_solution(tmp_path: Path) -> None:
    pages = {
        "index.md": r"""
            # Home

            The angle $\phi$ and the sum $\sum_{k=0}^{N-1} x_k$ in a sentence.

            $$
            \cross{\vect{\omega}}\,v = \vect{\omega} \times v
            \label{eq:cross}
            $$
            """,
        "exercises.md": SOLUTIONS,
    }
    result = build(
        tmp_path,
        pages,
        hooks=(HOOK, SEARCH_HOOK),
        theme="material",
        extensions=("admonition", "pymdownx.details", "md_in_html"),
    )
    assert result.returncode == 0, result.log
    index = json.loads((result.site / "search" / "search_index.json").read_text("utf-8"))
    text = " ".join(doc["text"] for doc in index["docs"])
    assert not TEX_MACRO_RE.search(text), TEX_MACRO_RE.search(text)
    assert "∑_(k = 0)^(N − 1) x_k" in text
    assert "[ω]_× v = ω×v (1.1)" in text
    # Once: not MathML, annotation and HTML run together.
    assert text.count("ω") == 2
    assert text.count("ϕ") == 1
    assert "in a sentence" in text
    for hidden in ("fortytwo", "inner", "stillhidden", "outerword", "afterinner"):
        assert hidden not in text, f"{hidden!r}, in a solution or an excluded block, was indexed"
    for kept in ("Before the exercise", "Show that the spin returns", "keptword"):
        assert kept in text
    # The pages themselves still show KaTeX's output and the solutions.
    assert '<span class="katex' in (result.site / "index.html").read_text("utf-8")
    shown = (result.site / "exercises.html").read_text("utf-8")
    assert "fortytwo" in shown
    assert "afterinner" in shown
