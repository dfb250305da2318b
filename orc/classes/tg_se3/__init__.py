"""TG_SE3: the reference trajectory in SE(3), eq. (32), through via frames (trajectory.py)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ... import ir
from ...codegen import runtime_params
from ..base import ClassUnit, ParamSpec, PortSpec, floats, param_value
from .start import check_start
from .trajectory import segments


def _check(m: ir.Module, robot: ir.Robot, sink: Any) -> None:
    via, durations = m.param("via"), m.param("durations")
    if via is None or durations is None:
        return
    n_via, dur = len(via.value), [float(d) for d in durations.value]  # type: ignore[arg-type, union-attr]
    if len(dur) != n_via - 1:
        sink.error(durations.span, f"'{m.name}.durations' must give one duration per segment: "
                   f"{n_via - 1} for {n_via} frames, found {len(dur)}")
    elif any(d <= 0 for d in dur):
        sink.error(durations.span, f"'{m.name}.durations' must be positive")


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    """The number of segments is structural; their coefficients (from the via frames and the
    durations, trajectory.py) are a run-time block `M.trajectory`, in the order of
    orc::TrajectorySE3::unpack: per segment t0, T, r[6], pc[3][6], A0 (row by row), u[3],
    theta; then T_total."""
    via = [np.asarray(f, dtype=float) for f in param_value(m, "via")]
    dur = floats(m, "durations")
    segs = segments(via, dur, str(param_value(m, "interpolation")), str(param_value(m, "path")))
    block: list[float] = []
    for s in segs:
        block += [s.t0, s.T, *s.r, *(x for row in s.pc for x in row), *(x for row in s.A0 for x in row),
                  *s.u, s.theta]
    block.append(sum(dur))
    mc.tunables.append(runtime_params.array(m.name, "trajectory", block,
                                            f"segment coefficients from {m.name}.via and {m.name}.durations"))
    return {"nseg": len(segs), "traj": "traj", "block": mc.tunables[-1].member}



UNIT = ClassUnit(
    "TG_SE3", "module",
    (PortSpec("Rd", "out", "frame"), PortSpec("dRd", "out", "twist"),
     PortSpec("ddRd", "out", "twist", False), PortSpec("done", "out", "event", False)),
    (ParamSpec("via", "frames", runtime="derived"), ParamSpec("durations", "vector", "s", runtime="derived"),
     ParamSpec("interpolation", "word", default="auto", words=("auto", "quintic", "spline44", "spline434")),
     ParamSpec("path", "word", default="scalar", words=("scalar", "coordinates"))),
    "reference trajectory in SE(3), eq. (32), through via frames",
    "TG_SE3.hpp.j2", runtime=("se3.hpp", "poly.hpp", "trajectory.hpp"),
    check=_check, check_task=check_start, build=_build, motion="durations")
