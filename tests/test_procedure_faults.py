"""Numerical-fault guards in a Robot-procedure (orc/codegen/fault_guards.py, orc/check/): each
task's guards raise that task's own fault event (`TASK_orc_nan`), so a fault in a module of a
task that is not running is not heard, and one in the running task stops the application by
the task's default T3 (exit 8). specs/procedures/joint_limit.rt: Track drives from 0 s, Back
from 1.04 s (docs/procedures.md); the control period is 10 ms."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SPEC = "specs/procedures/joint_limit.rt"
PERIOD = 0.01  # s, the release period of the modules of both tasks


def test_each_task_s_guards_raise_its_own_fault_event() -> None:
    from orc.pipeline import compile_file

    ctx = compile_file(str(ROOT / SPEC)).context
    assert {"Track_orc_nan", "Back_orc_nan"} <= set(ctx.event_names)
    numeric = {json.loads(p).split(".")[0] for p in ctx.faults["port_names"]}  # modules with a numeric output
    guarded = [step for step in ctx.steps if step.name in numeric]
    assert {s.name.split("_", 1)[0] for s in guarded} == {"Track", "Back"}
    for step in ctx.steps:
        raised = {e.name for e in step.events if e.name.endswith("_orc_nan")}
        want = {f"{step.name.split('_', 1)[0]}_orc_nan"} if step.name in numeric else set()
        assert raised == want, (step.name, raised)
    plant = {h.name for h in ctx.faults["instant"] if h.name.endswith("_orc_nan")}
    assert plant == {"Track_orc_nan", "Back_orc_nan"}  # the shared plant: every task's


def _run(tmp_path: Path, inject: str) -> tuple[int, dict]:
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "orc", "run", SPEC, "-o", str(out), "--quiet", "--inject", inject],
                       cwd=ROOT, capture_output=True, text=True, timeout=900)
    return r.returncode, json.loads((out / "summary.json").read_text())


def test_a_fault_in_the_running_task_stops_the_application(tmp_path: Path) -> None:
    code, s = _run(tmp_path, "nan:Track_TF.e@0.5s")
    assert code == 8 and s["end_reason"] == "T3:Track.orc_nan" and s["nan_port"] == "Track_TF.e"
    assert s["t_event"] == pytest.approx(0.5, abs=PERIOD)


def test_a_fault_in_a_task_not_yet_running_is_not_heard(tmp_path: Path) -> None:
    code, s = _run(tmp_path, "nan:Back_CO.Gamma@0.5s")  # Back drives only from 1.04 s
    assert code == 0 and s["end_reason"] == "good_end" and s["t_end"] == pytest.approx(2.54, abs=PERIOD)
