"""Schedulability of a task set under fixed-priority preemptive scheduling, and the latency of
its data-flow chains (docs/timing.md, "Analysis").

Utilisation U = sum C_i / T_i per processor (Liu & Layland 1973: rate-monotonic scheduling of
n tasks is guaranteed when U <= n (2^(1/n) - 1)). Exact response times (Joseph & Pandya 1986):
R_i = C_i + sum_{j in hp(i)} ceil(R_i / T_j) C_j, iterated from R_i = C_i until it is stable or
exceeds the deadline D_i = T_i; tasks are independent and released together at the critical
instant. All times are integer microseconds, so the recurrence is exact.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .taskset import RtTask


@dataclass(frozen=True)
class Response:
    task: RtTask
    response: int | None  # us; None: the recurrence exceeded the deadline (unschedulable)
    bound: int  # the last value of the recurrence (us): above the deadline when unschedulable

    @property
    def schedulable(self) -> bool:
        return self.response is not None


def utilisation(tasks: Sequence[RtTask]) -> dict[str, float]:
    """Per processor, sum of C_i / T_i."""
    out: dict[str, float] = {}
    for t in tasks:
        out[t.processor] = out.get(t.processor, 0.0) + t.wcet / t.period
    return out


def liu_layland_bound(n: int) -> float:
    """The rate-monotonic utilisation bound n (2^(1/n) - 1); 1 for n = 0."""
    return 1.0 if n == 0 else n * (2.0 ** (1.0 / n) - 1.0)


def higher_priority(tasks: Sequence[RtTask], t: RtTask) -> list[RtTask]:
    return [o for o in tasks if o.processor == t.processor and o.rank < t.rank]


def response_time(t: RtTask, hp: Sequence[RtTask], limit: int | None = None) -> Response:
    """Joseph & Pandya's recurrence for `t` below the tasks `hp`, up to `limit` (default D)."""
    cap = t.deadline if limit is None else limit
    r = t.wcet
    while True:
        nxt = t.wcet + sum(math.ceil(r / h.period) * h.wcet for h in hp)
        if nxt > cap:
            return Response(t, None, nxt)
        if nxt == r:
            return Response(t, r, r)
        r = nxt


def response_times(tasks: Sequence[RtTask]) -> list[Response]:
    return [response_time(t, higher_priority(tasks, t)) for t in tasks]


@dataclass(frozen=True)
class Chain:
    modules: tuple[str, ...]  # from the first reader of the plant to the plant's command driver
    latency: int | None  # us, the worst case from the sample read to the command applied; None: unbounded


def _hop(w: RtTask, r: RtTask, resp: dict[str, int | None]) -> int | None:
    """Worst delay (us) from the completion of a job of w to that of the r job reading it.
    Released together on one processor, w first: r reads w's value of the same release, so
    at most R_r; otherwise r may just have started: T_r + R_r."""
    rr = resp[r.name]
    if rr is None:
        return None
    together = (w.period == r.period and w.offset == r.offset and w.processor == r.processor
                and w.rank < r.rank)
    return rr if together else r.period + rr


def chain_latency(chain: Sequence[RtTask], resp: dict[str, int | None], plant_period: int) -> int | None:
    """Sample (a tick at or after the first job's release) -> completion of the last job (the
    first job's response at most, then each hop) -> the plant's next step (plant_period)."""
    first = resp[chain[0].name]
    if first is None:
        return None
    total = first
    for w, r in zip(chain, chain[1:]):
        hop = _hop(w, r, resp)
        if hop is None:
            return None
        total += hop
    return total + plant_period


def chains(edges: dict[str, list[str]], sources: Sequence[str], sinks: set[str]) -> list[tuple[str, ...]]:
    """Every simple path of the data-flow graph `edges` from a module in `sources` (reading
    the plant) to one in `sinks` (driving the plant's command), in a deterministic order."""
    out: list[tuple[str, ...]] = []

    def walk(path: tuple[str, ...]) -> None:
        if path[-1] in sinks:
            out.append(path)
        for n in edges.get(path[-1], []):
            if n not in path:
                walk(path + (n,))

    for s in sources:
        walk((s,))
    return out
