r"""MkDocs hook: build the figures, put them on the site, number them and link references.

One job: the figures. In order of the build's events:

* ``on_files``: the figures that ``labels.yml`` lists are built by ``python -m
  rodrigues_site.figures`` (in a subprocess, so that a ``mkdocs serve`` rebuild always imports the
  current library and figure sources) into the cache ``.cache/figures/``, which is keyed by
  content: figure ``NAME`` is stored as ``NAME.KEY.svg``, ``NAME.KEY-dark.svg`` and
  ``NAME.KEY.csv``, where the key hashes its module, the library sources (``src/rodrigues``),
  the rest of ``scripts/rodrigues_site/figures`` (style, helpers, builder), ``docs/data`` and the versions
  of Python, numpy, mpmath and matplotlib. The builder writes each file to a temporary file
  beside it and renames it into place, then the entry ``NAME.KEY.json`` naming those files:
  an entry whose files exist is complete, so only figures without one are built, and
  nothing needs to know which process wrote what. Then the files of other keys are removed.
  Each figure's three files are added to the site under ``figures/``; nothing is written
  into ``docs/``, so ``mkdocs serve`` never reacts to its own output.
  ``RODRIGUES_FIGURE_CACHE`` moves the cache elsewhere. The builder's bytecode goes to
  ``pycache/`` in the cache (``PYTHONPYCACHEPREFIX``), so that a new key does not compile
  matplotlib again, nor write ``.pyc`` files where ``mkdocs serve`` looks.
* ``on_serve``: ``src/``, ``scripts/rodrigues_site/figures`` and ``labels.yml`` are watched, so an edit of
  the library or of a figure rebuilds the site, and with it (new keys) the figures it
  changes.
* ``on_nav``: the figures of every page are collected from the Markdown sources in ``nav``
  order (``<figure ... id="fig-NAME">``), and numbered per chapter, ``chapter.index``, with
  the chapter numbers of ``site_rules.chapter_numbers`` (the math hook's too), into the
  registry of labels (:mod:`rodrigues_site.labels`), which every hook reads; a figure
  on an unnumbered page is numbered ``1, 2, ...`` without a chapter. A figure shown on several
  pages (the home page reuses one) keeps the number of its first numbered page everywhere.
* ``on_page_content``: each figure's caption gets ``Figure 8.1:`` in front and the links
  "Download SVG" (and its twin "for dark backgrounds") and "Download data (CSV)" at the end;
  its image names both drawings, ``NAME.svg`` and ``NAME-dark.svg``, for the script that
  shows the one of the palette in use (see :func:`palette_image`);
  ``\figref{fig-NAME}`` in the prose becomes a link "Figure 8.1" to the figure, on whatever
  page it is. An interactive figure (``data-interactive="..."``, drawn in the page by a script
  of ``docs/javascripts/interactive/``) has no image: it is numbered and captioned the same
  way, without download links.

Warnings (so that ``mkdocs build --strict`` fails): a ``\figref`` to no figure (once, naming
every page that uses it), a figure whose
image was not built (or is not under ``figures/``), a figure with no or empty alt text, a
figure with no caption or no ``fig-`` id, a duplicate id on one page, a failed figure build.
"""

from __future__ import annotations

import hashlib
import html
import json
import logging
import os
import posixpath
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml
from mkdocs.plugins import event_priority
from mkdocs.structure.files import File, Files
from mkdocs.structure.nav import Navigation
from mkdocs.structure.pages import Page

from rodrigues_site.hooks.site_rules import FENCE_RE, download_link, page_source
from rodrigues_site.labels import REGISTRY, Target
from rodrigues_site.paths import ROOT

log = logging.getLogger("mkdocs.plugins.rodrigues.figures")

# The cache of built figures; RODRIGUES_FIGURE_CACHE moves it (the tests do).
CACHE = Path(os.environ.get("RODRIGUES_FIGURE_CACHE") or ROOT / ".cache" / "figures")
#: The list of the built figures (and of every label of the site), relative to the root.
LABELS = "labels.yml"
#: Where the figure modules are: figure NAME is drawn by FIGURE_PACKAGE/NAME_WITH_UNDERSCORES.py.
FIGURE_PACKAGE = "scripts/rodrigues_site/figures"
#: Directories whose files are inputs of the figures (relative to the root); docs/data holds
#: the committed benchmark results that a figure draws.
KEY_SOURCES = ("src/rodrigues", FIGURE_PACKAGE, "docs/data")
#: Distributions whose versions are inputs of the figures.
KEY_PACKAGES = ("numpy", "mpmath", "matplotlib")
#: The folder of the cache where the builder's bytecode is kept (never pruned).
PYCACHE = "pycache"
#: The files of one figure in the cache, ``NAME.KEY.svg``, ``NAME.KEY-dark.svg``,
#: ``NAME.KEY.csv`` and the entry ``NAME.KEY.json``, and their temporary files while written.
ENTRY_RE = re.compile(
    r"^\.?(?P<name>[a-z0-9]+(?:-[a-z0-9]+)*)\.(?P<key>[0-9a-f]{20})(?:-dark)?\.(?:svg|csv|json)"
    r"(?:\.[^/]*\.tmp)?$"
)
#: The kinds of file of one figure, as its entry names them.
FILE_KINDS = ("svg", "svg_dark", "csv")
#: The name of each kind of file of figure NAME on the site, under SITE_DIR.
SITE_FILES = {"svg": "{name}.svg", "svg_dark": "{name}-dark.svg", "csv": "{name}.csv"}
SITE_DIR = "figures"

FIGURE_RE = re.compile(
    r"<figure\b(?P<attrs>[^>]*)>(?P<body>.*?)</figure>", re.DOTALL | re.IGNORECASE
)
ID_RE = re.compile(r"""\bid\s*=\s*(["'])(?P<id>[^"']*)\1""", re.IGNORECASE)
IMG_RE = re.compile(r"<img\b(?P<attrs>[^>]*)>", re.DOTALL | re.IGNORECASE)
ALT_RE = re.compile(r"""\balt\s*=\s*(["'])(?P<alt>.*?)\1""", re.DOTALL | re.IGNORECASE)
SRC_RE = re.compile(r"""\bsrc\s*=\s*(["'])(?P<src>.*?)\1""", re.DOTALL | re.IGNORECASE)
#: An interactive figure (docs/javascripts/interactive/): it has a caption but no image.
INTERACTIVE_RE = re.compile(r"""\bdata-interactive\s*=""", re.IGNORECASE)
CAPTION_RE = re.compile(r"(<figcaption\b[^>]*>)(.*?)(</figcaption>)", re.DOTALL | re.IGNORECASE)

#: A figure of the site, in the registry of labels (:mod:`rodrigues_site.labels`): its id
#: (the label), its number and the page that owns the number.
Figure = Target


@dataclass
class State:
    #: The figures on the site: name -> its files in the cache, by kind (FILE_KINDS).
    built: dict[str, dict[str, Path]] = field(default_factory=dict)
    #: How many times the figures were actually built (not taken from the cache).
    builds: int = 0

    @property
    def figures(self) -> dict[str, Figure]:
        """The site's figures by id: the registry's (:mod:`rodrigues_site.labels`)."""
        return REGISTRY.targets["figure"]


STATE = State()


# ---------------------------------------------------------------------------------------
# The cache


def figure_names(root: Path = ROOT) -> list[str]:
    """The built figures of ``labels.yml`` (each one's module is ``scripts/rodrigues_site/figures/NAME.py``)."""
    try:
        data = yaml.safe_load((root / LABELS).read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as error:
        log.warning("%s cannot be read: %s", LABELS, error)
        return []
    names = data.get("figures") or []
    return [str(name) for name in names]


def module_of(root: Path, name: str) -> Path:
    """The module that draws figure ``name``: ``scripts/rodrigues_site/figures/NAME_WITH_UNDERSCORES.py``."""
    return root / FIGURE_PACKAGE / f"{name.replace('-', '_')}.py"


def cache_keys(root: Path = ROOT, names: list[str] | None = None) -> dict[str, str]:
    """Each figure's key: a hash of its module, and of everything any figure depends on.

    The shared inputs are the library sources, the other files of ``scripts/rodrigues_site/figures`` (the
    style, the shared helpers, the builder) but not the other figures' modules, the
    committed data and the versions of Python and of the packages that draw.
    """
    names = figure_names(root) if names is None else names
    modules = {module_of(root, name) for name in names}
    shared = hashlib.sha256()
    for top in KEY_SOURCES:
        for path in sorted((root / top).rglob("*")):
            if "__pycache__" in path.parts or not path.is_file() or path.suffix == ".pyc":
                continue
            if path in modules:
                continue
            shared.update(path.relative_to(root).as_posix().encode() + b"\0")
            shared.update(path.read_bytes() + b"\0")
    shared.update(f"python {sys.version_info[:3]}\0".encode())
    for package in KEY_PACKAGES:
        try:
            version = metadata.version(package)
        except metadata.PackageNotFoundError:
            version = "missing"
        shared.update(f"{package} {version}\0".encode())
    keys = {}
    for name in names:
        digest = shared.copy()
        module = module_of(root, name)
        source = module.read_bytes() if module.is_file() else b"missing"
        digest.update(f"figure {name}\0".encode() + source)
        keys[name] = digest.hexdigest()[:20]
    return keys


def run_builder(root: Path, cache: Path, keys: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """Run ``python -m rodrigues_site.figures --out CACHE --key NAME=KEY ...`` in a fresh interpreter."""
    env = dict(os.environ, MPLBACKEND="Agg")
    # Bytecode under the cache, not next to the sources: `mkdocs serve` watches scripts/ and
    # would rebuild once more for new .pyc files there. Kept, it saves the next build the
    # compilation of matplotlib and numpy (a second or two of CPU on every new key) where
    # PYTHONDONTWRITEBYTECODE is set or site-packages is read-only.
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(cache / PYCACHE)
    # The library is imported from the sources the cache key hashed, installed or not.
    paths = [str(root / "src"), str(root / "scripts"), *filter(None, [env.get("PYTHONPATH")])]
    env["PYTHONPATH"] = os.pathsep.join(paths)
    args = [sys.executable, "-m", "rodrigues_site.figures", "--out", str(cache), "--quiet"]
    for name, key in keys.items():
        args += ["--key", f"{name}={key}"]
    return subprocess.run(args, cwd=root, env=env, capture_output=True, text=True, check=False)


def read_entry(cache: Path, name: str, key: str) -> dict[str, Path] | None:
    """The files of figure ``name`` built with key ``key``, or ``None`` if not (all) there.

    The entry ``NAME.KEY.json`` is written after the files it names, each file is written
    whole or not at all, and a key names its inputs: an entry whose files exist is complete
    and current.
    """
    try:
        entry = json.loads((cache / f"{name}.{key}.json").read_text(encoding="utf-8"))
        files = {kind: cache / entry[kind] for kind in FILE_KINDS}
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return files if all(path.is_file() for path in files.values()) else None


def ensure_built(root: Path = ROOT, cache: Path = CACHE) -> dict[str, dict[str, Path]]:
    """The files of every figure of ``labels.yml``, built into the cache if not there yet.

    Only the figures whose key has no entry are built. A figure that fails to build is
    warned about, left out (its page then warns that it was not built) and tried again on
    the next build. Entries of other keys are removed once the current ones are there.
    """
    names = []
    for name in figure_names(root):
        if module_of(root, name).is_file():
            names.append(name)
        else:
            log.warning(
                "labels.yml lists figure %s, but %s is missing", name, module_of(root, name)
            )
    keys = cache_keys(root, names)
    found = {name: read_entry(cache, name, keys[name]) for name in names}
    missing = {name: keys[name] for name in names if found[name] is None}
    if missing:
        cache.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        proc = run_builder(root, cache, missing)
        STATE.builds += 1
        for name in missing:
            found[name] = read_entry(cache, name, keys[name])
        failed = sorted(name for name in missing if found[name] is None)
        if proc.returncode != 0 or failed:
            tail = "\n".join((proc.stderr or proc.stdout or "").strip().splitlines()[-40:])
            log.warning(
                "building the figures failed (exit %s; not built: %s):\n%s",
                proc.returncode,
                ", ".join(failed) or "none",
                tail,
            )
        log.info("%d figure(s) built in %.1f s", len(missing), time.perf_counter() - start)
    if cache.is_dir():
        _prune(cache, keys)
    return {name: files for name, files in found.items() if files is not None}


def _prune(cache: Path, keys: dict[str, str]) -> None:
    """Remove the files of figures built with any other key than the current one.

    Only names the cache writes are touched (``NAME.KEY...``, and the hidden temporary files
    ``.NAME.KEY....tmp`` a killed build leaves), never ``pycache/`` or anything else. The
    current keys' temporary files are left: they may be those of a build in progress.
    """
    for path in cache.iterdir():
        match = ENTRY_RE.match(path.name)
        if match is None or not path.is_file():
            continue
        if keys.get(match.group("name")) != match.group("key"):
            path.unlink(missing_ok=True)


# ---------------------------------------------------------------------------------------
# Events


def on_files(files: Files, config: Any) -> Files:
    """Build (or reuse) the figures and add them to the site under ``figures/``."""
    STATE.built = ensure_built()
    for name, paths in sorted(STATE.built.items()):
        for kind, path in paths.items():
            uri = f"{SITE_DIR}/{SITE_FILES[kind].format(name=name)}"
            existing = files.get_file_from_path(uri)
            if existing is not None:
                log.warning("docs/%s exists but figures are built, not kept in docs/", uri)
                files.remove(existing)
            files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files


def on_serve(server: Any, config: Any, builder: Any) -> Any:
    """Rebuild the site when the library or a figure source changes."""
    for top in KEY_SOURCES:
        server.watch(str(ROOT / top))
    server.watch(str(ROOT / LABELS))
    return server


def figure_ids(markdown: str) -> list[str]:
    """The ids of the ``<figure>`` elements of a page's Markdown source, in order."""
    body = FENCE_RE.sub("", markdown)
    ids = []
    for match in FIGURE_RE.finditer(body):
        found = ID_RE.search(match.group("attrs"))
        if found and found.group("id").startswith("fig-"):
            ids.append(found.group("id"))
    return ids


def on_nav(nav: Navigation, config: Any, files: Files) -> Navigation:
    """Number every figure of the site, so that references work across pages."""
    chapters = REGISTRY.start(nav)
    pages = {page.file.src_uri: page for page in nav.pages}
    shown: dict[str, list[str]] = {}
    for uri in chapters:
        shown[uri] = figure_ids(page_source(pages[uri]) or "")
    # The page that owns a figure's number: its first numbered page, else its first page.
    owner: dict[str, str] = {}
    for numbered_only in (True, False):
        for uri, ids in shown.items():
            if numbered_only and chapters[uri] is None:
                continue
            for fig_id in ids:
                owner.setdefault(fig_id, uri)
    for uri, ids in shown.items():
        index = 0
        for fig_id in dict.fromkeys(ids):
            if owner[fig_id] != uri:
                continue
            index += 1
            chapter = chapters[uri]
            number = f"{chapter}.{index}" if chapter is not None else str(index)
            STATE.figures[fig_id] = Figure(fig_id, number, pages[uri].url, uri)
    return nav


# Early among the page hooks, so that later ones see the finished HTML.
@event_priority(50)
def on_page_content(html_text: str, page: Page, config: Any, files: Files) -> str:
    """Number the page's figures, add the download links, link ``\\figref``."""
    where = page.file.src_uri
    seen: set[str] = set()

    def one_figure(match: re.Match[str]) -> str:
        attrs, body = match.group("attrs"), match.group("body")
        found = ID_RE.search(attrs)
        fig_id = found.group("id") if found else ""
        img = IMG_RE.search(body)
        if not fig_id.startswith("fig-"):
            if img is not None and _figure_name(img.group("attrs")) is not None:
                log.warning('%s: a <figure> showing a built figure needs id="fig-..."', where)
            return match.group(0)
        if fig_id in seen:
            log.warning("%s: duplicate figure id %s on one page", where, fig_id)
        seen.add(fig_id)
        figure = STATE.figures.get(fig_id)
        if figure is None:  # not seen in the Markdown source (made by some other hook)
            log.warning("%s: figure %s is not in the page's Markdown source", where, fig_id)
            return match.group(0)
        if img is None and INTERACTIVE_RE.search(attrs) is not None:
            # drawn by a script in the page: numbered and captioned, no drawing to download
            return _number_caption(where, fig_id, attrs, body, figure.number, links="")
        if img is None:
            log.warning("%s: figure %s has no image", where, fig_id)
            return match.group(0)
        alt = ALT_RE.search(img.group("attrs"))
        if alt is None or not html.unescape(alt.group("alt")).strip():
            log.warning(
                "%s: figure %s: the image needs alt text saying what it shows", where, fig_id
            )
        name = _figure_name(img.group("attrs"))
        links = ""
        if name is None:
            log.warning("%s: figure %s: the image is not one of figures/NAME.svg", where, fig_id)
        elif name not in STATE.built:
            log.warning(
                "%s: figure %s shows figures/%s.svg, which was not built (a figure is built when"
                " labels.yml lists it)",
                where,
                fig_id,
                name,
            )
        else:
            svg = download_link(page, f"{SITE_DIR}/{name}.svg", "Download SVG")
            dark = download_link(page, f"{SITE_DIR}/{name}-dark.svg", "for dark backgrounds")
            csv = download_link(page, f"{SITE_DIR}/{name}.csv", "Download data (CSV)")
            links = f' <span class="figure-downloads">{svg} ({dark}) · {csv}</span>'
            body = body.replace(img.group(0), palette_image(img.group(0), name), 1)
        return _number_caption(where, fig_id, attrs, body, figure.number, links=links)

    text = FIGURE_RE.sub(one_figure, html_text)
    return _link_figrefs(text, page)


def _number_caption(
    where: str, fig_id: str, attrs: str, body: str, number: str, *, links: str
) -> str:
    """The figure with ``Figure N:`` before its caption and ``links`` after it."""
    label = f'<span class="figure-number">Figure {number}:</span> '
    if CAPTION_RE.search(body) is None:
        log.warning("%s: figure %s has no <figcaption>", where, fig_id)
        return f"<figure{attrs}>{body}</figure>"
    body = CAPTION_RE.sub(
        lambda m: m.group(1) + label + m.group(2).rstrip() + links + m.group(3), body, count=1
    )
    return f"<figure{attrs}>{body}</figure>"


def palette_image(img: str, name: str) -> str:
    """The ``<img>`` of figure ``name``, naming both palettes' drawings.

    ``src`` stays the light drawing (``data-src-light``); ``data-src-dark`` names its twin,
    which ``docs/javascripts/figures.js`` puts in ``src`` while the dark palette is on. One
    image, so a reader downloads the drawing of the palette in use (in the dark palette, the
    light one too, which the HTML starts loading before any script runs). Two images, one
    hidden per palette by Material's ``#only-light`` and ``#only-dark``, would cost every
    reader both; made lazy, the hidden one is never fetched but Material's instant
    navigation then often fails to scroll to a link's anchor. An image whose URL already
    has a fragment, or names its dark twin itself, is left as the author wrote it.
    """
    src = SRC_RE.search(img)
    if src is None or "#" in src.group("src") or "data-src-dark" in img:
        return img
    url = src.group("src")
    path, _, query = url.partition("?")
    query = f"?{query}" if query else ""
    dark = path.removesuffix(f"{name}.svg") + f"{name}-dark.svg" + query
    quote = src.group(1)
    names = f" data-src-light={quote}{url}{quote} data-src-dark={quote}{dark}{quote}"
    return img[: src.end()] + names + img[src.end() :]


def _figure_name(img_attrs: str) -> str | None:
    """``NAME`` when the image is ``.../figures/NAME.svg``, else ``None``."""
    src = SRC_RE.search(img_attrs)
    if src is None:
        return None
    path = html.unescape(src.group("src")).split("#")[0].split("?")[0]
    folder, file = posixpath.split(path)
    if posixpath.basename(folder) != SITE_DIR or not file.endswith(".svg"):
        return None
    return file.removesuffix(".svg")


#: A reference to a figure, found and not found.
FIGREF_LINK = '<a class="figref" href="{href}">Figure {number}</a>'
FIGREF_MISSING = '<span class="figref figref-missing">Figure ??</span>'


def _link_figrefs(text: str, page: Page) -> str:
    return REGISTRY.link("figure", text, page, found=FIGREF_LINK, missing=FIGREF_MISSING)
