"""`make demo`: shoulder trajectory 2 of RR-2654 with and without the singularity treatment.

Compiles specs/shoulder_2.rt (and the same with --set SING.det_s=0), builds and runs both,
prints the comparison and writes the paper's figures as PNG under runs/demo/.
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orc.files import write_tree  # noqa: E402
from orc.pipeline import compile_file  # noqa: E402
from orc.plot.runs import load_run  # noqa: E402
from orc.plot.write import write_figures  # noqa: E402
from orc.sim.build import build  # noqa: E402
from orc.sim.simulate import read_description, simulate, summary_table  # noqa: E402

SPEC = "specs/shoulder_2.rt"
OUT = Path("runs/demo")


def run(label: str, sets: list[str]) -> dict:
    files = compile_file(SPEC, sets).files
    write_tree(files, OUT / f"generated_{label}")  # the goldens under generated/ stay untouched
    binary, cached = build(files)
    print(f"[{label}] {'reusing' if cached else 'built'} {binary}")
    s = simulate(binary, OUT / label, quiet=True)
    print(summary_table(s, read_description(OUT / label)))
    return s


def main() -> int:
    treated = run("treated", [])
    untreated = run("untreated", ["SING.det_s=0"])
    print("\nshoulder 2, treated vs untreated (paper: detected at 0.6 s, peak |qdot1| ~2 rad/s "
          "treated; 'excessive' torques and velocities on axes 1, 4, 6 untreated)")
    print(f"  {'':28s}{'treated':>12s}{'untreated':>12s}")
    for j in (1, 4, 6):
        print(f"  max |qdot{j}| (rad/s)         {treated['max_qd'][j - 1]:12.2f}{untreated['max_qd'][j - 1]:12.2f}")
        print(f"  max |tau{j}| (N m)            {treated['max_tau'][j - 1]:12.2f}{untreated['max_tau'][j - 1]:12.2f}")
    print(f"  max O6 error (mm)            {1e3 * treated['max_pos_err']:12.1f}{1e3 * untreated['max_pos_err']:12.1f}")
    print(f"  end                          {treated['end_reason']:>12s}  {untreated['end_reason']}")
    for p in write_figures([load_run(OUT / "treated"), load_run(OUT / "untreated")], OUT):
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
