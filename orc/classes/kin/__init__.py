"""KIN: the geometric model, pose of a frame of the robot (0: the tool frame), and O4."""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import (
    ClassUnit,
    Column,
    Contribution,
    MemberSpec,
    ParamSpec,
    PortSpec,
    ValueSpec,
    param_value,
    ref,
)


def _check(m: ir.Module, robot: ir.Robot, sink: Any) -> None:
    p = m.param("frame")
    if p is not None and not 0 <= int(p.value) <= robot.dof:  # type: ignore[arg-type]
        sink.error(p.span, f"'{m.name}.frame' must be 0 (the tool frame) or a frame 1..{robot.dof} "
                           f"of '{robot.name}'")


def _point_index(robot: ir.Robot) -> int:
    return min(3, robot.dof - 1)  # O4, the wrist centre of a 6R arm (frame 4, 0-based 3)


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    frame, n = int(param_value(m, "frame")), task.robot.dof
    return {"frame_index": n if frame == 0 else frame - 1,
            "o4_index": _point_index(task.robot)}


def _contribute(task: ir.RobotTask, m: ir.Module, mc: Any) -> Contribution:
    if m.port("o4") is None:  # O4 in the trace only when the spec declares the port
        return Contribution()
    o4 = ref(mc, "o4")
    return Contribution(columns=tuple(Column(f"{c}4", f"{o4}({i})", "m", "point", vector="O4")
                                      for i, c in enumerate("xyz")))


UNIT = ClassUnit(
    "KIN", "module",
    (PortSpec("q", "in", "jointvec", doc="the joint positions, rad (m on a prismatic joint)"),
     PortSpec("x", "out", "frame", doc="the pose of the frame of interest in the base frame, "
              "position in m"),
     PortSpec("o4", "out", "vec3", False, doc="the origin O4 of frame 4 (the wrist centre of a 6R "
              "arm) in the base frame, m")),
    (ParamSpec("frame", "int", default=0,
               doc="the frame of interest: 0 the tool frame, k in 1..joints the frame of link k"),),
    "geometric model: pose of the frame of interest (0: the tool frame)",
    "KIN.hpp.j2", runtime=("se3.hpp",), check=_check, build=_build, contribute=_contribute,
    members=(MemberSpec("data", doc="the robot model's workspace (forward kinematics)"),),
    values=(ValueSpec("frame_index", doc="the 0-based index of the frame of interest in the model's frames"),
            ValueSpec("o4_index", doc="the 0-based index of frame 4, the wrist centre")))
