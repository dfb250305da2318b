"""The selectable models of the module-task library, each in a run that builds with
-Wall -Wextra -Werror and ends normally, checked against independent computations on the
logged state (tests/reference: numpy + Pinocchio, its own robot-file parser and DH model):

* OBS_SING measure = sigma_min: detection within one control period of the first logged
  instant with sigma_min < threshold; logged sigma_min = numpy SVD of Pinocchio's Jacobian.
* TD_SE3 model = full (eq. 30 with its last two terms): de/dt by central differences in t of
  eq. (27) at fixed q (reference trajectory, reference lambda schedule) plus -lambda dy/dt
  (backward difference of the logged y).
* JD_SE3 model = full (eq. 25 with W(r) of eq. 28, second-order terms neglected, W
  symmetrised): W from central differences in q of sin(theta) u (eq. 29), and the distance to
  the exact de/dq (central differences of eq. 27) bounded by the neglected O(|eps|) terms.
* CO_SE3 model = perturbed: the command equals eq. (4) with M and N from a Pinocchio model
  whose link i dynamic parameters are scaled by c_i = 1 +/- p (orc/classes/co_se3/disturbance.py).
The aux trace (--aux) logs e, y, dy, dlambda, dedt, dedq and CO's unsaturated command."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest
from sim_runs import ROOT, run_variant

from orc.sim.trace import read_trace

pin = pytest.importorskip("pinocchio")
from reference import Robot, Trajectory, experiments, frames, so3  # noqa: E402
from reference import control as ctl  # noqa: E402

ROBOT = Robot(robot_file=str(ROOT / "specs/robots/aid_v5.robot"))
TG_US, CO_H = 15000, 0.01


def _load(exp: str, sets: tuple[str, ...]):
    d = run_variant(exp, sets)
    return read_trace(d / "trace.csv"), read_trace(d / "aux.csv"), json.loads((d / "summary.json").read_text())


def _vec(tr, name: str, i: int, n: int = 6) -> np.ndarray:
    return np.array([tr[f"{name}{j}"][i] for j in range(1, n + 1)])


def _mat(aux, i: int) -> np.ndarray:
    return np.array([[aux[f"JD.dedq{a}{b}"][i] for b in range(1, 7)] for a in range(1, 7)])


def _traj(exp: str) -> Trajectory:
    e = experiments()[exp]
    return Trajectory(frames(e, "printed"), e.durations, "scalar")


def _t_tg(t: float) -> float:
    return np.floor(round(t * 1e6) / TG_US) * TG_US * 1e-6  # TG released every 15 ms, held


def _switches(tr) -> list[tuple[float, bool]]:
    """Instants where TF sees the indicator change: the TF release after the T1 event (10 ms
    later, docs/simulation.md), with the new indicator."""
    out = []
    for t, ev in zip(tr["t"], tr["events"]):
        for name, ind in (("T1_sing_in", True), ("T1_sing_out", False)):
            if name in ev.split():
                out.append((round(t + CO_H, 6), ind))
    return out


def _lambda(exp: str, switches: list[tuple[float, bool]], t: float) -> float:
    """lambda(t) of the reference eq. (33) schedule (C2 restart), replaying the switches up to t."""
    e = experiments()[exp]
    sched = ctl.LambdaSchedule(e.lambda_max, e.T_lambda, "hermite")
    for ts, ind in switches:
        if ts <= t + 1e-12:
            sched.switch(ts, ind)
    return sched.value(t)[0]


# ------------------------------------------------------------------ OBS_SING sigma_min
SIGMA_SETS = ("SING.measure=sigma_min", "SING.det_s=0.05")


def test_sigma_min_measure_detects_at_the_first_instant_below_threshold() -> None:
    tr, _, s = _load("shoulder_2", SIGMA_SETS)
    assert s["end_reason"] == "good_end" and s["warnings"] == 0
    thr = 0.05
    sig = np.array([np.linalg.svd(ROBOT.kinematics(_vec(tr, "q", i))[2], compute_uv=False)[-1]
                    for i in range(len(tr["t"]))])
    assert np.abs(sig - tr["sigma_min"]).max() < 1e-9
    first = tr["t"][np.argmax(sig < thr)]
    assert s["t_detect"] is not None and abs(s["t_detect"] - first) <= CO_H + 1e-9
    # the det measure would have fired at once (|det J(q0)| = 0.027 < 0.05): sigma_min was used
    assert abs(tr["detJ"][0]) < thr and s["t_detect"] > 1.0
    inside = sig < thr
    for i in range(1, len(inside)):  # every entry / exit of the region is an event of that instant
        ev = tr["events"][i].split()
        assert ("sing_in" in ev) == (inside[i] and not inside[i - 1]), tr["t"][i]
        assert ("sing_out" in ev) == (inside[i - 1] and not inside[i]), tr["t"][i]


# ------------------------------------------------------------------ TD_SE3 full
TD_EXP, TD_SETS = "wrist_3", ("TD.model=full",)


def _eps(q: np.ndarray, p_d: np.ndarray, R_d: np.ndarray) -> np.ndarray:
    x, R, _, _ = ROBOT.kinematics(q)
    return ctl.task_error(x, R, p_d, R_d)


def test_full_td_is_the_time_derivative_of_the_task_function() -> None:
    tr, aux, s = _load(TD_EXP, TD_SETS)
    assert s["end_reason"] == "good_end" and s["warnings"] == 0
    traj, sw = _traj(TD_EXP), _switches(tr)
    h, delta = CO_H, 1e-6
    t_det = s["t_detect"]
    idx = [int(round(t / h)) for t in (0.3, t_det + 0.02, t_det + 0.1, t_det + 0.3, t_det + 0.6, 2.0)]
    extra = 0.0
    for i in idx:
        t, q = tr["t"][i], _vec(tr, "q", i)
        y, y_prev = _vec(aux, "TF.y", i), _vec(aux, "TF.y", i - 1)
        J = ROBOT.kinematics(q)[2]
        t0 = _t_tg(t)
        a, b = traj(t0 + delta), traj(t0 - delta)
        deps = (_eps(q, a.p, a.R) - _eps(q, b.p, b.R)) / (2 * delta)  # d eps / dt at fixed q
        lam = _lambda(TD_EXP, sw, t)
        assert abs(lam - tr["lambda"][i]) < 1e-12
        dlam = (_lambda(TD_EXP, sw, t + delta) - _lambda(TD_EXP, sw, t - delta)) / (2 * delta)
        dy = (y - y_prev) / h  # the filter's rate over the last period
        expected = J.T @ deps + dlam * (q - y) - lam * dy
        got = _vec(aux, "TD.dedt", i)
        assert np.abs(got - expected).max() <= 1e-6 * (1 + np.abs(expected).max()), (t, got, expected)
        extra = max(extra, float(np.abs(dlam * (q - y) - lam * dy).max()))
    assert extra > 1e-3  # the last two terms of eq. (30) are exercised, not zero


# ------------------------------------------------------------------ JD_SE3 full
JD_EXP, JD_SETS = "wrist_1", ("JD.model=full",)


def test_full_jd_is_eq25_with_w_of_eq28() -> None:
    tr, aux, s = _load(JD_EXP, JD_SETS)
    assert s["end_reason"] == "good_end" and s["warnings"] == 0
    traj = _traj(JD_EXP)
    dq = 1e-6
    for t in (0.2, 0.8, 1.2, 1.6, 2.4):
        i = int(round(t / CO_H))
        q, y, lam = _vec(tr, "q", i), _vec(aux, "TF.y", i), tr["lambda"][i]
        tg = traj(_t_tg(t))
        x, R, J, _ = ROBOT.kinematics(q)
        S = np.zeros((3, 6))  # d sin(theta)u / dq by central differences of eq. (29)
        E = np.zeros((6, 6))  # exact de/dq by central differences of eq. (27)
        for k in range(6):
            dk = np.eye(6)[k] * dq
            xp, Rp, Jp, _ = ROBOT.kinematics(q + dk)
            xm, Rm, Jm, _ = ROBOT.kinematics(q - dk)
            S[:, k] = (so3.sin_theta_u(Rp, tg.R) - so3.sin_theta_u(Rm, tg.R)) / (2 * dq)
            ep = ctl.task_function(Jp, ctl.task_error(xp, Rp, tg.p, tg.R), lam, q + dk, y)
            em = ctl.task_function(Jm, ctl.task_error(xm, Rm, tg.p, tg.R), lam, q - dk, y)
            E[:, k] = (ep - em) / (2 * dq)
        W = S @ np.linalg.pinv(J[3:])  # S = W(r) J_w: W of eq. (28), from the differences
        assert np.allclose(W, so3.W(R @ tg.R.T), atol=1e-7)  # eq. (28) is that derivative
        Ws = 0.5 * (W + W.T)
        expected = J.T @ np.block([[J[:3]], [Ws @ J[3:]]]) + lam * np.eye(6)
        got = _mat(aux, i)
        simplified = J.T @ J + lam * np.eye(6)
        assert np.abs(got - expected).max() < 1e-7, t
        # the W term is resolved (not the simplified model by accident) ...
        assert np.abs((got - simplified) - (expected - simplified)).max() \
            <= 1e-3 * np.abs(expected - simplified).max() + 1e-12, t
        # ... and what full neglects of the exact de/dq (second-order terms of eq. 25, the
        # antisymmetric part of W) is O(|eps|)
        eps = ctl.task_error(x, R, tg.p, tg.R)
        assert np.abs(got - E).max() <= 2.0 * np.linalg.norm(eps) + 1e-6, t


# ------------------------------------------------------------------ CO_SE3 perturbed
P = 0.2
CO_EXP, CO_SETS = "shoulder_2", ("CO.model=perturbed", f"CO.perturbation={P}")


def _perturbed_reference(p: float) -> Robot:
    """The reference robot with link i's mass, inertia, rotor inertia and friction scaled by
    1 + p (odd i) or 1 - p (even i), COM kept: Pinocchio times the documented perturbation."""
    r = Robot(robot_file=str(ROOT / "specs/robots/aid_v5.robot"))
    c = np.array([1 + p, 1 - p] * 3)
    for i in range(6):
        I = r.model.inertias[i + 1]
        r.model.inertias[i + 1] = pin.Inertia(c[i] * I.mass, I.lever.copy(), c[i] * I.inertia)
    r.model.armature = c * r.model.armature
    r.viscous, r.coulomb = c * r.viscous, c * r.coulomb
    r.data = r.model.createData()
    return r


def test_perturbed_model_is_pinocchio_with_the_documented_scaling() -> None:
    tr, aux, s = _load(CO_EXP, CO_SETS)
    assert s["end_reason"] == "good_end" and s["warnings"] == 0
    rp = _perturbed_reference(P)
    k, mu = 15.0, 17.0
    worst, moved = 0.0, 0.0
    for i in range(0, len(tr["t"]), 5):
        q, qd = _vec(tr, "q", i), _vec(tr, "qd", i)
        e, dedt, H = _vec(aux, "TF.e", i), _vec(aux, "TD.dedt", i), _mat(aux, i)
        gamma = _vec(aux, "CO.Gamma", i)
        expect = ctl.control_law(rp.mass_matrix(q), rp.nonlinear(q, qd), H, e, dedt, qd, k, mu)
        exact = ctl.control_law(ROBOT.mass_matrix(q), ROBOT.nonlinear(q, qd), H, e, dedt, qd, k, mu)
        scale = 1.0 + np.abs(expect).max()
        worst = max(worst, float(np.abs(gamma - expect).max() / scale))
        moved = max(moved, float(np.abs(gamma - exact).max() / scale))
        assert np.allclose(_vec(tr, "tau", i), ROBOT.saturate(gamma), atol=1e-12)
    assert worst < 1e-9, worst
    assert moved > 1e-2, moved  # the perturbation is visible (20 % on every link)


def test_perturbed_model_header_is_generated_and_deterministic() -> None:
    from orc.pipeline import compile_file

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        a, b = (compile_file("specs/shoulder_2.rt", CO_SETS).files for _ in range(2))
    finally:
        os.chdir(cwd)
    assert a == b and "robot_aid_v5_perturbed.hpp" in a
    assert "struct robot_AID_V5_perturbed" in a["robot_aid_v5_perturbed.hpp"]
    assert "robot_AID_V5_perturbed::mass_matrix" in a["mt_CO.hpp"]
    assert "1.2, 0.8, 1.2, 0.8, 1.2, 0.8" in a["mt_CO.hpp"]
