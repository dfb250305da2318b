"""Schedulability of a task set under fixed-priority preemptive scheduling, and the latency of
its data-flow chains (docs/timing.md, "Analysis").

Utilisation U = sum C_i / T_i per processor (Liu & Layland 1973: rate-monotonic scheduling of
n tasks is guaranteed when U <= n (2^(1/n) - 1)). Exact response times (Joseph & Pandya 1986):
R_i = C_i + sum_{j in hp(i)} ceil(R_i / T_j) C_j, iterated from R_i = C_i until it is stable or
exceeds the deadline D_i = T_i; tasks are independent and released together at the critical
instant. All times are integer microseconds, so the recurrence is exact.

A module whose every job waits for a value its writer computes in the same release (an
`async/sync` or `sync/sync` link between modules of equal periods: docs/timing.md) starts at
most R_w after its release: that wait is a release jitter J (Tindell & Clark's holistic
analysis, 1994): R_i = J_i + w_i, w_i = C_i + sum_{j in hp(i)} ceil((w_i + J_j) / T_j) C_j, the
jitters J_r = max over its writers of R_w iterated to a fixed point (they only grow; a response
past its deadline stops the iteration: unschedulable). Without such links J = 0 and this is
Joseph & Pandya's recurrence.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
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


def _ceil_div(a: int, b: int) -> int:
    return -(-a // b)  # integers throughout: the recurrence is exact


def _recurrence(t: RtTask, terms: Iterable[tuple[int, int, int]], own: int, cap: int) -> Response:
    """R = own + w, w = C + sum ceil((w + J) / T) * C' over `terms` (T, J, C'), iterated from C."""
    terms = list(terms)
    w = t.wcet
    while True:
        nxt = t.wcet + sum(_ceil_div(w + j, period) * c for period, j, c in terms)
        if own + nxt > cap:
            return Response(t, None, own + nxt)
        if nxt == w:
            return Response(t, own + w, own + w)
        w = nxt


def response_time(t: RtTask, hp: Sequence[RtTask], limit: int | None = None,
                  jitter: Mapping[str, int] | None = None) -> Response:
    """Joseph & Pandya's recurrence for `t` below the tasks `hp`, up to `limit` (default D),
    with the release jitters `jitter` (us, by name; default none)."""
    j = jitter or {}
    return _recurrence(t, ((h.period, j.get(h.name, 0), h.wcet) for h in hp), j.get(t.name, 0),
                       t.deadline if limit is None else limit)


def _all_responses(tasks: Sequence[RtTask], jitter: Mapping[str, int]) -> dict[str, Response]:
    """Every task's response under the given jitters. The tasks above one of a processor enter
    its recurrence as one term per (period, jitter) with their durations summed (ceil((w + J) /
    T) is the same for each): linear in the tasks for a bounded number of distinct periods,
    where comparing each task with every one above it was quadratic."""
    by_processor: dict[str, list[RtTask]] = {}
    for t in tasks:
        by_processor.setdefault(t.processor, []).append(t)
    out: dict[str, Response] = {}
    for mine in by_processor.values():
        above: dict[tuple[int, int], int] = {}  # (period, jitter) -> the durations of the tasks so far
        for t in sorted(mine, key=lambda x: x.rank):
            out[t.name] = _recurrence(t, ((p, j, c) for (p, j), c in above.items()), jitter[t.name], t.deadline)
            key = (t.period, jitter[t.name])
            above[key] = above.get(key, 0) + t.wcet
    return out


def response_times(tasks: Sequence[RtTask], waits: Mapping[str, Sequence[str]] | None = None) -> list[Response]:
    """Every task's response (us); `waits`: reader -> the writers whose same-release value each
    of its jobs waits for (their response is its release jitter, module docstring). A reader
    of an unschedulable writer is unschedulable too. The jitters only grow and every response
    is bounded by its deadline, so the iteration ends."""
    waits = {r: [w for w in ws if w != r] for r, ws in (waits or {}).items()}
    jitter = {t.name: 0 for t in tasks}
    while True:
        out = _all_responses(tasks, jitter)
        unbounded = _unbounded(out, waits)
        grown = {n: max([j] + [out[w].response or 0 for w in waits.get(n, ()) if w in out])
                 if n not in unbounded else j for n, j in jitter.items()}
        if grown == jitter:
            return [out[t.name] if t.name not in unbounded else Response(t, None, out[t.name].bound)
                    for t in tasks]
        jitter = grown


def _unbounded(out: Mapping[str, Response], waits: Mapping[str, Sequence[str]]) -> set[str]:
    """The tasks without a bounded response: unschedulable, or waiting (transitively) on one
    (a walk from the unschedulable ones along the waits reversed: each wait followed once)."""
    readers: dict[str, list[str]] = {}
    for r, ws in waits.items():
        if r in out:
            for w in ws:
                readers.setdefault(w, []).append(r)
    found = {n for n, r in out.items() if r.response is None}
    todo = list(found)
    while todo:
        for r in readers.get(todo.pop(), ()):
            if r not in found:
                found.add(r)
                todo.append(r)
    return found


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


MAX_CHAINS = 10_000  # bounded time on a dense graph: the first chains found, in order
MAX_STEPS = 200_000  # paths extended, found or not


def chains(edges: dict[str, list[str]], sources: Sequence[str], sinks: set[str]) -> list[tuple[str, ...]]:
    """Every simple path of the data-flow graph `edges` from a module in `sources` (reading
    the plant) to one in `sinks` (driving the plant's command), in a deterministic order; at
    most MAX_CHAINS of them, within MAX_STEPS path extensions."""
    out: list[tuple[str, ...]] = []
    steps = [0]

    def walk(path: tuple[str, ...]) -> None:
        steps[0] += 1
        if len(out) >= MAX_CHAINS or steps[0] > MAX_STEPS:
            return
        if path[-1] in sinks:
            out.append(path)
        for n in edges.get(path[-1], []):
            if n not in path:
                walk(path + (n,))

    for s in sources:
        walk((s,))
    return out
