"""CO_JOINT_PD with TG_JOINT on the PUMA 560 (specs/examples/puma560_joint_pd.rt), against an
independent simulation written here: the closed-form quintic from q0, tau = Kp (qr - q) +
Kd (dqr - qd) + g(q) with g from Pinocchio, held over each 1 ms step, Pinocchio's ABA and the
classical RK4 step. `TG.mode = hold`: the arm stays at q0 with tau = g(q0) (no friction)."""
from __future__ import annotations

import numpy as np
import pytest

try:
    from joint_runs import quintic, run, summary, table
except ImportError:  # tests/ imported as a package
    from tests.joint_runs import quintic, run, summary, table

pin = pytest.importorskip("pinocchio")

SPEC = "specs/examples/puma560_joint_pd.rt"
Q0 = np.array([0.0, -0.5, 0.3, 0.0, -0.8, 0.0])
VIA = np.array([0.5, -0.2, 0.6, 0.4, -0.4, 0.5])
T = 1.5
KP = np.array([300, 600, 300, 50, 50, 50.0])
KD = np.array([80, 160, 60, 10, 10, 10.0])
H = 1e-3


def _model():
    from tests.support.pinocchio_model import pinocchio_model
    from tests.support.robot_loading import load_robot

    model = pinocchio_model(load_robot("specs/robots/puma560.robot"))
    return model, model.createData()


def _columns(tr, name):
    return np.stack([tr[f"{name}{i}"] for i in range(1, 7)], 1)


def _rk4(model, data, q, v, tau):
    def acc(qq, vv):
        return pin.aba(model, data, qq, vv, tau)

    k1q, k1v = v, acc(q, v)
    k2q, k2v = v + H / 2 * k1v, acc(q + H / 2 * k1q, v + H / 2 * k1v)
    k3q, k3v = v + H / 2 * k2v, acc(q + H / 2 * k2q, v + H / 2 * k2v)
    k4q, k4v = v + H * k3v, acc(q + H * k3q, v + H * k3v)
    return q + H / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), v + H / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)


def test_quintic_tracking_matches_an_independent_simulation():
    out = run(SPEC)
    s, tr = summary(out), table(out / "trace.csv")
    assert s["end_reason"] == "good_end" and s["t_end"] == pytest.approx(T)
    model, data = _model()
    t = tr["t"]
    qr, dqr, _ = quintic(Q0, VIA, t, T)
    q, v, qs = Q0.copy(), np.zeros(6), []
    for k in range(len(t)):
        qs.append(q.copy())
        tau = KP * (qr[k] - q) + KD * (dqr[k] - v) + pin.computeGeneralizedGravity(model, data, q)
        q, v = _rk4(model, data, q, v, tau)
    dq = np.max(np.abs(_columns(tr, "q") - np.array(qs)))
    dref = np.max(np.abs(_columns(tr, "qr") - qr))
    print(f"CO_JOINT_PD vs independent simulation: |dq| {dq:.2e} rad, |dqr| {dref:.2e} rad; "
          f"max |qr - q| {np.array2string(np.array(s['max_joint_err']), precision=2)} rad")
    assert dref < 1e-12 and dq < 1e-9


def test_hold_keeps_the_configuration_at_activation():
    out = run(SPEC, ("TG.mode=hold",))
    s, tr = summary(out), table(out / "trace.csv")
    assert s["end_reason"] == "time_limit" and s["events"]["TG.done"] is None
    model, data = _model()
    g = pin.computeGeneralizedGravity(model, data, Q0)
    assert np.max(np.abs(_columns(tr, "q") - Q0)) < 1e-12
    assert np.max(np.abs(_columns(tr, "qr") - Q0)) == 0.0
    assert np.max(np.abs(_columns(tr, "tau")[1:] - g)) < 1e-9
