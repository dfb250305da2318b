"""CO_JOINT_CT: joint-space computed torque with the robot's own model,
tau = M(q) (ddqr + Kd (dqr - qd) + Kp (qr - q)) + N(q, qd).

With the exact model and a continuous command the closed loop is e'' + Kd e' + Kp e = 0 per
joint (e = qr - q); gains per joint in 1/s^2 and 1/s, for both joint types (they scale an
acceleration). Kp = w^2, Kd = 2 w: critically damped at w rad/s.
"""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, ParamSpec, PortSpec


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    return {"kKp": "kKp", "kKd": "kKd", "data": "data", "M": "M", "N": "N", "a": "a"}


def _uniform(value: float) -> Any:
    """The same gain on every joint (gains in 1/s^2 and 1/s do not depend on the joint type)."""
    def default(robot: ir.Robot) -> ir.Value:
        return tuple(value for _ in robot.joints)
    default.__doc__ = f"{value:g} per joint"
    return default


UNIT = ClassUnit(
    "CO_JOINT_CT", "module",
    (PortSpec("q", "in", "jointvec"), PortSpec("qd", "in", "jointvec"),
     PortSpec("qr", "in", "jointvec"), PortSpec("dqr", "in", "jointvec"),
     PortSpec("ddqr", "in", "jointvec"), PortSpec("Gamma", "out", "jointvec")),
    (ParamSpec("Kp", "vector", "1/s^2", default=_uniform(100.0), size="dof", bound="nonnegative", runtime="member"),
     ParamSpec("Kd", "vector", "1/s", default=_uniform(20.0), size="dof", bound="nonnegative", runtime="member")),
    "joint computed torque: M(q) (ddqr + Kd (dqr - qd) + Kp (qr - q)) + N(q, qd)",
    "CO_JOINT_CT.hpp.j2", build=_build)
