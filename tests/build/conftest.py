"""What the tests of the build report beside passing and failing, at the end of the run.

A test appends a line to the ``build_report`` fixture; the lines are printed in a section
"build report" of pytest's terminal summary, so that ``make test`` shows them (the count of
duplicated code is one).
"""

from __future__ import annotations

import pytest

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
