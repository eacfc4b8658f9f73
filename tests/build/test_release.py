"""The release: the GitHub workflows, linted, and the package, built and installed.

* The workflow files in ``.github/workflows`` pass ``actionlint`` and ``zizmor --offline``
  with no finding, pin every action to a full commit SHA and give every job explicit
  permissions (the top level grants none).
* ``python -m build`` makes an sdist and a wheel (the wheel built from the sdist, as from a
  fresh clone); ``twine check --strict`` passes; the wheel carries the licence, ``py.typed``
  and every module; its version is the one in ``src/rodrigues/_version.py``.
* The wheel installs into a new virtual environment (``uv venv`` + ``uv pip install``, with
  numpy from the package index or uv's cache) and works there: it imports from that
  environment, not from this checkout, and the doctest of ``rodrigues.exp`` passes.
* The long description (the README) renders with the renderer the package index uses.

The build and the environments live in pytest's temporary directory.
"""

from __future__ import annotations

import ast
import email
import email.message
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import textwrap
import zipfile
from importlib import metadata
from pathlib import Path
from typing import Any

import pytest
import tomllib
import yaml

from helpers import BIN, tool

ROOT = Path(__file__).resolve().parents[2]
WORKFLOWS = ROOT / ".github" / "workflows"
PACKAGE = ROOT / "src" / "rodrigues"

# `uses: owner/repo[/path]@<40 hex digits>` (local actions `./...` need no pin).
PINNED_RE = re.compile(r"^[\w.-]+/[\w.-]+(/[\w./-]+)?@[0-9a-f]{40}$")


def uv() -> str:
    """The uv that runs this session: `uv run` exports it as UV; else PATH or .tools/."""
    for candidate in (os.environ.get("UV"), shutil.which("uv"), ROOT / ".tools/bin/uv"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("uv not found (neither $UV, nor on PATH, nor .tools/bin/uv): run `make env`")


def run(args: list[str | Path], cwd: Path = ROOT, env: dict[str, str] | None = None) -> str:
    """Run a command; fail with its output when it exits non-zero; return its stdout."""
    environ = os.environ.copy()
    # build's uv installer and the tools look uv up on PATH.
    environ["PATH"] = os.pathsep.join([str(BIN), str(Path(uv()).parent), environ["PATH"]])
    environ.update(env or {})
    proc = subprocess.run(
        [str(a) for a in args],
        cwd=cwd,
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=False,
        env=environ,
    )
    if proc.returncode != 0:
        shown = [a if "\n" not in a else "<script>" for a in map(str, args[1:])]
        command = " ".join([Path(str(args[0])).name, *shown])
        output = (proc.stdout + proc.stderr).strip()
        pytest.fail(f"`{command}` failed (exit {proc.returncode}):\n{output}", pytrace=False)
    return proc.stdout


def source_version() -> str:
    """``__version__`` read from the source file, without importing the package."""
    tree = ast.parse((PACKAGE / "_version.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "__version__" for t in node.targets
        ):
            value = ast.literal_eval(node.value)
            assert isinstance(value, str)
            return value
    pytest.fail("src/rodrigues/_version.py defines no __version__ = '...'")


# --------------------------------------------------------------------------------------------
# Workflows


def workflow_files() -> list[Path]:
    files = sorted([*WORKFLOWS.glob("*.yml"), *WORKFLOWS.glob("*.yaml")])
    assert files, f"no workflow files in {WORKFLOWS}"
    return files


def load_workflow(path: Path) -> dict[str, object]:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert isinstance(data, dict), f"{path.name}: not a mapping"
    # YAML 1.1 reads the key `on` as True.
    if True in data:
        data["on"] = data.pop(True)
    return data


def jobs(workflow: dict[str, object]) -> dict[str, dict[str, object]]:
    found = workflow.get("jobs")
    assert isinstance(found, dict)
    assert found
    return found


def steps_text(job: dict[str, object]) -> str:
    """Every `run:` of a job, joined."""
    steps = job.get("steps", [])
    assert isinstance(steps, list)
    return "\n".join(str(s.get("run", "")) for s in steps if isinstance(s, dict))


def upstream(all_jobs: dict[str, dict[str, object]], name: str) -> set[str]:
    """The jobs that job `name` waits for, directly or through others."""
    needs = all_jobs[name].get("needs", [])
    direct = {needs} if isinstance(needs, str) else set(needs)  # type: ignore[arg-type]
    return direct.union(*(upstream(all_jobs, n) for n in direct))


def test_actionlint() -> None:
    # actionlint runs shellcheck on every `run:` when shellcheck is on PATH.
    run([tool("actionlint"), "-no-color", *workflow_files()])


def test_zizmor_offline_no_findings() -> None:
    # --no-ignores: an inline `# zizmor: ignore[...]` cannot hide a finding either.
    out = run(
        [tool("zizmor"), "--offline", "--no-ignores", "--format", "plain", WORKFLOWS.parent],
        env={"NO_COLOR": "1"},
    )
    assert "No findings" in out, out


@pytest.mark.parametrize("path", workflow_files(), ids=lambda p: p.name)
def test_actions_pinned_and_permissions_explicit(path: Path) -> None:
    workflow = load_workflow(path)
    assert workflow.get("permissions") == {}, (
        f"{path.name}: the top level must grant nothing (`permissions: {{}}`); "
        f"got {workflow.get('permissions')!r}"
    )
    for name, job in jobs(workflow).items():
        assert isinstance(job.get("permissions"), dict), f"{path.name}: job {name} sets none"
        for step in job.get("steps", []):
            uses = step.get("uses")
            if uses is None or uses.startswith("./"):
                continue
            assert PINNED_RE.match(uses), f"{path.name}: {name}: {uses} is not pinned to a SHA"
            checkout_options = step.get("with", {})
            if uses.startswith("actions/checkout@"):
                assert checkout_options.get("persist-credentials") is False, (
                    f"{path.name}: {name}: checkout must not leave the token in .git/config"
                )


def test_ci_runs_make_test_on_push_and_pull_request() -> None:
    workflow = load_workflow(WORKFLOWS / "ci.yml")
    triggers = workflow["on"]
    assert isinstance(triggers, dict)
    assert {"push", "pull_request"} <= set(triggers)
    assert any(
        re.search(r"^make test$", steps_text(job), re.MULTILINE) for job in jobs(workflow).values()
    ), "no job of ci.yml runs `make test` (the README's test command)"


def test_release_on_tag_publishes_site_and_distributions() -> None:
    workflow = load_workflow(WORKFLOWS / "release.yml")
    triggers = workflow["on"]
    assert isinstance(triggers, dict)
    assert set(triggers) == {"push"}
    assert triggers["push"].get("tags"), "release.yml must run on version tags only"
    assert "branches" not in triggers["push"]
    all_jobs = jobs(workflow)
    text = {name: steps_text(job) for name, job in all_jobs.items()}
    testing = [n for n, t in text.items() if re.search(r"^make test$", t, re.MULTILINE)]
    deploying = [n for n, t in text.items() if "mike deploy" in t]
    building = [n for n, t in text.items() if "-m build" in t]
    assert testing, text
    assert deploying, text
    assert building, text
    # Nothing is published before the tests pass: every publishing job depends on them.
    for name in deploying + building:
        assert set(testing) & upstream(all_jobs, name), f"job {name} does not wait for {testing}"
    deploy = text[deploying[0]]
    assert "latest" in deploy
    assert "--update-aliases" in deploy
    assert "twine check" in text[building[0]]
    # Only the jobs that push or publish may write, each for its one purpose.
    for name, job in all_jobs.items():
        granted = {k: v for k, v in job["permissions"].items() if v != "none"}
        assert set(granted) <= {"contents", "id-token"}, (name, granted)
        if name in testing or name in building:
            assert granted == {"contents": "read"}, (name, granted)


# --------------------------------------------------------------------------------------------
# The package


@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The sdist and the wheel, built by `python -m build` (the wheel from the sdist)."""
    out = tmp_path_factory.mktemp("dist")
    run([sys.executable, "-m", "build", "--installer", "uv", "--outdir", out, ROOT])
    sdists = sorted(out.glob("*.tar.gz"))
    wheels = sorted(out.glob("*.whl"))
    built = sorted(p.name for p in out.iterdir())
    assert len(sdists) == 1, built
    assert len(wheels) == 1, built
    return {"sdist": sdists[0], "wheel": wheels[0]}


def wheel_metadata(wheel: Path) -> email.message.Message:
    with zipfile.ZipFile(wheel) as zf:
        (name,) = [n for n in zf.namelist() if n.endswith(".dist-info/METADATA")]
        return email.message_from_bytes(zf.read(name))


def test_twine_check(dist: dict[str, Path]) -> None:
    out = run([tool("twine"), "check", "--strict", dist["sdist"], dist["wheel"]])
    assert out.count("PASSED") == 2, out


def test_wheel_contents(dist: dict[str, Path]) -> None:
    version = source_version()
    assert dist["wheel"].name == f"rodrigues-{version}-py3-none-any.whl"
    with zipfile.ZipFile(dist["wheel"]) as zf:
        names = set(zf.namelist())
        info = f"rodrigues-{version}.dist-info"
        licence = zf.read(f"{info}/licenses/LICENSE")
    modules = {f"rodrigues/{p.name}" for p in PACKAGE.glob("*.py")}
    assert modules <= names, f"modules missing from the wheel: {sorted(modules - names)}"
    assert "rodrigues/py.typed" in names, "no py.typed marker: type checkers would ignore it"
    assert licence == (ROOT / "LICENSE").read_bytes()
    assert not [n for n in names if n.startswith(("tests/", "docs/", "scripts/"))]
    meta = wheel_metadata(dist["wheel"])
    assert meta["Name"] == "rodrigues"
    assert meta["Version"] == version
    assert meta["License-Expression"] == "MIT"
    assert meta.get_all("License-File") == ["LICENSE"]
    assert meta["Description-Content-Type"] == "text/markdown"
    assert any(r.startswith("numpy") for r in meta.get_all("Requires-Dist"))
    # The long description is the README, unchanged.
    body = meta.get_payload()
    assert isinstance(body, str)
    assert body.strip() == (ROOT / "README.md").read_text(encoding="utf-8").strip()


def test_sdist_contents(dist: dict[str, Path]) -> None:
    version = source_version()
    top = f"rodrigues-{version}"
    assert dist["sdist"].name == f"{top}.tar.gz"
    with tarfile.open(dist["sdist"]) as tf:
        names = set(tf.getnames())
    for required in [
        "pyproject.toml",
        "README.md",
        "LICENSE",
        "CHANGELOG.md",
        "PKG-INFO",
        "src/rodrigues/_version.py",
        "src/rodrigues/py.typed",
    ]:
        assert f"{top}/{required}" in names, f"{required} missing from the sdist"
    # The tests import the build scripts and the site: an sdist that shipped them could not
    # run them, so it ships none.
    shipped = sorted(n for n in names if n.startswith((f"{top}/tests", f"{top}/scripts")))
    assert not shipped, shipped


def fresh_venv(path: Path) -> Path:
    """A new virtual environment with this session's interpreter; its python."""
    run([uv(), "venv", "--quiet", "--python", sys.executable, path])
    python = path / "bin" / "python"
    assert python.is_file()
    return python


# Runs inside the fresh environment, in isolated mode (-I) and outside the checkout, so
# the package can only come from what was installed.
PROBE = textwrap.dedent(
    r"""
    import doctest, json, sys
    from importlib import metadata
    from pathlib import Path
    import numpy as np
    import rodrigues

    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(rodrigues.exp, "rodrigues.exp", globs={})
    for test in tests:
        runner.run(test)
    result = runner.summarize(verbose=False)

    # Identities every rotation satisfies, for a few rotation vectors.
    rng = np.random.default_rng(7)
    omega = rng.normal(size=(5, 3)) * [[0.1], [1.0], [2.0], [3.0], [1e-9]]
    R = np.asarray(rodrigues.exp(omega))
    phi = np.linalg.norm(omega, axis=-1)
    identities = {
        "orthogonal": bool(np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(3), atol=1e-14)),
        "det_one": bool(np.allclose(np.linalg.det(R), 1.0, atol=1e-14)),
        "axis_fixed": bool(np.allclose(np.einsum("...ij,...j", R, omega), omega, atol=1e-14)),
        "trace": bool(np.allclose(np.trace(R, axis1=-2, axis2=-1), 1 + 2 * np.cos(phi))),
    }
    print(json.dumps({
        "file": rodrigues.__file__,
        "prefix": sys.prefix,
        "version": rodrigues.__version__,
        "dist_version": metadata.version("rodrigues"),
        "py_typed": (Path(rodrigues.__file__).parent / "py.typed").is_file(),
        "doctests": len(tests),
        "attempted": result.attempted,
        "failed": result.failed,
        "identities": identities,
    }))
    """
)


def test_wheel_installs_and_works_in_fresh_venv(dist: dict[str, Path], tmp_path: Path) -> None:
    venv = tmp_path / "venv"
    python = fresh_venv(venv)
    numpy = f"numpy=={metadata.version('numpy')}"
    run([uv(), "pip", "install", "--quiet", "--python", python, dist["wheel"], numpy])
    workdir = tmp_path / "elsewhere"
    workdir.mkdir()
    out = run([python, "-I", "-c", PROBE], cwd=workdir, env={"PYTHONPATH": ""})
    report = json.loads(out.strip().splitlines()[-1])
    installed = Path(report["file"]).resolve()
    assert installed.is_relative_to(venv.resolve()), (
        f"imported from {installed}, not from the new environment {venv}"
    )
    assert not installed.is_relative_to(ROOT)
    assert report["version"] == report["dist_version"] == source_version()
    assert report["py_typed"]
    assert report["doctests"] == 1, "rodrigues.exp has no docstring examples"
    assert report["attempted"] > 0
    assert report["failed"] == 0, f"{report['failed']} doctest example(s) of rodrigues.exp failed"
    assert all(report["identities"].values()), report["identities"]


def test_long_description_renders(dist: dict[str, Path]) -> None:
    # The renderer the package index uses for text/markdown, with its Markdown extra.
    import readme_renderer.markdown

    body = wheel_metadata(dist["wheel"]).get_payload()
    assert isinstance(body, str)
    html = readme_renderer.markdown.render(body, variant="GFM")
    assert html, "the README does not render as GFM"
    # Everything the Markdown says is there once rendered: headings, code blocks, tables.
    prose = re.sub(r"^```.*?^```", "", body, flags=re.DOTALL | re.MULTILINE)
    headings = re.findall(r"^(#{1,6}) ", prose, re.MULTILINE)
    for level in range(1, 7):
        expected = sum(1 for h in headings if len(h) == level)
        assert html.count(f"<h{level}") == expected, f"<h{level}>: {expected} in the source"
    fences = len(re.findall(r"^```", body, re.MULTILINE)) // 2
    assert html.count("<pre") == fences
    tables = len(re.findall(r"^\|[ :-]+\|[ :|-]*$", prose, re.MULTILINE))
    assert html.count("<table") == tables


# --------------------------------------------------------------------------------------------
# One version everywhere a reader or a tool reads it


def test_version_is_the_same_everywhere_it_is_cited() -> None:
    version = source_version()
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert str(cff["version"]) == version, "CITATION.cff gives another version"
    cite = (ROOT / "docs" / "cite.md").read_text(encoding="utf-8")
    bibtex = re.findall(r"^\s*version\s*=\s*\{([^}]*)\}", cite, re.MULTILINE)
    assert bibtex == [version], f"the BibTeX of docs/cite.md gives {bibtex}, not {version}"
    current = re.findall(r"This is version \*\*([^*]+)\*\*", cite)
    assert current == [version], f"docs/cite.md says it is version {current}, not {version}"
    # A release has its section in the CHANGELOG (release.yml takes its notes from there);
    # a development version collects its changes under [Unreleased].
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    heading = "[Unreleased]" if ".dev" in version else f"[{version}]"
    assert re.search(rf"^## {re.escape(heading)}", changelog, re.MULTILINE), (
        f"CHANGELOG.md has no section '## {heading}' for version {version}"
    )


# --------------------------------------------------------------------------------------------
# What a package others depend on needs besides its code


def pyproject() -> dict[str, Any]:
    with (ROOT / "pyproject.toml").open("rb") as fh:
        return tomllib.load(fh)


def floor(requirement: str, name: str) -> str:
    """The version after ``>=`` in a requirement such as ``numpy>=1.24``."""
    found = re.fullmatch(rf"{name}>=([\d.]+)", requirement.replace(" ", ""))
    assert found, f"{requirement!r} is not of the form {name}>=X"
    return found.group(1)


def test_builds_with_the_oldest_build_backend_it_requires(tmp_path: Path) -> None:
    (requirement,) = pyproject()["build-system"]["requires"]
    constraint = tmp_path / "constraint.txt"
    constraint.write_text(f"hatchling=={floor(requirement, 'hatchling')}\n", encoding="utf-8")
    run([uv(), "build", "--quiet", "--build-constraint", constraint, "--out-dir", tmp_path, ROOT])
    assert len(list(tmp_path.glob("*.whl"))) == 1


def test_library_jobs_cover_the_oldest_and_newest_supported_versions() -> None:
    project = pyproject()["project"]
    python_floor = floor(project["requires-python"], "")
    (numpy,) = [r for r in project["dependencies"] if r.startswith("numpy")]
    workflow = load_workflow(WORKFLOWS / "ci.yml")
    job = jobs(workflow)["library"]
    matrix = job["strategy"]["matrix"]["include"]  # type: ignore[index]
    rows = {(row["python"], row["numpy"]) for row in matrix}
    assert (python_floor, f"numpy=={floor(numpy, 'numpy')}.*") in rows, rows
    assert any(row["numpy"] == "numpy" for row in matrix), "no job on the newest numpy"
    assert {row["os"].split("-")[0] for row in matrix} >= {"ubuntu", "macos", "windows"}
    # It runs the library's folder of tests, which needs neither the build code nor the site.
    assert "pytest -p no:cacheprovider src README.md tests/library" in steps_text(job)
    assert (ROOT / "tests" / "library").is_dir()


def test_coverage_gate_lives_in_the_configuration() -> None:
    assert pyproject()["tool"]["coverage"]["report"]["fail_under"] >= 95
    assert "--cov-fail-under" not in (ROOT / "Makefile").read_text(encoding="utf-8")


def test_pre_commit_runs_the_suites_linters() -> None:
    run([tool("pre-commit"), "validate-config", ROOT / ".pre-commit-config.yaml"])
    config = yaml.safe_load((ROOT / ".pre-commit-config.yaml").read_text(encoding="utf-8"))
    entries = " ".join(h["entry"] for repo in config["repos"] for h in repo["hooks"])
    # One mypy run over src/ and scripts/, as tests/build/test_quality.py does.
    linters = ["ruff check", "ruff format", "mypy", "codespell", "actionlint"]
    for linter in [*linters, "zizmor"]:
        assert linter in entries, f"no pre-commit hook runs {linter}"


def test_repo_review_failures_are_each_explained() -> None:
    """sp-repo-review passes but for the checks CONTRIBUTING explains, and those still fail."""
    # It exits non-zero when any check fails; the JSON says which.
    proc = subprocess.run(
        [tool("repo-review"), str(ROOT), "--format", "json"],
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=False,
    )
    out = proc.stdout
    failed = {code for code, c in json.loads(out)["checks"].items() if c["result"] is False}
    contributing = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    section = contributing.split("## The Scientific Python repo-review", 1)[1].split("\n## ")[0]
    explained = set(re.findall(r"\b[A-Z]{2,3}\d{3}\b", section))
    assert failed <= explained, f"failing and not explained: {sorted(failed - explained)}"
    assert explained <= failed, f"explained but passing now: {sorted(explained - failed)}"
