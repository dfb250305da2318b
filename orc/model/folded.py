"""A robot's kinematics for the constants that generation folds, in orc.portable's arithmetic.

FK of the initial configuration (`start`, an anchor's start frame), the joint transforms the base
inertial parameters are moved through (orc.model.regroup): these numbers reach generated files,
so they must round the same on every machine, which numpy's (orc.model.numeric: BLAS products,
SIMD-dispatched sines) does not promise. Same conventions as orc.model.numeric (modified DH,
Khalil-Kleinfinger): T_{i-1,i} = RotX(alpha) TransX(d) RotZ(theta) TransZ(r).
"""
from __future__ import annotations

from .. import portable as pt
from ..ir import Joint, Robot
from ..portable import Mat


def dh_matrix(alpha: float, d: float, theta: float, r: float) -> Mat:
    """RotX(alpha) TransX(d) RotZ(theta) TransZ(r) as a 4x4 matrix."""
    ca, sa, ct, st = pt.cos(alpha), pt.sin(alpha), pt.cos(theta), pt.sin(theta)
    return [[ct, -st, 0.0, d],
            [ca * st, ca * ct, -sa, -sa * r],
            [sa * st, sa * ct, ca, ca * r],
            [0.0, 0.0, 0.0, 1.0]]


def joint_matrix(j: Joint, qi: float) -> Mat:
    """T_{i-1,i}(q_i) of one joint."""
    if j.revolute:
        return dh_matrix(j.alpha, j.d, qi + j.theta, j.r)
    return dh_matrix(j.alpha, j.d, j.theta, qi + j.r)


def forward_frames(robot: Robot, q: list[float]) -> list[Mat]:
    """World poses (4x4) of frames 1..N, then of the tool frame."""
    T = pt.homogeneous(robot.base)
    out = []
    for j, qi in zip(robot.joints, q, strict=True):
        T = pt.matmul(T, joint_matrix(j, qi))
        out.append(T)
    out.append(pt.matmul(T, pt.homogeneous(robot.tool)))
    return out
