"""TG_SE3 at check time: does the robot start where the trajectory starts?

The pre-condition observer of an SE(3) task waits for ||e(q0, 0)|| < eps, e the task function
of eq. (27) at t = 0 (lambda = 0): the position error and sin(theta) u of the attitude error.
When FK(q0) is farther than that from the first via frame the run can never start; `orc check`
says so, with both poses.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ... import ir
from ...check.values import forward_frames
from ...memo import memoized

Rows = Sequence[Sequence[float]]


def _tracked_frame(task: ir.RobotTask, tg: ir.Module) -> int:
    """The index (numeric.forward_kinematics) of the frame compared with TG's Rd: the `frame`
    parameter (0: the tool) of the module whose frame output meets Rd in the same module."""
    users = {c.dst_module for c in task.connections if c.src_module == tg.name and c.src_port == "Rd"}
    for c in task.connections:
        src = task.module(c.src_module)
        port = src.port(c.src_port) if src is not None else None
        if (c.dst_module in users and c.src_module != tg.name and src is not None
                and port is not None and port.type.kind == "frame"):
            p = src.param("frame")
            frame = int(p.value) if p is not None else 0  # type: ignore[arg-type]
            return -1 if frame == 0 else frame - 1
    return -1


def _eps(task: ir.RobotTask) -> tuple[str, float, str] | None:
    """(observer, eps, event) of an observer emitting a pre-condition event and reading `eps`."""
    for m in task.modules:
        p = m.param("eps")
        events = [e for e in m.emits if e in task.preconditions]
        if m.role == "observer" and p is not None and events:
            return m.name, float(p.value), events[-1]  # type: ignore[arg-type]
    return None


def start_error(frame: Rows, via0: Rows) -> float:
    """||e|| at t = 0: position error and sin(theta) u = vex(R Rd^T) (eq. 29), of two frames
    (rows [R | p], 3x4 or 4x4). A kernel of the checker (orc/memo.py), in orc.portable's
    arithmetic (the number reaches a warning's text)."""
    from ...portable import dot, matmul, transpose, vex_of_antisymmetric

    R, Rd = [row[:3] for row in frame[:3]], [row[:3] for row in via0[:3]]
    w = vex_of_antisymmetric(matmul(R, transpose(Rd)))
    dp = [float(frame[i][3]) - float(via0[i][3]) for i in range(3)]
    return math.sqrt(dot(dp, dp) + dot(w, w))


def pose_text(T: Rows) -> str:
    """A frame as the language writes it: [[r11, r12, r13, px], ...] (m)."""
    return "[" + ", ".join("[" + ", ".join(f"{float(x):.4g}" for x in row[:4]) + "]" for row in T[:3]) + "]"


def check_start(task: ir.RobotTask, sink: Any) -> None:
    plant = next((m for m in task.modules if m.role == "plant"), None)
    q0 = plant.param("q0") if plant is not None else None
    guard = _eps(task)
    if q0 is None or guard is None:
        return
    observer, eps, event = guard
    for tg in (m for m in task.modules if m.cls == "TG_SE3"):
        via = tg.param("via")
        if via is None or not via.value:
            continue
        v0 = [[float(x) for x in row] for row in via.value[0]]  # type: ignore[index, union-attr]
        T = memoized(forward_frames, task.robot, q0.value)[_tracked_frame(task, tg)]
        err = memoized(start_error, T, v0)
        if err >= eps:
            sink.warning(via.span, f"the robot does not start on '{tg.name}.via[0]': ||e(q0, 0)|| = "
                         f"{err:.4g} > '{observer}.eps' = {eps:g}, so the pre-condition '{event}' never "
                         f"holds and the run will not start; FK(q0) = {pose_text(T)}, "
                         f"via[0] = {pose_text(v0)}",
                         sink.note(q0.span, "q0 is set here"))


def start_frame(task: ir.RobotTask, tg: ir.Module) -> list[list[float]]:
    """FK(q0) of the frame TG's reference is compared with (4x4): `start`, the pose the via
    frames are written from; `anchor = activation` moves it onto the frame measured then."""
    plant = next(m for m in task.modules if m.role == "plant")
    q0 = plant.param("q0")
    assert q0 is not None  # required by the plant class (checked)
    return memoized(forward_frames, task.robot, q0.value)[_tracked_frame(task, tg)]  # type: ignore[no-any-return]
