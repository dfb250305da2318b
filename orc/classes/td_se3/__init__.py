"""TD_SE3: the partial time derivative of the task function, eq. (30)."""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, ParamSpec, PortSpec, param_value
from ..dif import check_six_joints


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    return {"model": str(param_value(m, "model"))}


UNIT = ClassUnit(
    "TD_SE3", "module",
    (PortSpec("J", "in", "mat6"), PortSpec("x", "in", "frame"), PortSpec("Rd", "in", "frame"),
     PortSpec("dRd", "in", "twist"), PortSpec("q", "in", "jointvec", False),
     PortSpec("lambda", "in", "scalar", False), PortSpec("dlambda", "in", "scalar", False),
     PortSpec("y", "in", "jointvec", False), PortSpec("dy", "in", "jointvec", False),
     PortSpec("dedt", "out", "vec6")),
    (ParamSpec("model", "word", default="simplified", words=("simplified", "full")),),
    "partial time derivative of the task function, eq. (30)",
    "TD_SE3.hpp.j2", runtime=("se3.hpp", "control.hpp"), check=check_six_joints, build=_build)
