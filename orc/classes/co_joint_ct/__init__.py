"""CO_JOINT_CT: joint-space computed torque with the robot's own model,
tau = M(q) (ddqr + Kd (dqr - qd) + Kp (qr - q)) + N(q, qd).

With the exact model and a continuous command the closed loop is e'' + Kd e' + Kp e = 0 per
joint (e = qr - q); gains per joint in 1/s^2 and 1/s, for both joint types (they scale an
acceleration). Kp = w^2, Kd = 2 w: critically damped at w rad/s.
"""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, MemberSpec, ParamSpec, PortSpec


def _uniform(value: float) -> Any:
    """The same gain on every joint (gains in 1/s^2 and 1/s do not depend on the joint type)."""
    def default(robot: ir.Robot) -> ir.Value:
        return tuple(value for _ in robot.joints)
    default.__doc__ = f"{value:g} per joint"
    return default


UNIT = ClassUnit(
    "CO_JOINT_CT", "module",
    (PortSpec("q", "in", "jointvec", doc="the measured joint positions, rad (m on a prismatic joint)"),
     PortSpec("qd", "in", "jointvec", doc="the measured joint velocities, rad/s (m/s on a prismatic joint)"),
     PortSpec("qr", "in", "jointvec", doc="the reference joint positions, rad (m on a prismatic joint)"),
     PortSpec("dqr", "in", "jointvec", doc="the reference joint velocities, rad/s (m/s on a prismatic joint)"),
     PortSpec("ddqr", "in", "jointvec",
              doc="the reference joint accelerations, rad/s^2 (m/s^2 on a prismatic joint)"),
     PortSpec("Gamma", "out", "jointvec", doc="the joint torques, N*m (N on a prismatic joint)")),
    (ParamSpec("Kp", "vector", "1/s^2", default=_uniform(100.0), size="dof", bound="nonnegative", runtime="member",
               doc="the position gain of each joint's error dynamics e'' + Kd e' + Kp e = 0, in "
                   "1/s^2 for both joint types (w^2 for a natural frequency w)"),
     ParamSpec("Kd", "vector", "1/s", default=_uniform(20.0), size="dof", bound="nonnegative", runtime="member",
               doc="the velocity gain of each joint's error dynamics, in 1/s for both joint types "
                   "(2 w: critically damped)")),
    "joint computed torque: M(q) (ddqr + Kd (dqr - qd) + Kp (qr - q)) + N(q, qd)",
    "CO_JOINT_CT.hpp.j2",
    members=(MemberSpec("Kp", doc="the run-time position gains per joint, 1/s^2"),
             MemberSpec("Kd", doc="the run-time velocity gains per joint, 1/s"),
             MemberSpec("data", doc="the robot model's workspace"),
             MemberSpec("M", doc="the mass matrix M(q)"),
             MemberSpec("N", doc="the nonlinear effects N(q, qd), N*m (N on a prismatic joint)"),
             MemberSpec("a", doc="the commanded joint acceleration, rad/s^2 (m/s^2 on a prismatic joint)")))
