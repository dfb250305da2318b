"""TF_SE3's posture option (issue 14, 'staying on, tracked'): its checks, and the settings of
docs/targets.md that track shoulder 3 and wrist 3 below 2 cm with joint velocities below
5 rad/s while the robot still stays on the singular set (the claims of tests/reference/claims.py
measured on these runs)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest
from reference.claims import CLAIMS, Run, Runs
from sim_runs import ROOT, run_variant

from orc.diagnostics import Severity
from orc.pipeline import check_file

sys.path.insert(0, str(ROOT / "scripts"))
from claims_table import POSTURE_S3 as SHOULDER_3  # noqa: E402
from claims_table import POSTURE_W3 as WRIST_3  # noqa: E402

STAYS_ON = {"shoulder_3": ("s3.on_z1", "s3.z_up", "s3.detect"), "wrist_3": ("w3.detJ", "w3.q5", "w3.detect")}


def _errors(sets: list[str]) -> list[str]:
    _, _, diags = check_file(str(ROOT / "specs" / "shoulder_3.rt"), sets, str(ROOT))
    return [d.message for d in diags if d.severity is Severity.ERROR]


def test_posture_defaults_and_valid_settings_check_clean() -> None:
    assert _errors([]) == []
    assert _errors(list(SHOULDER_3)) == []


@pytest.mark.parametrize("sets, fragment", [
    (["TF.posture_weight=[2, 0, 0, 0, 0, 0]", "TF.posture_until=3 s"], "must lie in [0, 1]"),
    (["TF.posture_weight=[1, 0, 0, 0, 0, 0]", "TF.posture_from=2 s", "TF.posture_until=1 s"], "must be after"),
    (["TF.posture_weight=[1, 0, 0, 0, 0, 0]", "TF.posture_until=3 s", "TF.y_filter=off"], "needs the y filter"),
    (["TF.posture_weight=[-1, 0, 0, 0, 0, 0]"], "TF.posture_weight"),
])
def test_posture_checks(sets: list[str], fragment: str) -> None:
    assert any(fragment in e for e in _errors(sets)), _errors(sets)


@pytest.mark.parametrize("exp, sets", [("shoulder_3", SHOULDER_3), ("wrist_3", WRIST_3)])
def test_posture_tracks_the_staying_on_runs(exp: str, sets: tuple[str, ...]) -> None:
    run = Run.load(Path(run_variant(exp, sets)))
    s = run.summary
    assert s["end_reason"] == "good_end" and s["warnings"] == 0
    assert s["max_pos_err"] < 0.020, s["max_pos_err"]
    assert max(s["max_qd"]) < 5.0, s["max_qd"]
    by_key = {c.key: c for c in CLAIMS}
    for key in STAYS_ON[exp]:
        text, ok = by_key[key].measure(Runs(run))
        assert ok, f"{key}: {text}"
