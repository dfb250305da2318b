"""CO_SE3 `model = perturbed`: the controller's own robot model with wrong dynamic parameters.

Reading (docs/simulation.md, "CO_SE3 model"): with `perturbation = p` (|p| < 1), every dynamic
parameter of link/joint i is scaled by

    c_i = 1 + p    for odd i (joints 1, 3, 5)
    c_i = 1 - p    for even i (joints 2, 4, 6)

namely the link mass (the centre of mass is kept, so the first moment scales too), the
inertia tensor about the centre of mass, the rotor inertia and both friction coefficients
(viscous, Coulomb). Kinematics (DH table, tool, base), gravity and torque limits are the
robot's. The mass matrix and the non-linear torques being linear in these parameters,

    M_hat(q) = sum_i c_i M_i(q) + diag(c_i Ia_i),  N_hat(q, qd) = sum_i c_i N_i(q, qd) + c_i f_i(qd)

with M_i, N_i the contributions of link i. The plant keeps the true parameters. The
perturbed model is generated like the true one (orc.model.header), as a second header, so it
is deterministic and costs the same as the exact model.
"""
from __future__ import annotations

from dataclasses import replace

from ... import ir

SUFFIX = "_perturbed"


def factors(n: int, p: float) -> list[float]:
    """c_i, i = 1..n: 1 + p on odd joints, 1 - p on even joints."""
    return [1.0 + p if i % 2 == 1 else 1.0 - p for i in range(1, n + 1)]


def perturbed_robot(robot: ir.Robot, p: float) -> ir.Robot:
    if not -1.0 < p < 1.0:
        raise ValueError(f"the perturbation must lie in (-1, 1) (every link keeps a positive "
                           f"mass), got {p}")
    joints = []
    for j, c in zip(robot.joints, factors(len(robot.joints), p)):
        inertia = tuple(tuple(c * float(x) for x in row) for row in j.inertia)
        joints.append(replace(j, mass=c * j.mass, inertia=inertia, rotor_inertia=c * j.rotor_inertia,
                              viscous=c * j.viscous, coulomb=c * j.coulomb))
    return replace(robot, name=robot.name + SUFFIX, joints=tuple(joints))
