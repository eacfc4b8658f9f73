"""What several test modules need alike: the tools of this environment and the browser.

Importable as ``helpers`` from every test module and conftest: pyproject.toml's pytest
``pythonpath`` puts ``tests/`` on ``sys.path``. It imports nothing of the build code, so the
library's tests run where only the library is installed; browser tests take their flags from
:mod:`rodrigues_site.chromium_flags`, as the scripts do.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

#: The executables of the environment running the tests (ruff, mypy, twine, mike, ...).
BIN = Path(sys.executable).parent

#: Debian's Chromium, unless $CHROMIUM names another.
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")

#: How long one wait of a test (a page to load, a condition in a page, a notebook cell, a
#: tool) may last before the test fails as hung, in seconds. Tests wait on conditions; this
#: ceiling only turns a hang into a failure, so it is far above any normal wait: a machine
#: busy with other work makes the tests slower, not red. RODRIGUES_TEST_PATIENCE sets it.
PATIENCE = float(os.environ.get("RODRIGUES_TEST_PATIENCE", "600"))

#: The deep hypothesis profile (see conftest.py) multiplies every example count by this.
DEEP_FACTOR = 50 if os.environ.get("HYPOTHESIS_PROFILE") == "deep" else 1


def examples(n: int) -> int:
    """A test's own hypothesis example count, scaled like the profile's under the deep run."""
    return n * DEEP_FACTOR


def float_vectors(
    bound: float, max_dims: int, max_side: int
) -> tuple[st.SearchStrategy[np.ndarray], st.SearchStrategy[np.ndarray]]:
    """Hypothesis strategies of float64 3-vectors with components in [-bound, bound]: one
    vector, and batches of shape (..., 3) with up to ``max_dims`` leading axes of up to
    ``max_side`` each."""
    components = st.floats(-bound, bound, allow_nan=False, allow_infinity=False)
    batch_shapes = hnp.array_shapes(min_dims=1, max_dims=max_dims, max_side=max_side)
    return (
        hnp.arrays(np.float64, (3,), elements=components),
        hnp.arrays(np.float64, batch_shapes.map(lambda s: (*s, 3)), elements=components),
    )


def unit_vectors(rng: np.random.Generator, n: int) -> np.ndarray:
    """n directions, uniform on the sphere (normalised Gaussian vectors)."""
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1)[:, None]


def angle_regimes(
    rng: np.random.Generator,
    n: int,
    *,
    zeros: int = 0,
    near_pi_exponents: tuple[float, float] = (-16.0, -12.0),
) -> dict[str, np.ndarray]:
    """Rotation vectors in each regime of the angle, n of each on random directions: tiny,
    small and moderate angles, pi less 10^e for e in ``near_pi_exponents``, the float
    nearest pi, beyond pi and large; first ``zeros`` zero vectors where asked. The draws
    come in that order, so a caller keeping the first regimes keeps their values."""
    u = unit_vectors(rng, n)
    low, high = near_pi_exponents
    zero = {"zero": np.zeros((zeros, 3))} if zeros else {}
    return {
        **zero,
        "tiny": u * 10.0 ** rng.uniform(-300, -12, n)[:, None],
        "small": u * 10.0 ** rng.uniform(-12, -3, n)[:, None],
        "moderate": u * rng.uniform(1e-3, 3.0, n)[:, None],
        "near-pi": u * (np.pi - 10.0 ** rng.uniform(low, high, n))[:, None],
        "pi": u * np.pi,
        "beyond-pi": u * rng.uniform(np.pi, 10.0, n)[:, None],
        "large": u * 10.0 ** rng.uniform(1, 6, n)[:, None],
    }


def tool(name: str) -> str:
    """An executable of this environment (next to the running Python), else from PATH."""
    local = BIN / name
    if local.is_file():
        return str(local)
    found = shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed: run `uv sync --locked`")
    return found


#: Resolves once Material's instant navigation has its sitemap (it takes over clicks on
#: links then), and at once over file://, where it stays off; then lets the tasks queued
#: by the sitemap's arrival run.
INSTANT_READY_JS = """async () => {
  if (location.protocol === "file:") return true;
  const arrived = () => performance.getEntriesByType("resource").some(
    (e) => e.name.endsWith("/sitemap.xml") && e.responseEnd > 0);
  while (typeof document$ === "undefined" || !arrived()) {
    await new Promise((done) => setTimeout(done, 10));  // polled, not waited out
  }
  for (let i = 0; i < 2; i += 1) await new Promise((done) => setTimeout(done, 0));
  return true;
}"""


def wait_for_instant_navigation(tab: Any) -> None:
    """Wait until a click on a link of ``tab`` is Material's instant navigation (over http)."""
    tab.evaluate(INSTANT_READY_JS)


def open_tab(context: Any, url: str) -> tuple[Any, list[str]]:
    """A new tab of ``context`` loaded at ``url``, and the list its console errors and page
    errors are appended to from then on."""
    tab = context.new_page()
    errors: list[str] = []
    tab.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    tab.on("pageerror", lambda e: errors.append(str(e)))
    tab.goto(url, wait_until="load")
    return tab, errors


def chromium_executable() -> str | None:
    """The Chromium to launch: $CHROMIUM or /usr/bin/chromium if present, else PATH's."""
    return CHROMIUM if Path(CHROMIUM).is_file() else shutil.which("chromium")


def deck_pages() -> list[str]:
    """The lectures' slide decks the slides hook writes: one per lecture of each plan."""
    # Imported here: the library's tests import this module where only the library is installed.
    import yaml

    teaching = Path(__file__).resolve().parents[1] / "docs" / "data" / "teaching.yml"
    text = teaching.read_text(encoding="utf-8")
    return [
        f"slides/{plan['id']}-lecture-{i}.html"
        for plan in yaml.safe_load(text)["plans"]
        for i in range(1, len(plan["lectures"]) + 1)
    ]


def nav_files(nav: Any) -> list[str]:
    """The Markdown files of a MkDocs ``nav`` (a list of names, titled or in sections), in
    order."""
    out: list[str] = []

    def walk(item: Any) -> None:
        if isinstance(item, str) and item.endswith(".md"):
            out.append(item)
        elif isinstance(item, list):
            for child in item:
                walk(child)
        elif isinstance(item, dict):
            for child in item.values():
                walk(child)

    walk(nav)
    return out


@dataclass
class Build:
    """What ``mkdocs build --strict`` of a throwaway project gave: exit status, log, site."""

    returncode: int
    log: str
    site: Path

    def page(self, name: str) -> str:
        return (self.site / name).read_text(encoding="utf-8")


def mkdocs_config(hooks: Sequence[Path], extensions: Sequence[object], **settings: object) -> str:
    """The ``mkdocs.yml`` of a throwaway project that uses ``hooks`` (hook files) and the
    Markdown ``extensions`` (names, or {name: options}), with ``settings`` added or replaced
    (``theme={"name": "material"}``, ``extra={...}``, ...)."""
    import yaml  # the build's dependency: only the tests of the build call this

    config: dict[str, object] = {
        "site_name": "hook test",
        "use_directory_urls": False,
        "strict": True,
        "theme": {"name": "mkdocs"},
        "markdown_extensions": list(extensions),
        "hooks": [hook.as_posix() for hook in hooks],
    }
    return yaml.safe_dump(config | settings, sort_keys=False)


def build_site(
    project: Path,
    config: str,
    pages: Mapping[str, str],
    nav: Sequence[str] | None = None,
    *,
    env: Mapping[str, str] | None = None,
    args: Sequence[str] = (),
) -> Build:
    """Build a throwaway MkDocs project in ``project`` with ``mkdocs build --strict``.

    The pages (name -> Markdown, dedented) go to ``project/docs``, ``config`` followed by a
    ``nav`` of ``nav`` (default: the pages in order) to ``project/mkdocs.yml``, and the site
    to ``project/site``; the build runs in a subprocess with ``env`` added to the
    environment, so that a hook's module state never leaks between builds.
    """
    docs = project / "docs"
    docs.mkdir(parents=True)
    for name, text in pages.items():
        (docs / name).parent.mkdir(parents=True, exist_ok=True)
        (docs / name).write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    nav_yaml = "".join(f"  - {name}\n" for name in (nav or list(pages)))
    (project / "mkdocs.yml").write_text(f"{config}nav:\n{nav_yaml}", encoding="utf-8")
    site = project / "site"
    proc = mkdocs_build(project, site, *args, env=env, timeout=PATIENCE)
    return Build(proc.returncode, proc.stdout + proc.stderr, site)


class BackgroundRun:
    """A command started in a process of its own, so that it runs beside other tests;
    ``result`` waits for it (output captured, as ``subprocess.run`` gives it)."""

    def __init__(self, args: list[str], cwd: Path) -> None:
        self.args = args
        self.proc = subprocess.Popen(
            args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            encoding="utf-8",
        )  # fmt: skip

    def result(self) -> subprocess.CompletedProcess[str]:
        out, err = self.proc.communicate(timeout=PATIENCE)
        return subprocess.CompletedProcess(self.args, self.proc.returncode, out, err)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def mkdocs_build_command(site: Path, *args: str) -> list[str]:
    """``mkdocs build --strict`` into ``site`` by this environment's Python."""
    return [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site), *args]


def mkdocs_build(
    project: Path, site: Path, *args: str, env: Mapping[str, str] | None, timeout: float
) -> subprocess.CompletedProcess[str]:
    """``mkdocs build --strict`` of the project in ``project`` into ``site``, in a subprocess
    of this environment with ``env`` added to the environment, its output captured."""
    return subprocess.run(
        mkdocs_build_command(site, *args),
        cwd=project,
        capture_output=True,
        text=True,
        encoding="utf-8",
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1", **(env or {})},
        check=False,
        timeout=timeout,
    )


def assert_build_fails(result: Build, *needles: str) -> None:
    """The build failed, and one warning or error line names every needle."""
    assert result.returncode != 0, f"the build should have failed; its log:\n{result.log}"
    lines = [line for line in result.log.splitlines() if "WARNING" in line or "ERROR" in line]
    matching = [line for line in lines if all(n in line for n in needles)]
    assert matching, f"no warning names all of {needles!r}; the warnings were:\n" + "\n".join(
        lines
    )


def words(text: str) -> list[str]:
    """The words and numbers of a text, lower case, in order (for comparing texts that were
    laid out differently: HTML, a search index, a PDF's text)."""
    return re.findall(r"[a-z]{2,}|\d+", text.lower())


def shingles(text: str, size: int = 6) -> set[tuple[str, ...]]:
    """Every run of ``size`` consecutive words of ``text``."""
    found = words(text)
    return {tuple(found[i : i + size]) for i in range(len(found) - size + 1)}


def uv() -> str:
    """The uv that runs this session: `uv run` exports it as UV; else PATH or .tools/."""
    root = Path(__file__).resolve().parents[1]
    for candidate in (os.environ.get("UV"), shutil.which("uv"), root / ".tools/bin/uv"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("uv not found (neither $UV, nor on PATH, nor .tools/bin/uv): run `make env`")
