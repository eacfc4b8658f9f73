"""Session fixtures for the site tests: one strict build, a loopback server, one Chromium.

* ``site_dir``: the real site, built once per session with ``mkdocs build --strict`` into a
  temporary directory. Set ``RODRIGUES_SITE_DIR`` to an already built site to skip the build
  (handy while iterating on the tests; the build itself is then not tested).
* ``site``: every built HTML page parsed once (no browser), for the link and equation checks.
* ``server``: a threaded HTTP server for the site on 127.0.0.1 (port 8000 when free).
  Material's instant navigation only takes over links listed in ``sitemap.xml``, whose URLs
  carry ``site_url``, port included; a plain build has no ``site_url`` and its sitemap lists
  nothing. So the server serves ``sitemap.xml`` as a build with ``site_url`` set to its own
  origin would: ``site_url`` replaced by the origin, or, when the build has none, every built
  page under the origin, as MkDocs lists them (instant navigation reads only ``<loc>``).
* ``browser``: Debian's Chromium driven by Playwright, launched once.
* ``visits``: loads a page over http or ``file://`` in the light or dark palette once, records
  every request, console message and page error, what the rendered DOM shows and what axe
  finds; tests parametrized over (page, transport, scheme) each assert one aspect of the
  same visit (see ``visited_as`` for the pairs each page is visited in).

Full-page screenshots of every visit are written to ``RODRIGUES_SCREENSHOTS=DIR`` when
that is set (they add about a second a page, so they are off by default).
"""

from __future__ import annotations

import functools
import http.server
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest
import yaml

from helpers import (
    CHROMIUM,
    PATIENCE,
    chromium_executable,
    deck_pages,
    mkdocs_build_command,
    nav_files,
)
from rodrigues_site import print_pdf
from rodrigues_site.chromium_flags import HEADLESS_FLAGS

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
PREFERRED_PORT = 8000
#: The page made by the theme, not from docs/*.md.
NOT_FOUND = "404.html"


def _config() -> dict[str, Any]:
    """mkdocs.yml as MkDocs reads it: ``!ENV [NAME, default]`` resolved, other tags ignored."""

    class Loader(yaml.SafeLoader):
        pass

    def env(loader: yaml.SafeLoader, node: yaml.Node) -> Any:
        if isinstance(node, yaml.ScalarNode):
            names, default = [loader.construct_scalar(node)], None
        else:
            items = loader.construct_sequence(node)  # type: ignore[arg-type]
            names, default = (
                items[:-1] if len(items) > 1 else items,
                (items[-1] if len(items) > 1 else None),
            )
        for name in names:
            if os.environ.get(str(name)):
                return os.environ[str(name)]
        return default

    Loader.add_constructor("!ENV", env)
    # Other tags (!!python/name: ...) carry nothing the tests need.
    Loader.add_multi_constructor("", lambda loader, suffix, node: None)
    with (ROOT / "mkdocs.yml").open(encoding="utf-8") as fh:
        config: dict[str, Any] = yaml.load(fh, Loader=Loader)
    return config


CONFIG = _config()
#: The public address the site is built with, or None (a plain build has none).
SITE_URL: str | None = CONFIG.get("site_url") or None


def source_pages() -> list[str]:
    """The HTML pages built from docs/**/*.md (use_directory_urls is false)."""
    return sorted(p.relative_to(DOCS).with_suffix(".html").as_posix() for p in DOCS.rglob("*.md"))


def all_pages() -> list[str]:
    """Every page a reader can open: the Markdown pages and the 404 page."""
    return [*source_pages(), NOT_FOUND]


def visited_as(page: str) -> list[tuple[str, str]]:
    """The (transport, palette) pairs a page is visited in. What differs between http and
    file:// (addresses, fetches, the search worker) does not depend on the palette, nor the
    palette on the transport, so each page is loaded twice, each transport and each palette
    once: light over http, dark over file://. Material's 404 page uses root-absolute URLs (a
    server serves it at any depth), so it cannot work over file:// and is visited over http
    in both palettes."""
    if page == NOT_FOUND:
        return [("http", "light"), ("http", "dark")]
    return [("http", "light"), ("file", "dark")]


def nav_pages() -> list[str]:
    """The nav's Markdown files in nav order, as built HTML names."""
    return [name.removesuffix(".md") + ".html" for name in nav_files(CONFIG.get("nav", []))]


@pytest.fixture(scope="session")
def expected_pages() -> list[str]:
    return [*all_pages(), *deck_pages()]


@pytest.fixture(scope="session")
def nav_order() -> list[str]:
    return nav_pages()


# ---------------------------------------------------------------------------------------
# Parametrization: tests that take `page`, `transport`, `scheme` run over all combinations.


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    names = metafunc.fixturenames
    if "page" in names and "transport" in names:
        params = [
            (page, transport, scheme)
            for page in all_pages()
            for transport, scheme in visited_as(page)
        ]
        if "scheme" in names:
            metafunc.parametrize(
                ("page", "transport", "scheme"),
                params,
                ids=[f"{p}-{t}-{s}" for p, t, s in params],
            )
        else:
            pairs = list(dict.fromkeys((p, t) for p, t, _ in params))
            metafunc.parametrize(("page", "transport"), pairs, ids=[f"{p}-{t}" for p, t in pairs])
    elif "page" in names:
        metafunc.parametrize("page", all_pages())
    if "audited_page" in names:
        metafunc.parametrize("audited_page", all_pages())
    if "scheme" in names and "transport" not in names:
        metafunc.parametrize("scheme", ["light", "dark"])


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Everything under tests/site is a site test: `-m browser` runs them alone."""
    here = Path(__file__).parent
    for item in items:
        if here in Path(str(item.path)).parents:
            item.add_marker(pytest.mark.browser)


def pytest_collection_finish(session: pytest.Session) -> None:
    """What the selected tests need from the build; the build itself started at once, so that
    it runs beside the tests collected before the site's (tests/build, tests/library), and
    the second build and the printing as soon as it is done, beside them too."""

    def wanted(name: str) -> bool:
        return any(name in getattr(item, "fixturenames", ()) for item in session.items)

    WANTS_SECOND_BUILD.extend([True] if wanted("second_build") else [])
    WANTS_PRINT.extend([True] if wanted("printed") else [])
    WANTS_DECKS.extend([True] if wanted("deck_pdfs") else [])
    if session.config.option.collectonly or os.environ.get("RODRIGUES_SITE_DIR"):
        return
    if wanted("built_site"):
        work = Path(tempfile.mkdtemp(prefix="rodrigues-site-"))
        session.config.add_cleanup(functools.partial(shutil.rmtree, work, ignore_errors=True))
        # a session ended early leaves nothing running (cleanups run last added first)
        for job in (FIRST, SECOND, PRINT):
            session.config.add_cleanup(job.stop)
        FIRST.start(work / "site", then=functools.partial(start_followers, work))


def start_followers(work: Path) -> None:
    """What waits for the first build (in ``work/site``), started when it ends well: on its
    waiting thread, or by ``built_site`` when nothing started them yet."""
    if WANTS_SECOND_BUILD and SECOND.proc is None:
        SECOND.start(work / "second-site")
    if WANTS_PRINT and PRINT.proc is None:
        (work / "print").mkdir(exist_ok=True)
        PRINT.start(work / "site", work / "print", decks=bool(WANTS_DECKS))


# ---------------------------------------------------------------------------------------
# The build


@dataclass
class BuiltSite:
    path: Path
    log: str
    seconds: float


@pytest.fixture(scope="session")
def built_site(tmp_path_factory: pytest.TempPathFactory) -> BuiltSite:
    given = os.environ.get("RODRIGUES_SITE_DIR")
    if given:
        path = Path(given).resolve()
        if not (path / "sitemap.xml").is_file():
            pytest.fail(f"RODRIGUES_SITE_DIR={given} holds no built site (no sitemap.xml)")
        return BuiltSite(path, "", 0.0)
    if FIRST.proc is None:  # not started at collection (a test asking for it indirectly)
        FIRST.start(tmp_path_factory.mktemp("build") / "site")
    first = FIRST.wait()
    start_followers(first.path.parent)
    return first


class BackgroundBuild:
    """A clean ``mkdocs build --strict`` of the real project in a process of its own: the
    first at the end of collection (it overlaps with tests/build and tests/library), the
    second, for the reproducibility test, as soon as the first is done. A thread waits for
    the build when it has something to start after it (``then``). Waiting for it fails the
    test on any warning."""

    def __init__(self, name: str, *, other_hash_seed: bool = False) -> None:
        self.name = name
        self.other_hash_seed = other_hash_seed
        self.proc: subprocess.Popen[str] | None = None
        self.path: Path | None = None
        self.started = 0.0
        self.done: BuiltSite | None = None
        self.waiter: threading.Thread | None = None
        self.stopped = False

    def start(self, destination: Path, then: Callable[[], None] | None = None) -> None:
        if self.stopped:
            return
        env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
        if self.other_hash_seed:
            # Another hash seed, so that output depending on the order of a set shows up.
            seed = os.environ.get("PYTHONHASHSEED")
            env["PYTHONHASHSEED"] = "4242" if seed != "4242" else "77"
        self.path = destination
        self.started = time.perf_counter()
        self.proc = subprocess.Popen(
            mkdocs_build_command(destination),
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            encoding="utf-8",
            env=env,
        )
        if then is not None:
            self.waiter = threading.Thread(target=self._collect, args=(then,), daemon=True)
            self.waiter.start()

    def _collect(self, then: Callable[[], None] | None = None) -> None:
        assert self.proc is not None
        assert self.path is not None
        log, _ = self.proc.communicate(timeout=1800)
        self.done = BuiltSite(self.path, log, time.perf_counter() - self.started)
        if then is not None and self.proc.returncode == 0 and not self.stopped:
            then()

    def stop(self) -> None:
        self.stopped = True
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            if self.waiter is None:
                self.proc.communicate()

    def wait(self) -> BuiltSite:
        assert self.proc is not None
        if self.waiter is not None:
            self.waiter.join()
        elif self.done is None:
            self._collect()
        assert self.done is not None
        if self.proc.returncode != 0:
            lines = self.done.log.splitlines()
            problems = [ln for ln in lines if "WARNING" in ln or "ERROR" in ln]
            pytest.fail(
                f"{self.name} `mkdocs build --strict` failed (exit {self.proc.returncode}); "
                "its warnings and errors:\n" + "\n".join((problems or lines)[-40:]),
                pytrace=False,
            )
        return self.done


FIRST = BackgroundBuild("the")
SECOND = BackgroundBuild("the second", other_hash_seed=True)
WANTS_SECOND_BUILD: list[bool] = []


class BackgroundPrint:
    """`make pdf`'s printing (the book, the handouts, the sheets, and the decks when their
    tests run too) of a copy of the built site, started in the background as soon as the site
    is built, so that its minutes of Chromium overlap with the browser tests; on a copy,
    because printing writes the book's page into the site it prints while it runs."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None
        self.out: Path | None = None
        self.decks = False
        self.log: str | None = None
        self.stopped = False

    def stop(self) -> None:
        self.stopped = True
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()

    def start(self, site: Path, work: Path, *, decks: bool) -> None:
        if self.stopped:
            return
        copy = work / "site"
        shutil.copytree(site, copy)
        self.out = work / "pdf"
        self.out.mkdir()
        self.decks = decks
        command = [sys.executable, "-m", "rodrigues_site.print_pdf", str(copy)]
        command += ["-o", str(self.out / "rodrigues.pdf"), "--handouts", str(self.out)]
        self.proc = subprocess.Popen(
            [*command] if decks else [*command, "--no-decks"],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            encoding="utf-8",
        )

    def wait(self) -> list[Path]:
        """The PDFs written, the book first; fails the test with the printer's output."""
        assert self.proc is not None
        if self.log is None:
            self.log, _ = self.proc.communicate(timeout=3600)
        if self.proc.returncode != 0:
            pytest.fail(f"rodrigues_site.print_pdf failed:\n{self.log[-4000:]}", pytrace=False)
        lines = self.log.splitlines()
        return [Path(line.split()[1]) for line in lines if line.startswith("wrote ")]

    @staticmethod
    def is_deck(path: Path) -> bool:
        return path.parent.name == print_pdf.DECKS


PRINT = BackgroundPrint()
WANTS_PRINT: list[bool] = []
WANTS_DECKS: list[bool] = []


@pytest.fixture(scope="session")
def printed_paths(site_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """The PDFs `make pdf` prints but the decks', the book first (see `BackgroundPrint`)."""
    if PRINT.proc is None:  # not started at the build (a prebuilt site, or chosen alone)
        PRINT.start(site_dir, tmp_path_factory.mktemp("print"), decks=False)
    return [path for path in PRINT.wait() if not PRINT.is_deck(path)]


@pytest.fixture(scope="session")
def deck_pdfs(
    site_dir: Path, browser: Any, tmp_path_factory: pytest.TempPathFactory
) -> dict[str, Path]:
    """Each deck's PDF: the one the site publishes if it was built with them (``make pdf``),
    else the background print's, else (the decks' tests chosen without the book's) printed
    here, one deck after the other in the session's Chromium."""
    found = found_in(site_dir)
    if all(path.is_file() for path in found.values()):
        return found
    if PRINT.proc is not None and PRINT.decks:
        assert PRINT.out is not None
        PRINT.wait()
        return found_in(PRINT.out)
    out = tmp_path_factory.mktemp("decks")
    printer = print_pdf.Printer(site_dir, browser)
    try:
        for document in print_pdf.decks(site_dir):
            printer.print_deck(document.page, out / document.pdf)
    finally:
        printer.close()
    return found_in(out)


def found_in(folder: Path) -> dict[str, Path]:
    """Each deck's PDF under ``folder``, laid out as in the site."""
    return {deck: folder / deck.replace(".html", ".pdf") for deck in deck_pages()}


@pytest.fixture(scope="session")
def second_build(built_site: BuiltSite) -> BuiltSite:
    if not built_site.log:
        pytest.skip("RODRIGUES_SITE_DIR gives a prebuilt site: nothing to rebuild against")
    if SECOND.proc is None:  # not started early (the test was selected on its own)
        SECOND.start(built_site.path.parent / "second-site")
    return SECOND.wait()


@pytest.fixture(scope="session")
def site_dir(built_site: BuiltSite) -> Path:
    return built_site.path


# ---------------------------------------------------------------------------------------
# Static view of the built HTML


@dataclass(eq=False)
class Element:
    tag: str
    attrs: dict[str, str]
    parent: Element | None
    line: int
    children: list[Element | str] = field(default_factory=list)

    def classes(self) -> set[str]:
        return set(self.attrs.get("class", "").split())

    def text(self) -> str:
        return "".join(c if isinstance(c, str) else c.text() for c in self.children)

    def iter(self) -> Iterator[Element]:
        yield self
        for child in self.children:
            if isinstance(child, Element):
                yield from child.iter()

    def ancestors(self) -> Iterator[Element]:
        node = self.parent
        while node is not None:
            yield node
            node = node.parent

    def find_all(self, tag: str | None = None, cls: str | None = None) -> list[Element]:
        return [
            e
            for e in self.iter()
            if (tag is None or e.tag == tag) and (cls is None or cls in e.classes())
        ]


VOID = {
    "area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
    "track", "wbr",
}  # fmt: skip


class TreeBuilder(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.root = Element("#document", {}, None, 0)
        self.current = self.root

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        element = Element(tag, {k: v or "" for k, v in attrs}, self.current, self.getpos()[0])
        self.current.children.append(element)
        if tag not in VOID:
            self.current = element

    def handle_startendtag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        element = Element(tag, {k: v or "" for k, v in attrs}, self.current, self.getpos()[0])
        self.current.children.append(element)

    def handle_endtag(self, tag: str) -> None:
        node: Element | None = self.current
        while node is not None and node.tag != tag:
            node = node.parent
        if node is not None and node.parent is not None:
            self.current = node.parent

    def handle_data(self, data: str) -> None:
        self.current.children.append(data)


@dataclass
class HtmlPage:
    name: str
    path: Path
    root: Element

    @functools.cached_property
    def ids(self) -> dict[str, Element]:
        found: dict[str, Element] = {}
        for e in self.root.iter():
            for key in ("id", "name") if e.tag == "a" else ("id",):
                if key in e.attrs:
                    found.setdefault(e.attrs[key], e)
        return found

    @functools.cached_property
    def duplicate_ids(self) -> list[str]:
        seen: dict[str, int] = {}
        for e in self.root.iter():
            if "id" in e.attrs:
                seen[e.attrs["id"]] = seen.get(e.attrs["id"], 0) + 1
        return sorted(k for k, n in seen.items() if n > 1)

    @functools.cached_property
    def article(self) -> Element:
        found = [e for e in self.root.iter() if e.tag == "article"]
        return found[0] if found else self.root


def parse_html(path: Path, name: str) -> HtmlPage:
    builder = TreeBuilder()
    builder.feed(path.read_text(encoding="utf-8"))
    builder.close()
    return HtmlPage(name, path, builder.root)


class Site:
    """The built site's HTML pages, parsed on first use."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._pages: dict[str, HtmlPage] = {}

    def names(self) -> list[str]:
        return sorted(p.relative_to(self.path).as_posix() for p in self.path.rglob("*.html"))

    def page(self, name: str) -> HtmlPage:
        if name not in self._pages:
            file = self.path / name
            if not file.is_file():
                pytest.fail(f"{name} was not built (no {file})", pytrace=False)
            self._pages[name] = parse_html(file, name)
        return self._pages[name]

    def resolve(self, source: str, url: str) -> tuple[str | None, str]:
        """(built file the URL points at, relative to the site, or None if external; fragment)."""
        parts = urllib.parse.urlsplit(url)
        if parts.scheme or parts.netloc:
            origin = f"{parts.scheme}://{parts.netloc}/" if parts.scheme else ""
            if origin and SITE_URL and SITE_URL.startswith(origin):
                # An absolute link to our own site_url (canonical links): map it back.
                rel = posixpath_normalize(parts.path.lstrip("/"))
                return rel or "index.html", urllib.parse.unquote(parts.fragment)
            return None, ""
        path = urllib.parse.unquote(parts.path)
        if not path:
            target = source
        elif path.startswith("/"):
            target = posixpath_normalize(path.lstrip("/"))
        else:
            base = source.rsplit("/", 1)[0] + "/" if "/" in source else ""
            target = posixpath_normalize(base + path)
        if target == "" or target.endswith("/"):
            target += "index.html"
        return target, urllib.parse.unquote(parts.fragment)


def posixpath_normalize(path: str) -> str:
    parts: list[str] = []
    for piece in path.split("/"):
        if piece in ("", "."):
            continue
        if piece == "..":
            if parts:
                parts.pop()
            continue
        parts.append(piece)
    trailing = "/" if path.endswith("/") and parts else ""
    return "/".join(parts) + trailing


@pytest.fixture(scope="session")
def site(site_dir: Path) -> Site:
    return Site(site_dir)


# ---------------------------------------------------------------------------------------
# Serving over http


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    origin = ""

    def log_message(self, format: str, *args: Any) -> None:
        pass

    def do_GET(self) -> None:
        if self.origin and self.path.split("?")[0] == "/sitemap.xml":
            body = served_sitemap(Path(self.directory), self.origin)
            self.send_response(200)
            self.send_header("Content-Type", "application/xml")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            return
        super().do_GET()


def served_sitemap(site_dir: Path, origin: str) -> bytes:
    """``sitemap.xml`` as a build with ``site_url`` = ``origin`` would write it (its ``<loc>``s)."""
    body = (site_dir / "sitemap.xml").read_bytes()
    if SITE_URL:
        return body.replace(SITE_URL.encode(), origin.encode())
    pages = [p.relative_to(site_dir).as_posix() for p in sorted(site_dir.rglob("*.html"))]
    locs = [origin] + [origin + page for page in pages if page != NOT_FOUND]
    entries = "".join(f"<url><loc>{loc}</loc></url>" for loc in locs)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>'
        f'<urlset xmlns="http://www.sitemaps.org/schemas/sitemap/0.9">{entries}</urlset>'
    ).encode()


@dataclass
class Server:
    origin: str  # http://127.0.0.1:PORT/
    port: int
    rewrites_sitemap: bool
    site_dir: Path

    def url(self, page: str) -> str:
        return self.origin + page

    def file_url(self, page: str) -> str:
        return (self.site_dir / page).as_uri()


def port_is_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        try:
            probe.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


@pytest.fixture(scope="session")
def server(site_dir: Path) -> Iterator[Server]:
    port = PREFERRED_PORT if port_is_free(PREFERRED_PORT) else 0
    handler = functools.partial(QuietHandler, directory=str(site_dir))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    httpd.daemon_threads = True
    port = httpd.server_address[1]
    origin = f"http://127.0.0.1:{port}/"
    rewrites = origin != SITE_URL
    QuietHandler.origin = origin if rewrites else ""
    thread = threading.Thread(target=httpd.serve_forever, name="site-server", daemon=True)
    thread.start()
    try:
        yield Server(origin, port, rewrites, site_dir)
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=5)


# ---------------------------------------------------------------------------------------
# The browser


@pytest.fixture(scope="session")
def playwright_instance() -> Iterator[Any]:
    if chromium_executable() is None:
        pytest.fail(f"no Chromium at {CHROMIUM}: run `make browser`", pytrace=False)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        yield pw


class PatientBrowser:
    """A Playwright browser whose contexts wait as long as :data:`helpers.PATIENCE` allows.

    Playwright's own default (30 s a wait) is a clock, and a busy machine outlasts it: every
    context made here waits on its conditions (a load event, a selector, a function) with
    the one ceiling against a hang instead.
    """

    def __init__(self, browser: Any) -> None:
        self._browser = browser

    def new_context(self, **options: Any) -> Any:
        context = self._browser.new_context(**options)
        context.set_default_timeout(PATIENCE * 1000)
        context.set_default_navigation_timeout(PATIENCE * 1000)
        return context

    def __getattr__(self, name: str) -> Any:
        return getattr(self._browser, name)


@pytest.fixture(scope="session")
def browser(playwright_instance: Any) -> Iterator[Any]:
    executable = chromium_executable()
    instance = playwright_instance.chromium.launch(
        executable_path=executable, args=list(HEADLESS_FLAGS), timeout=PATIENCE * 1000
    )
    try:
        yield PatientBrowser(instance)
    finally:
        instance.close()


LOOPBACK_HOSTS = {"127.0.0.1", "localhost", "::1", "[::1]"}
LOCAL_SCHEMES = {"file", "data", "blob", "about"}


def is_local(url: str) -> bool:
    parts = urllib.parse.urlsplit(url)
    if parts.scheme in LOCAL_SCHEMES:
        return True
    return parts.scheme in ("http", "https", "ws", "wss") and parts.hostname in LOOPBACK_HOSTS


# What the rendered page shows: run in the page after load. Text is collected per block
# (outside code, KaTeX output, scripts), so `$x$` split by markup still shows as one string.
INSPECT_JS = r"""
async () => {
  const out = {};
  out.scheme = document.body.getAttribute("data-md-color-scheme");
  const images = [...document.querySelectorAll("img")];
  for (const img of images) { img.loading = "eager"; }
  await Promise.all(images.map((img) => img.complete ? null : new Promise((done) => {
    img.addEventListener("load", done, { once: true });
    img.addEventListener("error", done, { once: true });
  })));
  out.images = images.map((img) => ({
    src: img.getAttribute("src"), url: img.currentSrc || img.src, alt: img.getAttribute("alt"),
    width: img.naturalWidth, height: img.naturalHeight, complete: img.complete,
    figure: img.closest("figure") ? (img.closest("figure").id || "(figure without id)") : null,
  }));
  out.objects = [...document.querySelectorAll("article object, article embed, article iframe")].map((o) => ({
    tag: o.tagName.toLowerCase(), url: o.data || o.src || "",
    width: o.getBoundingClientRect().width,
  }));
  await document.fonts.ready;
  out.fonts = [...document.fonts].map((f) => ({ family: f.family, status: f.status }));
  const skip = "script, style, noscript, template, pre, code, kbd, samp, textarea, " +
               ".katex, .katex-error, .md-search, [data-md-component=search]";
  const blocks = new Map();
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    const parent = node.parentElement;
    if (!parent || parent.closest(skip)) continue;
    const block = parent.closest("p, li, td, th, h1, h2, h3, h4, h5, h6, dt, dd, figcaption, " +
                                 "summary, blockquote, div, section, article, nav, header") ||
                  document.body;
    blocks.set(block, (blocks.get(block) || "") + node.data);
  }
  const patterns = [
    [/\$\$/, "TeX"], [/\$[^\s$][^$]*\$/, "TeX"], [/\\[()\[\]]/, "TeX"],
    [/\\[A-Za-z]{2,}/, "TeX"], [/\\[{}_^]/, "TeX"],
    [/:(?:func|mod|class|meth|attr|exc|obj|data|ref|doc|math|term):(?=`|\s|$)/, "reST role"],
  ];
  out.tex = [];
  for (const [block, text] of blocks) {
    for (const [pattern, kind] of patterns) {
      const m = pattern.exec(text);
      if (m) {
        const start = Math.max(0, m.index - 40);
        out.tex.push({
          kind: kind,
          where: block.tagName.toLowerCase() + (block.id ? "#" + block.id : ""),
          text: text.slice(start, m.index + m[0].length + 40).replace(/\s+/g, " "),
        });
        break;
      }
    }
  }
  out.katex = document.querySelectorAll(".katex").length;
  out.katexErrors = [...document.querySelectorAll(".katex-error")].map(
    (e) => (e.getAttribute("title") || "") + " " + e.textContent.slice(0, 80));
  out.arithmatex = [...document.querySelectorAll(".arithmatex")].map(
    (e) => e.textContent.slice(0, 80));
  const katexNode = document.querySelector(".katex");
  out.katexFont = katexNode ? getComputedStyle(katexNode).fontFamily : null;
  out.overflow = document.documentElement.scrollWidth - document.documentElement.clientWidth;
  out.title = document.title;
  return out;
}
"""


#: At 1280 px (wide, with a pointer that hovers) the tools over a display's top left (code
#: links, #, TeX): how many the page has, and the id of each display whose formula they cover.
EQUATION_TOOLS_JS = """() => {
  const shown = [...document.querySelectorAll('.equation:not(.equation-restated)')];
  const covered = shown.flatMap((eq) => {
    const tools = eq.querySelector('.equation-tools');
    if (!tools || getComputedStyle(tools).position !== 'absolute') return [];
    const t = tools.getBoundingClientRect();
    return [...eq.querySelectorAll('.katex-html .katex-base')].filter((base) => {
      const b = base.getBoundingClientRect();
      return b.width > 0 && b.left < t.right && t.left < b.right
          && b.top < t.bottom && t.top < b.bottom;
    }).map(() => eq.id);
  });
  return { count: document.querySelectorAll('.equation-tools').length, covered };
}"""


#: axe rules whose result depends on the colours, rerun in the dark palette.
PALETTE_RULES = ("color-contrast", "link-in-text-block")
#: Parts of the page that are Material's own (theme) markup, by CSS selector.
THEME_REGIONS = [
    ".md-header", ".md-search", ".md-sidebar", ".md-nav", ".md-footer", ".md-top",
    ".md-typeset__scrollwrap", ".md-code__nav", ".highlight", ".md-typeset a",
]  # fmt: skip
#: Empties the elements a selector finds (their own box stays, with no content).
EMPTY_JS = """
(selector) => { for (const e of document.querySelectorAll(selector)) e.replaceChildren(); }
"""
REGIONS_JS = """
({ targets, regions }) => targets.map((target) => {
  let element = null;
  try { element = document.querySelector(target); } catch (err) { element = null; }
  return element ? regions.filter((r) => element.closest(r) !== null) : [];
})
"""


@dataclass
class Visit:
    page: str
    transport: str
    scheme: str
    url: str
    requests: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    dom: dict[str, Any] = field(default_factory=dict)
    #: ``EQUATION_TOOLS_JS``'s answer (at 1280 px; light visits only).
    equation_tools: dict[str, Any] = field(default_factory=dict)
    axe: list[dict[str, Any]] | None = None
    screenshot: Path | None = None
    status: int | None = None
    seconds: float = 0.0

    @property
    def label(self) -> str:
        return f"{self.page} over {self.transport} in the {self.scheme} palette"

    def external_requests(self) -> list[str]:
        """Requests that would leave the machine (anything but loopback, file:, data:, blob:)."""
        return [url for url in self.requests if not is_local(url)]


class Visitor:
    """Loads each (page, transport, scheme) once and keeps what it saw."""

    def __init__(self, browser: Any, server: Server, site_dir: Path, shots: Path | None) -> None:
        self.browser = browser
        self.server = server
        self.site_dir = site_dir
        self.shots = shots
        self.cache: dict[tuple[str, str, str], Visit] = {}
        self.contexts: dict[str, Any] = {}

    def context(self, scheme: str) -> Any:
        if scheme not in self.contexts:
            self.contexts[scheme] = self.browser.new_context(
                color_scheme="dark" if scheme == "dark" else "light",
                viewport={"width": 1280, "height": 900},
            )
        return self.contexts[scheme]

    def url(self, page: str, transport: str) -> str:
        if transport == "http":
            return self.server.url(page)
        return (self.site_dir / page).as_uri()

    def in_palette(self, page: str, scheme: str) -> Visit:
        """The page's visit in the palette (over the transport it is visited in with it)."""
        (transport,) = [t for t, s in visited_as(page) if s == scheme]
        return self.get(page, transport, scheme)

    def get(self, page: str, transport: str, scheme: str) -> Visit:
        key = (page, transport, scheme)
        if key not in self.cache:
            self.cache[key] = self._visit(*key)
        return self.cache[key]

    def _visit(self, page: str, transport: str, scheme: str) -> Visit:
        visit = Visit(page, transport, scheme, self.url(page, transport))
        tab = self.context(scheme).new_page()
        tab.on("request", lambda r: visit.requests.append(r.url))
        tab.on(
            "requestfailed",
            lambda r: visit.failed.append(f"{r.url} ({r.failure})"),
        )
        tab.on(
            "response",
            lambda r: (
                visit.failed.append(f"{r.url} (HTTP {r.status})") if r.status >= 400 else None
            ),
        )
        tab.on(
            "console",
            lambda m: (
                visit.console_errors.append(f"{m.text} [{m.location.get('url', '')}]")
                if m.type == "error"
                else None
            ),
        )
        tab.on("pageerror", lambda e: visit.page_errors.append(str(e)))
        start = time.perf_counter()
        try:
            response = tab.goto(visit.url, wait_until="load")
            visit.status = response.status if response is not None else None
            visit.dom = tab.evaluate(INSPECT_JS)
            if scheme == "light":  # where things are does not depend on the palette
                visit.equation_tools = tab.evaluate(EQUATION_TOOLS_JS)
            if self.shots is not None:
                name = f"{page.replace('/', '_')[: -len('.html')]}-{scheme}.png"
                visit.screenshot = self.shots / name
                tab.screenshot(path=str(visit.screenshot), full_page=True)
            visit.axe = self._audit(tab, scheme)
        finally:
            visit.seconds = time.perf_counter() - start
            tab.close()
        return visit

    @staticmethod
    def _audit(tab: Any, scheme: str) -> list[dict[str, Any]]:
        """axe-core violations, each node tagged with the theme regions that contain it.

        KaTeX's HTML layer is left out: it is aria-hidden (screen readers get KaTeX's MathML)
        and its colours are the body text's. It is emptied, not only excluded, because axe
        walks every node of the page even when a rule's results are excluded, and those
        spans are two thirds of a chapter's elements (half the audit's time). In the dark
        palette only the palette-dependent rules run: every other rule sees the same DOM as
        in the light one, and the MathML, visually hidden, has no colours to check, so it is
        emptied too. The audit runs last on the tab: it leaves the page without its math.
        """
        from axe_playwright_python.sync_playwright import Axe

        options: dict[str, Any] = {"resultTypes": ["violations"]}
        if scheme == "dark":
            options["runOnly"] = {"type": "rule", "values": list(PALETTE_RULES)}
        emptied = ".katex-html, .katex-mathml" if scheme == "dark" else ".katex-html"
        tab.evaluate(EMPTY_JS, emptied)
        results = Axe().run(tab, context={"exclude": [[".katex-html"]]}, options=options)
        violations: list[dict[str, Any]] = list(results.response.get("violations", []))
        for violation in violations:
            targets = [node.get("target", [""])[-1] for node in violation["nodes"]]
            regions = tab.evaluate(REGIONS_JS, {"targets": targets, "regions": THEME_REGIONS})
            for node, inside in zip(violation["nodes"], regions, strict=True):
                node["regions"] = inside
        return violations

    def close(self) -> None:
        for context in self.contexts.values():
            context.close()


@pytest.fixture(scope="session")
def screenshots() -> Path | None:
    given = os.environ.get("RODRIGUES_SCREENSHOTS")
    if not given:
        return None
    path = Path(given)
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="session")
def visits(
    browser: Any, server: Server, site_dir: Path, screenshots: Path | None
) -> Iterator[Visitor]:
    visitor = Visitor(browser, server, site_dir, screenshots)
    try:
        yield visitor
    finally:
        visitor.close()
        if visitor.cache:
            total = sum(v.seconds for v in visitor.cache.values())
            slowest = sorted(visitor.cache.values(), key=lambda v: -v.seconds)[:5]
            sys.stderr.write(
                "\n[site tests] slowest visits: "
                + ", ".join(
                    f"{v.page} {v.transport} {v.scheme} {v.seconds:.1f} s" for v in slowest
                )
            )
            sys.stderr.write(
                f"\n[site tests] {len(visitor.cache)} page visits in {total:.1f} s; "
                + (
                    f"screenshots in {screenshots}"
                    if screenshots
                    else "set RODRIGUES_SCREENSHOTS=DIR for screenshots"
                )
                + "\n"
            )
