"""`orc run --realtime` on shoulder trajectory 2 (one build, about 3.1 s of real time) against
the logical-time run (tests/traces/shoulder_2.csv, written by `make golden`). The comparison is
docs/timing.md "Real-time target / agreement": it holds on a loaded machine because its
tolerances grow with the jitter measured in the run itself; deadline misses are reported, not
asserted."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from orc.check.schedule import analyse
from orc.pipeline import compile_file

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "shoulder_2.rt"
LOGICAL = ROOT / "tests" / "traces" / "shoulder_2.csv"
JOINTS = 6


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("rt") / "run"


@pytest.fixture(scope="module")
def run(out: Path) -> tuple[dict[str, Any], list[dict[str, str]], str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-m", "orc", "run", str(SPEC), "--realtime", "--duration", "3.5",
                           "-o", str(out), "--quiet"], capture_output=True, text=True, env=env, timeout=600, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    return json.loads((out / "summary.json").read_text()), _rows(out / "trace.csv"), proc.stderr


def _us(t: str) -> int:
    return round(float(t) * 1e6)


def test_it_reports_its_jitter_and_its_policy(run: tuple[dict[str, Any], list[dict[str, str]], str]) -> None:
    summary, _, stderr = run
    names = {m.name for m in compile_file(str(SPEC)).task.modules}
    assert set(summary["release_jitter_us"]) == names  # every module and the plant
    for name, (p50, p99, mx) in summary["release_jitter_us"].items():
        assert 0 <= p50 <= p99 <= mx, name
        assert summary["releases"][name] > 0
    assert summary["scheduling"] in ("SCHED_FIFO", "default (SCHED_FIFO not permitted)")
    assert ("SCHED_FIFO not permitted" in stderr) == (summary["scheduling"] != "SCHED_FIFO")


def test_no_event_is_lost_or_reordered(run: tuple[dict[str, Any], list[dict[str, str]], str]) -> None:
    summary, rows, _ = run
    assert summary["events_lost"] == 0
    assert summary["events_emitted"] == summary["events_received"]  # counted in each thread
    assert sum(summary["events_emitted"].values()) >= 4  # start, init_ok, sing_in, TG.done at least
    assert summary["instants_out_of_order"] == 0
    # the logical run's events, in order, are in the real-time run's, in the same order
    seq = [e for r in rows for e in r["events"].split()]
    logical = [e for r in _rows(LOGICAL) for e in r["events"].split()]
    it = iter(seq)
    assert all(e in it for e in logical), (logical, seq)


def _tolerance(summary: dict[str, Any]) -> tuple[int, int]:
    """(extra latency bound in us, activation-shift bound in us): along the longest sensing-
    to-command chain each module may take its producer's value of the previous release (one
    period each), and each release is late by at most the largest jitter measured; in logical
    time the chain runs within one instant."""
    task = compile_file(str(SPEC)).task
    period = {m.name: m.timing.period_us for m in task.modules}
    chain = max(analyse(task).chains, key=lambda c: len(c.modules)).modules
    jitter = max(summary["release_jitter_us"][m][2] for m in chain)
    plant = next(m.name for m in task.modules if m.role == "plant")
    return sum(period[m] for m in chain) + period[plant] + jitter, sum(period[m] for m in chain) + jitter


def test_final_state_agrees_with_logical_time(run: tuple[dict[str, Any], list[dict[str, str]], str]) -> None:
    summary, rows, _ = run
    logical = _rows(LOGICAL)
    lag_us, shift_bound_us = _tolerance(summary)
    assert summary["end_reason"] == "good_end" and "GoodEnd" in logical[-1]["events"]
    assert rows[-1]["state"] == logical[-1]["state"]
    # activation comes later by the first-value waits only; times are compared after that shift
    t_act = next(_us(r["t"]) for r in rows if "Activate" in r["events"].split())
    shift = t_act - next(_us(r["t"]) for r in logical if "Activate" in r["events"].split())
    assert 0 <= shift <= shift_bound_us
    tg_period = next(m.timing.period_us for m in compile_file(str(SPEC)).task.modules if m.name == "TG")
    t_end_logical = _us(logical[-1]["t"])
    assert t_end_logical <= round(summary["t_event"] * 1e6) - shift <= t_end_logical + tg_period
    # positions: |q_rt(t + shift) - q_logical(t)| <= max |qdot_logical| * lag, at every logical row
    by_t = {_us(r["t"]): r for r in rows}
    compared = 0
    for j in range(1, JOINTS + 1):
        tol = max(abs(float(r[f"qd{j}"])) for r in logical) * lag_us * 1e-6
        for r in logical[:-1]:
            rt = by_t.get(_us(r["t"]) + shift)
            if rt is not None:
                compared += 1
                assert abs(float(rt[f"q{j}"]) - float(r[f"q{j}"])) <= tol, (j, r["t"], tol)
        assert abs(float(rows[-1][f"q{j}"]) - float(logical[-1][f"q{j}"])) <= tol, (j, tol)
    assert compared >= JOINTS * (len(logical) - 1) // 2


@pytest.mark.parametrize("duration", ["0", "-1", "4000"])
def test_a_bad_duration_is_an_error_before_anything_is_built(tmp_path: Path, duration: str) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-m", "orc", "run", str(SPEC), "--realtime", "--duration", duration,
                           "-o", str(tmp_path / "out")], capture_output=True, text=True, env=env, timeout=120, cwd=ROOT)
    assert proc.returncode == 1 and proc.stderr.startswith("orc: error: --duration:"), proc.stderr
    assert not (tmp_path / "out").exists()


def test_a_trace_past_its_size_limit_is_refused_before_the_build(tmp_path: Path) -> None:
    """ORC_MAX_TRACE_BYTES bounds the real-time trace as it bounds `orc run`'s, over the
    `--duration` (shoulder 2's trace: 43 numbers a row every 10 ms, at most 1.5 kB a row)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "ORC_MAX_TRACE_BYTES": "100000"}
    proc = subprocess.run([sys.executable, "-m", "orc", "run", str(SPEC), "--realtime", "--duration", "2.5",
                           "-o", str(tmp_path / "r")], capture_output=True, text=True, env=env, timeout=120, cwd=ROOT)
    assert proc.returncode == 1, proc.stderr
    assert "orc: error: the trace of this run could take" in proc.stderr and "(251 rows of 43 numbers, to t = 2.5 s)" in proc.stderr
    assert "built" not in proc.stderr and "reusing" not in proc.stderr and not (tmp_path / "r").exists()


def test_the_binary_keeps_its_trace_under_max_trace_bytes(run: tuple[dict[str, Any], list[dict[str, str]], str],
                                                         out: Path, tmp_path: Path) -> None:
    """The built real-time simulator run by hand with --max-trace-bytes: the rows after the one
    that crossed the cap are not written, and summary.json's trace_rows counts the rows kept."""
    from orc.cli.run_realtime import realtime_files, realtime_toolchain
    from orc.sim.build import build

    binary, cached = build(realtime_files(compile_file(str(SPEC))), tc=realtime_toolchain(), progress=False)
    assert cached  # the module's run built it
    cap = 20000
    proc = subprocess.run([str(binary), "--trace", str(tmp_path / "t.csv"), "--summary", str(tmp_path / "s.json"),
                           "--params", str(out / "params.txt"), "--t-max", "1.0", "--quiet", "--max-trace-bytes", str(cap)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    lines = (tmp_path / "t.csv").read_text().splitlines(keepends=True)
    written = sum(len(x) for x in lines)
    assert cap < written <= cap + max(len(x) for x in lines)  # stopped at the row that crossed it
    assert sum(len(x) for x in lines[:-1]) <= cap
    assert json.loads((tmp_path / "s.json").read_text())["trace_rows"] == len(lines) - 1 < 101
    assert "of 101 rows written" in proc.stderr
