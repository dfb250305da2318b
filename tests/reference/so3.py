"""SO(3) helpers of the reference implementation (numpy only).

Conventions: rotation matrices act on column vectors; ``hat(w) @ v == cross(w, v)``;
``exp(hat(phi))`` is the rotation of angle ``|phi|`` about ``phi / |phi|``.
"""

from __future__ import annotations

import numpy as np


def hat(w: np.ndarray) -> np.ndarray:
    """Skew-symmetric matrix of a 3-vector: ``hat(w) @ v == np.cross(w, v)``."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def vee(S: np.ndarray) -> np.ndarray:
    """Inverse of :func:`hat` applied to the skew part of ``S`` (``vee(hat(w)) == w``)."""
    A = 0.5 * (S - S.T)
    return np.array([A[2, 1], A[0, 2], A[1, 0]])


def exp(phi: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: rotation matrix of the rotation vector ``phi``."""
    th = float(np.linalg.norm(phi))
    K = hat(phi)
    if th < 1e-9:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + np.sin(th) / th * K + (1.0 - np.cos(th)) / th**2 * K @ K


def rot(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation of ``angle`` about the unit vector ``axis`` (the paper's A(u, angle))."""
    return exp(np.asarray(axis, float) * angle)


def log(R: np.ndarray, hint: np.ndarray | None = None) -> np.ndarray:
    """Rotation vector ``phi`` with ``exp(phi) == R`` and ``|phi| <= pi``.

    At (or very near) an angle of pi the axis sign is ambiguous; ``hint`` (a rotation
    vector) selects the sign whose axis is closest to it.
    """
    c = np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0)
    th = float(np.arccos(c))
    if th < 1e-9:
        return vee(R)
    if np.pi - th > 1e-6:
        return th / (2.0 * np.sin(th)) * np.array(
            [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    # angle ~ pi: R = 2 u u^T - I (+ tiny skew part)
    S = 0.5 * (R + R.T)  # = c I + (1 - c) u u^T
    M = (S - c * np.eye(3)) / (1.0 - c)
    i = int(np.argmax(np.diag(M)))
    u = M[:, i] / np.sqrt(max(M[i, i], 1e-300))
    u /= np.linalg.norm(u)
    s = vee(R)
    if np.dot(s, u) < 0.0:
        u = -u
    if hint is not None and np.linalg.norm(s) < 1e-9 and np.dot(hint, u) < 0.0:
        u = -u
    return th * u


def right_jacobian(phi: np.ndarray) -> np.ndarray:
    """Right Jacobian of SO(3): for ``R = A exp(phi(t))``, ``R^T dR/dt = hat(Jr(phi) dphi/dt)``."""
    th = float(np.linalg.norm(phi))
    K = hat(phi)
    if th < 1e-6:
        return np.eye(3) - 0.5 * K + K @ K / 6.0
    return (np.eye(3) - (1.0 - np.cos(th)) / th**2 * K
            + (th - np.sin(th)) / th**3 * K @ K)


def nearest_rotation(A: np.ndarray) -> np.ndarray:
    """Closest rotation matrix (Frobenius norm, polar decomposition) to ``A``."""
    U, _, Vt = np.linalg.svd(A)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def angle(R: np.ndarray) -> float:
    """Geodesic distance of ``R`` to the identity (radians, in [0, pi])."""
    return float(np.arccos(np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0)))


def sin_theta_u(R: np.ndarray, Rd: np.ndarray, sign: str = "feedback") -> np.ndarray:
    """Orientation error of eq. (29).

    ``sign='feedback'`` (orc's reading): ``1/2 (n_d x n + s_d x s + a_d x a)``, which equals
    ``sin(theta) u`` of ``R_e = R R_d^T`` (actual minus desired, world axes), the sign that
    gives negative feedback together with ``x - x_d``.
    ``sign='printed'``: eq. (29) exactly as printed, ``1/2 (n x n_d + s x s_d + a x a_d)``,
    i.e. ``-sin(theta) u``.
    """
    v = 0.5 * (np.cross(Rd[:, 0], R[:, 0]) + np.cross(Rd[:, 1], R[:, 1])
               + np.cross(Rd[:, 2], R[:, 2]))
    return v if sign == "feedback" else -v


def sin_theta_u_dt(R: np.ndarray, Rd: np.ndarray, wd: np.ndarray,
                   sign: str = "feedback") -> np.ndarray:
    """Partial time derivative of :func:`sin_theta_u` at fixed ``R`` (the rotational part of
    eq. (30)): ``1/2 sum_i (wd x d_i) x r_i`` with ``d_i`` the columns of ``Rd``,
    ``r_i`` those of ``R`` and ``wd`` the desired angular velocity (world axes)."""
    v = np.zeros(3)
    for i in range(3):
        v += np.cross(np.cross(wd, Rd[:, i]), R[:, i])
    v *= 0.5
    return v if sign == "feedback" else -v


def W(Re: np.ndarray) -> np.ndarray:
    """W of eq. (28) evaluated at the error rotation ``R_e = R R_d^T``:
    ``d/dt sin_theta_u = W(R_e) (w - w_d')`` with ``W = 1/2 (tr(R_e) I - R_e)``."""
    return 0.5 * (np.trace(Re) * np.eye(3) - Re)
