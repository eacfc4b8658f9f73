"""Rehearsal of a release of the versioned site: two versions deployed with mike, served, clicked.

What the release workflow does on a tag, done here on this machine, in a throwaway git
repository in pytest's temporary directory:

1. the project's files (what ``git ls-files`` reports, tracked or new, not ignored) are
   copied into a new repository and committed as release 0.1.0;
2. ``mike deploy --update-aliases 0.1.0 latest`` builds the site with the real
   ``mkdocs.yml`` into the branch gh-pages, and ``mike set-default latest`` makes the root
   redirect to ``latest``;
3. a second commit (release 0.2.0, with a visible change on the home page) is deployed
   the same way, which moves ``latest`` to 0.2.0 and leaves 0.1.0 frozen;
4. the gh-pages tree is checked out and served over HTTP on 127.0.0.1;
5. headless Chromium checks that the version selector lists both versions, that choosing
   one shows that version's text, and that an equation link into the older version
   (``/0.1.0/rodrigues-formula.html#eq-rodrigues``) lands on the equation.

No request may leave the loopback interface, and no page may log a console error.
"""

from __future__ import annotations

import functools
import http.server
import json
import logging
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple
from urllib.parse import urlsplit

import pytest

from helpers import BIN, PATIENCE, chromium_executable
from rodrigues_site.chromium_flags import HEADLESS_FLAGS

pytestmark = [pytest.mark.slow, pytest.mark.browser]

log = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
OLD, NEW = "0.1.0", "0.2.0"
#: The equation a citation points at, and the page that holds it (see docs/cite.md).
EQUATION_PAGE, EQUATION_ID = "rodrigues-formula.html", "eq-rodrigues"
#: Every wait in the browser is on a condition; this only turns a hang into a failure.
WAIT_MS = PATIENCE * 1000


def marker(version: str) -> str:
    """A sentence that only the home page of `version` carries."""
    return f"Rehearsal build of release {version}."


def git_env() -> dict[str, str]:
    """Git isolated from the user's configuration, with a fixed identity."""
    env = os.environ.copy()
    env.update(
        GIT_CONFIG_NOSYSTEM="1",
        GIT_CONFIG_GLOBAL=os.devnull,
        GIT_AUTHOR_NAME="Rehearsal",
        GIT_AUTHOR_EMAIL="rehearsal@localhost",
        GIT_COMMITTER_NAME="Rehearsal",
        GIT_COMMITTER_EMAIL="rehearsal@localhost",
    )
    return env


def run(args: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    proc = subprocess.run(
        args,
        cwd=cwd,
        env=env if env is not None else git_env(),
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=False,
    )
    if proc.returncode != 0:
        output = (proc.stdout + proc.stderr).strip()
        pytest.fail(f"`{' '.join(args)}` failed (exit {proc.returncode}):\n{output}")
    return proc.stdout


def project_files() -> list[str]:
    """The files a commit of the work tree would hold: tracked or new, never ignored."""
    if not (ROOT / ".git").exists():
        pytest.fail(f"{ROOT} is not a git checkout: the rehearsal copies the project's files")
    out = run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], ROOT)
    return sorted({f for f in out.split("\0") if f and (ROOT / f).is_file()})


def copy_project(dest: Path) -> None:
    for name in project_files():
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, target)
    # The math hook runs KaTeX from node_modules (installed by `make env`, never committed).
    modules = ROOT / "node_modules"
    if not (modules / "katex").is_dir():
        pytest.fail("node_modules/katex is missing: run `make env` (npm ci)")
    (dest / "node_modules").symlink_to(modules, target_is_directory=True)


def set_release(repo: Path, version: str) -> None:
    """What a release commit changes: the version, and (here) a line on the home page."""
    (repo / "src" / "rodrigues" / "_version.py").write_text(
        f'"""The one source of the package version."""\n\n__version__ = "{version}"\n',
        encoding="utf-8",
    )
    index = repo / "docs" / "index.md"
    text = index.read_text(encoding="utf-8")
    text = re.sub(r"\n\nRehearsal build of release [0-9.]+\.\n$", "\n", text)
    index.write_text(text.rstrip("\n") + f"\n\n{marker(version)}\n", encoding="utf-8")
    run(["git", "add", "--all"], repo)
    run(["git", "commit", "--quiet", "--message", f"Release {version}"], repo)


def mike(repo: Path, *args: str) -> float:
    """Run mike in the repository as the release workflow does; return the seconds taken."""
    env = git_env()
    env["PATH"] = os.pathsep.join([str(BIN), env.get("PATH", "")])
    env["RODRIGUES_VERSION_PROVIDER"] = "mike"
    env["NO_MKDOCS_2_WARNING"] = "1"
    start = time.perf_counter()
    run([str(BIN / "mike"), *args], repo, env)
    return time.perf_counter() - start


class Handler(http.server.SimpleHTTPRequestHandler):
    """Static files, quietly; every request's path and status is kept."""

    requests: list[tuple[str, int]]

    def log_request(self, code: int | str = "-", size: int | str = "-") -> None:
        self.requests.append((self.path, int(code) if str(code).isdigit() else 0))

    def log_message(self, format: str, *args: Any) -> None:
        return


class Deployed(NamedTuple):
    served: Path  # the gh-pages tree, checked out
    old_tree: tuple[str, str]  # git tree of OLD/ after its own deploy, and after NEW's
    seconds: tuple[float, float]  # each deploy's


def deploy_two_releases(base: Path) -> Deployed:
    """Two releases deployed with mike under ``base``; the gh-pages tree checked out on its own."""
    repo = base / "repo"
    repo.mkdir()
    copy_project(repo)
    run(["git", "init", "--quiet", "--initial-branch", "main"], repo)
    set_release(repo, OLD)
    first = mike(repo, "deploy", "--update-aliases", OLD, "latest")
    mike(repo, "set-default", "latest")
    old_before = run(["git", "rev-parse", f"gh-pages:{OLD}"], repo).strip()
    set_release(repo, NEW)
    second = mike(repo, "deploy", "--update-aliases", NEW, "latest")
    old_after = run(["git", "rev-parse", f"gh-pages:{OLD}"], repo).strip()
    served = base / "gh-pages"
    run(["git", "worktree", "add", "--quiet", "--detach", str(served), "gh-pages"], repo)
    return Deployed(served, (old_before, old_after), (first, second))


#: The deploys started when collection ends (see `start_early`), if they were.
DEPLOYING: list[Future[Deployed]] = []


def start_early(config: pytest.Config) -> None:
    """Called by tests/build/conftest.py when collection ends: the deploys, two builds of the
    site, start on a thread of their own and run beside the tests before these."""
    base = Path(tempfile.mkdtemp(prefix="rodrigues-rehearsal-"))
    worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="deploys")
    DEPLOYING.append(worker.submit(deploy_two_releases, base))
    worker.shutdown(wait=False)
    config.add_cleanup(functools.partial(shutil.rmtree, base, ignore_errors=True))


@pytest.fixture(scope="module")
def deployed(tmp_path_factory: pytest.TempPathFactory) -> Deployed:
    """Two releases deployed with mike: the deploys started early, else now."""
    if DEPLOYING:
        done = DEPLOYING.pop().result(timeout=PATIENCE)
    else:
        done = deploy_two_releases(tmp_path_factory.mktemp("rehearsal"))
    log.info("mike deploy: %s in %.1f s, %s in %.1f s", OLD, done.seconds[0], NEW, done.seconds[1])
    return done


@pytest.fixture(scope="module")
def gh_pages(deployed: Deployed) -> Path:
    return deployed.served


@pytest.fixture(scope="module")
def server(gh_pages: Path) -> Iterator[tuple[str, list[tuple[str, int]]]]:
    """The gh-pages tree over HTTP on 127.0.0.1: its base URL and the requests it served."""
    requests: list[tuple[str, int]] = []
    handler = type("RecordingHandler", (Handler,), {"requests": requests})
    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(handler, directory=str(gh_pages))
    )
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/", requests
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join()


def test_older_release_is_frozen(deployed: Deployed) -> None:
    before, after = deployed.old_tree
    assert before == after, f"deploying {NEW} changed the files of {OLD}"


def test_gh_pages_holds_both_versions(gh_pages: Path) -> None:
    versions = json.loads((gh_pages / "versions.json").read_text(encoding="utf-8"))
    assert [(v["version"], v["aliases"]) for v in versions] == [(NEW, ["latest"]), (OLD, [])]
    # latest is an alias of the newest release, not a third copy.
    latest = gh_pages / "latest"
    assert latest.is_symlink()
    assert latest.resolve() == (gh_pages / NEW).resolve()
    # Each version is a whole site of its own, frozen with its own text.
    for version, other in [(OLD, NEW), (NEW, OLD)]:
        home = (gh_pages / version / "index.html").read_text(encoding="utf-8")
        assert marker(version) in home
        assert marker(other) not in home
        assert (gh_pages / version / EQUATION_PAGE).is_file()
        assert (gh_pages / version / "sitemap.xml").is_file()
    # The root sends readers to latest.
    root = (gh_pages / "index.html").read_text(encoding="utf-8")
    assert re.search(r'window\.location\.replace\(\s*"latest/"', root), root
    assert (gh_pages / ".nojekyll").is_file()


class Chromium:
    """Headless Chromium driven by Playwright on a thread of its own.

    Playwright's sync API allows one instance per thread, and the site tests keep theirs
    open for the whole session; this one lives on its worker thread, and every use of it
    is a function sent there with `run`.
    """

    def __init__(self) -> None:
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rehearsal")
        self.browser = self.worker.submit(self._start).result()

    def _start(self) -> Any:
        from playwright.sync_api import sync_playwright

        executable = chromium_executable()
        if executable is None:
            pytest.fail("Chromium is not at /usr/bin/chromium nor on PATH: run `make browser`")
        self.manager = sync_playwright()
        playwright = self.manager.__enter__()
        return playwright.chromium.launch(executable_path=executable, args=list(HEADLESS_FLAGS))

    def run(self, check: Callable[[Any], None]) -> None:
        """Run `check(page)` on a fresh page; fail on any problem the page showed: a
        console error, a page error, or a request that is not to the loopback server."""
        self.worker.submit(self._run, check).result()

    def _run(self, check: Callable[[Any], None]) -> None:
        context = self.browser.new_context(viewport={"width": 1280, "height": 800})
        context.set_default_timeout(WAIT_MS)
        context.set_default_navigation_timeout(WAIT_MS)
        tab = context.new_page()
        problems: list[str] = []

        def on_request(request: Any) -> None:
            parts = urlsplit(request.url)
            if parts.scheme not in {"data", "blob"} and (
                parts.scheme != "http" or parts.hostname != "127.0.0.1"
            ):
                problems.append(f"request leaves the loopback server: {request.url}")

        def on_console(message: Any) -> None:
            if message.type == "error":
                problems.append(f"console error: {message.text} at {message.location}")

        tab.on("request", on_request)
        tab.on("console", on_console)
        tab.on("pageerror", lambda error: problems.append(f"page error: {error}"))
        try:
            check(tab)
        finally:
            context.close()
        assert not problems, problems

    def close(self) -> None:
        def stop() -> None:
            self.browser.close()
            self.manager.__exit__(None, None, None)

        self.worker.submit(stop).result()
        self.worker.shutdown()


@pytest.fixture(scope="module")
def chromium() -> Iterator[Chromium]:
    instance = Chromium()
    try:
        yield instance
    finally:
        instance.close()


def selector_state(tab: Any) -> dict[str, Any]:
    """What Material's version selector shows: the current version and the listed ones
    (each as its title, without the alias that follows it)."""
    tab.wait_for_selector(".md-version__current", state="attached", timeout=WAIT_MS)
    title = "el => el.firstChild.textContent.trim()"
    links = tab.locator(".md-version__list .md-version__link")
    return {
        "current": tab.locator(".md-version__current").first.evaluate(title),
        "titles": [link.evaluate(title) for link in links.all()],
        "aliases": tab.locator(".md-version__list .md-version__alias").all_inner_texts(),
    }


def choose_version(tab: Any, version: str) -> None:
    """Open the selector (it opens while the pointer is over it) and click a version."""
    tab.locator(".md-version").first.hover()
    link = tab.locator(".md-version__list .md-version__link", has_text=version).first
    link.wait_for(state="visible", timeout=WAIT_MS)
    link.click()


def no_failed_requests(requests: list[tuple[str, int]]) -> None:
    failed = [(path, code) for path, code in requests if code >= 400]
    assert not failed, f"the server answered these with an error: {failed}"


def test_version_selector_lists_both_and_switches(
    server: tuple[str, list[tuple[str, int]]], chromium: Chromium
) -> None:
    base, requests = server

    def check(tab: Any) -> None:
        # The root redirects to latest, which is the newest release.
        tab.goto(base, wait_until="load")
        tab.wait_for_url(f"{base}latest/**", timeout=WAIT_MS)
        assert marker(NEW) in tab.inner_text("article")
        state = selector_state(tab)
        assert state["current"] == NEW
        assert state["titles"] == [NEW, OLD]
        assert state["aliases"] == ["latest"]
        assert tab.locator(".md-version__current .md-version__alias").inner_text() == "latest"
        # Choosing the older version shows the older text, under the older address.
        choose_version(tab, OLD)
        tab.wait_for_url(f"{base}{OLD}/**", timeout=WAIT_MS)
        tab.wait_for_load_state("load")
        article = tab.inner_text("article")
        assert marker(OLD) in article
        assert marker(NEW) not in article
        assert selector_state(tab)["current"] == OLD
        # And back to the newest, by its number.
        choose_version(tab, NEW)
        tab.wait_for_url(f"{base}{NEW}/**", timeout=WAIT_MS)
        tab.wait_for_load_state("load")
        assert marker(NEW) in tab.inner_text("article")
        assert selector_state(tab)["current"] == NEW

    chromium.run(check)
    no_failed_requests(requests)


def test_equation_link_into_older_version_resolves(
    server: tuple[str, list[tuple[str, int]]], chromium: Chromium
) -> None:
    base, requests = server

    def check(tab: Any) -> None:
        response = tab.goto(f"{base}{OLD}/{EQUATION_PAGE}#{EQUATION_ID}", wait_until="load")
        assert response is not None
        assert response.status == 200
        equation = tab.locator(f"#{EQUATION_ID}")
        assert equation.count() == 1, f"no element #{EQUATION_ID} in {OLD}/{EQUATION_PAGE}"
        # The browser scrolled to the equation: the page moved, and it is in the window.
        tab.wait_for_function(
            """id => {
                const box = document.getElementById(id).getBoundingClientRect();
                return window.scrollY > 0 && box.top >= 0 && box.top < window.innerHeight;
            }""",
            arg=EQUATION_ID,
            timeout=WAIT_MS,
        )
        # A numbered equation (n.k) of this chapter n, in the version that was cited.
        number = equation.get_attribute("data-number") or ""
        assert re.fullmatch(r"\d+\.\d+", number), f"#{EQUATION_ID} has no number: {number!r}"
        chapter = re.search(r"\d+", tab.inner_text("h1 .chapter-number"))
        assert chapter is not None
        assert number.split(".")[0] == chapter.group(), (number, chapter.group())
        assert tab.url.startswith(f"{base}{OLD}/")
        assert selector_state(tab)["current"] == OLD

    chromium.run(check)
    no_failed_requests(requests)
