"""Reference trajectory generator TG_SE3 (eq. 32) and its interpolation schemes.

Scalar interpolation functions
------------------------------
* :func:`quintic` -- ``r(s) = 10 s^3 - 15 s^4 + 6 s^5``, ``s = t/T``: rest-to-rest, C2.
* :func:`via_spline` -- the classical 4-4 / 4-3-4 via-point spline (Paul; Fu, Gonzalez &
  Lee): for knots ``(t_0, v_0) ... (t_n, v_n)``, ``n >= 2``, the first and last segments are
  quartics, the interior ones cubics; rest (zero velocity and acceleration) at ``t_0`` and
  ``t_n``; position, velocity and acceleration continuous at every via point. The ``4n + 2``
  coefficients solve the ``4n + 2`` linear equations listed in :func:`via_spline`. For
  ``n == 1`` the quintic is returned.

SE(3) schemes (``Trajectory(scheme=...)``)
------------------------------------------
* ``"scalar"`` (orc's default): ONE scalar path parameter ``s(t)`` is interpolated through
  the knot values ``s_j = j`` at the knot times with :func:`via_spline`; on segment j,
  ``r = s - j`` and eq. (32) is applied between frames j and j+1:
  ``P = P_j + r (P_{j+1} - P_j)``, ``A = A_j Rot(u_j, r Theta_j)`` with
  ``(u_j, Theta_j)`` from ``log(A_j^T A_{j+1})`` (``u_j`` in frame-j axes). Straight-line
  segments and single-axis rotations exactly as the text describes; C2 in ``s``; the
  Cartesian velocity changes direction at via points (velocity is continuous only in ``s``).
* ``"coordinates"``: each coordinate is splined separately through its knot values with
  :func:`via_spline` -- the three position coordinates and the three components of
  ``phi_j = log(A_0^T A_j)`` (``A = A_0 exp(phi(t))``). C2 in SE(3), not straight.
* ``"stop"``: each segment has its own rest-to-rest quintic (the robot stops at via points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import so3


# ---------------------------------------------------------------------------------------
# scalar interpolation
# ---------------------------------------------------------------------------------------
def quintic(s: float) -> tuple[float, float, float]:
    """``xi(s), xi'(s), xi''(s)`` of ``xi = 10 s^3 - 15 s^4 + 6 s^5`` (clamped to [0, 1])."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    return (s**3 * (10.0 - 15.0 * s + 6.0 * s * s),
            30.0 * s * s * (1.0 - s) ** 2,
            60.0 * s * (1.0 - s) * (1.0 - 2.0 * s))


def via_spline(times: np.ndarray, values: np.ndarray) -> list[np.ndarray]:
    """Coefficients of the rest-to-rest C2 via-point spline through ``(times, values)``.

    Returns one coefficient array per segment, ascending powers of the LOCAL time
    ``tau = t - times[j]`` (seconds): ``p_j(tau) = sum_m c[j][m] tau^m``.

    * one segment: the quintic ``v0 + (v1 - v0) r(tau / h)``;
    * ``n >= 2`` segments: quartic, cubic, ..., cubic, quartic, with unknowns solved from
      (1) ``p_0(0) = v_0, p_0'(0) = 0, p_0''(0) = 0``;
      (2) for every via point j = 1..n-1: ``p_{j-1}(h_{j-1}) = v_j``, ``p_j(0) = v_j``,
      ``p_{j-1}'(h_{j-1}) = p_j'(0)``, ``p_{j-1}''(h_{j-1}) = p_j''(0)``;
      (3) ``p_{n-1}(h_{n-1}) = v_n, p_{n-1}'(h_{n-1}) = 0, p_{n-1}''(h_{n-1}) = 0``.
      That is ``3 + 4 (n - 1) + 3 = 4n + 2`` equations for ``5 + 4 (n - 2) + 5`` unknowns.
    """
    t = np.asarray(times, float)
    v = np.asarray(values, float)
    n = len(t) - 1
    h = np.diff(t)
    if n < 1 or np.any(h <= 0):
        raise ValueError("need increasing knot times")
    if n == 1:
        H = h[0]
        dv = v[1] - v[0]
        return [np.array([v[0], 0.0, 0.0, 10 * dv / H**3, -15 * dv / H**4, 6 * dv / H**5])]
    deg = [4] + [3] * (n - 2) + [4]
    off = np.concatenate([[0], np.cumsum([d + 1 for d in deg])])
    N = int(off[-1])
    A = np.zeros((N, N))
    b = np.zeros(N)
    row = 0

    def basis(j: int, tau: float, der: int) -> np.ndarray:
        out = np.zeros(N)
        for m in range(der, deg[j] + 1):
            c = 1.0
            for k in range(der):
                c *= m - k
            out[off[j] + m] = c * tau ** (m - der)
        return out

    for der in range(3):                         # (1) rest at the start
        A[row] = basis(0, 0.0, der)
        b[row] = v[0] if der == 0 else 0.0
        row += 1
    for j in range(1, n):                        # (2) via points
        A[row] = basis(j - 1, h[j - 1], 0)
        b[row] = v[j]
        row += 1
        A[row] = basis(j, 0.0, 0)
        b[row] = v[j]
        row += 1
        for der in (1, 2):
            A[row] = basis(j - 1, h[j - 1], der) - basis(j, 0.0, der)
            row += 1
    for der in range(3):                         # (3) rest at the end
        A[row] = basis(n - 1, h[n - 1], der)
        b[row] = v[n] if der == 0 else 0.0
        row += 1
    assert row == N
    c = np.linalg.solve(A, b)
    return [c[off[j]:off[j + 1]].copy() for j in range(n)]


def poly_eval(c: np.ndarray, tau: float) -> tuple[float, float, float]:
    """Value, first and second derivative of ``sum_m c[m] tau^m`` (Horner)."""
    p = dp = ddp = 0.0
    for m in range(len(c) - 1, -1, -1):
        ddp = ddp * tau + 2.0 * dp
        dp = dp * tau + p
        p = p * tau + c[m]
    return p, dp, ddp


class ScalarSpline:
    """Piecewise polynomial from :func:`via_spline`; constant outside ``[t_0, t_n]``."""

    def __init__(self, times, values):
        self.t = np.asarray(times, float)
        self.v = np.asarray(values, float)
        self.coef = via_spline(self.t, self.v)

    def segment(self, t: float) -> int:
        j = int(np.searchsorted(self.t, t, side="right")) - 1
        return min(max(j, 0), len(self.coef) - 1)

    def __call__(self, t: float) -> tuple[float, float, float]:
        if t <= self.t[0]:
            return float(self.v[0]), 0.0, 0.0
        if t >= self.t[-1]:
            return float(self.v[-1]), 0.0, 0.0
        j = self.segment(t)
        return poly_eval(self.coef[j], t - self.t[j])


# ---------------------------------------------------------------------------------------
# SE(3) trajectory
# ---------------------------------------------------------------------------------------
@dataclass
class Sample:
    """Desired frame and its derivatives at one instant (world axes)."""
    p: np.ndarray      # position of O6
    R: np.ndarray      # rotation
    v: np.ndarray      # linear velocity
    w: np.ndarray      # angular velocity
    a: np.ndarray      # linear acceleration
    dw: np.ndarray     # angular acceleration
    done: bool


class Trajectory:
    """TG_SE3: a trajectory through ``frames`` (list of 4x4 or 3x4) with segment
    ``durations`` (s), interpolated with ``scheme`` in {"scalar", "coordinates", "stop"}."""

    def __init__(self, frames, durations, scheme: str = "scalar"):
        self.P = [np.asarray(F, float)[:3, 3].copy() for F in frames]
        self.A = [so3.nearest_rotation(np.asarray(F, float)[:3, :3]) for F in frames]
        self.h = np.asarray(durations, float)
        if len(self.h) != len(frames) - 1:
            raise ValueError("one duration per segment")
        self.times = np.concatenate([[0.0], np.cumsum(self.h)])
        self.T = float(self.times[-1])
        self.scheme = scheme
        n = len(self.h)
        # per-segment axis/angle of eq. (32): A_{j+1} = A_j Rot(u_j, Theta_j)
        self.phi_seg = [so3.log(self.A[j].T @ self.A[j + 1]) for j in range(n)]
        if scheme == "scalar":
            self.s = ScalarSpline(self.times, np.arange(n + 1, dtype=float))
        elif scheme == "stop":
            pass
        elif scheme == "coordinates":
            phis = [np.zeros(3)]
            for j in range(1, n + 1):
                # unwrap: rotation vector of A_0^T A_j; sign at pi chosen near the previous one
                phis.append(so3.log(self.A[0].T @ self.A[j], hint=phis[-1] if j > 1 else
                                    self.phi_seg[0]))
            self.phis = np.array(phis)
            self.cp = [ScalarSpline(self.times, np.array(self.P)[:, i]) for i in range(3)]
            self.cr = [ScalarSpline(self.times, self.phis[:, i]) for i in range(3)]
        else:
            raise ValueError(f"unknown scheme {scheme!r}")

    def _segment_sample(self, j: int, r: float, dr: float, ddr: float) -> tuple:
        dP = self.P[j + 1] - self.P[j]
        phi = self.phi_seg[j]
        R = self.A[j] @ so3.exp(r * phi)
        axis_w = self.A[j] @ phi          # world-axis rotation vector of the segment
        return (self.P[j] + r * dP, R, dr * dP, dr * axis_w, ddr * dP, ddr * axis_w)

    def __call__(self, t: float) -> Sample:
        """Desired frame at time ``t`` (clamped to [0, T]; ``done`` once ``t >= T``)."""
        done = t >= self.T
        tc = min(max(t, 0.0), self.T)
        n = len(self.h)
        if self.scheme == "scalar":
            s, ds, dds = self.s(tc)
            j = self.s.segment(tc)        # segment chosen by time; s(t_j) = j exactly
            out = self._segment_sample(j, s - j, ds, dds)
        elif self.scheme == "stop":
            j = min(int(np.searchsorted(self.times, tc, side="right")) - 1, n - 1)
            r, dr, ddr = quintic((tc - self.times[j]) / self.h[j])
            out = self._segment_sample(j, r, dr / self.h[j], ddr / self.h[j] ** 2)
        else:
            pv = np.array([c(tc) for c in self.cp])
            rv = np.array([c(tc) for c in self.cr])
            phi, dphi, _ddphi = rv[:, 0], rv[:, 1], rv[:, 2]
            R = self.A[0] @ so3.exp(phi)
            Jr = so3.right_jacobian(phi)
            w = R @ (Jr @ dphi)
            # angular acceleration by a central difference of w (not used by the control)
            eps = 1e-5
            ta, tb = max(tc - eps, 0.0), min(tc + eps, self.T)
            if tb > ta:
                wa = self._w_coord(ta)
                wb = self._w_coord(tb)
                dw = (wb - wa) / (tb - ta)
            else:
                dw = np.zeros(3)
            out = (pv[:, 0], R, pv[:, 1], w, pv[:, 2], dw)
        if done:
            out = (out[0], out[1], np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))
        return Sample(*out, done=done)

    def _w_coord(self, t: float) -> np.ndarray:
        rv = np.array([c(t) for c in self.cr])
        R = self.A[0] @ so3.exp(rv[:, 0])
        return R @ (so3.right_jacobian(rv[:, 0]) @ rv[:, 1])
