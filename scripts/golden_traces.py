"""Rewrites tests/traces/<run>.csv through `orc test --update`'s code (orc/project/): the runs
of the repository's orc.toml (every 10th control instant; untreated runs up to 1 s only).
Tolerances: orc.toml; the comparison: tests/test_sim_traces.py."""
from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orc.project.config import load_project  # noqa: E402
from orc.project.runner import execute, record, temporary_work  # noqa: E402


def main() -> int:
    project = load_project(ROOT / "orc.toml")
    with temporary_work() as work:
        for outcome in execute(project, list(project.runs), Path(work), os.cpu_count() or 1):
            if outcome.error:
                print(f"{outcome.run.name}: {outcome.error}", file=sys.stderr)
                return 1
            for name in record(project, outcome):
                print(f"{name}: rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())
