"""DIF: the differential model, base-frame Jacobian of the tool frame, det J and sigma_min."""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, Column, Contribution, MemberSpec, PortSpec, ref


def check_six_joints(m: ir.Module, robot: ir.Robot, sink: Any) -> None:
    """The SE(3) classes use square 6x6 Jacobians: a 6-joint robot."""
    if robot.dof != 6:
        sink.error(m.span, f"module '{m.name}' of class '{m.cls}' needs a 6-joint robot "
                           f"(its Jacobian is 6x6); '{robot.name}' has {robot.dof} joints")


def _contribute(task: ir.RobotTask, m: ir.Module, mc: Any) -> Contribution:
    return Contribution(columns=tuple(Column(port, ref(mc, port), "1", "measure")
                                      for port in ("detJ", "sigma_min") if m.port(port) is not None))


UNIT = ClassUnit(
    "DIF", "module",
    (PortSpec("q", "in", "jointvec", doc="the joint positions, rad"),
     PortSpec("J", "out", "mat6", doc="the base-frame Jacobian of the tool frame: linear rows in m "
              "(per rad), angular rows dimensionless"),
     PortSpec("detJ", "out", "scalar", False, doc="det J, m^3 for a 6R arm (three linear rows)"),
     PortSpec("sigma_min", "out", "scalar", False, doc="the smallest singular value of J")),
    (),
    "differential model: base-frame Jacobian of the tool frame",
    "DIF.hpp.j2", runtime=("se3.hpp",), check=check_six_joints, contribute=_contribute,
    members=(MemberSpec("data", doc="the robot model's workspace (forward kinematics)"),
             MemberSpec("jac", doc="the base-frame Jacobian of the tool frame")))
