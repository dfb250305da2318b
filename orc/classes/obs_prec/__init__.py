"""OBS_PREC: the pre-conditions, the user's start at `start_at`, then ||e(q0, 0)|| < eps."""
from __future__ import annotations

from ..base import ClassUnit, MemberSpec, ParamSpec, PortSpec

UNIT = ClassUnit(
    "OBS_PREC", "observer",
    (PortSpec("e", "in", "vec6", False, doc="the task function e, whose norm at the start is compared "
              "with eps"),),
    (ParamSpec("start_at", "scalar", "s", default=0.0, bound="nonnegative", runtime="member",
               doc="the instant of the user's start command, in seconds since the run began"),
     ParamSpec("eps", "scalar", default=0.01, bound="nonnegative", runtime="member",
               doc="the bound on ||e(q0, 0)||, dimensionless as e is: the pre-condition holds "
                   "while the norm is below it")),
    "pre-conditions: the user's start at `start_at`, then ||e(q0, 0)|| < eps",
    "OBS_PREC.hpp.j2", min_events=1, max_events=2,
    members=(MemberSpec("fired", doc="per event, whether it has been raised (each is raised once)"),
             MemberSpec("start_us", doc="start_at in microseconds, set once the parameter file is read")))
