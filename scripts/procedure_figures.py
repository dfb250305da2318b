"""Figures of the Robot-procedure scenarios for docs/procedures.md, made by orc itself: each
spec of specs/procedures/ is run (`orc run`), drawn (`orc plot`: joint torques and velocities,
tracking errors), and a counterexample of `orc verify` is drawn as a timeline (`orc verify
--timeline`). The block `procedure-figures` of docs/procedures.md lists them with each run's end
and the instants at which control passed from one task to the next (from `summary.json` and the
trace's events). Rewritten by hand: `python scripts/procedure_figures.py`; review `git diff`."""
from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from study_common import md_table, replace_block  # noqa: E402

DOC = ROOT / "docs" / "procedures.md"
FIGURES = ROOT / "docs" / "figures" / "procedures"
KEPT = ("joints", "errors")  # of `orc plot`'s figure set


def orc(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "orc", *args], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def activations(trace: Path) -> list[tuple[float, str]]:
    """(t, task) of every `<task>_Activate` in the trace's events column, in time order."""
    out = []
    with trace.open() as f:
        for row in csv.DictReader(f):
            for e in row["events"].split():
                if e.endswith("_Activate"):
                    out.append((float(row["t"]), e.removesuffix("_Activate")))
    return out


def main() -> int:
    FIGURES.mkdir(parents=True, exist_ok=True)
    rows, lines = [], []
    with tempfile.TemporaryDirectory() as work:
        for spec in sorted((ROOT / "specs" / "procedures").glob("*.rt")):
            run = Path(work) / spec.stem
            orc("run", str(spec.relative_to(ROOT)), "-o", str(run), "--quiet")
            orc("plot", str(run), "-o", str(run / "plots"))
            summary = json.loads((run / "summary.json").read_text())
            switches = ", ".join(f"{task} {t:.3f} s" for t, task in activations(run / "trace.csv"))
            rows.append((f"`{spec.name}`", summary["end_reason"], f"{summary['t_end']:.3f}", switches))
            for fig in KEPT:
                shutil.copyfile(run / "plots" / f"{fig}.png", FIGURES / f"{spec.stem}_{fig}.png")
                lines.append(f"![{spec.stem}: {fig}](figures/procedures/{spec.stem}_{fig}.png)")
        # exit 1: the verification fails, which is the point of this example
        subprocess.run([sys.executable, "-m", "orc", "verify", "tests/specs/procedures/unhandled.rt",
                        "--timeline", str(Path(work) / "cx")], cwd=ROOT, stdout=subprocess.DEVNULL)
        shutil.copyfile(Path(work) / "cx" / "Forgets_T2_recovery.png", FIGURES / "unhandled_T2_recovery.png")
    body = md_table(("spec", "end", "t_end (s)", "activations (task, instant)"), rows) + "\n\n" + \
        "\n\n".join(lines) + "\n\nThe counterexample of `orc verify tests/specs/procedures/unhandled.rt " \
        "--timeline DIR`:\n\n![unhandled T2](figures/procedures/unhandled_T2_recovery.png)\n"
    DOC.write_text(replace_block(DOC.read_text(), "procedure-figures", body))
    print(f"wrote {DOC.relative_to(ROOT)} and {len(lines) + 1} figures in {FIGURES.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
