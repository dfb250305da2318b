"""Bounds on the work a task asks for, checked with the program (docs/language.md, "Size bounds").

Logical time is int64 microseconds (`orc::Micros`). The run of a task lasts until the end of
the motion its classes command (the sum of a class's `motion` parameter: the trajectory
generators' `durations`) plus MOTION_MARGIN_US; that must fit in the *horizon*: by default
DEFAULT_HORIZON_US (2 h of simulated time, which covers every experiment and the soak run),
a task's `horizon DURATION;` declaration to change it for the task (orc/check/faults.py reads
it, with its span), `orc run --horizon DURATION` for one run (it wins over the declaration). Beyond it: an error at the span of the
parameter, at check time, before anything is generated or built.
"""
from __future__ import annotations

import math
import re

from .. import ir
from ..classes import unit_of
from ..classes.base import floats
from ..diagnostics import DiagnosticSink

MOTION_MARGIN_US = 2_000_000  # the run's time limit: 2 s after the end of the commanded motion
DEFAULT_HORIZON_US = 2 * 3600 * 10**6
MAX_TIME_US = 2**62  # any logical time orc handles (int64 microseconds, with room for sums)

_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "min": 60.0, "h": 3600.0}
_DURATION = re.compile(r"^([0-9]+(?:\.[0-9]*)?(?:[eE][+-]?[0-9]+)?)\s*(us|ms|s|min|h)$", re.ASCII)


def parse_duration(text: str) -> int:
    """`--horizon` text (`90 s`, `500ms`, `2 h`: ASCII digits, a unit) -> microseconds;
    ValueError with the reason."""
    m = _DURATION.match(text.strip())
    if not m:
        raise ValueError(f"'{text}' is not a duration (a number and a unit: us, ms, s, min or h)")
    us = float(m.group(1)) * _UNITS[m.group(2)] * 1e6
    if not 1 <= us <= MAX_TIME_US:
        raise ValueError(f"'{text}' is outside 1 us .. {MAX_TIME_US / 3.6e9:.3g} h")
    return int(round(us))


def run_end_us(task: ir.RobotTask) -> tuple[float, ir.Module | None]:
    """(microseconds, module) of the latest motion end plus the margin (a float: may be huge)."""
    latest, which = 0.0, None
    for m in task.modules:
        param = unit_of(m.cls).motion
        if param and m.param(param) is not None:
            end = math.fsum(floats(m, param)) * 1e6
            if not end <= latest:  # NaN or later
                latest, which = end, m
    return latest + MOTION_MARGIN_US, which


def check_horizon(task: ir.RobotTask, sink: DiagnosticSink, horizon_us: int | None = None) -> None:
    declared = task.horizon_us if task.horizon_us is not None else DEFAULT_HORIZON_US
    horizon = declared if horizon_us is None else horizon_us
    end, m = run_end_us(task)
    if end <= horizon or m is None:
        return
    param = unit_of(m.cls).motion
    p = m.param(param or "")
    assert p is not None and param is not None
    total = (end - MOTION_MARGIN_US) / 1e6
    declared_here = ([sink.note(task.horizon_span, f"the horizon of {horizon / 1e6:g} s is declared here")]
                     if horizon_us is None and task.horizon_span is not None else [])
    sink.error(p.span, f"'{m.name}.{param}' add up to {total:.6g} s: the run (the motion and "
                       f"{MOTION_MARGIN_US / 1e6:g} s after it) would end after the horizon of "
                       f"{horizon / 1e6:g} s; shorten the motion, or give a longer horizon with "
                       "`horizon DURATION;` in the task or `orc run --horizon DURATION`", *declared_here)
