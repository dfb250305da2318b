"""OBS_TRACK: a task-space tracking-error bound between a measured frame x and its reference xd.

Emits its event on entering the region |p - p_d| > max_pos_err (m) or angle(R R_d^T) >
max_ori_err (rad), the angle in [0, pi] of the relative rotation (orc::rotation_angle).
"""
from __future__ import annotations

from ..base import ClassUnit, MemberSpec, ParamSpec, PortSpec

UNIT = ClassUnit(
    "OBS_TRACK", "observer",
    (PortSpec("x", "in", "frame", doc="the measured frame, position in m"),
     PortSpec("xd", "in", "frame", doc="its reference frame, position in m")),
    (ParamSpec("max_pos_err", "scalar", "m", default=0.01, tunable=True, bound="positive",
               doc="the bound on the position error |p - p_d|, in m, above which the event is emitted"),
     ParamSpec("max_ori_err", "scalar", "rad", default=0.05, tunable=True, bound="positive",
               doc="the bound on the orientation error, the angle of R R_d^T in rad, above which "
                   "the event is emitted")),
    "task-space error bound: |p - p_d| above `max_pos_err` or angle(R R_d^T) above `max_ori_err`",
    "OBS_TRACK.hpp.j2", runtime=("se3.hpp",), min_events=1, max_events=1,
    members=(MemberSpec("outside", doc="whether the pose was outside the error bounds at the last release"),))
