"""``make test``: the whole pytest suite as three processes side by side.

Usage::

    python -m rodrigues_site.test_suite [PYTEST_ARGS ...]

The site tests (``tests/site``: a strict build, the PDFs, every page in Chromium), the
build's (``tests/build``) and the library's with the doctests (the rest of pytest's
configured ``testpaths``: ``src``, ``tests/library``, README.md) share no fixture, so they
run at once, and the machine's two cores stay busy: run one after the other, the first
phase left a core idle for minutes. Between them the parts are every folder of tests (the
last is the configured ``testpaths`` with the other two ignored, so a new folder lands
there).

The site part's output is shown as it runs; the others' is kept and shown when it ends, so
that none interleaves with another. Coverage is measured in the library's part only (see
``PARTS``); its report, and the gate in pyproject.toml's ``[tool.coverage.report]``, come
last. The exit status is 0 only when every part passes and the coverage gate holds.
PYTEST_ARGS are given to every part (``-x``, ``-k NAME``, ``--durations=20``...); with them,
a part left nothing to run is no failure, and the coverage gate, which is about every test of
the library, is reported but not applied.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from rodrigues_site.paths import ROOT

SITE_TESTS = "tests/site"
BUILD_TESTS = "tests/build"


@dataclass(frozen=True)
class Part:
    name: str
    paths: tuple[str, ...]
    measured: bool  # run under coverage

    def command(self, data_file: Path, extra: list[str]) -> list[str]:
        """This part's pytest, under coverage writing to ``data_file`` when measured."""
        coverage = ["-m", "coverage", "run", f"--data-file={data_file}"] if self.measured else []
        return [sys.executable, *coverage, "-m", "pytest", *self.paths, *extra]


#: The part shown live first, then those kept until it ends. Only the library's tests are
#: measured: coverage is of what they check, not of what the figures and the site happen to
#: call, and under coverage's tracer the build's and the site's tests took twice the CPU time.
PARTS = (
    Part("site", (SITE_TESTS,), measured=False),
    Part("build", (BUILD_TESTS,), measured=False),
    Part("library and doctests", (f"--ignore={SITE_TESTS}", f"--ignore={BUILD_TESTS}"), True),
)


#: pytest's exit status when a part's selection (``-k``) leaves it nothing to run.
NOTHING_SELECTED = 5


def outcome(code: int) -> str:
    if code == NOTHING_SELECTED:
        return "nothing selected"
    return "passed" if code == 0 else f"FAILED (exit {code})"


def main(argv: list[str]) -> int:
    shown, *kept = PARTS
    codes: dict[str, int] = {}
    with tempfile.TemporaryDirectory(prefix="rodrigues-tests-") as work:
        data = Path(work) / "coverage"
        logs = {part.name: Path(work) / f"part-{n}.log" for n, part in enumerate(kept)}
        started = time.perf_counter()
        background = {}
        try:
            for part in kept:
                with logs[part.name].open("w", encoding="utf-8") as log:
                    background[part.name] = subprocess.Popen(
                        part.command(data, argv), cwd=ROOT, stdout=log, stderr=subprocess.STDOUT
                    )
            codes[shown.name] = subprocess.run(
                shown.command(data, argv), cwd=ROOT, check=False
            ).returncode
            shown_time = time.perf_counter() - started
            for name, proc in background.items():
                codes[name] = proc.wait()
        finally:
            for proc in background.values():
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()
        for part in kept:
            print(f"\n{'=' * 20} {part.name}: run beside the above {'=' * 20}")
            sys.stdout.write(logs[part.name].read_text(encoding="utf-8", errors="replace"))
        sys.stdout.flush()
        # A part that crashed before its end wrote no data; the report then fails on the gate.
        gate = subprocess.run(
            [sys.executable, "-m", "coverage", "report", f"--data-file={data}", "--skip-covered"],
            cwd=ROOT,
            check=False,
        ).returncode
        codes["coverage"] = 0 if argv else gate
    print(
        f"\n{shown.name}: {outcome(codes[shown.name])} in {shown_time:.0f} s; "
        + "; ".join(f"{part.name}: {outcome(codes[part.name])}" for part in kept)
        + f"; coverage {'held' if gate == 0 else 'under its gate'}"
        + (" (not applied to a selection)" if argv and gate else "")
    )
    allowed = {0, NOTHING_SELECTED} if argv else {0}
    return 0 if set(codes.values()) <= allowed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
