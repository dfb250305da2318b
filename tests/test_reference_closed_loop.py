"""Short closed-loop runs of the reference: consistency of the logs and the readings that
must (or must not) work. Each run is a fraction of a second."""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.reference import Options, Robot, experiments, simulate
from tests.reference.closed_loop import untreated
from tests.reference.robot import fk_dh

ROBOT = Robot()
EXP = experiments()
DEFAULT = Options(y_filter="plant")


@pytest.fixture(scope="module")
def sh2():
    return simulate(EXP["shoulder_2"], DEFAULT, ROBOT)


def test_deterministic_and_logged_pose_is_fk(sh2):
    again = simulate(EXP["shoulder_2"], DEFAULT, ROBOT)
    assert np.array_equal(sh2.q, again.q) and np.array_equal(sh2.tau, again.tau)
    assert np.allclose(np.diff(sh2.t), 0.01, atol=1e-12)
    for i in range(0, len(sh2.t), 37):
        T = fk_dh(sh2.q[i])
        assert np.allclose(T[:3, 3], sh2.x6[i], atol=1e-12)
        _, _, J, _ = ROBOT.kinematics(sh2.q[i])
        assert np.linalg.det(J) == pytest.approx(sh2.det[i], abs=1e-12)


def test_detection_at_first_instant_below_det_s(sh2):
    s = sh2.summary
    first = sh2.t[np.argmax(np.abs(sh2.det) < s["det_s"])]
    assert s["t_detect"] == pytest.approx(first)
    assert abs(s["t_detect"] - 0.6) < 0.1
    assert np.all(sh2.lam >= 0) and np.all(sh2.lam <= s["lambda_max"] + 1e-15)


def test_plant_satisfies_dynamics():
    """Re-integrating one control period from the logged state with the logged (held)
    torque by an independent fine explicit midpoint scheme gives the next logged state
    (smooth dynamics: the frictionless default set, so that RK4 is 4th-order accurate)."""
    rb = Robot(source="default")
    sh2 = simulate(EXP["shoulder_2"], DEFAULT, rb)
    for i in (40, 150, 160, 250):
        q, qd, tau = sh2.q[i].copy(), sh2.qd[i].copy(), sh2.tau[i]
        h = 1e-5
        for _ in range(1000):
            a = rb.forward_dynamics(q, qd, tau)
            qm, qdm = q + 0.5 * h * qd, qd + 0.5 * h * a
            q, qd = q + h * qdm, qd + h * rb.forward_dynamics(qm, qdm, tau)
        assert np.allclose(q, sh2.q[i + 1], atol=1e-8)
        assert np.allclose(qd, sh2.qd[i + 1], atol=1e-6)


def test_printed_orientation_sign_diverges():
    good = simulate(EXP["wrist_1"], DEFAULT, ROBOT).summary
    bad = simulate(EXP["wrist_1"], replace(DEFAULT, ori_sign="printed"), ROBOT).summary
    assert good["ori_err_max"] < 0.05 and good["end_reason"] == "done"
    assert bad["ori_err_max"] > 0.5 or bad["joint_limit"]


def test_mu_on_error_dot_is_unstable_at_10ms():
    """Read with mu on e-dot, eq. (4) oscillates at the 10 ms hold: torques saturate and
    the error grows to decimetres (or a joint limit stops the run)."""
    s = simulate(EXP["shoulder_1"], replace(DEFAULT, mu_on="rate"), ROBOT).summary
    assert s["end_reason"] != "done" or s["pos_err_max"] > 0.1
    g = simulate(EXP["shoulder_1"], DEFAULT, ROBOT).summary
    assert g["pos_err_max"] < 0.01


def test_untreated_shoulder_2_is_excessive(sh2):
    u = simulate(EXP["shoulder_2"], untreated(DEFAULT), ROBOT).summary
    t = sh2.summary
    assert u["t_detect"] is None
    assert u["joint_limit"] or max(u["qd_max"]) >= 2 * max(t["qd_max"])
    assert t["end_reason"] == "done" and max(t["qd_max"]) < 10
