"""The data-flow order of the modules (orc/check/order.py `execution_order`): the same order as the
definition (docs/simulation.md, "Scheduler": topological over the connections, ties by
priority then declaration order, a cycle broken at the first module left in declaration
order), and in about linear time (2000 modules took 47 s when it grew like n^3)."""
from __future__ import annotations

import random
import time
from types import SimpleNamespace

from orc.check.order import execution_order


def _task(n: int, edges: list[tuple[int, int]], prio: list[int]) -> SimpleNamespace:
    mods = [SimpleNamespace(name=f"M{i}", timing=SimpleNamespace(priority=prio[i])) for i in range(n)]
    conns = [SimpleNamespace(src_module=f"M{a}", dst_module=f"M{b}") for a, b in edges]
    return SimpleNamespace(modules=mods + [SimpleNamespace(name="PR", timing=SimpleNamespace(priority=0))],
                           connections=conns)


def _reference(task: SimpleNamespace) -> list[str]:
    """The definition, written plainly (quadratic or worse)."""
    mods = [m for m in task.modules if m.name != "PR"]
    index = {m.name: i for i, m in enumerate(mods)}
    deps = {m.name: {c.src_module for c in task.connections
                     if c.dst_module == m.name and c.src_module != m.name and c.src_module in index} for m in mods}
    done: list[str] = []
    left = list(mods)
    while left:
        ready = [m for m in left if deps[m.name] <= set(done)] or [left[0]]
        nxt = min(ready, key=lambda m: (-m.timing.priority, index[m.name]))
        done.append(nxt.name)
        left.remove(nxt)
    return done


def test_order_matches_its_definition_on_random_graphs() -> None:
    rng = random.Random(10)
    for _ in range(300):
        n = rng.randint(1, 9)
        edges = [(rng.randrange(n), rng.randrange(n)) for _ in range(rng.randint(0, 2 * n))]
        task = _task(n, edges, [rng.randint(0, 3) for _ in range(n)])
        assert [m.name for m in execution_order(task, "PR")] == _reference(task)


def test_two_thousand_modules_order_in_well_under_a_second() -> None:
    n = 2000
    task = _task(n, [(i + 1, i) for i in range(n - 1)] + [(0, n - 1)], [0] * n)  # one long cycle
    start = time.monotonic()
    assert len(execution_order(task, "PR")) == n
    assert time.monotonic() - start < 1.0
