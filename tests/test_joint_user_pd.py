"""A user controller (specs/examples/user_pd.rt, body user_pd.hpp) driving the PUMA 560:
tau = Kp (q_ref - q) - Kd qd + g(q), held over each 1 ms plant step.

Checked against an independent simulation written here: Pinocchio's forward dynamics (ABA,
rotor inertias as armature; the PUMA file has no friction), g(q) from Pinocchio, the command
computed from the state at each step and held, the classical RK4 step. And the analytic
property of PD plus exact gravity compensation without friction: the rest point is q_ref
(V = 1/2 qd^T M qd + 1/2 e^T Kp e decreases, LaSalle), reached here within 2 s."""
from __future__ import annotations

import numpy as np
import pytest

try:
    from joint_runs import run, summary, table
except ImportError:  # tests/ imported as a package
    from tests.joint_runs import run, summary, table

pin = pytest.importorskip("pinocchio")

SPEC = "specs/examples/user_pd.rt"
KP = np.array([200, 400, 200, 40, 40, 40.0])
KD = np.array([60, 120, 40, 8, 8, 8.0])
Q_REF = np.array([0.4, -0.2, 0.5, 0.3, -0.5, 0.4])
Q0 = np.array([0.0, -0.5, 0.3, 0.0, -0.8, 0.0])
H = 1e-3  # s


@pytest.fixture(scope="module")
def trace():
    out = run(SPEC)
    return summary(out), table(out / "trace.csv")


def _simulate(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from tests.support.pinocchio_model import pinocchio_model
    from tests.support.robot_loading import load_robot

    robot = load_robot("specs/robots/puma560.robot")
    assert all(j.viscous == 0 and j.coulomb == 0 for j in robot.joints)
    model = pinocchio_model(robot)
    data = model.createData()

    def acc(q, v, tau):
        return pin.aba(model, data, q, v, tau)

    q, v = Q0.copy(), np.zeros(6)
    qs, vs, taus = [], [], []
    for _ in range(n):
        tau = KP * (Q_REF - q) - KD * v + pin.computeGeneralizedGravity(model, data, q)
        qs.append(q.copy()), vs.append(v.copy()), taus.append(tau)
        k1q, k1v = v, acc(q, v, tau)
        k2q, k2v = v + H / 2 * k1v, acc(q + H / 2 * k1q, v + H / 2 * k1v, tau)
        k3q, k3v = v + H / 2 * k2v, acc(q + H / 2 * k2q, v + H / 2 * k2v, tau)
        k4q, k4v = v + H * k3v, acc(q + H * k3q, v + H * k3v, tau)
        q = q + H / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        v = v + H / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return np.array(qs), np.array(vs), np.array(taus)


def test_run_ends_at_the_time_limit(trace):
    s, _ = trace
    assert s["end_reason"] == "time_limit" and s["t_end"] == pytest.approx(2.0)
    assert s["events"]["joint_lim"] is None and s["events"]["too_fast"] is None


def test_matches_an_independent_simulation(trace):
    _, tr = trace
    n = len(tr["t"])
    assert np.allclose(tr["t"], H * np.arange(n), atol=1e-12)
    q_ref, v_ref, tau_ref = _simulate(n)
    q = np.stack([tr[f"q{i}"] for i in range(1, 7)], 1)
    v = np.stack([tr[f"qd{i}"] for i in range(1, 7)], 1)
    tau = np.stack([tr[f"tau{i}"] for i in range(1, 7)], 1)
    dq, dv, dtau = (np.max(np.abs(a - b)) for a, b in ((q, q_ref), (v, v_ref), (tau, tau_ref)))
    print(f"user PD vs independent simulation over {n} steps: |dq| {dq:.2e} rad, "
          f"|dqd| {dv:.2e} rad/s, |dtau| {dtau:.2e} N*m")
    assert dq < 1e-9 and dv < 1e-8 and dtau < 1e-6


def test_rests_at_the_set_point(trace):
    _, tr = trace
    q_end = np.array([tr[f"q{i}"][-1] for i in range(1, 7)])
    v_end = np.array([tr[f"qd{i}"][-1] for i in range(1, 7)])
    print("final q - q_ref:", np.array2string(q_end - Q_REF, precision=2))
    assert np.max(np.abs(q_end - Q_REF)) < 1e-3 and np.max(np.abs(v_end)) < 1e-2
