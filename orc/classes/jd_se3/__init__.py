"""JD_SE3: the task Jacobian, eq. (31), or eq. (25) with W(r) of eq. (28)."""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, ParamSpec, PortSpec, param_value
from ..dif import check_six_joints


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    return {"model": str(param_value(m, "model"))}


UNIT = ClassUnit(
    "JD_SE3", "module",
    (PortSpec("J", "in", "mat6"), PortSpec("lambda", "in", "scalar"), PortSpec("x", "in", "frame", False),
     PortSpec("Rd", "in", "frame", False), PortSpec("dedq", "out", "mat6")),
    (ParamSpec("model", "word", default="simplified", words=("simplified", "full")),),
    "task Jacobian: eq. (31), or eq. (25) with W(r) of eq. (28)",
    "JD_SE3.hpp.j2", runtime=("se3.hpp", "control.hpp"), check=check_six_joints, build=_build)
