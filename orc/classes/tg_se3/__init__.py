"""TG_SE3: the reference trajectory in SE(3), eq. (32), through via frames (trajectory.py)."""
from __future__ import annotations

from typing import Any

from ... import ir
from ...memo import memoized
from .. import runtime_params
from ..base import ClassUnit, MemberSpec, ParamSpec, PortSpec, ValueSpec, floats, param_value
from .start import check_start, start_frame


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
    anchor = m.param("anchor")
    if anchor is not None and anchor.value == "activation" and m.port("x") is None:
        sink.error(anchor.span, f"'{m.name}.anchor = activation' moves the trajectory to the frame measured "
                                f"at activation: declare 'in x: frame' and connect the measured frame to it")


def _build(task: ir.RobotTask, m: ir.Module, mc: Any) -> dict[str, Any]:
    """The number of segments is structural; their coefficients (from the via frames and the
    durations, trajectory.py) are a run-time block `M.trajectory`, in the order of
    orc::TrajectorySE3::unpack: per segment t0, T, r[6], pc[3][6], A0 (row by row), u[3],
    theta; then T_total."""
    dur = floats(m, "durations")
    nseg, block = memoized(coefficient_block, param_value(m, "via"), dur, str(param_value(m, "interpolation")),
                           str(param_value(m, "path")))
    runtime_params.add_block(mc, m.name, "trajectory", block,
                             f"segment coefficients from {m.name}.via and {m.name}.durations")
    anchor = param_value(m, "anchor") == "activation"
    if anchor:
        # Xs = FK(q0), from which the via frames are written: a run-time block as well (q0 is)
        Xs = start_frame(task, m)
        runtime_params.add_block(
            mc, m.name, "anchor_start", [float(x) for row in Xs[:3] for x in row[:3]] + [float(row[3]) for row in Xs[:3]],
            f"the start frame of {m.name}'s via frames: R row by row, then p (m)")
    return {"nseg": nseg, "anchor": anchor}


def coefficient_block(via: Any, dur: list[float], interpolation: str, path: str) -> tuple[int, list[float]]:
    """(segments, their coefficients as the block lists them, T_total last). A kernel of the
    generator (orc/memo.py), in orc.portable's arithmetic (trajectory.py)."""
    from ...portable import fsum
    from .trajectory import segments

    segs = segments([[[float(x) for x in row] for row in f] for f in via], dur, interpolation, path)
    block: list[float] = []
    for s in segs:
        block += [s.t0, s.T, *s.r, *(x for row in s.pc for x in row), *(x for row in s.A0 for x in row),
                  *s.u, s.theta]
    block.append(fsum(dur))  # `sum` rounds differently from Python 3.12 on
    return len(segs), block


UNIT = ClassUnit(
    "TG_SE3", "module",
    (PortSpec("Rd", "out", "frame", doc="the reference frame of eq. (32), position in m"),
     PortSpec("dRd", "out", "twist", doc="the reference's velocity: linear in m/s, then angular in rad/s"),
     PortSpec("ddRd", "out", "twist", False,
              doc="the reference's acceleration: linear in m/s^2, then angular in rad/s^2"),
     PortSpec("done", "out", "event", False, doc="raised at every release after the last segment"),
     PortSpec("x", "in", "frame", False,
              doc="the measured frame, position in m: with anchor = activation, the trajectory "
                  "starts on it")),
    (ParamSpec("via", "frames", "m", runtime="derived",
               doc="the frames the trajectory passes through, at least 2, each 3x4 [R | p]: "
                   "rotation dimensionless, position in m"),
     ParamSpec("durations", "vector", "s", runtime="derived",
               doc="the duration in seconds of each segment, one per pair of consecutive via frames"),
     ParamSpec("interpolation", "word", default="auto", words=("auto", "quintic", "spline44", "spline434"),
               doc="quintic rests at every via frame; spline44 and spline434 (one scheme) pass them "
                   "C2, quartic end and cubic inner segments; auto: quintic for one segment, else "
                   "the spline"),
     ParamSpec("path", "word", default="scalar", words=("scalar", "coordinates"),
               doc="scalar splines one path parameter (eq. 32 per segment); coordinates splines each "
                   "position coordinate, the attitude still on the scalar path"),
     ParamSpec("anchor", "word", default="spec", words=("spec", "activation"),
               doc="spec keeps the via frames as written; activation moves the whole trajectory "
                   "rigidly onto the frame x measured at activation")),
    "reference trajectory in SE(3), eq. (32), through via frames",
    "TG_SE3.hpp.j2", runtime=("se3.hpp", "poly.hpp", "trajectory.hpp"),
    check=_check, check_task=check_start, build=_build, motion="durations",
    members=(MemberSpec("traj", doc="the trajectory's segments, unpacked from the run-time block"),
             MemberSpec("anchor_R", doc="the rotation of the rigid move onto the frame at activation"),
             MemberSpec("anchor_p", doc="the translation of the rigid move onto the frame at activation, m")),
    values=(ValueSpec("nseg", doc="the number of segments"),
            ValueSpec("anchor", doc="whether the trajectory is moved onto the frame measured at activation")))
