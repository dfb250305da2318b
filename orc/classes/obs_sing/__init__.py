"""OBS_SING: the singular region, |det J| < det_s (or sigma_min < det_s); entering, leaving.

Its first event's first instant is the run's detection time (summary `t_detect`).
"""
from __future__ import annotations

from typing import Any

from ... import ir
from ..base import (
    Band,
    ClassUnit,
    Contribution,
    MemberSpec,
    Metric,
    ParamSpec,
    PortSpec,
    ValueSpec,
    param_value,
)
from ..dif import check_six_joints


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    return {"measure": str(param_value(m, "measure"))}


def _band(m: ir.Module) -> Band:
    """The singular region on the trace column of the measure this observer watches."""
    det_s, measure = float(param_value(m, "det_s")), str(param_value(m, "measure"))
    column, low = ("detJ", -det_s if det_s else 0.0) if measure == "det" else ("sigma_min", 0.0)
    return Band(column, low, det_s, f"{m.name}.det_s = {det_s:g}")


def _contribute(task: ir.RobotTask, m: ir.Module, mc: Any) -> Contribution:
    return Contribution(metrics=(Metric("t_detect", "first_event", event=m.emits[0], unit="s",
                                        label="singular region detected"),), bands=(_band(m),))


UNIT = ClassUnit(
    "OBS_SING", "observer",
    (PortSpec("J", "in", "mat6", doc="the base-frame Jacobian of the tool frame"),),
    (ParamSpec("measure", "word", default="det", words=("det", "sigma_min"),
               doc="the measure of proximity to a singularity: |det J| (the paper's choice) or the "
                   "smallest singular value of J"),
     ParamSpec("det_s", "scalar", default=0.0, tunable=True, bound="nonnegative",
               doc="the detection threshold on the measure: the region |det J| < det_s (or "
                   "sigma_min < det_s) is singular (m^3 for det J of the AID-V5); 0: never")),
    "singular region: |det J| < det_s (or sigma_min < det_s); enter, leave",
    "OBS_SING.hpp.j2", runtime=("se3.hpp",), min_events=1, max_events=2,
    check=check_six_joints, build=_build, contribute=_contribute,
    members=(MemberSpec("inside", doc="whether the measure was inside the singular region at the last release"),),
    values=(ValueSpec("measure", doc="the measure parameter's word, det or sigma_min"),))
