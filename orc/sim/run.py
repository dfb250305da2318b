"""Running a built simulator: temporary outputs renamed into place only on success."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any


class RunError(Exception):
    """The simulator failed; the previous trace and summary were left in place."""


def simulate(binary: Path, out: Path, quiet: bool = False, aux: bool = False) -> dict[str, Any]:
    """Runs `binary`, writes out/trace.csv and out/summary.json atomically, returns the summary."""
    out.mkdir(parents=True, exist_ok=True)
    tag = f".tmp-{os.getpid()}"
    trace, summary = out / ("trace.csv" + tag), out / ("summary.json" + tag)
    cmd = [str(binary.resolve()), "--trace", str(trace), "--summary", str(summary)]
    if aux:
        cmd += ["--aux", str(out / "aux.csv")]
    if quiet:
        cmd.append("--quiet")
    try:
        proc = subprocess.run(cmd, stderr=subprocess.PIPE if quiet else None, text=True)
        if proc.returncode != 0:
            raise RunError(f"the simulator exited with status {proc.returncode}"
                           + (f": {proc.stderr.strip()}" if proc.stderr else ""))
        data = json.loads(summary.read_text())
        os.replace(trace, out / "trace.csv")
        os.replace(summary, out / "summary.json")
        return data
    finally:
        for p in (trace, summary):
            if p.exists():
                p.unlink()


def summary_table(s: dict[str, Any], sim_s: float | None = None) -> str:
    n = len(s["max_qd"])
    det = "none" if s.get("t_detect") is None else f"{s['t_detect']:.3f} s"
    rows = [f"{s['task']} ({s['spec']}): {s['end_reason']} at t = {s['t_end']:.3f} s",
            f"  singular region detected    {det}",
            "  joint                       " + "".join(f"{i + 1:>9d}" for i in range(n)),
            "  max |qdot| (rad/s)          " + "".join(f"{v:9.3f}" for v in s["max_qd"]),
            "  max |torque| (N m)          " + "".join(f"{v:9.2f}" for v in s["max_tau"]),
            f"  O6 error max / final (mm)   {1e3 * s['max_pos_err']:.2f} / {1e3 * s['final_pos_err']:.2f}",
            f"  R6 error max / final (mrad) {1e3 * s['max_ori_err']:.2f} / {1e3 * s['final_ori_err']:.2f}"]
    wall = s.get("sim_wall_s") or 0.0
    speed = f" ({s['t_end'] / wall:.0f} simulated s per wall s)" if wall > 0 else ""
    rows.append(f"  simulation loop             {wall * 1e3:.2f} ms{speed}")
    return "\n".join(rows)
