"""Computed-torque tracking on the AID-V5 with the exact model (specs/examples/aid_v5_joint_ct.rt
at 1 ms, aid_v5_joint_ct_10ms.rt at 10 ms), on a copy of the robot without Coulomb friction.

Why the copy: with Coulomb friction the RK4 steps integrate through sign(qd) flips near zero
speed (at the start and the end of the rest-to-rest motion) and the controller compensates the
sign measured at the last sample; the stick-slip this causes dominates the error (9e-3 rad on
joint 6 at 1 ms). Without it the closed loop is smooth and the error is the zero-order hold's.

The bound, derived here and computed independently of orc (closed-form quintic, Pinocchio):
on a step [t_k, t_k + h) the command is held, so qdd(t) = a_k + delta(t) with a_k = ddqr_k +
Kd (dqr_k - qd_k) + Kp (qr_k - q_k) the commanded acceleration (exact at t_k: exact model)
and the reference moves on, ddqr(t) = ddqr_k + rho(t). Then e = qr - q obeys
    e'' = -Kd e'_k - Kp e_k + w(t),   |w(t)| <= (J + D) (t - t_k),
J = max |d3 qr / dt3| = 60 |dq| / T^3 (the quintic's jerk, largest at the ends) and
D = max |d/dt M^-1 (tau_k - N(q, qd))| = max |M^-1 (dRNEA/dq qd + (dRNEA/dqd + F_v) qdd)|
along the motion (Pinocchio's RNEA derivatives at the logged q, qd and the reference qdd).
Over one step w adds at most (J + D) h^2 / 2 to e' and (J + D) h^3 / 6 to e; the sampled loop
x_{k+1} = A x_k + (those) with A the ZOH double integrator under the gains gives
    |e_k| <= (J + D) sum_j (|A^j[0,0]| h^3 / 6 + |A^j[0,1]| h^2 / 2)  ~  (J + D) h / (2 Kp)
(the continuous limit: the impulse response of 1/(s^2 + Kd s + Kp) integrates to 1/Kp when
critically damped). The error is first order in h: ten times larger at 10 ms.
"""
from __future__ import annotations

import os
import re

import numpy as np
import pytest

try:
    from joint_runs import ROOT, quintic, run, summary, table
    from scratch import scratch
except ImportError:  # tests/ imported as a package
    from tests.joint_runs import ROOT, quintic, run, summary, table
    from tests.scratch import scratch

pin = pytest.importorskip("pinocchio")

Q0 = np.array([0.0, -1.0, 1.2, 0.0, -0.8, 0.0])
VIA = np.array([0.5, -0.6, 0.7, 0.6, -0.3, -0.7])
T = 2.0  # s
KP, KD = 400.0, 40.0  # 1/s^2, 1/s (every joint)
COPY = scratch("joint-specs")  # the examples beside a Coulomb-free robot file


def _write(path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.is_file() or path.read_text() != text:
        tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
        tmp.write_text(text)
        os.replace(tmp, path)  # whole: a reader never sees half a file


def _coulomb_free_copy() -> str:
    robot = (ROOT / "specs" / "robots" / "aid_v5.robot").read_text()
    free, n = re.subn(r"coulomb = [0-9.eE+-]+ N\*m", "coulomb = 0 N*m", robot)
    assert n == 6
    _write(COPY / "robots" / "aid_v5.robot", free)
    for name in ("aid_v5_joint_ct.rt", "aid_v5_joint_ct_10ms.rt"):
        _write(COPY / "examples" / name, (ROOT / "specs" / "examples" / name).read_text())
    return str((COPY / "examples").relative_to(ROOT))


def _l1(h: float) -> tuple[float, float]:
    """sum_j |A^j[0,0]|, sum_j |A^j[0,1]|: the ZOH double integrator under u = -Kp e - Kd e'."""
    A = np.array([[1 - KP * h * h / 2, h - KD * h * h / 2], [-KP * h, 1 - KD * h]])
    P, s0, s1 = np.eye(2), 0.0, 0.0
    for _ in range(int(40 / (KD * h)) + 10):  # e^{-20 t} over 2 s: below 1e-17
        s0, s1 = s0 + abs(P[0, 0]), s1 + abs(P[0, 1])
        P = A @ P
    return s0, s1


@pytest.fixture(scope="module")
def drift():
    """D per joint: the largest |d/dt qdd| of the robot under a held torque along the motion."""
    from tests.support.pinocchio_model import pinocchio_model
    from tests.support.robot_loading import load_robot

    runs = runs_cache()  # writes the Coulomb-free copy first (a fresh clone has no build/ yet)
    robot = load_robot(str(COPY / "robots" / "aid_v5.robot"))
    model = pinocchio_model(robot)
    data = model.createData()
    fv = np.array([j.viscous for j in robot.joints])
    assert all(j.coulomb == 0 for j in robot.joints)
    tr = table(runs[1e-3] / "trace.csv")
    q = np.stack([tr[f"q{i}"] for i in range(1, 7)], 1)
    qd = np.stack([tr[f"qd{i}"] for i in range(1, 7)], 1)
    _, _, qdd = quintic(Q0, VIA, tr["t"], T)
    D = np.zeros(6)
    for qk, vk, ak in zip(q, qd, qdd):
        dq, dv, M = pin.computeRNEADerivatives(model, data, qk, vk, ak)
        M = np.triu(M) + np.triu(M, 1).T
        D = np.maximum(D, np.abs(np.linalg.solve(M, dq @ vk + (dv + np.diag(fv)) @ ak)))
    return D


_RUNS: dict = {}


def runs_cache():
    if not _RUNS:
        d = _coulomb_free_copy()
        _RUNS[1e-3] = run(f"{d}/aid_v5_joint_ct.rt", (), "AidJointCT")
        _RUNS[1e-2] = run(f"{d}/aid_v5_joint_ct_10ms.rt", (), "AidJointCT10")
    return _RUNS


def _max_err(out) -> np.ndarray:
    tr = table(out / "trace.csv")
    return np.array([np.max(np.abs(tr[f"qr{i}"] - tr[f"q{i}"])) for i in range(1, 7)])


def bound(h: float, D: np.ndarray) -> np.ndarray:
    J = 60.0 * np.abs(VIA - Q0) / T**3
    s0, s1 = _l1(h)
    return (J + D) * (s0 * h**3 / 6 + s1 * h**2 / 2)


@pytest.mark.parametrize("h", [1e-3, 1e-2])
def test_error_within_the_zoh_bound(h, drift):
    out = runs_cache()[h]
    assert summary(out)["end_reason"] == "good_end"
    err, b = _max_err(out), bound(h, drift)
    print(f"h = {h * 1e3:g} ms: max |qr - q| = {np.array2string(err, precision=3)} rad, "
          f"bound = {np.array2string(b, precision=3)} rad, h/(2 Kp) (J + D) = "
          f"{np.array2string((60 * np.abs(VIA - Q0) / T**3 + drift) * h / (2 * KP), precision=3)}")
    assert np.all(err <= b), (err, b)
    assert np.all(err >= 0.05 * b)  # the bound is not vacuous: the error is of its order


def test_error_is_first_order_in_the_period():
    e1, e10 = _max_err(runs_cache()[1e-3]), _max_err(runs_cache()[1e-2])
    print("max error ratio 10 ms / 1 ms per joint:", np.round(e10 / e1, 2))
    assert np.all((e10 / e1 > 7) & (e10 / e1 < 13))


def test_summary_metric_is_the_trace_error():
    out = runs_cache()[1e-3]
    assert np.allclose(summary(out)["max_joint_err"], _max_err(out), rtol=0, atol=1e-15)
