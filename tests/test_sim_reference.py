"""orc's closed loop against the independent numpy + Pinocchio reference (tests/reference).

1. Per instant, on the treated shoulder-2 run (whole run): the reference kernels fed with
   orc's logged q, qdot and y give orc's logged lambda (eq. 33), e (eq. 27), e_norm and the
   unsaturated command of eq. (4); the applied torque is its saturation.
2. Closed loop, shoulder 2: the two loops run side by side from q0. Two known differences of
   the reference are taken out: (a) Coulomb friction at rest: orc's joints 1, 4, 6 stay at
   exactly zero velocity while the reference's rounding noise (1e-16) makes them chatter
   through sign(qdot) (2 mrad by the singular instant), so both run a copy of the robot file
   with Coulomb friction 0; (b) the reference's `tg_hold` samples TG only at control instants
   that are multiples of 15 ms (every 30 ms); it is given a trajectory held over 15 ms
   releases (TG's period), as orc's scheduler does. What remains: orc's lambda ramp starts at
   TF's release after the T1 event, 10 ms after the reference's (docs/simulation.md), so
   lambda_orc(t) = lambda_ref(t - 10 ms) exactly, and the states agree to rounding up to the
   detection and to a few 1e-5 rad up to detection + T_lambda.
"""
from __future__ import annotations

import os
import re
import shutil

import numpy as np
import pytest
from scratch import scratch
from sim_runs import ROOT, run

from orc.sim.trace import read_trace

pytest.importorskip("pinocchio")
from reference import Options, Robot, Trajectory, experiments, frames, simulate  # noqa: E402
from reference import control as ctl  # noqa: E402

EXP = "shoulder_2"
CO_H, TG_US = 0.01, 15000
E = experiments()[EXP]


def _vec(tr, name: str, i: int) -> np.ndarray:
    return np.array([tr[f"{name}{j}"][i] for j in range(1, 7)])


def _held(traj: Trajectory):
    class Held:  # TG released every 15 ms, its outputs held in between
        T = traj.T

        def __call__(self, t: float):
            return traj(np.floor(round(t * 1e6) / TG_US) * TG_US * 1e-6)

    return Held()


def _switch_times(tr) -> list[tuple[float, bool]]:
    out = []
    for t, ev in zip(tr["t"], tr["events"]):
        for name, ind in (("T1_sing_in", True), ("T1_sing_out", False)):
            if name in ev.split():
                out.append((round(t + CO_H, 6), ind))  # effective at TF's next release
    return out


def test_controller_of_each_instant_equals_the_reference_kernels() -> None:
    d = run(EXP)
    tr, aux = read_trace(d / "trace.csv"), read_trace(d / "aux.csv")
    rb = Robot(robot_file=str(ROOT / "specs/robots/aid_v5.robot"))
    tg = _held(Trajectory(frames(E, "printed"), E.durations, "scalar"))
    switches = _switch_times(tr)
    sched = ctl.LambdaSchedule(E.lambda_max, E.T_lambda, "hermite")
    worst = {"lambda": 0.0, "e": 0.0, "e_norm": 0.0, "gamma": 0.0}
    for i, t in enumerate(tr["t"]):
        for ts, ind in switches:
            if abs(ts - t) < 1e-9:
                sched.switch(t, ind)
        lam, _ = sched.value(t)
        q, qd, y = _vec(tr, "q", i), _vec(tr, "qd", i), _vec(aux, "TF.y", i)
        x, R, J, _ = rb.kinematics(q)
        ref = tg(t)
        e = ctl.task_function(J, ctl.task_error(x, R, ref.p, ref.R), lam, q, y)
        L = ctl.task_jacobian(J, lam)
        dedt = ctl.task_time_derivative(J, R, ref.R, ref.v, ref.w)
        gamma = ctl.control_law(rb.mass_matrix(q), rb.nonlinear(q, qd), L, e, dedt, qd, 15.0, 17.0)
        worst["lambda"] = max(worst["lambda"], abs(tr["lambda"][i] - lam))
        worst["e"] = max(worst["e"], float(np.abs(_vec(aux, "TF.e", i) - e).max()))
        worst["e_norm"] = max(worst["e_norm"], abs(tr["e_norm"][i] - np.linalg.norm(e)))
        worst["gamma"] = max(worst["gamma"], float(np.abs(_vec(aux, "CO.Gamma", i) - gamma).max()
                                                   / (1 + np.abs(gamma).max())))
        assert np.allclose(_vec(tr, "tau", i), rb.saturate(_vec(aux, "CO.Gamma", i)), atol=1e-12)
    assert tr["lambda"].max() == pytest.approx(E.lambda_max)  # the ramp is exercised
    assert worst["lambda"] < 1e-15 and worst["e"] < 1e-12 and worst["e_norm"] < 1e-12, worst
    assert worst["gamma"] < 1e-9, worst


@pytest.fixture(scope="module")
def no_coulomb():
    """orc and the reference on a copy of the specs whose robot has no Coulomb friction."""
    root = scratch("test-specs-no-coulomb")
    shutil.rmtree(root, ignore_errors=True)
    shutil.copytree(ROOT / "specs", root / "specs")
    rf = root / "specs" / "robots" / "aid_v5.robot"
    text, n = re.subn(r"coulomb = [0-9.]+ N\*m", "coulomb = 0 N*m", rf.read_text())
    assert n == 6
    rf.write_text(text)
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate as orc_simulate

    cwd = os.getcwd()
    os.chdir(root)
    try:
        files = compile_file(f"specs/{EXP}.rt").files
    finally:
        os.chdir(cwd)
    binary, _ = build(files)
    s = orc_simulate(binary, root / "run", quiet=True, aux=True)
    tr = read_trace(root / "run" / "trace.csv")
    rb = Robot(robot_file=str(rf))
    assert not rb.coulomb.any()
    traj = Trajectory(frames(E, "printed"), E.durations, "scalar")
    res = simulate(E, Options(y_filter="plant", init_frame="printed", tg_hold=False), rb, traj=_held(traj))
    return s, tr, res, rb, traj


def test_closed_loop_agrees_with_the_reference(no_coulomb) -> None:
    s, tr, res, rb, traj = no_coulomb
    assert s["end_reason"] == "good_end" and res.summary["end_reason"] == "done"
    assert len(tr["t"]) == len(res.t) and np.allclose(tr["t"], res.t, atol=1e-12)
    assert s["t_detect"] == pytest.approx(res.summary["t_detect"], abs=1e-9)
    t_det = s["t_detect"]
    q = np.array([tr[f"q{j}"] for j in range(1, 7)]).T
    qd = np.array([tr[f"qd{j}"] for j in range(1, 7)]).T
    held = _held(traj)

    def e_norm_ref(i: int) -> float:
        x, R, J, _ = rb.kinematics(res.q[i])
        g = held(res.t[i])
        return float(np.linalg.norm(ctl.task_function(J, ctl.task_error(x, R, g.p, g.R), res.lam[i],
                                                      res.q[i], res.y[i])))

    e_ref = np.array([e_norm_ref(i) for i in range(len(res.t))])
    before = tr["t"] <= t_det + 1e-9
    assert np.abs(q[before] - res.q[before]).max() < 1e-12
    assert np.abs(qd[before] - res.qd[before]).max() < 1e-10
    assert np.abs(tr["detJ"][before] - res.det[before]).max() < 1e-12
    assert np.abs(tr["e_norm"][before] - e_ref[before]).max() < 1e-12
    assert np.abs(tr["lambda"][before]).max() == 0.0 and np.abs(res.lam[before]).max() == 0.0
    # lambda: the same eq. (33) ramp, 10 ms later in orc (the T1 action reaches TF at its
    # next release); the whole run
    lam_ref_delayed = np.concatenate([[0.0], res.lam[:-1]])
    assert np.abs(tr["lambda"] - lam_ref_delayed).max() < 1e-15
    assert tr["lambda"].max() == pytest.approx(E.lambda_max)
    # up to detection + T_lambda (+ the 10 ms): states and |e| within the effect of that delay
    upto = tr["t"] <= t_det + E.T_lambda + CO_H + 1e-9
    # (measured: 1.7e-5 rad, 1.3e-6 on |e| of up to 1.4e-3, 4.3e-6 m)
    assert np.abs(q[upto] - res.q[upto]).max() < 1e-4
    assert np.abs(tr["e_norm"][upto] - e_ref[upto]).max() < 1e-5
    assert np.abs(tr["pos_err"][upto] - res.pos_err[upto]).max() < 2e-5
