"""The soak run (issue 10, item 8): one hour of simulated time, shoulder 2's motion driven back
and forth through its via frames (60 segments of 60 s), built and run like `orc run`. Checked
exactly at the end: logical time is integer microseconds, so the run ends at t = 3600 s to the
bit and the trace has one row per 10 ms control instant; the simulator's memory high-water
mark (wait4 rusage) stays that of a short run. Part of `make test` (about a minute with the
build), alone as `make soak`; the measurements go to build/soak.txt and docs/reliability.md's soak block."""
from __future__ import annotations

import json
import os
import subprocess
import time
from pathlib import Path

import pytest
from doc_blocks import check_block
from sim_runs import ROOT

from orc import compile_file
from orc.sim.build import build

SEGMENTS, SEGMENT_S = 60, 60
MAX_RSS_MB = 64
SHORT_SLACK_MB = 8  # the soak's RSS above the 3 s run's, at most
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
    assert rss < MAX_RSS_MB and rss < short_rss + SHORT_SLACK_MB, (rss, short_rss)
    mb = trace.stat().st_size / 1e6
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "soak.txt").write_text(
        f"{hour} s simulated in {wall:.1f} s wall, {rows} trace rows ({mb:.0f} MB), "
        f"max RSS {rss:.1f} MB (a 3 s run: {short_rss:.1f} MB), end at t = {s['t_end']!r} s exactly, "
        f"{s['warnings']} warnings\n")
    trace.unlink()
    _check_doc(s, rows, {"wall": f"{wall:.0f}", "mb": f"{mb:.0f}", "rss": f"{rss:.1f}", "short_rss": f"{short_rss:.1f}"})


def _check_doc(summary: dict, rows: int, measured: dict[str, str]) -> None:
    """docs/reliability.md's soak block: the simulated length, segments, rows and end exactly;
    the wall time, trace size and memory high-water marks, which depend on the machine, written
    only under ORC_WRITE_DOCS=1 and otherwise held to the bounds this test asserts."""
    body = (f"{SEGMENTS} segments of {SEGMENT_S} s: {SEGMENTS * SEGMENT_S} s of simulated time, {rows:,} trace rows, "
            f"the end `{summary['end_reason']}` at t = {summary['t_end']!r} s exactly (integer logical time), "
            f"{summary['warnings']} warnings. On the machine that last wrote this page: {{wall}} s of wall time, "
            f"a {{mb}} MB trace, the simulator's maximum RSS {{rss}} MB against {{short_rss}} MB for the 3 s run "
            f"(GNU time's wait4); every run asserts below {MAX_RSS_MB} MB and within {SHORT_SLACK_MB} MB of the 3 s run.")
    recorded = check_block("soak", "tests/test_soak.py", body, measured)
    assert float(recorded["rss"]) < MAX_RSS_MB and float(recorded["rss"]) < float(recorded["short_rss"]) + SHORT_SLACK_MB
