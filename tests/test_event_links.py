"""Module-to-module `event` connections (`TICK.pulse -> COUNT.go : event`) in the logical, timed
and real-time targets (orc/codegen/event_links.py). Before, `orc check` accepted them and no
simulator copied them: the reader's port stayed false.

The expected counts come from a small Python model of the latch semantics (docs/language.md,
"Connections"), run over the release instants computed from the task's periods: at each instant
the released modules in the scheduler's order; the writer's raising job posts, the reader's job
takes (and counts) what was posted before it."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from sim_runs import ROOT

from orc.check.schedule import data_flow_order
from orc.pipeline import compile_file

SPEC = ROOT / "tests" / "specs" / "event_link.rt"
WRITER, READER = "TICK", "COUNT"


def _run(task: str, out: Path, *options: str, exit_code: int = 0) -> list[dict[str, str]]:
    proc = subprocess.run([sys.executable, "-m", "orc", "run", str(SPEC), "--task", task, "-o", str(out), "--quiet",
                           *options], capture_output=True, text=True, cwd=ROOT, timeout=600,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.returncode == exit_code, proc.stderr
    with open(out / "trace.csv") as f:
        return list(csv.DictReader(f))


def _expected(task_name: str, t_end_us: int) -> dict[int, float]:
    """n after every instant (us) up to t_end_us, by the latch model."""
    task = compile_file(str(SPEC), task=task_name).task
    period = {m.name: m.timing.period_us for m in task.modules}
    stride = int(next(p.value for m in task.modules if m.name == WRITER for p in m.params if p.name == "stride"))
    order = [m for m in data_flow_order(task) if m in (WRITER, READER)]
    latch, n, jobs, out = False, 0.0, 0, {}
    step = min(period[WRITER], period[READER])
    for t in range(0, t_end_us + 1, step):
        for m in order:
            if t % period[m]:
                continue
            if m == WRITER:
                latch |= jobs % stride == stride - 1
                jobs += 1
            elif latch:
                n, latch = n + 1, False
        out[t] = n
    return out


def _at(expected: dict[int, float], t: int) -> float:
    """n at t: after the last instant at or before t (the last row may fall between instants)."""
    return expected[max(k for k in expected if k <= t)]


def _counts(rows: list[dict[str, str]]) -> dict[int, float]:
    return {round(float(r["t"]) * 1e6): float(r[f"{READER}.n"]) for r in rows}


@pytest.mark.parametrize("task", ["EventLink", "EventLinkFast"])
def test_logical_time_delivers_each_event_once(task: str, tmp_path: Path) -> None:
    seen = _counts(_run(task, tmp_path / "r"))
    expected = _expected(task, max(seen))
    assert seen == {t: _at(expected, t) for t in seen}
    assert seen[max(seen)] >= 99  # about one event per 30 ms over 3 s: not a stuck or doubled port


def test_timed_simulation_delivers_at_job_boundaries(tmp_path: Path) -> None:
    """--timed: the writer posts at its job's completion (100 us after its release), the reader
    takes at its job's start; EventLink's instants are 10 ms apart, so each reader job sees what
    it sees in logical time. A trace row at a reader's release may be written before that job
    starts (higher-priority jobs first): there it may show the count before the job."""
    seen = _counts(_run("EventLink", tmp_path / "r", "--timed"))
    expected = _expected("EventLink", max(seen))
    reader_us = compile_file(str(SPEC), task="EventLink").task.module(READER).timing.period_us
    for t, n in seen.items():
        allowed = {_at(expected, t), _at(expected, t - 10_000)} if t % reader_us == 0 and t else {_at(expected, t)}
        assert n in allowed, (t, n, allowed)


def test_realtime_target_delivers_each_event_once(tmp_path: Path) -> None:
    """The real-time target: latches shared by the threads (atomics). Releases jitter, so the
    count may lag by one at a row; never more than one event per reader job, none lost at the end."""
    rows = _run("EventLink", tmp_path / "r", "--realtime", "--duration", "1", exit_code=6)  # 6: ended by --duration
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    seen = _counts(rows)
    expected = _expected("EventLink", max(seen))
    for t, n in seen.items():
        assert _at(expected, t) - 1 <= n <= _at(expected, t), (t, n, _at(expected, t))
    increments = [b - a for a, b in zip(list(seen.values()), list(seen.values())[1:])]
    assert all(d in (0.0, 1.0) for d in increments)
    assert seen[max(seen)] >= _at(expected, max(seen)) - 1 >= 30 and summary["events_lost"] == 0
