"""Closed-loop runs checked against independent computations: Pinocchio (FK, Jacobian,
dynamics) on the logged q, finite differences of the logged motion, the y and lambda
properties, detection times, and the numpy reference of tests/reference (TG, lambda, e)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from sim_runs import ROOT, files, run

from orc.model import numeric
from orc.sim.trace import read_trace
from tests.support.robot_loading import load_robot

pin = pytest.importorskip("pinocchio")
from tests.support.pinocchio_model import pinocchio_model  # noqa: E402

ROBOT = load_robot(str(ROOT / "specs/robots/aid_v5.robot"))
MODEL = pinocchio_model(ROBOT)
DATA = MODEL.createData()
TOOL = MODEL.getFrameId("tool")
N = 6


@pytest.fixture(scope="module", params=["shoulder_2", "wrist_2"])
def trace(request):
    d = run(request.param)
    return request.param, read_trace(d / "trace.csv"), json.loads((d / "summary.json").read_text()), \
        read_trace(d / "aux.csv")


def _q(tr, i):
    return np.array([tr[f"q{j}"][i] for j in range(1, N + 1)])


def test_trace_columns_are_the_documented_ones(trace) -> None:
    _, tr, s, _ = trace
    cols = (["t"] + [f"q{i}" for i in range(1, 7)] + [f"qd{i}" for i in range(1, 7)]
            + [f"tau{i}" for i in range(1, 7)] + "x6 y6 z6 xd6 yd6 zd6".split()
            + [f"r{i}{j}" for i in range(1, 4) for j in range(1, 4)]
            + "x4 y4 z4 detJ sigma_min lambda e_norm pos_err ori_err state events".split())
    assert list(tr) == cols
    for key in ("t_detect", "max_qd", "max_tau", "max_pos_err", "max_ori_err", "end_reason", "sim_wall_s"):
        assert key in s
    assert s["end_reason"] == "good_end"


def test_logged_pose_and_det_equal_pinocchio_of_logged_q(trace) -> None:
    _, tr, _, _ = trace
    for i in range(0, len(tr["t"]), 7):
        q = _q(tr, i)
        pin.forwardKinematics(MODEL, DATA, q)
        pin.updateFramePlacements(MODEL, DATA)
        M = DATA.oMf[TOOL]
        assert np.allclose([tr["x6"][i], tr["y6"][i], tr["z6"][i]], M.translation, atol=1e-9)
        R = np.array([[tr[f"r{a}{b}"][i] for b in range(1, 4)] for a in range(1, 4)])
        assert np.allclose(R, M.rotation, atol=1e-9)
        assert np.allclose([tr["x4"][i], tr["y4"][i], tr["z4"][i]], DATA.oMi[4].translation, atol=1e-9)
        J = pin.computeFrameJacobian(MODEL, DATA, q, TOOL, pin.LOCAL_WORLD_ALIGNED)
        assert abs(tr["detJ"][i] - np.linalg.det(J)) < 1e-9
        assert abs(tr["sigma_min"][i] - np.linalg.svd(J, compute_uv=False)[-1]) < 1e-7


def test_logged_motion_satisfies_the_dynamics(trace) -> None:
    """M(q) qdd + N(q, qd) + friction = tau, qdd by central differences of the logged qdot over
    two control periods (held torque: compare at instants where tau is constant on both sides
    is impossible at 10 ms; use the mean torque of the two periods)."""
    _, tr, _, _ = trace
    t = tr["t"]
    h = t[1] - t[0]
    qd = np.array([[tr[f"qd{j}"][i] for j in range(1, 7)] for i in range(len(t))])
    tau = np.array([[tr[f"tau{j}"][i] for j in range(1, 7)] for i in range(len(t))])
    worst = 0.0
    for i in range(5, len(t) - 1, 3):
        if np.max(np.abs(qd[i])) < 0.05:  # Coulomb sign(qd) is not differentiable at rest
            continue
        q = _q(tr, i)
        qdd = (qd[i + 1] - qd[i - 1]) / (2 * h)
        M = pin.crba(MODEL, DATA, q)
        M = np.triu(M) + np.triu(M, 1).T
        Nn = pin.nonLinearEffects(MODEL, DATA, q, qd[i]) + numeric.friction(ROBOT, qd[i])
        resid = M @ qdd + Nn - 0.5 * (tau[i - 1] + tau[i])
        scale = 1.0 + np.abs(tau[i]).max()
        worst = max(worst, float(np.abs(resid).max() / scale))
    assert worst < 0.15, worst  # O(h) from the held torque and the 10 ms differences


def test_lambda_is_bounded_and_c2(trace) -> None:
    exp, tr, _, aux = trace
    lam_max = {"shoulder_2": 0.001, "wrist_2": 0.009}[exp]
    lam = tr["lambda"]
    assert lam.min() >= -1e-12 and lam.max() <= lam_max * (1 + 1e-9)
    h = tr["t"][1] - tr["t"][0]
    d2 = np.diff(lam, 2) / h**2
    jumps = np.abs(np.diff(d2))
    assert jumps.max() < 0.2 * max(np.abs(d2).max(), 1e-12)  # second derivative continuous
    dl = aux["TF.dlambda"]
    assert np.allclose(np.gradient(lam, h)[2:-2], dl[2:-2], atol=0.05 * max(np.abs(dl).max(), 1e-12))


def test_y_velocity_bound_of_eq15_holds(trace) -> None:
    _, tr, _, aux = trace
    exp = trace[0]
    tf = next(m for m in json.loads(files(exp)["context.json"])["modules"] if m["cls"] == "TF_SE3")
    per_release = tf["value"]["substeps"] if tf["value"]["mode"] == "orc::YMode::Plant" else 1
    y = np.array([aux[f"TF.y{j}"] for j in range(1, 7)]).T
    steps = np.linalg.norm(np.diff(y, axis=0), axis=1)
    # eq. (15): |dy/dt| <= v_max per filter step (0.0015 rad per 10 ms tick, or per 1 ms step)
    assert steps.max() <= 0.0015 * per_release * (1 + 1e-9)
    q = np.array([tr[f"q{j}"] for j in range(1, 7)]).T
    assert np.allclose(y[0], q[0])  # y(0) = q(0)


def test_detection_within_one_period_of_first_instant_below_det_s(trace) -> None:
    exp, tr, s, _ = trace
    det_s = {"shoulder_2": 0.025, "wrist_2": 0.018}[exp]
    first = tr["t"][np.argmax(np.abs(tr["detJ"]) < det_s)]
    assert s["t_detect"] is not None and abs(s["t_detect"] - first) <= 0.010 + 1e-9
    i = int(np.argmin(np.abs(tr["t"] - s["t_detect"])))
    assert "sing_in" in tr["events"][i] and "T1_sing_in" in tr["events"][i]


def test_reference_trajectory_matches_numpy_reference(trace) -> None:
    from reference.experiments import experiments, frames
    from reference.trajectory import Trajectory

    exp, tr, _, _ = trace
    e = experiments()[exp]
    ref = Trajectory(frames(e, "printed"), e.durations, "scalar")
    for i in range(len(tr["t"])):
        t = tr["t"][i]
        t_tg = np.floor(t / 0.015 + 1e-9) * 0.015  # TG releases every 15 ms, held in between
        p = ref(t_tg).p
        assert np.allclose([tr["xd6"][i], tr["yd6"][i], tr["zd6"][i]], p, atol=1e-9), t
