"""The three targets of one task and what their entry templates read beside the task's context.

logical: the simulator in logical time (templates/task/task.cpp.j2); timed: the simulation of
the implementation, durations and processors (templates/task/timed.cpp.j2, orc/codegen/timed.py);
realtime: the module tasks as POSIX threads (templates/task/realtime.cpp.j2,
orc/codegen/realtime.py). The three share templates/task/_common.j2, the two simulators also
templates/task/_sim.j2; what those compute from the context is computed here, once.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..context_types import MetricContext, ParamMember, TaskContext

TARGETS = ("logical", "timed", "realtime")
ENTRY_TEMPLATES = {"logical": "task/task.cpp.j2", "timed": "task/timed.cpp.j2",
                   "realtime": "task/realtime.cpp.j2"}
# Added to the Makefile's compile and link flags (templates/task/Makefile.j2): the real-time
# target's threads are POSIX threads (orc/cli/run_realtime.py builds it with the same flag)
BUILD_FLAGS = {"logical": "", "timed": "", "realtime": " -pthread"}

# orc::MetricKind (templates/runtime/orc/run.hpp) of a metric over trace columns; a
# first_event metric reads the first-instant table and has no entry in the MetricTable
METRIC_KINDS = {"max_abs": "MaxAbs", "final": "Final"}
FIRST_EVENT = "first_event"
T_ACT = "t_act"  # the simulators' activation instant, read by a module's compute (task.cpp.j2)


@dataclass(frozen=True)
class MetricAdd:
    """One `MetricTable::add` (kind: its orc::MetricKind) or `skip` (kind "") of the run's table."""

    key: str
    kind: str
    slots: tuple[int, ...]


# orc::ParamReader's method (templates/runtime/orc/params.hpp) per kind of run-time slot
PARAM_READERS = {"double": "scalar", "bool": "flag", "micros": "micros", "matrix": "matrix", "array": "array"}


@dataclass(frozen=True)
class ParamRead:
    """One `ok = ok && r.<reader>("<key>", S.<member>);` of load_params (templates/task/params.j2)."""

    reader: str
    key: str
    member: str  # in the state S: `m_X.p_y`, or `t_limit_us` for the run's time limit (no owner)


def param_read(slot: ParamMember) -> ParamRead:
    return ParamRead(PARAM_READERS[slot.kind], slot.key, f"{slot.owner}.{slot.member}" if slot.owner else slot.member)


@dataclass(frozen=True)
class SharedView:
    """What templates/task/_common.j2 and the entry templates read that is computed, not named."""

    metric_values: int  # the MetricTable's values: one per column slot of every non-event metric
    metric_adds: tuple[MetricAdd, ...]  # in the metrics' (summary) order
    t_act: dict[str, str]  # step name -> the activation instant its compute reads
    param_reads: tuple[ParamRead, ...]  # the parameter file's slots, in its order


def metric_add(metric: MetricContext) -> MetricAdd:
    if metric.kind == FIRST_EVENT:
        return MetricAdd(metric.key, "", ())
    return MetricAdd(metric.key, METRIC_KINDS[metric.kind], tuple(metric.slots))


def shared_view(ctx: TaskContext) -> SharedView:
    adds = tuple(metric_add(m) for m in ctx.metrics)
    # a procedure's task gives some steps their own activation instant (orc/codegen/procedure_controller.py)
    t_act = {s.name: ctx.step_t_act.get(s.name, T_ACT) for s in ctx.steps}
    return SharedView(sum(len(a.slots) for a in adds), adds, t_act, tuple(param_read(p) for p in ctx.params))


def target_of(ctx: TaskContext) -> str:
    """The simulator target a context was built for (context.build_context's `timed`)."""
    return "timed" if ctx.timed is not None else "logical"
