"""The paper's SE(3) classes on the PUMA 560 (specs/examples/puma560_se3_line.rt): a straight
line of the flange at constant orientation. The reference is recomputed here: the line's closed
form (one segment: the rest-to-rest quintic path parameter of eq. 32) and the flange pose from
Pinocchio's forward kinematics of the logged q.

Bound on the tracking error. With the exact model, eq. (4) with G = D = I gives qdd =
-H^-1 k (edot + mu e), and for the position part (lambda = 0: e_p = p - p_d, H's rows = J_v)
    e_p'' + k e_p' + k mu e_p = w,   w = Jdot_v qd - p_d''
(the velocity-product acceleration of the flange and the reference acceleration, which the law
does not feed forward). Hence |e_p| <= ||g||_1 max |w|, g the impulse response of
1/(s^2 + k s + k mu) (k = 15, k mu = 255: underdamped, ||g||_1 = 5.74e-3 s^2 > 1/(k mu)), w from
Pinocchio (classical acceleration of the flange at qdd = 0) and the closed-form p_d''. The
zero-order hold of the 10 ms command is left out of this continuous-time bound.
"""
from __future__ import annotations

import numpy as np
import pytest

try:
    from joint_runs import run, summary, table
except ImportError:  # tests/ imported as a package
    from tests.joint_runs import run, summary, table

pin = pytest.importorskip("pinocchio")

SPEC = "specs/examples/puma560_se3_line.rt"
P0 = np.array([0.273001111527, 0.1501, 0.627449795017])  # Rd_init's position (m)
P1 = P0 + np.array([0.1, 0.15, -0.1])  # Rd_fin's
R0 = np.array([[np.cos(1.0), 0, -np.sin(1.0)], [0, 1, 0], [np.sin(1.0), 0, np.cos(1.0)]])  # RotY(-1)
T = 2.0  # s
K, MU = 15.0, 17.0


@pytest.fixture(scope="module")
def ref():
    from tests.support.pinocchio_model import pinocchio_model
    from tests.support.robot_loading import load_robot

    out = run(SPEC)
    tr = table(out / "trace.csv")
    model = pinocchio_model(load_robot("specs/robots/puma560.robot"))
    data, tool = model.createData(), model.getFrameId("tool")
    q = np.stack([tr[f"q{i}"] for i in range(1, 7)], 1)
    qd = np.stack([tr[f"qd{i}"] for i in range(1, 7)], 1)
    p, R, acc = [], [], []
    for qk, vk in zip(q, qd):
        pin.forwardKinematics(model, data, qk, vk, np.zeros(6))
        pin.updateFramePlacements(model, data)
        p.append(data.oMf[tool].translation.copy())
        R.append(data.oMf[tool].rotation.copy())
        acc.append(pin.getFrameClassicalAcceleration(model, data, tool, pin.LOCAL_WORLD_ALIGNED).linear.copy())
    tau = np.clip(tr["t"] / T, 0, 1)[:, None]
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / T**2
    return {"out": out, "tr": tr, "p": np.array(p), "R": np.array(R), "jdot_qd": np.array(acc),
            "pd": P0 + s * (P1 - P0), "pdd": sdd * (P1 - P0)}


def test_runs_to_the_end_away_from_singularities(ref):
    s = summary(ref["out"])
    assert s["end_reason"] == "good_end" and s["t_end"] == pytest.approx(T)
    assert s["events"]["sing_in"] is None and s["events"]["track_err"] is None
    assert np.min(ref["tr"]["sigma_min"]) > 0.15


def test_pose_is_pinocchios_forward_kinematics(ref):
    tr = ref["tr"]
    x = np.stack([tr["x6"], tr["y6"], tr["z6"]], 1)
    R = np.stack([np.stack([tr[f"r{i}{j}"] for j in (1, 2, 3)], 1) for i in (1, 2, 3)], 1)
    assert np.max(np.abs(x - ref["p"])) < 1e-12
    assert np.max(np.abs(R - ref["R"])) < 1e-12


def test_reference_is_the_line(ref):
    tr = ref["tr"]
    xd = np.stack([tr["xd6"], tr["yd6"], tr["zd6"]], 1)
    assert np.max(np.abs(xd - ref["pd"])) < 1e-12


def test_tracking_error_against_pinocchio(ref):
    tr, s = ref["tr"], summary(ref["out"])
    err = np.linalg.norm(ref["p"] - ref["pd"], axis=1)
    rel = ref["R"] @ R0.T
    ori = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
    assert np.max(np.abs(err - tr["pos_err"])) < 1e-12
    assert np.max(np.abs(ori - tr["ori_err"])) < 1e-6  # arccos near 0 loses digits
    assert s["max_pos_err"] == pytest.approx(np.max(err), abs=1e-12)
    assert s["final_pos_err"] == pytest.approx(err[-1], abs=1e-12)
    print(f"PUMA line: max position error {np.max(err) * 1e3:.3f} mm, final {err[-1] * 1e3:.3f} mm, "
          f"max orientation error {np.max(ori) * 1e3:.3f} mrad (Pinocchio FK of the logged q)")


def _l1_impulse(dt: float = 1e-5, horizon: float = 3.0) -> float:
    """||g||_1 of 1/(s^2 + K s + K MU), by integrating its impulse response (semi-implicit Euler)."""
    x, v, total = 0.0, 1.0, 0.0
    for _ in range(int(horizon / dt)):
        total += abs(x) * dt
        v += dt * (-K * v - K * MU * x)
        x += dt * v
    return total


def test_tracking_error_within_the_linear_bound(ref):
    err = np.linalg.norm(ref["p"] - ref["pd"], axis=1)
    w = np.max(np.linalg.norm(ref["jdot_qd"] - ref["pdd"], axis=1))
    b = _l1_impulse() * w
    print(f"bound ||g||_1 max|w| = {b * 1e3:.3f} mm (max |w| = {w:.3f} m/s^2), measured {np.max(err) * 1e3:.3f} mm")
    assert np.max(err) <= b
    assert np.max(err) >= 0.5 * b  # the bound is of the error's order, not vacuous
