"""Bounded work (issue 10, item 2), front end and automaton: every case ends quickly with a
diagnostic (exit 1), never a traceback, a hang or unbounded memory."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sim_runs import ROOT

PY = sys.executable


def orc(*args: str, cwd: Path, timeout: float = 60) -> tuple[subprocess.CompletedProcess, float]:
    start = time.monotonic()
    r = subprocess.run([PY, "-m", "orc", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    return r, time.monotonic() - start


def _module(body: str, inputs: str = "S") -> str:
    return f"module M:\ninput {inputs};\noutput O;\n{body}\nend module\n"


def _failed(r: subprocess.CompletedProcess, *needles: str) -> None:
    assert r.returncode == 1, r.stderr
    assert "Traceback" not in r.stderr
    for n in needles:
        assert n in r.stderr, r.stderr


def test_twenty_parallel_awaits_stop_at_the_transition_limit(tmp_path: Path) -> None:
    n = 20
    body = "[ " + " || ".join(f"await S{i}" for i in range(n)) + " ];\nemit O"
    (tmp_path / "par.strl").write_text(_module(body, ", ".join(f"S{i}" for i in range(n))))
    r, took = orc("esterel", "par.strl", "--inputs", "S0", cwd=tmp_path)
    _failed(r, "par.strl:1:1: error: the automaton of 'M' grows past the limit",
            "more than 100000 transitions", "note: waiting here: await S0")
    assert took < 30


def test_a_count_past_64_bits_is_refused_at_once(tmp_path: Path) -> None:
    (tmp_path / "c.strl").write_text(_module("await 99999999999999999999 S;\nemit O"))
    r, took = orc("esterel", "c.strl", "--inputs", "S", cwd=tmp_path)
    _failed(r, "c.strl:4:7: error: a delay count must fit in a 64-bit counter")
    assert took < 10


@pytest.mark.parametrize("count", ["5000", "1000000"])
def test_a_large_delay_count_is_a_counter_built_at_once(tmp_path: Path, count: str) -> None:
    (tmp_path / "c.strl").write_text(_module(f"await {count} S;\nemit O"))
    r, took = orc("esterel", "c.strl", "--states", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "states 3 (3 before minimisation)" in r.stdout and f"[c1 := {count}]" in r.stdout
    assert took < 10


def test_deep_nesting_is_a_diagnostic(tmp_path: Path) -> None:
    (tmp_path / "n.strl").write_text(_module("[" * 200 + "emit O" + "]" * 200))
    r, _ = orc("esterel", "n.strl", "--inputs", "S", cwd=tmp_path)
    _failed(r, "error: input nested too deeply")


def test_handling_an_undeclared_trap_is_a_diagnostic(tmp_path: Path) -> None:
    (tmp_path / "t.strl").write_text(_module("trap T in exit T handle U do emit O end"))
    r, _ = orc("esterel", "t.strl", "--inputs", "S", cwd=tmp_path)
    _failed(r, "t.strl:4:18: error: 'handle U' names no trap of this declaration")


@pytest.mark.parametrize("cmd", [["check"], ["esterel"], ["model", "--q", "0"], ["compile"]])
def test_only_regular_files_are_read(tmp_path: Path, cmd: list[str]) -> None:
    os.mkfifo(tmp_path / "fifo.rt")
    for target in ("fifo.rt", "/dev/zero"):
        r, took = orc(cmd[0], target, *cmd[1:], cwd=tmp_path, timeout=20)
        _failed(r, f"cannot read '{target}'")
        assert took < 10


def test_a_use_or_a_user_body_that_is_a_pipe_is_a_diagnostic(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "pipe.robot")
    os.mkfifo(tmp_path / "body.hpp")
    (tmp_path / "a.rt").write_text('use "pipe.robot";\n')
    r, _ = orc("check", "a.rt", cwd=tmp_path, timeout=20)
    _failed(r, "a.rt:1:1: error: cannot read 'pipe.robot': not a regular file")
    spec = (ROOT / "specs/examples/tracking_guard.rt").read_text()
    (tmp_path / "g.rt").write_text(spec.replace('"../', f'"{ROOT}/specs/').replace('user "tracking_guard.hpp"', 'user "body.hpp"'))
    r, _ = orc("check", "g.rt", "--root", "/", cwd=tmp_path, timeout=20)
    _failed(r, "cannot read its body 'body.hpp': not a regular file")


def test_sixteen_preconditions_fail_at_check_time(tmp_path: Path) -> None:
    """`orc check` passed at once while `orc compile` ran for minutes: check builds the ATR."""
    evs = ", ".join(f"p{i}" for i in range(16))
    text = (ROOT / "specs/common/se3_tracking.rt").read_text()
    text = text.replace('"../robots/', f'"{ROOT}/specs/robots/').replace("template robot_task SE3Tracking", "robot_task Big")
    text = text.replace("  observer SING : OBS_SING {", f'  observer U : user "u.hpp" {{ in e: vec6; emits {evs}; }}\n'
                        "  observer SING : OBS_SING {")
    text = text.replace("precondition start, init_ok;", f"precondition start, init_ok, {evs};")
    text = text.replace("  TF.e -> PREC.e : async/async;", "  TF.e -> PREC.e : async/async;\n  TF.e -> U.e : async/async;")
    s2 = (ROOT / "specs/shoulder_2.rt").read_text()  # its constants and settings, in place
    consts = "\n".join(line for line in s2.splitlines() if line.startswith("const "))
    settings = s2[s2.index("{", s2.index("robot_task")) + 1:s2.rindex("}")]
    text = text.replace("robot_task Big on AID_V5 {", consts + "\nrobot_task Big on AID_V5 {\n" + settings)
    (tmp_path / "big.rt").write_text(text)
    (tmp_path / "u.hpp").write_text("int compute(orc::Micros) noexcept { return orc::kOk; }\n")
    r, took = orc("check", "big.rt", "--root", "/", cwd=tmp_path)
    _failed(r, "error: the automaton of 'Big' grows past the limit", "waiting here: await start")
    assert took < 30


# ---------------------------------------------------------------- the run: horizon, time, trace
def test_a_run_beyond_the_horizon_is_refused_at_check_time_with_its_span(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text("previous")
    for durations, total in (("[1e9 s, 1e9 s]", "2e+09 s"), ("[1e12 s, 1e12 s]", "2e+12 s")):
        r, took = orc("run", "specs/wrist_2.rt", "--set", f"TG.durations={durations}", "-o", str(out), cwd=ROOT)
        _failed(r, f"--set[1]:1:14: error: 'TG.durations' add up to {total}", "horizon of 7200 s")
        assert took < 10 and (out / "summary.json").read_text() == "previous"
    spec = (ROOT / "specs/wrist_2.rt").read_text().replace('use "common/', f'use "{ROOT}/specs/common/')
    (tmp_path / "long.rt").write_text(spec.replace("TG.durations = [3 * 90 / 210 s, 3 * 120 / 210 s];",
                                                   "TG.durations = [7200 s, 1 s];"))
    r, _ = orc("check", "long.rt", "--root", "/", cwd=tmp_path)
    _failed(r, "long.rt:15:18: error: 'TG.durations' add up to 7201 s")


def test_horizon_option_widens_or_narrows_the_bound(tmp_path: Path) -> None:
    longer = ["--set", "TG.durations=[4000 s, 1 s]"]
    r, _ = orc("compile", "specs/wrist_2.rt", *longer, "--horizon", "3 h", "-o", str(tmp_path / "g"), cwd=ROOT)
    assert r.returncode == 0, r.stderr
    r, _ = orc("compile", "specs/wrist_2.rt", "--horizon", "4 s", "-o", str(tmp_path / "g"), cwd=ROOT)
    _failed(r, "error: 'TG.durations' add up to 3 s", "horizon of 4 s")
    for bad in ("3 parsecs", "1e30 h", "-1 s", "\u0661\u0665 s"):
        r, _ = orc("compile", "specs/wrist_2.rt", "--horizon", bad, cwd=ROOT)
        _failed(r, "orc: error: --horizon:")


def test_time_values_beyond_int64_microseconds_are_diagnostics(tmp_path: Path) -> None:
    for period in ("1e15 s", "1e300 s"):
        (tmp_path / "t.rt").write_text(f'use "{ROOT}/specs/shoulder_2.rt";\n'
                                       f"robot_task X extends SE3Tracking {{ timing {{ CO: period {period}; }} }}\n")
        r, _ = orc("check", "t.rt", "--root", "/", cwd=tmp_path)
        _failed(r, "t.rt:2:56: error: 'period' of 'CO'")


def test_a_trace_past_its_size_limit_is_refused_before_the_build(tmp_path: Path) -> None:
    start = time.monotonic()
    r = subprocess.run([PY, "-m", "orc", "run", "specs/wrist_2.rt", "-o", str(tmp_path / "r")], cwd=ROOT,
                       capture_output=True, text=True, env={**os.environ, "ORC_MAX_TRACE_BYTES": "100000"})
    _failed(r, "orc: error: the trace of this run could take 1 MB (501 rows of 43 numbers, to t = 5 s)")
    assert time.monotonic() - start < 10 and not (tmp_path / "r").exists()
