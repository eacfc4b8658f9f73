r"""MkDocs hook: math rendered at build time by KaTeX, equations numbered by chapter.

One job: turn the math that ``pymdownx.arithmatex`` (generic mode) leaves in each page into
KaTeX HTML, so that pages carry no math JavaScript at all.

* Chapters are numbered in ``nav`` order (``site_rules.chapter_numbers``, once per build, by
  the registry of labels, :mod:`rodrigues_site.labels`, which the figure and exercise hooks
  share); a page whose front matter says ``unnumbered: true`` takes no number. The H1 of a
  numbered page gets its number. The equations' labels and numbers go into that registry.
* Every display equation holds exactly one ``\label{eq:name}``; it is numbered
  ``chapter.index`` in page order, and its anchor is ``#eq-name``, made from the label and
  never from the number, so links survive renumbering. On any page a display may instead
  hold ``\restate{eq:name}``: it shows that equation again with the original number, linked
  to the original.
* ``\eqref{eq:name}`` in prose becomes a link that shows the number, across pages; inside
  math it becomes the number as text.
* A TeX error, a display with no label, a duplicate or unknown label is a warning, so
  ``mkdocs build --strict`` fails on it; an unknown label once, at ``on_env``, naming every
  page that uses it.

KaTeX runs in one persistent node process per build (``katex_server.js`` beside this module): each page
sends all its math in one request. The KaTeX stylesheet and fonts and the iframe-worker shim
(for offline search) are copied from ``node_modules`` into the site as generated files.

Rendered formulas are kept between builds in ``.cache/katex/renders.json``
(``RODRIGUES_KATEX_CACHE`` moves the folder): a formula is looked up by its TeX, exactly as sent
to KaTeX (``\tag`` and resolved ``\eqref`` included), and its display flag, in a cache
stamped with a hash of KaTeX itself (its ``package.json`` and ``dist/katex.js``) and of
``katex_server.js`` beside this module (the options and macros); a different stamp empties the cache. Node
is started only when some formula is not in the cache, so a rebuild with unchanged math
(``mkdocs serve`` after an edit of prose) does not start it at all. Formulas KaTeX rejects are
never cached (the warning comes back on every build). After the build the cache is rewritten,
only when it changed, with the formulas this build used and no others.
"""

from __future__ import annotations

import ast
import hashlib
import html
import json
import logging
import os
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File, Files
from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page
from mkdocs.utils import get_relative_url

from rodrigues_site.hooks.site_rules import FENCE_RE
from rodrigues_site.labels import EQREF_RE, LABEL_RE, REGISTRY, RESTATE_RE, Target
from rodrigues_site.labels import anchor as target_anchor
from rodrigues_site.paths import ROOT

log = logging.getLogger("mkdocs.plugins.rodrigues.katex")

NODE_MODULES = ROOT / "node_modules"
SERVER = Path(__file__).with_name("katex_server.js")

KATEX_DIST = NODE_MODULES / "katex" / "dist"
#: The folder of the cache of rendered formulas; RODRIGUES_KATEX_CACHE moves it (tests do).
CACHE_DIR = Path(os.environ.get("RODRIGUES_KATEX_CACHE") or ROOT / ".cache" / "katex")
CACHE_FILE = "renders.json"
#: Bumped when the layout of the cache file changes.
CACHE_FORMAT = 1
KATEX_CSS = "assets/katex/katex.min.css"
SHIM = "assets/javascripts/iframe-worker-shim.js"

# What arithmatex (generic mode) emits for inline and display math.
INLINE_RE = re.compile(r'<span class="arithmatex">\\\((.*?)\\\)</span>', re.DOTALL)
DISPLAY_RE = re.compile(r'<div class="arithmatex">\\\[(.*?)\\\]</div>', re.DOTALL)
# Display math in the Markdown source, once fenced code is removed.
SOURCE_DISPLAY_RE = re.compile(r"\$\$(.+?)\$\$", re.DOTALL)
H1_RE = re.compile(r"(<h1\b[^>]*>)", re.DOTALL)


#: An equation of the site, in the registry of labels (:mod:`rodrigues_site.labels`).
Equation = Target


@dataclass
class Implementation:
    """A public function whose docstring's Notes name an equation it implements."""

    qualname: str  # rodrigues.closed_form.exp: also the anchor mkdocstrings gives it
    page_url: str


@dataclass
class State:
    chapters: dict[str, str] = field(default_factory=dict)  # src_uri -> chapter number
    pages: list[Page] = field(default_factory=list)  # the nav's pages, in order
    implementations: dict[str, list[Implementation]] = field(default_factory=dict)
    renderer: Renderer | None = None
    cache: RenderCache | None = None

    @property
    def equations(self) -> dict[str, Equation]:
        """The site's equations by label: the registry's (:mod:`rodrigues_site.labels`)."""
        return REGISTRY.targets["equation"]


STATE = State()


def katex_stamp(root: Path = ROOT) -> str:
    """A hash of everything besides the TeX that KaTeX's output depends on.

    KaTeX's code and version (``node_modules/katex``) and the server script, which holds the
    rendering options and the site's macros.
    """
    katex = root / "node_modules" / "katex"
    if not katex.is_dir():
        msg = "node_modules/katex is missing: run `npm ci` (the README's commands do)"
        raise RuntimeError(msg)
    digest = hashlib.sha256(f"format {CACHE_FORMAT}\0".encode())
    for path in (
        katex / "package.json",
        katex / "dist" / "katex.js",
        root / SERVER.relative_to(ROOT),
    ):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


class RenderCache:
    """Rendered formulas from earlier builds, by display flag and TeX, for one stamp."""

    def __init__(self, folder: Path, stamp: str) -> None:
        self.path = folder / CACHE_FILE
        self.stamp = stamp
        self.loaded: dict[str, str] = {}
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            data = None
        if isinstance(data, dict) and data.get("stamp") == stamp:
            entries = data.get("renders")
            if isinstance(entries, dict):
                self.loaded = {k: v for k, v in entries.items() if isinstance(v, str)}
        #: What this build used or rendered: what the cache file will hold afterwards.
        self.used: dict[str, str] = {}
        self.hits = 0
        self.misses = 0

    @staticmethod
    def key(tex: str, display: bool) -> str:
        return ("display:" if display else "inline:") + tex

    def get(self, tex: str, display: bool) -> str | None:
        key = self.key(tex, display)
        found = self.used.get(key)
        if found is None:
            found = self.loaded.get(key)
        if found is None:
            self.misses += 1
            return None
        self.hits += 1
        self.used[key] = found
        return found

    def put(self, tex: str, display: bool, rendered: str) -> None:
        self.used[self.key(tex, display)] = rendered

    def save(self) -> bool:
        """Write the formulas this build used, if they differ from the file's; True if written."""
        if self.used == self.loaded:
            return False
        self.path.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps(
            {"stamp": self.stamp, "renders": self.used},
            ensure_ascii=False,
            sort_keys=True,
            separators=(",", ":"),
        )
        # Written aside and renamed: a build reading the cache meanwhile sees old or new.
        scratch = self.path.with_name(f"{CACHE_FILE}.{os.getpid()}.tmp")
        try:
            scratch.write_text(text, encoding="utf-8")
            os.replace(scratch, self.path)
        except BaseException:
            scratch.unlink(missing_ok=True)
            raise
        return True


class Renderer:
    """The node process that runs KaTeX, started once and fed one page at a time."""

    def __init__(self) -> None:
        if not (NODE_MODULES / "katex").is_dir():
            msg = "node_modules/katex is missing: run `npm ci` (the README's commands do)"
            raise RuntimeError(msg)
        self.proc = subprocess.Popen(
            ["node", str(SERVER)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            encoding="utf-8",
            cwd=ROOT,
        )

    def render(self, items: list[tuple[str, bool]]) -> list[dict[str, str]]:
        if not items:
            return []
        assert self.proc.stdin is not None
        assert self.proc.stdout is not None
        request = {"items": [{"tex": tex, "display": display} for tex, display in items]}
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        answer = json.loads(self.proc.stdout.readline())
        if "fatal" in answer:
            raise RuntimeError(f"KaTeX server failed: {answer['fatal']}")
        results: list[dict[str, str]] = answer["results"]
        return results

    def close(self) -> None:
        if self.proc.poll() is None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.proc.stdout is not None:
            self.proc.stdout.close()


def _renderer() -> Renderer:
    if STATE.renderer is None:
        STATE.renderer = Renderer()
    return STATE.renderer


def _cache() -> RenderCache:
    if STATE.cache is None:
        STATE.cache = RenderCache(CACHE_DIR, katex_stamp())
    return STATE.cache


def render(items: list[tuple[str, bool]]) -> list[dict[str, str]]:
    """KaTeX's answer for each (TeX, display) item: from the cache, else from node."""
    cache = _cache()
    results: list[dict[str, str] | None] = []
    missing: list[int] = []
    for i, (tex, display) in enumerate(items):
        cached = cache.get(tex, display)
        results.append(None if cached is None else {"html": cached})
        if cached is None:
            missing.append(i)
    if missing:
        fresh = _renderer().render([items[i] for i in missing])
        for i, result in zip(missing, fresh, strict=True):
            results[i] = result
            if "html" in result:
                cache.put(*items[i], result["html"])
    return [r for r in results if r is not None]


def _close() -> None:
    if STATE.renderer is not None:
        STATE.renderer.close()
        STATE.renderer = None
    STATE.cache = None


def anchor(label: str) -> str:
    """The HTML id of an equation: its label with the ``eq:`` prefix as ``eq-``."""
    return target_anchor("equation", label)


# ---------------------------------------------------------------------------------------
# Events


def on_config(config: Any) -> Any:
    config.extra_css = [KATEX_CSS, *[c for c in config.extra_css if c != KATEX_CSS]]
    # The offline plugin adds a remote shim unless one named iframe-worker is listed already;
    # its on_config runs before this hook, so mkdocs.yml lists ours in extra.polyfills.
    if SHIM not in config.extra.get("polyfills", []):
        log.warning("mkdocs.yml must list %s in extra.polyfills", SHIM)
    return config


def on_files(files: Files, config: Any) -> Files:
    """Serve KaTeX's stylesheet and fonts and the offline-search shim from the site."""
    assets = {KATEX_CSS: KATEX_DIST / "katex.min.css"}
    for font in sorted((KATEX_DIST / "fonts").iterdir()):
        assets[f"assets/katex/fonts/{font.name}"] = font
    assets[SHIM] = NODE_MODULES / "iframe-worker" / "shim" / "index.js"
    for uri, path in assets.items():
        if not path.is_file():
            log.warning("asset %s is missing (run `npm ci`)", path)
            continue
        files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files


def on_nav(nav: Navigation, config: Any, files: Files) -> Navigation:
    """Number the chapters in nav order and every labelled display equation in them."""
    STATE.chapters.clear()
    STATE.implementations.clear()
    chapters = REGISTRY.start(nav)
    STATE.pages = list(nav.pages)
    for page in nav.pages:
        if page.file.src_uri not in chapters:
            continue  # a page made by a plugin (the print page) is not a chapter
        source = Path(page.file.abs_src_path or "").read_text(encoding="utf-8")
        _collect_implementations(source, page)
        number = chapters[page.file.src_uri]
        if number is not None:
            STATE.chapters[page.file.src_uri] = number
        _collect_labels(source, page, number)
    return nav


def _collect_labels(source: str, page: Page, chapter: str | None) -> None:
    body = FENCE_RE.sub("", source)
    index = 0
    for match in SOURCE_DISPLAY_RE.finditer(body):
        labels = LABEL_RE.findall(match.group(1))
        if not labels:
            continue  # reported with its context when the page is rendered
        if chapter is None:
            log.warning(
                "%s: \\label{%s} on an unnumbered page; use \\restate{...} here",
                page.file.src_uri,
                labels[0],
            )
            continue
        index += 1
        for label in labels:
            if label in STATE.equations:
                other = STATE.equations[label]
                log.warning(
                    "%s: duplicate equation label %s (already defined in %s)",
                    page.file.src_uri,
                    label,
                    other.src_uri,
                )
                continue
            STATE.equations[label] = Equation(
                label, f"{chapter}.{index}", page.url, page.file.src_uri
            )


MODULE_DIRECTIVE_RE = re.compile(r"^:::\s+(rodrigues(?:\.\w+)+)\s*$", re.MULTILINE)
NOTES_RE = re.compile(r"^Notes\n-+\n(.*?)(?=^\w[\w ]*\n-+\n|\Z)", re.MULTILINE | re.DOTALL)


def _collect_implementations(source: str, page: Page) -> None:
    """Map each equation to the API functions whose Notes cite it, for links back to code.

    Docstrings are read from the source with ``ast`` (as mkdocstrings reads them, without
    importing), so ``mkdocs serve`` sees edits to ``src/`` at once.
    """
    for module in MODULE_DIRECTIVE_RE.findall(source):
        path = ROOT / "src" / Path(*module.split(".")).with_suffix(".py")
        if not path.is_file():
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        public = _public_names(tree)
        for node in tree.body:
            if not isinstance(node, (ast.FunctionDef, ast.ClassDef)) or node.name not in public:
                continue
            notes = NOTES_RE.search(ast.get_docstring(node) or "")
            for label in EQREF_RE.findall(notes.group(1) if notes else ""):
                impl = Implementation(f"{module}.{node.name}", page.url)
                STATE.implementations.setdefault(label, []).append(impl)


def _public_names(tree: ast.Module) -> set[str]:
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets
        ):
            value = ast.literal_eval(node.value)
            return {str(name) for name in value}
    return {
        node.name
        for node in tree.body
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_")
    }


def on_page_markdown(markdown: str, page: Page, config: Any, files: Files) -> str:
    number = STATE.chapters.get(page.file.src_uri)
    if number is not None:
        page.meta["chapter_number"] = number
    return markdown


# Early among the page hooks, so that later ones see the finished HTML.
@event_priority(60)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    """Render the page's math, number its displays and link its equation references."""
    where = page.file.src_uri
    items: list[tuple[str, bool]] = []
    displays: list[tuple[str, Equation | None, bool]] = []

    def collect_display(match: re.Match[str]) -> str:
        tex = html.unescape(match.group(1)).strip()
        labels = LABEL_RE.findall(tex)
        restated = RESTATE_RE.findall(tex)
        equation: Equation | None = None
        if len(labels) + len(restated) != 1:
            log.warning(
                "%s: a display equation needs exactly one \\label{eq:...} (or \\restate); "
                "found %d in: %s",
                where,
                len(labels) + len(restated),
                _excerpt(tex),
            )
        name = (labels or restated or [None])[0]
        if name is not None and restated:
            equation = REGISTRY.get("equation", name, where, r"\restate")
        elif name is not None:
            equation = STATE.equations.get(name)
        tex = LABEL_RE.sub("", RESTATE_RE.sub("", tex))
        tex = _eqref_in_math(tex, where)
        if equation is not None:
            tex += f"\\tag{{{equation.number}}}"
        items.append((tex, True))
        displays.append((tex, equation, bool(restated)))
        return f"\x00D{len(displays) - 1}\x00"

    def collect_inline(match: re.Match[str]) -> str:
        tex = _eqref_in_math(html.unescape(match.group(1)).strip(), where)
        items.append((tex, False))
        return f"\x00I{len(items) - 1}\x00"

    text = DISPLAY_RE.sub(collect_display, html_text)
    text = INLINE_RE.sub(collect_inline, text)
    results = render(items)

    rendered: list[str] = []
    for (tex, _), result in zip(items, results, strict=True):
        if "error" in result:
            log.warning("%s: KaTeX could not render %s: %s", where, _excerpt(tex), result["error"])
            rendered.append(f'<code class="katex-error">{html.escape(tex)}</code>')
        else:
            rendered.append(result["html"])

    display_index = {}
    pos = 0
    for i, (_, display) in enumerate(items):
        if display:
            display_index[pos] = i
            pos += 1

    def put_display(match: re.Match[str]) -> str:
        k = int(match.group(1))
        tex, equation, restated = displays[k]
        body = rendered[display_index[k]]
        return _equation_html(body, tex, equation, restated, page)

    text = re.sub(r"\x00D(\d+)\x00", put_display, text)
    text = re.sub(r"\x00I(\d+)\x00", lambda m: rendered[int(m.group(1))], text)
    text = _link_eqrefs(text, page)

    number = STATE.chapters.get(page.file.src_uri)
    if number is not None:
        text = H1_RE.sub(rf'\1<span class="chapter-number">{number}</span> ', text, count=1)
    return text


def _equation_html(
    body: str, tex: str, equation: Equation | None, restated: bool, page: Page
) -> str:
    if equation is None:
        return f'<div class="equation">{body}</div>'
    number = equation.number
    target = anchor(equation.label)
    source = html.escape(LABEL_RE.sub("", tex).replace(f"\\tag{{{number}}}", "").strip())
    if restated:
        href = get_relative_url(equation.page_url, page.url) + "#" + target
        return (
            f'<div class="equation equation-restated" data-label="{equation.label}">{body}'
            f'<span class="equation-number-narrow" aria-hidden="true" data-search-exclude>'
            f"({number})</span>"
            f'<span class="equation-tools" data-search-exclude>'
            f'<a class="equation-permalink" href="{href}" '
            f'title="Equation ({number}) where it is derived">where ({number}) is derived'
            f"</a></span></div>"
        )
    code = "".join(
        f'<a class="equation-code" href="{get_relative_url(impl.page_url, page.url)}'
        f'#{impl.qualname}" title="Implemented by {impl.qualname}">'
        f"<code>{impl.qualname.rsplit('.', 1)[-1]}()</code></a>"
        for impl in STATE.implementations.get(equation.label, [])
    )
    return (
        f'<div class="equation" id="{target}" data-label="{equation.label}" '
        f'data-number="{number}">{body}'
        # Shown instead of KaTeX's tag on narrow screens, where a wide formula scrolls
        # and would hide a tag at its right end.
        f'<span class="equation-number-narrow" aria-hidden="true" data-search-exclude>'
        f"({number})</span>"
        # The number and the tools repeat the formula's own tag: not for search previews.
        f'<span class="equation-tools" data-search-exclude>{code}'
        f'<a class="equation-permalink" href="#{target}" '
        f'aria-label="Link to equation ({number})" title="Link to equation ({number})">#</a>'
        f'<button type="button" class="equation-copy" data-tex="{source}" '
        f'aria-label="Copy the LaTeX of equation ({number})" '
        f'title="Copy the LaTeX of equation ({number})">TeX</button>'
        f"</span></div>"
    )


def _eqref_in_math(tex: str, where: str) -> str:
    def number(match: re.Match[str]) -> str:
        equation = REGISTRY.get("equation", match.group("label"), where)
        if equation is None:
            return r"\text{(??)}"
        return rf"\text{{({equation.number})}}"

    return EQREF_RE.sub(number, tex)


#: A reference to an equation, found and not found.
EQREF_LINK = '<a class="eqref" href="{href}" data-label="{label}">({number})</a>'
EQREF_MISSING = '<span class="eqref eqref-missing">(??)</span>'


def _link_eqrefs(text: str, page: Page) -> str:
    return REGISTRY.link("equation", text, page, found=EQREF_LINK, missing=EQREF_MISSING)


def _excerpt(tex: str) -> str:
    flat = " ".join(tex.split())
    return flat if len(flat) <= 80 else flat[:77] + "..."


def on_env(env: Any, config: Any, files: Files) -> Any:
    """Every numbered page's title carries its number, as its H1 does: the sidebar, the
    footer's previous and next links and the browser's title show it.

    Here, once every page is rendered and before any is written: each page's sidebar lists
    every other page's title. The unknown labels of the build are reported here too, once.
    """
    REGISTRY.report()
    for page in STATE.pages:
        number = STATE.chapters.get(page.file.src_uri)
        title = page.title
        if number is not None and title and not title.startswith(f"{number} "):
            page.title = f"{number} {title}"
    return env


def on_post_build(config: Any) -> None:
    cache = STATE.cache
    if cache is not None:
        written = cache.save()
        log.debug(
            "KaTeX: %d formulas from the cache, %d rendered%s",
            cache.hits,
            cache.misses,
            f"; cache written to {cache.path}" if written else "",
        )
    _close()


def on_build_error(error: Exception) -> None:
    _close()
