"""SO(3) identities used by the reference (eq. 28-30)."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.reference import so3

RNG = np.random.default_rng(2)


def rand_rot():
    return so3.exp(RNG.normal(size=3))


def test_exp_log_roundtrip_including_pi():
    for _ in range(50):
        phi = RNG.normal(size=3)
        phi *= min(1.0, 3.0 / np.linalg.norm(phi))
        assert np.allclose(so3.log(so3.exp(phi)), phi, atol=1e-9)
    for axis in (np.array([0, 1.0, 0]), np.array([1.0, 2.0, -2.0]) / 3):
        R = so3.rot(axis, np.pi)
        assert np.allclose(so3.exp(so3.log(R)), R, atol=1e-9)
        assert np.allclose(so3.log(R, hint=-axis), -np.pi * axis, atol=1e-6)


def test_sin_theta_u_sign():
    """Eq. (29) as printed is -sin(theta) u of R_e = R R_d^T; orc's reading is +."""
    for _ in range(20):
        R, Rd = rand_rot(), rand_rot()
        phi = so3.log(R @ Rd.T)
        th = np.linalg.norm(phi)
        expect = np.sin(th) * phi / th
        assert np.allclose(so3.sin_theta_u(R, Rd, "feedback"), expect, atol=1e-12)
        assert np.allclose(so3.sin_theta_u(R, Rd, "printed"), -expect, atol=1e-12)


def test_sin_theta_u_derivatives():
    h = 1e-6
    for _ in range(10):
        R, Rd = rand_rot(), rand_rot()
        w, wd = RNG.normal(size=3), RNG.normal(size=3)
        # d/dt at fixed Rd: W(R_e) w   (eq. 28)
        d1 = (so3.sin_theta_u(so3.exp(w * h) @ R, Rd) - so3.sin_theta_u(so3.exp(-w * h) @ R, Rd))
        assert np.allclose(d1 / (2 * h), so3.W(R @ Rd.T) @ w, atol=1e-7)
        # d/dt at fixed R (rotational part of eq. 30)
        d2 = (so3.sin_theta_u(R, so3.exp(wd * h) @ Rd) - so3.sin_theta_u(R, so3.exp(-wd * h) @ Rd))
        assert np.allclose(d2 / (2 * h), so3.sin_theta_u_dt(R, Rd, wd), atol=1e-7)
        assert np.allclose(so3.sin_theta_u_dt(R, Rd, wd), -so3.W(R @ Rd.T) @ (R @ Rd.T) @ wd,
                           atol=1e-12)


def test_right_jacobian():
    h = 1e-6
    for _ in range(10):
        phi, dphi = RNG.normal(size=3), RNG.normal(size=3)
        A = rand_rot()
        R0, R1 = A @ so3.exp(phi - h * dphi), A @ so3.exp(phi + h * dphi)
        wb = so3.log(R0.T @ R1) / (2 * h)
        assert np.allclose(wb, so3.right_jacobian(phi) @ dphi, atol=1e-6)


def test_nearest_rotation():
    R = rand_rot()
    A = np.round(R, 2)
    Q = so3.nearest_rotation(A)
    assert np.allclose(Q.T @ Q, np.eye(3), atol=1e-12) and np.linalg.det(Q) > 0
    assert np.linalg.norm(Q - R) < 0.02
