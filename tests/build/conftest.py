"""What the tests of the build report beside passing and failing, at the end of the run, and
the slow commands they start early.

A test appends a line to the ``build_report`` fixture; the lines are printed in a section
"build report" of pytest's terminal summary, so that ``make test`` shows them (the count of
duplicated code is one).

A test module's ``BACKGROUND`` maps a test's name to the command it checks (a function giving
its arguments): each selected one is started when collection ends, so that it runs beside the
tests before it, and the test's ``background_run`` fixture waits for its result. A test
module's ``start_early(config)`` is called then too, once, when any of its tests is selected.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from helpers import BackgroundRun

ROOT = Path(__file__).resolve().parents[2]
RUNS: dict[str, BackgroundRun] = {}

REPORT = pytest.StashKey[list[str]]()


@pytest.fixture
def build_report(pytestconfig: pytest.Config) -> list[str]:
    """The lines to print in the terminal summary's "build report" section."""
    return pytestconfig.stash.setdefault(REPORT, [])


def pytest_terminal_summary(
    terminalreporter: pytest.TerminalReporter, config: pytest.Config
) -> None:
    lines = config.stash.get(REPORT, [])
    if lines:
        terminalreporter.section("build report")
        for line in lines:
            terminalreporter.write_line(line)


def pytest_collection_finish(session: pytest.Session) -> None:
    if session.config.option.collectonly:
        return
    modules = {id(m): m for m in (getattr(item, "module", None) for item in session.items)}
    for module in modules.values():
        if module is not None and hasattr(module, "start_early"):
            module.start_early(session.config)
    for item in session.items:
        commands = getattr(getattr(item, "module", None), "BACKGROUND", {})
        if item.name in commands:
            try:
                args = commands[item.name]()
            except pytest.fail.Exception:
                continue  # a tool missing: the test fails on it when it runs
            RUNS[item.nodeid] = BackgroundRun(args, ROOT)
            session.config.add_cleanup(RUNS[item.nodeid].stop)


@pytest.fixture
def background_run(request: pytest.FixtureRequest) -> subprocess.CompletedProcess[str]:
    """The result of the command of the test's name in its module's ``BACKGROUND``: started
    at collection, or now when the test was not collected with the others."""
    run = RUNS.pop(request.node.nodeid, None)
    if run is None:
        run = BackgroundRun(request.module.BACKGROUND[request.node.name](), ROOT)
    return run.result()
