"""The reference closed loop: TG_SE3, KIN/DIF, OBS_SING, OBS_BUT, TF_SE3, JD/JL/TD_SE3,
CO_SE3 and the AID_PR plant, on an integer microsecond clock.

Discrete timing (orc's default, see docs/readings.md):
* logical time ``t_us`` is an integer; the plant advances by RK4 steps of ``plant_us``
  (1000) with the torque held (zero-order hold) between control instants;
* TG_SE3 runs at multiples of ``tg_us`` (15000): it samples the trajectory at that instant
  and its outputs (Rd, dRd) are held until its next release (``tg_hold=True``); with
  ``tg_hold=False`` the controller evaluates the trajectory at its own instant;
* at every multiple of ``ctrl_us`` (10000), in this order: TG (if released at this
  instant) -> read q, qdot (plant state at the instant) -> KIN, DIF -> OBS_BUT (T3: stop)
  -> OBS_SING (|det J| < det_s; an indicator change restarts the lambda ramp at this
  instant) -> y filter (``'tick'``) -> TF (e, lambda, lambda_dot) -> JD, JL, TD -> CO;
  the new torque, clipped to the robot's torque limits, is applied from this instant to
  the next control instant (the logged ``tau`` is the applied one);
* y filter ``'plant'``: the rate limiter runs after every plant step instead (using q at
  the step's end); ``'continuous'``: dy/dt = alpha (q - y) integrated with the plant's RK4;
  ``'off'``: no y term in e (lambda only in JD: damped least squares).
The run ends at the trajectory's duration T (the instant T is computed and logged), at a
joint-limit event (T3), or at a blow-up (non-finite state or |qdot| > ``blowup_qd``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from . import control as ctl
from . import so3
from .experiments import Experiment, frames
from .robot import Q_MAX, Q_MIN, Robot
from .trajectory import Trajectory


@dataclass(frozen=True)
class Options:
    """Every reading / parameter of the reference loop. ``None`` means the experiment's."""
    scheme: str = "scalar"            # trajectory: scalar | coordinates | stop
    init_frame: str = "fk"            # fk | printed
    ori_sign: str = "feedback"        # feedback | printed   (eq. 29, 30)
    mu_on: str = "error"              # error | rate          (eq. 4)
    jd: str = "simplified"            # simplified (31) | full (exact de/dq)
    td: str = "simplified"            # simplified (30) | full
    y_filter: str = "tick"            # tick | plant | continuous | off
    v_max: float = 0.0015
    k: float = 15.0
    mu: float = 17.0
    det_s: float | None = None
    lambda_max: float | None = None
    T_lambda: float | None = None
    lambda_ramp: str = "hermite"      # hermite (C2 always) | paper (eq. 33 literally)
    plant_us: int = 1000
    ctrl_us: int = 10000
    tg_us: int = 15000
    tg_hold: bool = True
    limit_margin: float = 0.001
    stop_on_limit: bool = True
    blowup_qd: float = 1e3
    extra_time: float = 0.0           # simulate this long after T (reference at rest)
    # orc's TF_SE3 posture option: on [posture_window) the y filter is fed q + w (posture - q)
    posture: tuple = (0.0,) * 6
    posture_weight: tuple = (0.0,) * 6
    posture_window: tuple = (0.0, 0.0)


@dataclass
class Result:
    """Logs at control instants (arrays, one row per instant) and the summary."""
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    x6: np.ndarray
    xd6: np.ndarray
    xd6_true: np.ndarray
    o4: np.ndarray
    det: np.ndarray
    lam: np.ndarray
    pos_err: np.ndarray
    ori_err: np.ndarray
    y: np.ndarray
    summary: dict = field(default_factory=dict)


def _rk4(robot: Robot, q, qd, tau, h, y=None, v_max=0.0):
    """One RK4 step of (q, qd) [and y for the continuous filter] with torque held."""
    def f(q_, qd_, y_):
        qdd = robot.forward_dynamics(q_, qd_, tau)
        dy = ctl.y_continuous_rate(y_, q_, v_max) if y_ is not None else None
        return qd_, qdd, dy

    k1 = f(q, qd, y)
    k2 = f(q + 0.5 * h * k1[0], qd + 0.5 * h * k1[1], None if y is None else y + 0.5 * h * k1[2])
    k3 = f(q + 0.5 * h * k2[0], qd + 0.5 * h * k2[1], None if y is None else y + 0.5 * h * k2[2])
    k4 = f(q + h * k3[0], qd + h * k3[1], None if y is None else y + h * k3[2])
    qn = q + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
    qdn = qd + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    yn = None if y is None else y + h / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
    return qn, qdn, yn, k1[1]


def _y_input(opt: Options, q: np.ndarray, t: float) -> np.ndarray:
    """The y filter's input: q, or q + w (posture - q) inside the posture window."""
    t0, t1 = opt.posture_window
    if not t0 - 1e-9 <= t < t1 - 1e-9:
        return q
    w = np.asarray(opt.posture_weight, float)
    return q + w * (np.asarray(opt.posture, float) - q)


def simulate(exp: Experiment, opt: Options = Options(), robot: Robot | None = None,
             traj: Trajectory | None = None) -> Result:
    """Run the closed loop of ``exp`` with the readings ``opt``; deterministic."""
    robot = robot or Robot()
    traj = traj or Trajectory(frames(exp, opt.init_frame), exp.durations, opt.scheme)
    det_s = exp.det_s if opt.det_s is None else opt.det_s
    lmax = exp.lambda_max if opt.lambda_max is None else opt.lambda_max
    T_lam = exp.T_lambda if opt.T_lambda is None else opt.T_lambda
    sched = ctl.LambdaSchedule(lmax, T_lam, opt.lambda_ramp)
    use_y = opt.y_filter != "off"
    solve = "cholesky" if opt.jd == "simplified" else "lu"

    q = np.array(exp.q0, float)
    qd = np.zeros(6)
    y = q.copy()
    dy = np.zeros(6)
    T_end_us = round((traj.T + opt.extra_time) * 1e6)
    tg = traj(0.0)
    tau = np.zeros(6)
    logs: dict[str, list] = {k: [] for k in (
        "t", "q", "qd", "tau", "x6", "xd6", "xd6_true", "o4", "det", "lam", "pos_err",
        "ori_err", "y")}
    qd_max = np.zeros(6)
    qdd_max = np.zeros(6)
    t_detect = None
    t_exit = None
    events: list[tuple[float, str]] = []
    end_reason = "done"
    chol_fail = 0
    sat_count = 0
    tau_cmd_max = np.zeros(6)
    t_us = 0
    h = opt.plant_us * 1e-6
    Tc = opt.ctrl_us * 1e-6
    prev_tau = None
    dtau_max = 0.0
    last_release = -1
    while True:
        t = t_us * 1e-6
        # ---- control instant --------------------------------------------------------
        if opt.tg_hold:
            # TG's output is the one of its last release at or before this instant: releases
            # at multiples of 15 ms fall between 10 ms control instants, so test the release
            # index, not `t_us % tg_us == 0` (which only holds every 30 ms here)
            release = t_us // opt.tg_us
            if release != last_release:
                tg, last_release = traj(release * opt.tg_us * 1e-6), release
        else:
            tg = traj(t)
        x, R, J, o4 = robot.kinematics(q)
        det = float(np.linalg.det(J))
        # OBS_BUT
        hit = np.nonzero((q <= Q_MIN + opt.limit_margin) | (q >= Q_MAX - opt.limit_margin))[0]
        # OBS_SING + ATR (T1): indicator change restarts the lambda ramp now
        inside = abs(det) < det_s
        if inside != sched.ind:
            sched.switch(t, inside)
            events.append((t, "sing_in" if inside else "sing_out"))
            if inside and t_detect is None:
                t_detect = t
            if not inside and t_exit is None and t_detect is not None:
                t_exit = t
        lam, dlam = sched.value(t)
        y_in = _y_input(opt, q, t)
        if opt.y_filter == "tick":
            y_new = ctl.y_rate_limit(y, y_in, opt.v_max)
            dy = (y_new - y) / Tc
            y = y_new
        elif opt.y_filter == "continuous":
            dy = ctl.y_continuous_rate(y, q, opt.v_max)
        # TF, JD, TD, CO
        eps = ctl.task_error(x, R, tg.p, tg.R, opt.ori_sign)
        e = ctl.task_function(J, eps, lam, q, y, use_y)
        dJdq = None
        if opt.jd == "full":
            dJdq = [robot.jacobian_derivative(q, np.eye(6)[k]) for k in range(6)]
        L = ctl.task_jacobian(J, lam, opt.jd, R, tg.R, eps, dJdq)
        dedt = ctl.task_time_derivative(J, R, tg.R, tg.v, tg.w, opt.ori_sign, opt.td, lam,
                                        dlam, q, y, dy, use_y)
        M = robot.mass_matrix(q)
        N = robot.nonlinear(q, qd)
        try:
            tau = ctl.control_law(M, N, L, e, dedt, qd, opt.k, opt.mu, opt.mu_on, solve=solve)
        except np.linalg.LinAlgError:
            chol_fail += 1
            tau = ctl.control_law(M, N, L, e, dedt, qd, opt.k, opt.mu, opt.mu_on, solve="lu")
        tau_cmd_max = np.maximum(tau_cmd_max, np.abs(tau))
        tau_sat = robot.saturate(tau)
        if np.any(tau_sat != tau):
            sat_count += 1
        tau = tau_sat
        if prev_tau is not None:
            dtau_max = max(dtau_max, float(np.max(np.abs(tau - prev_tau))))
        prev_tau = tau
        true = traj(t)
        for k_, v_ in (("t", t), ("q", q.copy()), ("qd", qd.copy()), ("tau", tau.copy()),
                       ("x6", x), ("xd6", tg.p.copy()), ("xd6_true", true.p.copy()),
                       ("o4", o4), ("det", det), ("lam", lam),
                       ("pos_err", float(np.linalg.norm(x - true.p))),
                       ("ori_err", so3.angle(R @ true.R.T)), ("y", y.copy())):
            logs[k_].append(v_)
        if len(hit) and opt.stop_on_limit:
            end_reason = f"joint_limit q{hit[0] + 1} at {t:.3f}s"
            break
        if t_us >= T_end_us:
            break
        # ---- plant until the next control instant ------------------------------------
        bad = False
        for _ in range(opt.ctrl_us // opt.plant_us):
            q, qd, yc, qdd = _rk4(robot, q, qd, tau, h,
                                  y if opt.y_filter == "continuous" else None, opt.v_max)
            if yc is not None:
                y = yc
            if opt.y_filter == "plant":
                y_new = ctl.y_rate_limit(y, _y_input(opt, q, t), opt.v_max)
                dy = (y_new - y) / h
                y = y_new
            qdd_max = np.maximum(qdd_max, np.abs(qdd))
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))) or \
                    np.max(np.abs(qd)) > opt.blowup_qd:
                bad = True
                break
            qd_max = np.maximum(qd_max, np.abs(qd))
        t_us += opt.ctrl_us
        if bad:
            end_reason = f"blowup at {t_us * 1e-6:.3f}s"
            break
    res = Result(**{k: np.array(v) for k, v in logs.items()})
    pe = res.pos_err
    res.summary = {
        "experiment": exp.name, "det_s": det_s, "lambda_max": lmax, "T_lambda": T_lam,
        "t_detect": t_detect, "t_exit": t_exit, "t_detect_paper": exp.t_detect_paper,
        "t_min_det": float(res.t[int(np.argmin(np.abs(res.det)))]),
        "min_abs_det": float(np.min(np.abs(res.det))),
        "qd_max": qd_max.tolist(), "tau_max": np.max(np.abs(res.tau), axis=0).tolist(),
        "tau_cmd_max": tau_cmd_max.tolist(), "sat_count": sat_count,
        "dynamics": robot.dynamics_source,
        "qdd_max": qdd_max.tolist(), "dtau_max": dtau_max,
        "pos_err_max": float(np.max(pe)), "pos_err_final": float(pe[-1]),
        "ori_err_max": float(np.max(res.ori_err)), "ori_err_final": float(res.ori_err[-1]),
        "joint_limit": end_reason.startswith("joint_limit"), "end_reason": end_reason,
        "t_end": float(res.t[-1]), "chol_fail": chol_fail, "events": events,
        "min_margin": float(np.min(np.minimum(res.q - Q_MIN, Q_MAX - res.q))),
    }
    return res


def untreated(opt: Options) -> Options:
    """The same readings without the singularity treatment (det_s = 0)."""
    return replace(opt, det_s=0.0)
