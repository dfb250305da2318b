"""The module tasks of a Robot-task as a real-time task set: period, durations, offset,
processor and the fixed priority the timed simulation and the analysis both use.

Priority order on a processor (rank 0 first): the declared `priority` (larger first), then
rate-monotonic (shorter period first), then the data-flow order of the logical scheduler
(producers before their consumers). A task with no declared priorities is rate-monotonic.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .. import ir


@dataclass(frozen=True)
class RtTask:
    """One periodic task; times in integer microseconds."""

    name: str
    period: int
    wcet: int  # worst-case execution duration
    bcet: int  # best case (the range's bottom; = wcet for a constant duration)
    processor: str
    rank: int  # 0 = highest priority on its processor
    offset: int = 0

    @property
    def deadline(self) -> int:
        return self.period  # implicit deadlines: a job must complete before the next release


def task_set(task: ir.RobotTask, order: Sequence[str]) -> list[RtTask]:
    """Every non-plant module of `task`, in `order` (the data-flow order of its steps)."""
    mods = {m.name: m for m in task.modules if m.role != "plant"}
    index = {name: i for i, name in enumerate(order)}
    key = {n: (-mods[n].timing.priority, mods[n].timing.period_us, index[n]) for n in order}
    rank: dict[str, int] = {}
    seen_on: dict[str, int] = {}  # processor -> tasks ranked on it so far
    for n in sorted(order, key=key.__getitem__):  # the keys are distinct (index): a total order
        proc = mods[n].timing.processor
        rank[n] = seen_on.get(proc, 0)
        seen_on[proc] = rank[n] + 1
    out = []
    for n in order:
        tm = mods[n].timing
        out.append(RtTask(n, tm.period_us, tm.wcet_us, tm.duration_us, tm.processor, rank[n], tm.offset_us))
    return out


def processors(task: ir.RobotTask) -> list[str]:
    """The task's processors, in declaration order (indices of the timed simulation)."""
    return list(task.processors)
