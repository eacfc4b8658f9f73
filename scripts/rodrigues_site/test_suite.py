"""``make test``: the whole pytest suite as two processes side by side, one per core.

Usage::

    python -m rodrigues_site.test_suite [PYTEST_ARGS ...]

The site tests (``tests/site``: a strict build, the PDFs, every page in Chromium) and the
rest (the library's tests, the build's, the doctests in ``src`` and README.md) share no
fixture, so they run at once: the rest is about a third of the work, and run one after the
other it left a core idle. The two parts are every folder of tests between them (the rest is
pytest's configured ``testpaths`` with ``tests/site`` ignored).

The site part's output is shown as it runs; the rest's is kept and shown when the site part
ends, so that neither interleaves with the other. Coverage is measured in both (``coverage run``)
and combined; its report, and the gate in pyproject.toml's ``[tool.coverage.report]``, come
last. The exit status is 0 only when both parts pass and the coverage gate holds.
PYTEST_ARGS are given to both parts (``-x``, ``-k NAME``, ``--durations=20``...).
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


@dataclass(frozen=True)
class Part:
    name: str
    paths: tuple[str, ...]

    def command(self, data_file: Path, extra: list[str]) -> list[str]:
        """This part's pytest, under coverage writing to ``data_file``."""
        coverage = [sys.executable, "-m", "coverage", "run", f"--data-file={data_file}"]
        return [*coverage, "-m", "pytest", *self.paths, *extra]


#: The part shown live first, then the part kept until it ends.
PARTS = (
    Part("site", (SITE_TESTS,)),
    Part("library, build and doctests", (f"--ignore={SITE_TESTS}",)),
)


def main(argv: list[str]) -> int:
    shown, kept = PARTS
    with tempfile.TemporaryDirectory(prefix="rodrigues-tests-") as work:
        data = {part.name: Path(work) / f"coverage-{n}" for n, part in enumerate(PARTS)}
        log_path = Path(work) / "kept.log"
        started = time.perf_counter()
        with log_path.open("w", encoding="utf-8") as log:
            background = subprocess.Popen(
                kept.command(data[kept.name], argv), cwd=ROOT, stdout=log,
                stderr=subprocess.STDOUT,
            )  # fmt: skip
            try:
                shown_rc = subprocess.run(
                    shown.command(data[shown.name], argv), cwd=ROOT, check=False
                ).returncode
                shown_time = time.perf_counter() - started
                kept_rc = background.wait()
            except BaseException:
                background.kill()
                background.wait()
                raise
        kept_time = time.perf_counter() - started  # ended no later than this
        print(f"\n{'=' * 20} the {kept.name} tests, run beside the above {'=' * 20}")
        sys.stdout.write(log_path.read_text(encoding="utf-8", errors="replace"))
        sys.stdout.flush()
        coverage = [sys.executable, "-m", "coverage"]
        combined = Path(work) / "coverage"
        # A part that crashed before its end wrote no data; the report then fails on the gate.
        written = [str(path) for path in data.values() if path.exists()]
        subprocess.run(
            [*coverage, "combine", "-q", f"--data-file={combined}", *written],
            cwd=ROOT,
            check=False,
        )
        report = subprocess.run(
            [*coverage, "report", f"--data-file={combined}", "--skip-covered"],
            cwd=ROOT,
            check=False,
        ).returncode
    print(
        f"\n{shown.name}: {'passed' if shown_rc == 0 else f'FAILED (exit {shown_rc})'}"
        f" in {shown_time:.0f} s; {kept.name}: "
        f"{'passed' if kept_rc == 0 else f'FAILED (exit {kept_rc})'}, done by {kept_time:.0f} s;"
        f" coverage {'held' if report == 0 else 'under its gate'}"
    )
    return 0 if shown_rc == kept_rc == report == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
