"""'Staying on, tracked' (issue 14, item 3): shoulder 3 and wrist 3 stay on a singular set by
design; on it the task leaves one joint direction free (q1 on the z1 axis, a q4/q6 combination at
q5 = 0). TF_SE3's posture option feeds the y filter q + w (posture - q) during the singular
segment, so that lambda (q - y) uses that direction to prepare the exit the trajectory asks for.

The search runs the independent reference loop (tests/reference/closed_loop.py, ~1 s a run) over
the posture (none, +pi/2, -pi/2 on the free joint), lambda_max, v_max and mu, then confirms the
best setting that meets the targets (max O6 error < 20 mm, max |qdot| < 5 rad/s, normal end)
with `orc run`. --write-docs replaces the block in docs/targets.md.

Usage: scripts/study_staying_on.py [--write-docs]
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from reference import closed_loop as cl  # noqa: E402
from reference.experiments import experiments  # noqa: E402

DOC = ROOT / "docs" / "targets.md"
BEGIN, END = "<!-- BEGIN staying on (scripts/study_staying_on.py) -->", "<!-- END staying on -->"
MAX_ERR, MAX_QD = 0.020, 5.0
# experiment -> (free joint index, singular segment [t0, t1) s)
CASES = {"shoulder_3": (0, (1.5, 3.0)), "wrist_3": (3, (1.5, 2.25))}
POSTURES = (None, math.pi / 2, -math.pi / 2)
GRID = {"lambda_max": (0.05, 0.01, 0.003), "v_max": (0.0015, 0.003), "mu": (17.0, 30.0)}


def options(exp: str, target: float | None, **kw) -> cl.Options:
    joint, window = CASES[exp]
    if target is None:
        return cl.Options(y_filter="plant", **kw)
    post, w = [0.0] * 6, [0.0] * 6
    post[joint], w[joint] = target, 1.0
    return cl.Options(y_filter="plant", posture=tuple(post), posture_weight=tuple(w),
                      posture_window=window, **kw)


def search(exp: str) -> list[dict]:
    out = []
    e = experiments()[exp]
    for target, values in itertools.product(POSTURES, itertools.product(*GRID.values())):
        kw = dict(zip(GRID, values))
        s = cl.simulate(e, options(exp, target, **kw)).summary
        ok = s["end_reason"] == "done" and s["pos_err_max"] < MAX_ERR and max(s["qd_max"]) < MAX_QD
        out.append({"posture": target, **kw, "err": s["pos_err_max"], "final": s["pos_err_final"],
                    "qd": max(s["qd_max"]), "end": s["end_reason"], "meets": ok})
    return out


def orc_sets(exp: str, r: dict) -> list[str]:
    joint, (t0, t1) = CASES[exp]
    sets = [f"TF.lambda_max={r['lambda_max']:g}", f"TF.v_max={r['v_max']:g} rad", f"CO.mu={r['mu']:g}"]
    if r["posture"] is not None:
        post = ["0"] * 6
        post[joint] = f"{r['posture']:.4f}"
        w = ["1" if i == joint else "0" for i in range(6)]
        sets += [f"TF.posture=[{', '.join(post)}] rad", f"TF.posture_weight=[{', '.join(w)}]",
                 f"TF.posture_from={t0:g} s", f"TF.posture_until={t1:g} s"]
    return sets


def orc_run(exp: str, sets: list[str]) -> dict:
    out = ROOT / "runs" / "staying_on" / exp
    cmd = [sys.executable, "-m", "orc", "run", f"specs/{exp}.rt", "-o", str(out), "--quiet"]
    subprocess.run(cmd + [a for s in sets for a in ("--set", s)], cwd=ROOT, check=True)
    return json.loads((out / "summary.json").read_text())


def fmt_posture(exp: str, p: float | None) -> str:
    return "none" if p is None else f"q{CASES[exp][0] + 1} = {p:+.2f} rad"


def report(exp: str, rows: list[dict]) -> list[str]:
    lines = [f"| {exp} | {fmt_posture(exp, r['posture'])} | {r['lambda_max']:g} | {r['v_max']:g} | "
             f"{r['mu']:g} | {1e3 * r['err']:.1f} | {1e3 * r['final']:.1f} | {r['qd']:.2f} | {r['end']} | "
             f"{'yes' if r['meets'] else 'no'} |" for r in sorted(rows, key=lambda r: r["err"])[:8]]
    meets = [r for r in rows if r["meets"]]
    n_post = sum(r["meets"] and r["posture"] is not None for r in rows)
    bare = min((r for r in rows if r["posture"] is None), key=lambda r: r["err"])
    summary = (f"- {exp}: {len(meets)} of {len(rows)} settings meet the targets ({n_post} with a posture); "
               f"best without a posture {1e3 * bare['err']:.1f} mm at {bare['qd']:.2f} rad/s")
    if meets:
        best = min(meets, key=lambda r: r["err"])
        sets = orc_sets(exp, best)
        s = orc_run(exp, sets)
        summary += (f"; orc with `{'` `'.join(sets)}`: {1e3 * s['max_pos_err']:.1f} mm max, "
                    f"{1e3 * s['final_pos_err']:.1f} mm final, {max(s['max_qd']):.2f} rad/s, {s['end_reason']}")
    return lines + [summary]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
    head = ["| experiment | posture | lambda_max | v_max rad | mu | max O6 err mm | final mm | max qdot rad/s | "
            "end | meets |", "|---|---|---|---|---|---|---|---|---|---|"]
    rows, notes = [], []
    for exp in CASES:
        *lines, note = report(exp, search(exp))
        rows += lines
        notes.append(note)
    text = "\n".join(head + rows) + "\n\n" + "\n".join(notes)
    print(text)
    if args.write_docs:
        doc = DOC.read_text()
        pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
        DOC.write_text(pattern.sub(lambda _: f"{BEGIN}\n{text}\n{END}", doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
