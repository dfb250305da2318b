"""The soak run (issue 10, item 8): one hour of simulated time, shoulder 2's motion driven back
and forth through its via frames (60 segments of 60 s), built and run like `orc run`. Checked
exactly at the end: logical time is integer microseconds, so the run ends at t = 3600 s to the
bit and the trace has one row per 10 ms control instant; the simulator's memory high-water
mark (wait4 rusage) stays that of a short run. Part of `make test` (about a minute with the
build), alone as `make soak`; the measurements go to build/soak.txt for docs/reliability.md."""
from __future__ import annotations

import json
import os
import subprocess
import time
from pathlib import Path

import pytest
from sim_runs import ROOT

from orc import compile_file
from orc.sim.build import build

SEGMENTS, SEGMENT_S = 60, 60
MAX_RSS_MB = 64
TIME = "/usr/bin/time"


def _run(binary: Path, out: Path) -> tuple[dict, float, float]:
    """(summary, max RSS in MB, wall s). The RSS comes from GNU time's wait4 on the simulator:
    a child forked from pytest itself would count pytest's pages until its exec."""
    out.mkdir()
    (out / "params.txt").write_text(binary.params or "")  # type: ignore[attr-defined]  # orc.sim.build.Binary
    start = time.monotonic()
    r = subprocess.run([TIME, "-f", "maxrss %M", str(binary), "--params", str(out / "params.txt"),
                        "--trace", str(out / "trace.csv"),
                        "--summary", str(out / "summary.json"), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rss = float(r.stderr.strip().splitlines()[-1].split()[-1]) / 1024
    return json.loads((out / "summary.json").read_text()), rss, time.monotonic() - start


@pytest.mark.skipif(not os.access(TIME, os.X_OK), reason="GNU time measures the memory high-water mark")
def test_one_hour_of_simulated_time(tmp_path: Path) -> None:
    cycle = ["Rd_init", "Rd_int", "Rd_fin", "Rd_int"]
    via = [cycle[i % len(cycle)] for i in range(SEGMENTS)] + ["Rd_init"]
    sets = [f"TG.via=[{', '.join(via)}]", f"TG.durations=[{', '.join([f'{SEGMENT_S} s'] * SEGMENTS)}]"]
    c = compile_file(str(ROOT / "specs/shoulder_2.rt"), sets)
    binary, _ = build(c.files)
    short, short_rss, _ = _run(build(compile_file(str(ROOT / "specs/shoulder_2.rt")).files)[0], tmp_path / "short")
    s, rss, wall = _run(binary, tmp_path / "soak")
    hour = SEGMENTS * SEGMENT_S
    assert s["end_reason"] == "good_end" and s["t_end"] == float(hour)  # exact: integer logical time
    trace = tmp_path / "soak" / "trace.csv"
    with open(trace, "rb") as f:
        rows = sum(1 for _ in f) - 1
        f.seek(-4096, os.SEEK_END)
        last = f.read().splitlines()[-1].decode()
    assert last.split(",")[0] == str(hour) or float(last.split(",")[0]) == float(hour)
    assert rows == hour * 100 + 1  # t = 0, 0.01, ..., 3600 s
    assert rss < MAX_RSS_MB and rss < short_rss + 8, (rss, short_rss)
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "soak.txt").write_text(
        f"{hour} s simulated in {wall:.1f} s wall, {rows} trace rows ({trace.stat().st_size / 1e6:.0f} MB), "
        f"max RSS {rss:.1f} MB (a 3 s run: {short_rss:.1f} MB), end at t = {s['t_end']!r} s exactly, "
        f"{s['warnings']} warnings\n")
    trace.unlink()
