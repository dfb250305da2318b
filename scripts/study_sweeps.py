"""Study 5: for each of the seven experiments, the region of (det_s, lambda_max, T_lambda) that
crosses smoothly, made by `orc sweep` (issue 16, item 7).

A point crosses smoothly when its run ends as designed (`end_reason = good_end`: no joint
limit, no other exception) with every |qdot| below 5 rad/s; among those, the least largest
position error of O6. Next to it, the paper's hand-picked values (the spec's own), run the same
way. One `orc sweep` per experiment (one build, every point checked by the checker, the runs in
one process on 2 threads); results in runs/studies/sweeps/<exp>/ (not committed), a heatmap of
shoulder 2 in docs/studies/. `--write-docs` replaces the block `sweeps` of docs/studies.md.
"""
from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from study_common import PNG_DIR, ROOT, fmt_g, md_table, mm, study_args, write_docs_block  # noqa: E402

EXPERIMENTS = ("shoulder_1", "shoulder_2", "shoulder_3", "wrist_1", "wrist_2", "wrist_3", "elbow")
GRID = ["--grid", "SING.det_s=0.005:0.04:8", "--grid", "TF.lambda_max=0.0005,0.002,0.01,0.03,0.05,0.1",
        "--grid", "TF.T_lambda=150ms:900ms:4"]
SMOOTH = ["--subject-to", "end_reason=good_end", "--subject-to", "max_qd<5"]
OUT = ROOT / "runs" / "studies" / "sweeps"


def _sweep(exp: str, grid: list[str], label: str) -> dict[str, Any]:
    import subprocess

    out = OUT / exp / label
    cmd = [sys.executable, "-m", "orc", "sweep", f"specs/{exp}.rt", *grid, *SMOOTH, "--metric", "max_pos_err",
           "-j", "2", "-o", str(out)]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}:\n{r.stderr}")
    return json.loads((out / "sweep.json").read_text())


def _paper(exp: str) -> list[str]:
    from orc.pipeline import compile_file

    task = compile_file(str(ROOT / "specs" / f"{exp}.rt")).task
    vals = {k: task.module(k.split(".")[0]).param(k.split(".")[1]).value  # type: ignore[union-attr]
            for k in ("SING.det_s", "TF.lambda_max", "TF.T_lambda")}
    return [x for k, v in vals.items() for x in ("--grid", f"{k}={v!r}")]


def _smooth(p: dict[str, Any]) -> bool:
    return p["end_reason"] == "good_end" and isinstance(p["max_qd"], float) and p["max_qd"] < 5


def _span(rows: list[dict[str, Any]], key: str) -> str:
    vals = sorted({r[key] for r in rows})
    return f"{fmt_g(vals[0])} .. {fmt_g(vals[-1])}" if vals else "-"


def row(exp: str, data: dict[str, Any], paper: dict[str, Any]) -> list[str]:
    pts = data["points"]
    ok = [p for p in pts if _smooth(p)]
    best, pp = data["best"], paper["points"][0]
    paper_vals = ", ".join(fmt_g(pp[k]) for k in ("SING.det_s", "TF.lambda_max", "TF.T_lambda"))
    best_vals = ", ".join(fmt_g(best[k]) for k in ("SING.det_s", "TF.lambda_max", "TF.T_lambda")) if best else "-"
    return [exp, f"{len(ok)}/{len(pts)}", _span(ok, "SING.det_s"), _span(ok, "TF.lambda_max"),
            _span(ok, "TF.T_lambda"), best_vals, mm(best["max_pos_err"]) if best else "-",
            paper_vals, "yes" if _smooth(pp) else f"no ({pp['end_reason']}, {fmt_g(pp['max_qd'] or float('nan'))})",
            mm(pp["max_pos_err"]) if isinstance(pp["max_pos_err"], float) else "-"]


def main() -> int:
    args = study_args(__doc__)
    rows, n = [], 0
    for exp in EXPERIMENTS:
        data = _sweep(exp, GRID, "grid")
        paper = _sweep(exp, _paper(exp), "paper")
        rows.append(row(exp, data, paper))
        n = len(data["points"])
        print(f"{exp}: {rows[-1]}", file=sys.stderr)
    head = ["experiment", "smooth / points", "det_s", "lambda_max", "T_lambda (s)", "best (det_s, lambda_max, T_lambda)",
            "its max pos. err. (mm)", "paper (det_s, lambda_max, T_lambda)", "paper smooth", "paper max pos. err. (mm)"]
    text = (f"Grid: `{' '.join(GRID)}` ({len(EXPERIMENTS)} x {n} runs); smooth: "
            "`end_reason=good_end`, `max_qd<5`. The det_s, lambda_max and T_lambda columns give the range "
            "the smooth points span (not every combination inside it is smooth: see sweep.csv).\n\n"
            + md_table(head, rows))
    print(text)
    if not args.no_plots:
        PNG_DIR.mkdir(parents=True, exist_ok=True)
        src = OUT / "shoulder_2" / "grid" / "heatmap_max_pos_err.png"
        shutil.copyfile(src, PNG_DIR / "sweep_shoulder_2_max_pos_err.png")
        shutil.copyfile(OUT / "shoulder_2" / "grid" / "pareto.png", PNG_DIR / "sweep_shoulder_2_pareto.png")
    if args.write_docs:
        write_docs_block("sweeps", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
