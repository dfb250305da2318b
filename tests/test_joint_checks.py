"""`orc check` diagnostics of the joint-space classes: each user error at its file:line:col."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from orc.diagnostics import Severity
from orc.pipeline import check_file

ROOT = Path(__file__).resolve().parents[1]
SCARA = "specs/examples/scara_joint_move.rt"


def _diags(path: str, sets: list[str] | None = None, root: str | None = None):
    _, _, diags = check_file(path, sets or [], root)
    return [(d.severity, d.span.path, d.span.line, d.span.col, d.message) for d in diags]


def _errors(path, sets=None, root=None):
    return [d for d in _diags(path, sets, root) if d[0] is Severity.ERROR]


@pytest.fixture(autouse=True)
def _in_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def test_examples_check_clean():
    for spec in ("scara_joint_move", "aid_v5_joint_ct", "puma560_se3_line", "user_pd", "puma560_joint_pd"):
        assert _diags(f"specs/examples/{spec}.rt") == [], spec


@pytest.mark.parametrize("sets, fragment", [
    (["TG.durations=[2 s]"], "one duration per via configuration"),
    (["TG.durations=[2 s, -1 s]"], "must be positive"),
    (["TG.via=[]"], "at least one configuration"),
    (["TG.via=[[1.2, -0.4, 0.15]]"], "must be a list of 4 values"),
    (["TG.via=[[1, 1, 1, 1] rad]"], "must be in 'm'"),              # joint 3 is prismatic
    (["LIM.margin=[0.01, 0.01, 0.2, 0.01]"], "less than half its range"),
    (["LIM.qd_max=[3, 3, 0, 3]"], "must be positive"),
    (["CO.Kp=[1, 1, 1, 1] N*m/rad"], "must be in"),                  # CT gains are 1/s^2
    (["TRACK.max_pos_err=0"], "must be positive"),
])
def test_set_errors_point_into_the_option(sets, fragment):
    errs = _errors(SCARA, sets)  # a per-joint vector reports each wrong element
    assert errs and all(fragment in e[4] and e[1] == "--set[1]" and e[2] == 1 for e in errs), errs


def test_hold_with_a_trajectory_warns():
    diags = _diags(SCARA, ["TG.mode=hold"])
    assert [d[0] for d in diags] == [Severity.WARNING] and "no effect" in diags[0][4]


def _spec(tmp_path: Path, body: str) -> str:
    (tmp_path / "robots").mkdir()
    shutil.copy(ROOT / "specs/robots/scara_rrpr.robot", tmp_path / "robots")
    spec = tmp_path / "t.rt"
    spec.write_text('use "robots/scara_rrpr.robot";\nrobot_task T on SCARA_RRPR {\n' + body + "}\n")
    return str(spec)


PLANT = """  plant PR : AID_PR { in Gamma: jointvec; out q: jointvec; out qd: jointvec; q0 = [0, 0, 0.1, 0]; }
  module CO : CO_JOINT_PD { in q: jointvec; in qd: jointvec; in qr: jointvec; in dqr: jointvec; out Gamma: jointvec;
    %s }
  module TG : TG_JOINT { in q: jointvec; out qr: jointvec; out dqr: jointvec; mode = hold; }
  PR.q -> CO.q : async/async; PR.qd -> CO.qd : async/async; PR.q -> TG.q : async/async;
  TG.qr -> CO.qr : async/async; TG.dqr -> CO.dqr : async/async; CO.Gamma -> PR.Gamma : async/sync;
"""


def test_pd_gains_follow_the_joint_type(tmp_path):
    ok = _spec(tmp_path, PLANT % "Kp = [100 N*m/rad, 100 N*m/rad, 1000 N/m, 10 N*m/rad];")
    assert _errors(ok, root=str(tmp_path)) == []
    shutil.rmtree(tmp_path / "robots")
    bad = _spec(tmp_path, PLANT % "Kp = [100, 100, 1000, 10] N*m/rad;")
    errs = _errors(bad, root=str(tmp_path))
    assert len(errs) == 1 and "must be in 'kg/s^2'" in errs[0][4] and errs[0][2:4] == (5, 21), errs


def test_speed_event_needs_qd(tmp_path):
    spec = _spec(tmp_path, PLANT % "" + "  observer LIM : OBS_LIMITS { in q: jointvec; emits a, b; }\n"
                 "  PR.q -> LIM.q : async/async;\n  exception a : T3;\n  exception b : T3;\n")
    errs = _errors(spec, root=str(tmp_path))
    assert len(errs) == 1 and "no 'in qd: jointvec' port" in errs[0][4] and errs[0][2] == 9, errs
