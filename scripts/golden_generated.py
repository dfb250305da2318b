"""Rewrites generated/<experiment>[_untreated]/: the output of `orc compile` for the seven
experiments, with the treatment and without (--set SING.det_s=0), less the verbatim copies of
the runtime and robot header (tests/sim_runs.py: golden_view); for a few, also the files of
the timed and real-time targets that differ from the logical ones, in timed/ and realtime/
(tests/sim_runs.py: golden_tree, docs/timing.md "Three targets"). Review with `git diff`."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from sim_runs import EXPERIMENTS, VARIANTS, golden_tree  # noqa: E402

from orc.files import write_tree  # noqa: E402


def main() -> int:
    for exp in EXPERIMENTS:
        for suffix in VARIANTS:
            out = ROOT / "generated" / f"{exp}{suffix}"
            changed = write_tree(golden_tree(exp, suffix), out, prune=True)
            print(f"generated/{exp}{suffix}: {len(changed)} file(s) changed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
