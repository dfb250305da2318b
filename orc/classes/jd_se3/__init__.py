"""JD_SE3: the task Jacobian, eq. (31), or eq. (25) with W(r) of eq. (28)."""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import ClassUnit, ParamSpec, PortSpec, ValueSpec, param_value
from ..dif import check_six_joints


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    return {"model": str(param_value(m, "model"))}


UNIT = ClassUnit(
    "JD_SE3", "module",
    (PortSpec("J", "in", "mat6", doc="the base-frame Jacobian of the tool frame"),
     PortSpec("lambda", "in", "scalar", doc="lambda(t) of eq. (33), the damping of eq. (31)"),
     PortSpec("x", "in", "frame", False, doc="the measured frame, for W(r) of eq. (28) when model is full"),
     PortSpec("Rd", "in", "frame", False, doc="the reference frame, for W(r) of eq. (28) when model is full"),
     PortSpec("dedq", "out", "mat6", doc="the task Jacobian de/dq, eq. (31) or (25)")),
    (ParamSpec("model", "word", default="simplified", words=("simplified", "full"),
               doc="the task Jacobian: simplified is eq. (31) J^T J + lambda I, full is eq. (25) "
                   "with W(r) of eq. (28), second-order terms neglected"),),
    "task Jacobian: eq. (31), or eq. (25) with W(r) of eq. (28)",
    "JD_SE3.hpp.j2", runtime=("se3.hpp", "control.hpp"), check=check_six_joints, build=_build,
    values=(ValueSpec("model", doc="the model parameter's word, which chooses the code"),))
