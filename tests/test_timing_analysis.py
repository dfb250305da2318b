"""Response-time analysis and utilisation (orc/check/schedulability.py) against textbook examples
with their published numbers, and the latency of hand-computed chains."""
from __future__ import annotations

import math

import pytest

from orc.check.schedulability import (
    chain_latency,
    chains,
    liu_layland_bound,
    response_times,
    utilisation,
)
from orc.check.taskset import RtTask


def rm(*tasks: tuple[str, int, int], proc: str = "cpu0") -> list[RtTask]:
    """(name, C, T) in ms -> RtTasks in us, ranked rate-monotonic (given in that order)."""
    return [RtTask(n, T * 1000, C * 1000, C * 1000, proc, i) for i, (n, C, T) in enumerate(tasks)]


def responses(tasks: list[RtTask]) -> dict[str, int | None]:
    return {r.task.name: r.response for r in response_times(tasks)}


@pytest.mark.parametrize(("n", "published"), [(1, 1.0), (2, 0.828), (3, 0.780), (4, 0.757), (5, 0.743)])
def test_liu_layland_bound(n: int, published: float) -> None:
    # Liu & Layland (1973), Theorem 5, and the table of Buttazzo, Hard Real-Time Computing Systems
    assert liu_layland_bound(n) == pytest.approx(published, abs=5e-4)
    assert liu_layland_bound(1000) == pytest.approx(math.log(2), abs=1e-3)


def test_buttazzo_response_time_example() -> None:
    # Buttazzo, HRTCS, response time analysis example: (C, T) = (1, 4), (2, 6), (3, 10);
    # R3 iterates 3, 6, 7, 9, 10, 10: R = 1, 3, 10 ms, all schedulable
    assert responses(rm(("t1", 1, 4), ("t2", 2, 6), ("t3", 3, 10))) == {"t1": 1000, "t2": 3000, "t3": 10000}


def test_burns_wellings_example() -> None:
    # Burns & Wellings, Real-Time Systems and Programming Languages: a (T 7, C 3), b (12, 3),
    # c (20, 5): R = 3, 6, 20; U = 0.929, above the 3-task bound 0.780 but schedulable
    ts = rm(("a", 3, 7), ("b", 3, 12), ("c", 5, 20))
    assert responses(ts) == {"a": 3000, "b": 6000, "c": 20000}
    assert utilisation(ts)["cpu0"] == pytest.approx(3 / 7 + 3 / 12 + 5 / 20)


def test_rm_fails_where_edf_succeeds() -> None:
    # Buttazzo's RM/EDF example: (2, 5), (4, 7), U = 0.971; under RM t2 misses at t = 7
    r = {x.task.name: x for x in response_times(rm(("t1", 2, 5), ("t2", 4, 7)))}
    assert r["t1"].response == 2000
    assert r["t2"].response is None and r["t2"].bound == 8000  # 4, 6, 8 > 7


def test_harmonic_full_utilisation_is_schedulable() -> None:
    assert responses(rm(("a", 1, 2), ("b", 2, 4))) == {"a": 1000, "b": 4000}  # U = 1


def test_processors_are_separate() -> None:
    ts = rm(("a", 2, 5), proc="cpu0") + [RtTask("b", 7000, 4000, 4000, "cpu1", 0)]
    assert responses(ts) == {"a": 2000, "b": 4000}


def test_chain_latency_hand_computed() -> None:
    # S (10 ms, 1 ms, rank 0) -> F (10 ms, 2 ms, rank 1) on one processor: F reads S's value of
    # the same release, so R_S + R_F = 1 + 3 ms; then G on another processor (20 ms, 5 ms) may
    # just have started: T_G + R_G = 25 ms; plus one plant step (1 ms): 30 ms in all
    s, f = RtTask("S", 10000, 1000, 1000, "cpu0", 0), RtTask("F", 10000, 2000, 2000, "cpu0", 1)
    g = RtTask("G", 20000, 5000, 5000, "cpu1", 0)
    resp = responses([s, f, g])
    assert resp == {"S": 1000, "F": 3000, "G": 5000}
    assert chain_latency([s, f, g], resp, 1000) == 1000 + 3000 + 25000 + 1000
    # the reverse priority: F must wait up to its period for S's value
    f2 = RtTask("F", 10000, 2000, 2000, "cpu0", 0)
    s2 = RtTask("S", 10000, 1000, 1000, "cpu0", 1)
    resp2 = responses([s2, f2])
    assert resp2 == {"S": 3000, "F": 2000}
    assert chain_latency([s2, f2], resp2, 1000) == 3000 + 10000 + 2000 + 1000


def test_chains_are_every_simple_path() -> None:
    edges = {"A": ["B", "C"], "B": ["D"], "C": ["D", "A"], "D": []}
    assert chains(edges, ["A"], {"D"}) == [("A", "B", "D"), ("A", "C", "D")]


def test_chains_are_bounded_on_a_dense_graph() -> None:
    from orc.check.schedulability import MAX_CHAINS

    names = [f"M{i}" for i in range(24)]  # every edge forward: 2^22 paths from M0 to M23
    edges = {a: names[i + 1:] for i, a in enumerate(names)}
    assert len(chains(edges, ["M0"], {"M23"})) == MAX_CHAINS
    # no way to the sink: the search stops after MAX_STEPS extensions all the same
    assert chains(edges, ["M0"], {"nowhere"}) == []


def _waiting(waits: dict[str, list[str]], *tasks: tuple[str, int, int]) -> dict[str, int | None]:
    return {r.task.name: r.response for r in response_times(rm(*tasks), waits)}


def test_a_synchronised_reader_waits_for_its_writer() -> None:
    """R (rank 0, C 1 ms) reads W (rank 1, C 3 ms) through async/sync, both every 10 ms. By
    hand: with no wait R = 1 ms, W = 3 + 1 = 4 ms; R's jitter J = R_W = 4 ms, then W's window
    w = 3 + ceil((w + 4) / 10) 1 = 4 ms (stable) and R = J + 1 = 5 ms. (The timed simulation
    gives R 4 ms: waiting, R does not preempt W; the analysis bounds it.)"""
    assert _waiting({}, ("R", 1, 10), ("W", 3, 10)) == {"R": 1000, "W": 4000}
    assert _waiting({"R": ["W"]}, ("R", 1, 10), ("W", 3, 10)) == {"R": 5000, "W": 4000}
    # a chain of two waits, every 20 ms: R = 4 + 1 = 5 ms as above; S (rank 2, C 1 ms) waits for
    # R: J = 5 ms, w = 1 + ceil((w + 4) / 20) 1 + ceil(w / 20) 3 = 5 ms, S = 10 ms
    assert _waiting({"R": ["W"], "S": ["R"]}, ("R", 1, 20), ("W", 3, 20), ("S", 1, 20)) == {
        "R": 5000, "W": 4000, "S": 10000}
    # the same with 10 ms periods: R's jitter makes it hit S's window twice: w = 7 ms, S = 12 ms > 10
    assert _waiting({"R": ["W"], "S": ["R"]}, ("R", 1, 10), ("W", 3, 10), ("S", 2, 10))["S"] is None


def test_a_reader_of_an_unschedulable_writer_or_a_wait_cycle_is_unschedulable() -> None:
    assert _waiting({"R": ["W"]}, ("R", 1, 10), ("W", 12, 10)) == {"R": None, "W": None}
    assert _waiting({"A": ["B"], "B": ["A"]}, ("A", 1, 10), ("B", 1, 10)) == {"A": None, "B": None}
