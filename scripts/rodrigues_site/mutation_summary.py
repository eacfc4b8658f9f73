"""Count the verdicts of a mutmut run, per module: what `make mutation` prints at the end.

mutmut 3 keeps, next to each mutated file under ``mutants/``, a ``.meta`` file mapping every
mutant's name to the exit code of the tests run against it (None: not run). This reads them
and prints a Markdown table (killed, survived, no tests, timeouts, other, not run) with the
score killed / (killed + survived + no tests + timeout), and with ``--survivors`` the names of
the mutants that survived, to be looked at with ``mutmut show NAME``.

    uv run python scripts/rodrigues_site/mutation_summary.py [--survivors] [PATTERN ...]

PATTERNs (fnmatch, as for ``mutmut run``) restrict the count to matching mutant names.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
from collections import Counter
from pathlib import Path

MUTANTS = Path("mutants")
#: mutmut's exit codes (mutmut/stats.py): 1 and 3 kill, 0 survives, 5 and 33 mean no test
#: reached the mutant, 36, 24, 152 and 255 are timeouts.
VERDICT = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 33: "no tests"}
TIMEOUTS = {36, 24, -24, 152, 255}
COLUMNS = ("killed", "survived", "no tests", "timeout", "other", "not run")


def verdict(code: int | None) -> str:
    if code is None:
        return "not run"
    if code in TIMEOUTS:
        return "timeout"
    return VERDICT.get(code, "other")


def tally(patterns: list[str]) -> tuple[dict[str, Counter[str]], list[str]]:
    counts: dict[str, Counter[str]] = {}
    survivors = []
    for meta in sorted(MUTANTS.rglob("*.py.meta")):
        codes = json.loads(meta.read_text(encoding="utf-8")).get("exit_code_by_key", {})
        for name, code in codes.items():
            if patterns and not any(fnmatch.fnmatch(name, p) for p in patterns):
                continue
            module = name.partition(".x_")[0].partition(".xǁ")[0]
            counts.setdefault(module, Counter())[verdict(code)] += 1
            if verdict(code) == "survived":
                survivors.append(name)
    return counts, survivors


def score(c: Counter[str]) -> str:
    judged = c["killed"] + c["survived"] + c["no tests"] + c["timeout"]
    return f"{100 * c['killed'] / judged:.1f}%" if judged else "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("patterns", nargs="*")
    parser.add_argument("--survivors", action="store_true")
    args = parser.parse_args()
    counts, survivors = tally(args.patterns)
    print("| module | " + " | ".join(COLUMNS) + " | score |")
    print("|---" * (len(COLUMNS) + 2) + "|")
    total: Counter[str] = Counter()
    for module, c in counts.items():
        if sum(c[k] for k in COLUMNS if k != "not run") == 0:
            continue
        total.update(c)
        print(f"| {module} | " + " | ".join(str(c[k]) for k in COLUMNS) + f" | {score(c)} |")
    print("| all | " + " | ".join(str(total[k]) for k in COLUMNS) + f" | {score(total)} |")
    if args.survivors:
        print()
        for name in survivors:
            print(name)


if __name__ == "__main__":
    main()
