"""Robots of any size and joint type (issue 8, item 3): chains of 1, 3 and 12 joints, every
third one prismatic, written here, moved by TG_JOINT + CO_JOINT_CT + AID_PR.

Independent checks: the commanded motion is a rest-to-rest quintic of amplitude dq over T, whose
peak speed is 15/8 dq / T (analytic); computed torque at the plant's 1 ms step tracks it within
1 %. Units in trace.json and the summary follow each joint's type (m, m/s, N for prismatic).
A 13-joint robot is a diagnostic.
"""
from __future__ import annotations

import functools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orc.sim.trace import read_trace

T_MOVE = 0.5  # s
STEP_REVOLUTE, STEP_PRISMATIC = 0.3, 0.05  # rad, m


def _prismatic(i: int) -> bool:
    return i % 3 == 2


def robot_text(n: int) -> str:
    joints = []
    for i in range(n):
        kind, rng = ("prismatic", "[-0.2, 0.2]") if _prismatic(i) else ("revolute", "[-3, 3]")
        friction = "1 N*s/m" if _prismatic(i) else "0.1 N*m*s/rad"
        joints.append(f"  joint j{i + 1} : {kind} {{ alpha = {'pi/2' if i % 2 else '0'}; d = 0.1 m; "
                      f"range = {rng}; mass = 1 kg; com = [0.05, 0, 0] m; "
                      f"inertia = [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]] kg*m^2; viscous = {friction}; }}")
    return f"robot CHAIN{n} {{\n" + "\n".join(joints) + "\n}\n"


def targets(n: int) -> list[float]:
    return [STEP_PRISMATIC if _prismatic(i) else STEP_REVOLUTE for i in range(n)]


def task_text(n: int) -> str:
    vec = lambda xs: "[" + ", ".join(str(x) for x in xs) + "]"  # noqa: E731
    return f'''use "chain{n}.robot";
robot_task Move on CHAIN{n} {{
  module TG : TG_JOINT {{
    in q: jointvec; out qr: jointvec; out dqr: jointvec; out ddqr: jointvec; out done: event;
    via = [{vec(targets(n))}]; durations = [{T_MOVE} s];
  }}
  module CO : CO_JOINT_CT {{
    in q: jointvec; in qd: jointvec; in qr: jointvec; in dqr: jointvec; in ddqr: jointvec;
    out Gamma: jointvec; Kp = {vec([400] * n)}; Kd = {vec([40] * n)};
  }}
  plant PR : AID_PR {{ in Gamma: jointvec; out q: jointvec; out qd: jointvec; q0 = {vec([0.0] * n)}; }}
  observer PREC : OBS_PREC {{ emits start; }}
  PR.q -> TG.q : async/async;
  PR.q -> CO.q : async/async;
  PR.qd -> CO.qd : async/async;
  TG.qr -> CO.qr : async/async;
  TG.dqr -> CO.dqr : async/async;
  TG.ddqr -> CO.ddqr : async/async;
  CO.Gamma -> PR.Gamma : async/sync;
  precondition start;
  postcondition TG.done;
  timing {{ TG: period 1 ms; CO: period 1 ms; }}
}}
'''


def orc(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "orc", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


@functools.cache
def run(n: int, root: Path) -> Path:
    (root / f"chain{n}.robot").write_text(robot_text(n))
    (root / f"move{n}.rt").write_text(task_text(n))
    r = orc("run", f"move{n}.rt", "-o", f"run{n}", cwd=root)
    assert r.returncode == 0, r.stderr
    return root / f"run{n}"


@pytest.fixture(scope="module")
def root(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("sizes")


@pytest.mark.parametrize("n", [1, 3, 12])
def test_chain_moves_and_peaks_at_the_quintic_speed(root: Path, n: int) -> None:
    out = run(n, root)
    tr = read_trace(out / "trace.csv")
    s = json.loads((out / "summary.json").read_text())
    assert s["end_reason"] == "good_end" and len(s["max_qd"]) == n
    for i, dq in enumerate(targets(n)):
        peak = 15 / 8 * dq / T_MOVE  # rad/s or m/s
        assert abs(np.abs(tr[f"qd{i + 1}"]).max() / peak - 1) < 0.01, (n, i)
        assert abs(tr[f"q{i + 1}"][-1] - dq) < 0.01 * dq, (n, i)


@pytest.mark.parametrize("n", [3, 12])
def test_units_follow_the_joint_types(root: Path, n: int) -> None:
    described = json.loads((run(n, root) / "trace.json").read_text())
    units = {c["name"]: c["unit"] for c in described["columns"]}
    for i in range(n):
        want = ("m", "m/s", "N") if _prismatic(i) else ("rad", "rad/s", "N*m")
        assert (units[f"q{i + 1}"], units[f"qd{i + 1}"], units[f"tau{i + 1}"]) == want
        assert described["joints"][i]["type"] == ("prismatic" if _prismatic(i) else "revolute")


def test_thirteen_joints_are_a_diagnostic(tmp_path: Path) -> None:
    (tmp_path / "chain13.robot").write_text(robot_text(13))
    (tmp_path / "move13.rt").write_text(task_text(13))
    r = orc("check", "move13.rt", cwd=tmp_path)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "chain13.robot:14:" in r.stderr and "robots of 1 to 12 joints" in r.stderr
