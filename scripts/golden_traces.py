"""Rewrites tests/traces/<experiment>[_untreated].csv: every 10th control instant of each run
(untreated runs up to UNTREATED_GOLDEN_T only). Numeric tolerance: tests/sim_runs.py."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from sim_runs import EXPERIMENTS, UNTREATED_GOLDEN_T, VARIANTS, run  # noqa: E402


def golden_rows(trace: Path, suffix: str) -> str:
    lines = trace.read_text().splitlines()
    keep = [lines[0]]
    for i, line in enumerate(lines[1:]):
        t = float(line.split(",", 1)[0])
        if suffix and t > UNTREATED_GOLDEN_T:
            break
        if i % 10 == 0:
            keep.append(line)
    return "\n".join(keep) + "\n"


def main() -> int:
    out = ROOT / "tests" / "traces"
    out.mkdir(parents=True, exist_ok=True)
    for exp in EXPERIMENTS:
        for suffix in VARIANTS:
            text = golden_rows(run(exp, suffix) / "trace.csv", suffix)
            p = out / f"{exp}{suffix}.csv"
            if not p.exists() or p.read_text() != text:
                p.write_text(text)
                print(f"tests/traces/{p.name}: rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())
