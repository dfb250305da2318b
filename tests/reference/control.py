"""Module-task kernels of the reference closed loop: TF_SE3 (task function, lambda
schedule, y filter), JD_SE3, JL_SE3, TD_SE3 and CO_SE3 (eq. 4).

Readings (orc's defaults first):
* eq. (29)/(30) sign: ``'feedback'`` (``1/2 sum d_i x r_i``) or ``'printed'``;
* eq. (4): ``mu_on='error'``: ``Gamma = -k M L^-1 G (mu D e + edot) + N`` (closed loop
  ``e'' + k e' + k mu e = f``), or ``'rate'``: ``-k M L^-1 G (D e + mu edot) + N``;
* ``f = 0`` (no module computes it);
* JD: ``'simplified'`` eq. (31) ``J^T J + lambda I`` or ``'full'`` (exact derivative of
  eq. (27): ``J^T J' + lambda I + sum_k (dJ/dq_k)^T eps`` as column k, J' of eq. (28));
* TD: ``'simplified'`` ``J^T (-xd_dot ; d/dt sin_theta_u)`` or ``'full'`` (plus
  ``lambda_dot (q - y) - lambda y_dot``).
"""

from __future__ import annotations

import numpy as np

from . import so3


class LambdaSchedule:
    """Eq. (33): on a change of the indicator at ``t_k`` lambda ramps over ``T_lambda`` from
    its current value ``lambda(t_k)`` to ``lambda_max`` (indicator 1) or 0 (indicator 0).

    ``mode='paper'``: ``lambda = lambda_k + xi(s) (target - lambda_k)``, ``s = (t - t_k) /
    T_lambda``, ``xi = 10 s^3 - 15 s^4 + 6 s^5``. C2 only when the switch happens with lambda
    at rest; a switch in the middle of a ramp makes lambda_dot jump (xi'(0) = 0).
    ``mode='hermite'`` (orc's default): the quintic in s that starts from the current
    ``(lambda, lambda_dot, lambda_ddot)`` and ends at ``(target, 0, 0)`` -- identical to the
    paper's when the switch happens at rest, C2 always::

        D = target - l0;  v0 = T dl0;  a0 = T^2 ddl0
        lambda(s) = l0 + v0 s + a0/2 s^2 + (10 D - 6 v0 - 1.5 a0) s^3
                    + (-15 D + 8 v0 + 1.5 a0) s^4 + (6 D - 3 v0 - 0.5 a0) s^5
    """

    def __init__(self, lambda_max: float, T_lambda: float, mode: str = "hermite"):
        self.lmax = float(lambda_max)
        self.T = float(T_lambda)
        self.mode = mode
        self.ind = False
        self.tk = 0.0
        self.c = np.zeros(6)  # polynomial in s of the current ramp (lambda = 0 at rest)

    def _eval(self, t: float) -> tuple[float, float, float]:
        if self.T <= 0.0:
            return (self.lmax if self.ind else 0.0), 0.0, 0.0
        s = (t - self.tk) / self.T
        if s >= 1.0:
            return float(np.polyval(self.c[::-1], 1.0)), 0.0, 0.0
        s = max(s, 0.0)
        c = self.c
        p = sum(c[m] * s**m for m in range(6))
        dp = sum(m * c[m] * s ** (m - 1) for m in range(1, 6))
        ddp = sum(m * (m - 1) * c[m] * s ** (m - 2) for m in range(2, 6))
        return p, dp / self.T, ddp / self.T**2

    def value(self, t: float) -> tuple[float, float]:
        """``(lambda(t), lambda_dot(t))``, lambda clamped to ``[0, lambda_max]`` (a guard for
        the Hermite ramp; it never activates in the seven experiments beyond rounding)."""
        p, dp, _ = self._eval(t)
        if p < 0.0 or p > self.lmax:
            return min(max(p, 0.0), self.lmax), 0.0
        return p, dp

    def switch(self, t: float, indicator: bool) -> None:
        """Indicator change at ``t`` (no-op if unchanged)."""
        if bool(indicator) == self.ind:
            return
        l0, dl0, ddl0 = self._eval(t)
        target = self.lmax if indicator else 0.0
        D = target - l0
        if self.mode == "paper":
            v0 = a0 = 0.0
        else:
            v0, a0 = dl0 * self.T, ddl0 * self.T**2
        self.c = np.array([l0, v0, 0.5 * a0, 10 * D - 6 * v0 - 1.5 * a0,
                           -15 * D + 8 * v0 + 1.5 * a0, 6 * D - 3 * v0 - 0.5 * a0])
        self.tk = t
        self.ind = bool(indicator)


def y_rate_limit(y: np.ndarray, q: np.ndarray, v_max: float) -> np.ndarray:
    """One update of the y filter (13) with the paper's alpha of section 4.2.2:
    ``y_k = y_{k-1} + alpha (q_k - y_{k-1})``, ``alpha = v_max / ||q_k - y_{k-1}||`` when
    that norm exceeds ``v_max``, else 1. I.e. y moves toward q by at most ``v_max`` (rad,
    Euclidean norm over the six joints) per update."""
    d = q - y
    n = float(np.linalg.norm(d))
    if n > v_max:
        return y + (v_max / n) * d
    return q.copy()


def y_continuous_rate(y: np.ndarray, q: np.ndarray, v_max: float) -> np.ndarray:
    """``y_dot`` of the continuous-time reading of (13): ``alpha (q - y)`` with the same
    alpha taken in 1/s (so ``|y_dot| <= v_max`` rad/s when far, ``y_dot = q - y`` when near)."""
    d = q - y
    n = float(np.linalg.norm(d))
    return (v_max / n) * d if n > v_max else d


def task_error(x, R, xd, Rd, sign: str = "feedback") -> np.ndarray:
    """``eps = (x - x_d ; sin(theta) u)`` of eq. (27) with eq. (29)."""
    return np.concatenate([x - xd, so3.sin_theta_u(R, Rd, sign)])


def task_function(J, eps, lam, q, y, use_y: bool = True) -> np.ndarray:
    """Eq. (27): ``e = J^T eps + lambda (q - y)`` (``use_y=False``: ``e = J^T eps``)."""
    e = J.T @ eps
    if use_y:
        e = e + lam * (q - y)
    return e


def task_jacobian(J, lam, model: str = "simplified", R=None, Rd=None, eps=None,
                  dJdq=None) -> np.ndarray:
    """JD_SE3. ``'simplified'``: eq. (31) ``J^T J + lambda I``. ``'full'``: the exact
    ``de/dq`` of eq. (27): ``J^T [J_v ; W(R R_d^T) J_w] + lambda I + [(dJ/dq_k)^T eps]_k``
    (``dJdq`` a list of the six ``dJ/dq_k``)."""
    L = J.T @ J + lam * np.eye(6)
    if model == "simplified":
        return L
    Wm = so3.W(R @ Rd.T)
    Jp = J.copy()
    Jp[3:] = Wm @ J[3:]
    L = J.T @ Jp + lam * np.eye(6)
    for k in range(6):
        L[:, k] += dJdq[k].T @ eps
    return L


def task_time_derivative(J, R, Rd, vd, wd, sign: str = "feedback", model: str = "simplified",
                         lam: float = 0.0, dlam: float = 0.0, q=None, y=None, dy=None,
                         use_y: bool = True) -> np.ndarray:
    """TD_SE3, eq. (30) with orc's sign: ``J^T (-v_d ; 1/2 sum (w_d x d_i) x r_i)``
    (``'full'`` adds ``lambda_dot (q - y) - lambda y_dot``)."""
    d = J.T @ np.concatenate([-vd, so3.sin_theta_u_dt(R, Rd, wd, sign)])
    if model == "full" and use_y:
        d = d + dlam * (q - y) - lam * dy
    return d


def control_law(M, N, L, e, dedt, qd, k: float, mu: float, mu_on: str = "error",
                G=None, D=None, solve: str = "cholesky") -> np.ndarray:
    """CO_SE3, eq. (4) with f = 0 and ``edot = L qdot + de/dt`` (the models' edot):
    ``mu_on='error'``: ``Gamma = -k M L^-1 G (mu D e + edot) + N``;
    ``mu_on='rate'``:  ``Gamma = -k M L^-1 G (D e + mu edot) + N``.
    ``L^-1 z`` is a Cholesky solve (``solve='cholesky'``, L symmetric positive) or LU."""
    G = np.eye(6) if G is None else G
    D = np.eye(6) if D is None else D
    edot = L @ qd + dedt
    z = G @ (mu * (D @ e) + edot) if mu_on == "error" else G @ (D @ e + mu * edot)
    if solve == "cholesky":
        C = np.linalg.cholesky(L)
        w = np.linalg.solve(C.T, np.linalg.solve(C, z))
    else:
        w = np.linalg.solve(L, z)
    return -k * (M @ w) + N
