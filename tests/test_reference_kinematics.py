"""Reference model (tests/reference/robot.py) against independent computations."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.reference import so3
from tests.reference.experiments import (
    ELBOW_INT2_PRINTED,
    elbow_int2,
    experiments,
    frames,
)
from tests.reference.robot import (
    DH_LITERAL,
    DH_READING,
    Robot,
    det_j_closed_form,
    fk_dh,
)

RNG = np.random.default_rng(1)
ROBOT = Robot(source="default")


def test_pinocchio_fk_equals_dh_chain():
    for _ in range(20):
        q = RNG.uniform(-2, 2, 6)
        x, R, _J, o4 = ROBOT.kinematics(q)
        T = fk_dh(q)
        assert np.allclose(x, T[:3, 3], atol=1e-12)
        assert np.allclose(R, T[:3, :3], atol=1e-12)
        T4 = np.eye(4)
        for (al, d, off, r), qi in list(zip(DH_READING, q))[:4]:
            from tests.reference.robot import dh_transform
            T4 = T4 @ dh_transform(al, d, qi + off, r)
        assert np.allclose(o4, T4[:3, 3], atol=1e-12)


def test_jacobian_by_finite_differences():
    h = 1e-6
    for _ in range(5):
        q = RNG.uniform(-2, 2, 6)
        _x, _R, J, _ = ROBOT.kinematics(q)
        for k in range(6):
            dq = np.zeros(6)
            dq[k] = h
            T1, T0 = fk_dh(q + dq), fk_dh(q - dq)
            assert np.allclose((T1[:3, 3] - T0[:3, 3]) / (2 * h), J[:3, k], atol=1e-7)
            w = so3.log(T1[:3, :3] @ T0[:3, :3].T) / (2 * h)
            assert np.allclose(w, J[3:, k], atol=1e-7)


def test_det_j_closed_form():
    for _ in range(20):
        q = RNG.uniform(-3, 3, 6)
        _, _, J, _ = ROBOT.kinematics(q)
        assert np.linalg.det(J) == pytest.approx(det_j_closed_form(q), abs=1e-12)


@pytest.mark.parametrize("name", list(experiments()))
def test_initial_configurations_give_rd_init(name):
    e = experiments()[name]
    q0 = np.array(e.q0)
    F = e.frames[0]
    T = fk_dh(q0, DH_READING)
    tol = 3e-3 if name == "elbow" else 5e-4
    assert np.linalg.norm(T[:3, 3] - F[:, 3]) < tol
    assert so3.angle(T[:3, :3] @ so3.nearest_rotation(F[:, :3]).T) < 2 * tol + 1e-3
    # Table 1 read literally misses by decimetres
    assert np.linalg.norm(fk_dh(q0, DH_LITERAL)[:3, 3] - F[:, 3]) > 0.3


def test_elbow_truncation_and_int2_fix():
    # the printed elbow Rd_init is FK(q0) truncated (not rounded) to two digits
    e = experiments()["elbow"]
    T = fk_dh(np.array(e.q0))
    trunc = np.trunc(T[:3, :3] * 100) / 100
    assert np.allclose(trunc, e.frames[0][:, :3], atol=1e-9)
    # printed Rd_int^2 columns are not orthogonal; both fixes are rotations
    c = ELBOW_INT2_PRINTED[:, :3]
    assert abs(c[:, 0] @ c[:, 1]) > 0.1
    for fix in ("sign", "boundary"):
        R = so3.nearest_rotation(elbow_int2(fix)[:, :3])
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    F = elbow_int2("boundary")
    o4 = F[:, 3] - 0.13 * F[:, 2]
    assert np.linalg.norm(o4) == pytest.approx(0.66, abs=1e-9)
    # and it truncates to the printed numbers
    assert np.allclose(np.trunc(F[:2, :2] * 100) / 100, [[-0.99, -0.09], [-0.09, 0.99]])
    assert math.trunc(F[1, 3] * 1000) / 1000 == pytest.approx(-0.065)


def test_fk_first_frame_option():
    e = experiments()["shoulder_2"]
    F = frames(e, "fk")[0]
    assert np.allclose(F, fk_dh(np.array(e.q0)))
    P = frames(e, "printed")[0]
    assert np.allclose(P[:3, 3], e.frames[0][:, 3])


def test_dynamics_consistent():
    """ABA equals M^-1 (tau - N) with the file's rotor inertias and friction."""
    rb = Robot()
    for _ in range(5):
        q = RNG.uniform(-2, 2, 6)
        qd = RNG.normal(size=6)
        tau = RNG.normal(size=6) * 5
        qdd = rb.forward_dynamics(q, qd, tau)
        assert np.allclose(rb.mass_matrix(q) @ qdd + rb.nonlinear(q, qd), tau, atol=1e-9)
