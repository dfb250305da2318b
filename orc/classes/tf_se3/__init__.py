"""TF_SE3: the task function eq. (27), with lambda(t) of eq. (33) and the y filter of eq. (13).

It also contributes the tracked pose and its reference (its inputs x and Rd) to the trace,
with the position and orientation errors between them.
"""
from __future__ import annotations

from typing import Any

from ... import ir
from ...codegen.names import dbl
from ..base import ClassUnit, Column, Contribution, Metric, ParamSpec, PortSpec, param_value, ref
from ..dif import check_six_joints

_YMODES = {"tick": "orc::YMode::Tick", "plant": "orc::YMode::Plant",
           "continuous": "orc::YMode::Continuous", "off": "orc::YMode::Off"}


def plant_step_us(task: ir.RobotTask) -> int:
    plant = next(m for m in task.modules if m.role == "plant")
    return plant.timing.period_us


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    period = m.timing.period_us
    return {"sched": "schedule", "filter": "yfilter", "mode": _YMODES[str(param_value(m, "y_filter"))],
            "substeps": period // plant_step_us(task), "dt": dbl(period * 1e-6)}


def _pose_columns(x: str, xd: str) -> tuple[Column, ...]:
    cols = [Column(f"{c}6", f"{x}.p({i})", "m", "pose") for i, c in enumerate("xyz")]
    cols += [Column(f"{c}d6", f"{xd}.p({i})", "m", "pose") for i, c in enumerate("xyz")]
    cols += [Column(f"r{i + 1}{j + 1}", f"{x}.R({i}, {j})", "1", "pose") for i in range(3) for j in range(3)]
    return tuple(cols)


def _contribute(task: ir.RobotTask, m: ir.Module, mc: Any) -> Contribution:
    x, xd = ref(mc, "x"), ref(mc, "Rd")
    cols = _pose_columns(x, xd) + (
        Column("lambda", ref(mc, "lambda"), "1", "task"),
        Column("e_norm", ref(mc, "e") + ".norm()", "1", "task"),
        Column("pos_err", f"({x}.p - {xd}.p).norm()", "m", "error"),
        Column("ori_err", f"orc::rotation_angle({x}.R * {xd}.R.transpose())", "rad", "error"))
    metrics = (Metric("max_pos_err", "max_abs", ("pos_err",), unit="m", label="max position error"),
               Metric("max_ori_err", "max_abs", ("ori_err",), unit="rad", label="max orientation error"),
               Metric("final_pos_err", "final", ("pos_err",), unit="m", label="final position error"),
               Metric("final_ori_err", "final", ("ori_err",), unit="rad", label="final orientation error"))
    return Contribution(columns=cols, metrics=metrics)


UNIT = ClassUnit(
    "TF_SE3", "module",
    (PortSpec("x", "in", "frame"), PortSpec("Rd", "in", "frame"), PortSpec("J", "in", "mat6"),
     PortSpec("q", "in", "jointvec"), PortSpec("e", "out", "vec6"),
     PortSpec("lambda", "out", "scalar", False), PortSpec("dlambda", "out", "scalar", False),
     PortSpec("y", "out", "jointvec", False), PortSpec("dy", "out", "jointvec", False)),
    (ParamSpec("lambda_max", "scalar", default=0.0, tunable=True, bound="nonnegative"),
     ParamSpec("T_lambda", "scalar", "s", default=0.1, tunable=True, bound="positive"),
     ParamSpec("v_max", "scalar", "rad", default=0.0015, tunable=True, bound="nonnegative"),
     ParamSpec("singular", "bool", default=False, tunable=True),
     ParamSpec("y_filter", "word", default="plant", words=("tick", "plant", "continuous", "off"))),
    "task function eq. (27) with lambda(t) eq. (33) and y(t) eq. (13)",
    "TF_SE3.hpp.j2", runtime=("se3.hpp", "control.hpp", "lambda.hpp", "filters.hpp"),
    check=check_six_joints, build=_build, contribute=_contribute)
