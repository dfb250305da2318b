"""Several faults in one run (`orc run --inject A --inject B`), the same in `orc sweep`.

tests/specs/faults.rt (every limit, orc's default T3 for each fault) is built once. Each
expected instant is computed here from the injected instant and the period and offset of the
module whose guard hears the fault (or the declared saturation duration), never copied from
the simulator's output; the first fault to fire decides the end (its T3), the later ones still
raise their own event at their own instant while the robot is being stopped.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from sim_runs import ROOT

from orc import compile_file
from orc.diagnostics import DiagnosticSink
from orc.sim.build import build
from orc.sim.inject import MAX_INJECTIONS, parse_injections
from orc.sim.outcome import EXIT_FAULT
from orc.sim.simulate import simulate

FAULTS = "tests/specs/faults.rt"


@pytest.fixture(scope="module")
def faults_bin() -> tuple[Any, Path]:
    os.chdir(ROOT)
    c = compile_file(FAULTS)
    return c, build(c.files)[0]


def _first_release(c: Any, module: str, t_s: float) -> float:
    """The first release of `module` at or after t_s (s): offset + k * period."""
    timing = c.task.module(module).timing
    t_us, p, o = round(t_s * 1e6), timing.period_us, timing.offset_us
    k = max(0, -(-(t_us - o) // p))
    return (o + k * p) * 1e-6


def _run(compiled: tuple[Any, Path], out: Path, injects: list[str]) -> dict[str, Any]:
    c, binary = compiled
    sink = DiagnosticSink()
    injections = parse_injections(injects, c.context, sink, {})
    assert injections is not None and not sink.items
    args = [a for i in injections for a in ("--inject", i.argument())]
    return simulate(binary, out, quiet=True, extra=args)


def _orc(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "orc", *args], cwd=ROOT, capture_output=True, text=True, env=env)


@pytest.mark.parametrize("order", [1, -1])
def test_two_faults_each_raise_their_own_event(faults_bin: tuple[Any, Path], tmp_path: Path, order: int) -> None:
    """nan:TF.e@1.2s and sensor_dropout:q@1.25s..1.3s: orc_nan at TF's first release from
    1.2 s ends the run (T3); the dropout, during the stop, trips orc_tracking at TF's first
    release from 1.25 s. The order of the options changes nothing."""
    c = faults_bin[0]
    summary = _run(faults_bin, tmp_path, ["nan:TF.e@1.2s", "sensor_dropout:q@1.25s..1.3s"][::order])
    nan_at, drop_at = _first_release(c, "TF", 1.2), _first_release(c, "TF", 1.25)
    assert summary["end_reason"] == "T3:orc_nan"
    assert summary["t_event"] == pytest.approx(nan_at, abs=1e-9)
    assert summary["events"]["orc_nan"] == pytest.approx(nan_at, abs=1e-9)
    assert summary["events"]["orc_tracking"] == pytest.approx(drop_at, abs=1e-9)
    assert summary["t_end"] > drop_at and summary["nan_port"] == "TF.e"


def test_overlapping_windows(faults_bin: tuple[Any, Path], tmp_path: Path) -> None:
    """torque_pulse:3:300Nm@1.0s..1.1s and sensor_dropout:q@1.02s..1.2s overlap: the dropout
    trips orc_tracking first (TF's release from 1.02 s) and decides the end; the pulse, still
    acting under the brake, raises orc_saturation after the declared 50 ms of saturation."""
    c = faults_bin[0]
    summary = _run(faults_bin, tmp_path, ["torque_pulse:3:300Nm@1.0s..1.1s", "sensor_dropout:q@1.02s..1.2s"])
    track_at = _first_release(c, "TF", 1.02)
    assert summary["end_reason"] == "T3:orc_tracking"
    assert summary["t_event"] == pytest.approx(track_at, abs=1e-9)
    saturated = 1.0 + c.task.limits.saturation_us * 1e-6
    tolerance = c.task.base_tick_us * 1e-6 + c.task.module("CO").timing.period_us * 1e-6
    assert abs(summary["events"]["orc_saturation"] - saturated) <= tolerance + 1e-9
    assert summary["saturation_count"][2] > 0 and summary["saturation_count"][:2] == [0, 0]


def test_two_nans_apart_in_time(faults_bin: tuple[Any, Path], tmp_path: Path) -> None:
    """Two one-release NaNs on different ports at different instants: the first port is the
    one named (nan_port), at the first instant."""
    c = faults_bin[0]
    summary = _run(faults_bin, tmp_path, ["nan:TF.lambda@1.3s", "nan:TF.e@0.8s"])
    assert summary["end_reason"] == "T3:orc_nan"
    assert summary["t_event"] == pytest.approx(_first_release(c, "TF", 0.8), abs=1e-9)
    assert summary["nan_port"] == "TF.e"


@pytest.mark.parametrize("texts, message", [
    (["torque_pulse:3:50Nm@1s..2s", "torque_pulse:3:20Nm@1.5s..3s"], "two torque pulses on joint 3 at once"),
    (["nan:TF.e@1s..2s", "nan:TF.e@1.5s"], "two nan injections on TF.e at once"),
    (["nan:TF.e@1.2s", "nan:TF.e@1.2s"], "two nan injections on TF.e at once"),
    (["sensor_dropout:q@1s..2s", "nan:PR.q@1.9s..3s"], "a nan and a sensor_dropout on PR.q at once"),
    (["sensor_dropout:PR.q@1s..2s", "sensor_dropout:q@0.5s..1.01s"], "two sensor_dropout injections on PR.q"),
])
def test_two_faults_on_one_target_at_once_are_refused(faults_bin: tuple[Any, Path], texts: list[str],
                                                      message: str) -> None:
    sink = DiagnosticSink()
    assert parse_injections(texts, faults_bin[0].context, sink, {}) is None
    (d,) = sink.items
    assert message in d.message and d.span.path == "--inject[2]"
    assert d.notes[0].span.path == "--inject[1]"


@pytest.mark.parametrize("text, who", [
    ("nan:TF.e@1.0003s..1.0006s", "'TF' is released (every 10000 us from 0 us)"),
    ("torque_pulse:3:5Nm@1.0001s..1.0002s", "the plant 'PR' takes its command (every 1000 us"),
    ("sensor_dropout:q@1.0001s..1.0002s", "the plant is sampled (every 1000 us"),
])
def test_an_interval_where_the_fault_cannot_act_is_refused(faults_bin: tuple[Any, Path], text: str, who: str) -> None:
    """An interval between two releases of the module (two instants of the plant): the
    injection would never act; said at its interval, from the task's periods (TF every 10 ms)."""
    c = faults_bin[0]
    assert c.task.module("TF").timing.period_us == 10_000 and c.task.base_tick_us == 1000
    sink = DiagnosticSink()
    assert parse_injections([text], c.context, sink, {}) is None
    (d,) = sink.items
    assert f"no instant of the interval is one where {who}" in d.message and d.span.col == text.index("@") + 2


@pytest.mark.parametrize("texts", [
    ["nan:TF.e@1.2s", "nan:TF.e@1.2004s"],  # TF's releases at 1.2 s and 1.21 s: two of them
    ["torque_pulse:3:50Nm@1s..2s", "torque_pulse:3:20Nm@2s..3s"],  # [from, to): apart
    ["torque_pulse:3:50Nm@1s..2s", "torque_pulse:4:20Nm@1s..2s"],  # two joints
    ["nan:TF.e@1s", "nan:TF.e@1.5s"],
    ["sensor_dropout:q@1s..2s", "nan:PR.q@2s..3s", "nan:TF.e@1s..2s", "torque_pulse:1:1Nm@1s..2s"],
])
def test_faults_on_other_targets_or_instants_are_accepted(faults_bin: tuple[Any, Path], texts: list[str]) -> None:
    sink = DiagnosticSink()
    got = parse_injections(texts, faults_bin[0].context, sink, {})
    assert got is not None and not sink.items and len(got) == len(texts)


def test_at_most_the_compiled_in_number(faults_bin: tuple[Any, Path], tmp_path: Path) -> None:
    """orc refuses more --inject than the simulator's fixed table holds; the simulator itself
    refuses one more than kMaxInjections (usage, exit 2) and runs with exactly that many."""
    header = (ROOT / "templates/runtime/orc/faults.hpp").read_text()
    assert int(re.search(r"constexpr int kMaxInjections = (\d+);", header).group(1)) == MAX_INJECTIONS
    texts = [f"nan:TF.e@{k}s" for k in range(1, MAX_INJECTIONS + 2)]
    sink = DiagnosticSink()
    assert parse_injections(texts, faults_bin[0].context, sink, {}) is None
    (d,) = sink.items
    assert f"at most {MAX_INJECTIONS} --inject per run (here {MAX_INJECTIONS + 1})" in d.message
    binary = faults_bin[1]
    numbers = [f"nan:0:{k * 1000000}:-1" for k in range(10, 11 + MAX_INJECTIONS)]
    too_many = [a for n in numbers for a in ("--inject", n)]
    r = subprocess.run([str(binary), "--params", "/dev/null", *too_many], capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr
    summary = simulate(binary, tmp_path, quiet=True, extra=too_many[:-2])  # all after the run's end
    assert summary["end_reason"] == "good_end"


@pytest.mark.parametrize("bad", ["nan:1:2", "nan:0:5:3", "nan:0:-1:-1", "torque_pulse:0:nan:1:2", "nan:0:1:-7"])
def test_the_simulator_refuses_a_malformed_injection(faults_bin: tuple[Any, Path], bad: str) -> None:
    r = subprocess.run([str(faults_bin[1]), "--params", "/dev/null", "--inject", bad], capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr


def test_cli_several_injections(faults_bin: tuple[Any, Path], tmp_path: Path) -> None:
    """`orc run --inject A --inject B`: each text its own diagnostics file; a good pair runs."""
    bad = _orc("run", FAULTS, "-o", str(tmp_path / "x"), "--inject", "nan:TF.e@1.2s",
               "--inject", "torque_pulse:9:50Nm@1s..2s")
    assert bad.returncode == 1 and "--inject[2]:1:14: error: '9' is not a joint: 1 to 6" in bad.stderr
    assert not (tmp_path / "x").exists()
    run = _orc("run", FAULTS, "-o", str(tmp_path / "y"), "--quiet", "--inject", "sensor_dropout:q@1.25s..1.3s",
               "--inject", "nan:TF.e@1.2s")
    assert run.returncode == EXIT_FAULT and "T3:orc_nan at t = 1.200 s" in run.stderr
    events = json.loads((tmp_path / "y" / "summary.json").read_text())["events"]
    assert events["orc_tracking"] == pytest.approx(_first_release(faults_bin[0], "TF", 1.25), abs=1e-9)


def test_sweep_runs_every_point_under_the_injections(faults_bin: tuple[Any, Path], tmp_path: Path) -> None:
    """`orc sweep --inject`: every run of the batch under the same faults (the simulator's
    --batch copies them into each run); sweep.json records them; a bad one is refused first."""
    bad = _orc("sweep", FAULTS, "--grid", "SING.det_s=0.01,0.02", "-o", str(tmp_path / "bad"),
               "--inject", "nan:TF.nope@1s")
    assert bad.returncode == 1 and "--inject:1:5: error: 'TF.nope' is not a numeric output port" in bad.stderr
    assert not (tmp_path / "bad").exists()
    r = _orc("sweep", FAULTS, "--grid", "SING.det_s=0.01,0.02", "--t-max", "1.5", "-o", str(tmp_path / "s"),
             "--inject", "nan:TF.e@1.2s", "--inject", "sensor_dropout:q@1.25s..1.3s")
    assert r.returncode == 0, r.stderr
    study = json.loads((tmp_path / "s" / "sweep.json").read_text())
    assert study["inject"] == ["nan:TF.e@1.2s", "sensor_dropout:q@1.25s..1.3s"]
    nan_at = _first_release(faults_bin[0], "TF", 1.2)
    assert len(study["points"]) == 2
    for p in study["points"]:
        assert p["end_reason"] == "T3:orc_nan" and p["t_event"] == pytest.approx(nan_at, abs=1e-9)
