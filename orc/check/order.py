"""The order in which the module tasks of one instant run: data flow first (a module after the
modules it reads through a connection), then priority, then declaration order; a cycle of
connections (async ports read the previous value) keeps declaration order. The one definition
of that order: the generated scheduler runs it (orc/codegen/context.py) and the schedulability
analysis assumes it (orc/check/schedule.py)."""
from __future__ import annotations

import heapq

from .. import ir


def execution_order(task: ir.RobotTask, plant: str) -> list[ir.Module]:
    mods = [m for m in task.modules if m.name != plant]
    index = {m.name: i for i, m in enumerate(mods)}
    deps: dict[str, set[str]] = {m.name: set() for m in mods}
    for c in task.connections:
        if c.src_module in deps and c.dst_module in deps and c.src_module != c.dst_module:
            deps[c.dst_module].add(c.src_module)
    users: dict[str, list[str]] = {m.name: [] for m in mods}
    for name, ds in deps.items():
        for d in ds:
            users[d].append(name)
    waiting = {name: len(ds) for name, ds in deps.items()}
    key = {m.name: (-m.timing.priority, index[m.name]) for m in mods}
    ready = [key[n] for n, k in waiting.items() if k == 0]
    heapq.heapify(ready)
    done: list[ir.Module] = []
    placed: set[str] = set()
    first_left = 0  # declaration order: the first module not placed is at or after it
    while len(done) < len(mods):
        if ready:
            nxt = mods[heapq.heappop(ready)[1]]
        else:  # a cycle: async ports read the previous value, keep declaration order
            while mods[first_left].name in placed:
                first_left += 1
            nxt = mods[first_left]
        if nxt.name in placed:
            continue
        done.append(nxt)
        placed.add(nxt.name)
        for u in users[nxt.name]:
            waiting[u] -= 1
            if waiting[u] == 0 and u not in placed:
                heapq.heappush(ready, key[u])
    return done
