"""Kernels of TF/JD/TD/CO and the lambda schedule against independent computations."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.reference import control as ctl
from tests.reference import so3
from tests.reference.experiments import experiments, frames
from tests.reference.robot import Robot
from tests.reference.trajectory import Trajectory

RNG = np.random.default_rng(4)
ROBOT = Robot()


def _ramp(mode):
    s = ctl.LambdaSchedule(0.05, 0.6, mode)
    s.switch(0.3, True)
    ts = np.arange(0.0, 2.0, 1e-3)
    lam = []
    for t in ts:
        if abs(t - 0.6) < 5e-4:
            s.switch(t, False)                     # leave mid-ramp
        lam.append(s.value(t))
    return ts, np.array(lam)


def test_lambda_schedule_hermite_is_c2_bounded_and_from_current_value():
    ts, lam = _ramp("hermite")
    v = lam[:, 0]
    assert np.all(v >= 0) and np.all(v <= 0.05)
    assert np.max(np.abs(np.diff(v))) < 2e-4                   # continuous
    dv = np.gradient(v, ts)
    assert np.max(np.abs(dv - lam[:, 1])[1:-1]) < 2e-4         # lambda_dot is its derivative
    assert np.max(np.abs(np.diff(lam[:, 1]))) < 2e-3           # lambda_dot continuous
    assert v[-1] == 0.0
    # from rest it is exactly eq. (33) with the quintic xi
    s = ctl.LambdaSchedule(0.05, 0.6, "hermite")
    s.switch(0.2, True)
    from tests.reference.trajectory import quintic
    assert s.value(0.5)[0] == pytest.approx(0.05 * quintic(0.5)[0])


def test_lambda_schedule_paper_breaks_c1_at_mid_ramp_switch():
    _ts, lam = _ramp("paper")
    i = round(0.6 / 1e-3)
    assert lam[i - 1, 1] > 0.05 and abs(lam[i, 1]) < 1e-3     # lambda_dot jumps to 0


def test_y_filter_is_a_rate_limiter():
    y = np.zeros(6)
    q = np.full(6, 0.1)
    y1 = ctl.y_rate_limit(y, q, 0.0015)
    assert np.linalg.norm(y1 - y) == pytest.approx(0.0015)
    assert np.allclose(ctl.y_rate_limit(q - 1e-4, q, 0.0015), q)


def test_closed_loop_poles_of_eq4_readings():
    """ZOH at 10 ms: mu on e is stable, mu on e-dot is not (spectral radius > 1)."""
    k, mu, T = 15.0, 17.0, 0.01
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([[T * T / 2], [T]])
    rho_err = max(abs(np.linalg.eigvals(A - B @ np.array([[k * mu, k]]))))
    rho_rate = max(abs(np.linalg.eigvals(A - B @ np.array([[k, k * mu]]))))
    assert rho_err < 0.95 and rho_rate > 1.5


def _state():
    e = experiments()["wrist_2"]
    tr = Trajectory(frames(e), e.durations)
    q = np.array(e.q0) + RNG.normal(scale=0.05, size=6)
    return tr, q


def test_control_law_linearises_in_e_space():
    """With the exact task Jacobian and de/dt, L qdd = -k (mu e + edot)."""
    tr, q = _state()
    qd = RNG.normal(scale=0.3, size=6)
    s = tr(0.8)
    x, R, J, _ = ROBOT.kinematics(q)
    eps = ctl.task_error(x, R, s.p, s.R)
    y = q - RNG.normal(scale=0.01, size=6)
    lam = 0.02
    e = ctl.task_function(J, eps, lam, q, y)
    L = ctl.task_jacobian(J, lam)
    dedt = ctl.task_time_derivative(J, R, s.R, s.v, s.w)
    M, N = ROBOT.mass_matrix(q), ROBOT.nonlinear(q, qd)
    tau = ctl.control_law(M, N, L, e, dedt, qd, 15.0, 17.0)
    qdd = ROBOT.forward_dynamics(q, qd, tau)
    edot = L @ qd + dedt
    assert np.allclose(L @ qdd, -15.0 * (17.0 * e + edot), atol=1e-8)


def test_full_task_jacobian_matches_finite_differences():
    tr, q = _state()
    s = tr(0.8)
    y = q.copy()
    lam = 0.01

    def e_of(qq):
        x, R, J, _ = ROBOT.kinematics(qq)
        return ctl.task_function(J, ctl.task_error(x, R, s.p, s.R), lam, qq, y)

    x, R, J, _ = ROBOT.kinematics(q)
    eps = ctl.task_error(x, R, s.p, s.R)
    dJ = [ROBOT.jacobian_derivative(q, np.eye(6)[k]) for k in range(6)]
    L = ctl.task_jacobian(J, lam, "full", R, s.R, eps, dJ)
    h = 1e-6
    fd = np.column_stack([(e_of(q + h * np.eye(6)[k]) - e_of(q - h * np.eye(6)[k])) / (2 * h)
                          for k in range(6)])
    assert np.allclose(L, fd, atol=1e-6)
    # the simplified model (31) is its part J^T J + lambda I
    assert np.allclose(ctl.task_jacobian(J, lam), J.T @ J + lam * np.eye(6))


def test_task_time_derivative_matches_finite_differences():
    tr, q = _state()
    x, R, J, _ = ROBOT.kinematics(q)
    h = 1e-6
    t = 0.8

    def e_t(tt):
        s = tr(tt)
        return ctl.task_function(J, ctl.task_error(x, R, s.p, s.R), 0.0, q, q)

    s = tr(t)
    d = ctl.task_time_derivative(J, R, s.R, s.v, s.w)
    assert np.allclose((e_t(t + h) - e_t(t - h)) / (2 * h), d, atol=1e-6)
    # eq. (29)/(30) printed sign is the opposite of the true derivative's rotational part
    dp = ctl.task_time_derivative(J, R, s.R, s.v, s.w, sign="printed")
    assert not np.allclose(dp, d)
    assert np.allclose(so3.sin_theta_u_dt(R, s.R, s.w, "printed"),
                       -so3.sin_theta_u_dt(R, s.R, s.w))
