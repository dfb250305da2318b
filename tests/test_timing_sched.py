"""The timed scheduler (templates/runtime/orc/timed.hpp) through tests/timing_driver.cpp, built
once: a hand-computed timeline (three tasks, two processors, preemption, a miss), and random
task sets against the response-time analysis: with constant (worst-case) durations released
together, a set the analysis finds schedulable never misses in 60 s and its simulated worst
response times are the analysis' exactly; the first unschedulable task of a processor misses its
first deadline."""
from __future__ import annotations

import csv
import random
import shlex
import subprocess
from pathlib import Path

import pytest

from orc.check.schedulability import response_times
from orc.check.taskset import RtTask
from orc.sim.toolchain import toolchain

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def driver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("timing_driver")
    tc = toolchain()
    exe = out / "timing_driver"
    cmd = [tc.cxx, "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", f"-I{ROOT / 'templates' / 'runtime'}",
           "-isystem", tc.eigen, str(ROOT / "tests" / "timing_driver.cpp"), "-o", str(exe), *shlex.split(tc.ldflags)]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    return exe


def simulate(driver: Path, tmp: Path, tasks: list[RtTask], horizon_us: int, tick_us: int = 1000,
             links: tuple[tuple[int, int, int], ...] = ()) -> tuple[list[dict[str, str]], list[tuple[str, int]]]:
    procs = sorted({t.processor for t in tasks})
    args = [str(driver), str(tmp / "timeline.csv"), str(horizon_us), str(tick_us)]
    for t in tasks:
        args += [t.name, str(t.period), str(t.offset), str(t.bcet), str(t.wcet), str(procs.index(t.processor)), str(t.rank)]
    for w, r, kind in links:
        args += ["link", str(w), str(r), str(kind)]
    out = subprocess.run(args, capture_output=True, text=True, timeout=60, check=True).stdout.split("\n")
    assert out[-2].startswith("done")
    misses = [(w[1], int(w[2])) for w in (line.split() for line in out) if w and w[0] == "miss"]
    with open(tmp / "timeline.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["module"] != "unused"]
    return rows, misses


def ms(x: str) -> float:
    return round(float(x) * 1e3, 6)


def test_hand_computed_timeline(driver: Path, tmp_path: Path) -> None:
    # cpu0: A (T 4, C 2) above B (T 6, C 3), U = 1 but B's first job ends at 7 > 6: A 0-2,
    # B 2-4, A 4-6 preempts B, B 6-7: B's release at 6 is a miss (skipped); B again at 12:
    # A 12-14, B 14-16, A 16-18, B 18-19: a miss at 18. cpu1: C (T 5, C 2, offset 1) alone.
    tasks = [RtTask("A", 4000, 2000, 2000, "cpu0", 0), RtTask("B", 6000, 3000, 3000, "cpu0", 1),
             RtTask("C", 5000, 2000, 2000, "cpu1", 0, offset=1000)]
    rows, misses = simulate(driver, tmp_path, tasks, 20000)
    assert misses == [("B", 6000), ("B", 18000)]
    got = {(r["module"], int(r["job"])): (ms(r["release"]), ms(r["start"]), ms(r["completion"]),
                                          int(r["preemptions"]), int(r["missed"]), int(r["processor"]))
           for r in rows}
    assert got[("A", 0)] == (0, 0, 2, 0, 0, 0)
    assert got[("B", 0)] == (0, 2, 7, 1, 1, 0)
    assert got[("A", 1)] == (4, 4, 6, 0, 0, 0)
    assert got[("A", 2)] == (8, 8, 10, 0, 0, 0)
    assert got[("B", 1)] == (12, 14, 19, 1, 1, 0)
    assert [got[("C", k)][:3] for k in range(4)] == [(1, 1, 3), (6, 6, 8), (11, 11, 13), (16, 16, 18)]
    assert all(v[5] == 1 for (m, _), v in got.items() if m == "C")


def test_preemption_chain(driver: Path, tmp_path: Path) -> None:
    # A (10, 3), B (15, 4), C (30, 5) under RM: C runs 7-10, is preempted by A 10-13, ends at 15
    # (Joseph & Pandya: R_C = 5 + 2*3 + 1*4 = 15)
    tasks = [RtTask("A", 10000, 3000, 3000, "cpu0", 0), RtTask("B", 15000, 4000, 4000, "cpu0", 1),
             RtTask("C", 30000, 5000, 5000, "cpu0", 2)]
    rows, misses = simulate(driver, tmp_path, tasks, 30000)
    c0 = next(r for r in rows if r["module"] == "C")
    assert (ms(c0["start"]), ms(c0["completion"]), int(c0["preemptions"])) == (7, 15, 1) and not misses


def random_set(rng: random.Random) -> list[RtTask]:
    procs = ["cpu0", "cpu1"][: rng.randint(1, 2)]
    periods = [2, 3, 4, 5, 6, 8, 10, 12, 15, 20]
    tasks = []
    for i in range(rng.randint(3, 6)):
        period = rng.choice(periods) * 1000
        tasks.append((f"M{i}", period, rng.randint(1, period // 1500 + 1) * 500, rng.choice(procs)))
    ranked = []
    for name, period, wcet, proc in tasks:  # rate-monotonic, declaration order on ties
        rank = sum(1 for n, p, _, q in tasks if q == proc and (p, n) < (period, name))
        ranked.append(RtTask(name, period, wcet, wcet, proc, rank))
    return ranked


def test_analysis_agrees_with_the_simulation(driver: Path, tmp_path: Path) -> None:
    rng = random.Random(11)
    seen = {True: 0, False: 0}
    for _ in range(30):
        tasks = random_set(rng)
        resp = {r.task.name: r.response for r in response_times(tasks)}
        rows, misses = simulate(driver, tmp_path, tasks, 60_000_000)
        missed = {m for m, _ in misses}
        for t in tasks:
            above = [o for o in tasks if o.processor == t.processor and o.rank < t.rank]
            if resp[t.name] is None and all(resp[o.name] is not None for o in above):
                # the first unschedulable task of its processor: released together with every
                # task above it at 0, its first job is the worst case and misses
                assert (t.name, t.period) in misses, (tasks, misses)
            elif resp[t.name] is None:  # below an overloaded task, whose skipped releases help it
                assert any(m in missed for m in [o.name for o in above] + [t.name])
            else:
                assert t.name not in missed, (tasks, misses)
                worst = max(round(float(r["response"]) * 1e6) for r in rows if r["module"] == t.name)
                assert worst == resp[t.name], (t, tasks)
        seen[all(v is not None for v in resp.values())] += 1
    assert seen[True] >= 5 and seen[False] >= 5, seen


def test_gantt_segments_and_files(driver: Path, tmp_path: Path) -> None:
    from orc.plot.gantt import draw_timeline, hyperperiod, misses, read_timeline

    tasks = [RtTask("A", 4000, 2000, 2000, "cpu0", 0), RtTask("B", 6000, 3000, 3000, "cpu0", 1),
             RtTask("C", 5000, 2000, 2000, "cpu1", 0, offset=1000)]
    simulate(driver, tmp_path, tasks, 20000)
    run = tmp_path / "run"
    run.mkdir()
    with open(tmp_path / "timeline.csv") as f:  # the driver's unused slots dropped
        (run / "trace_timeline.csv").write_text("".join(line for line in f if not line.startswith("unused")))
    jobs = read_timeline(run / "trace_timeline.csv")
    b0 = next(j for j in jobs if j.module == "B")
    # B runs 2-4 ms, A preempts it 4-6 ms, B ends 6-7 ms (the hand timeline above)
    assert [(round(a * 1e3, 6), round(b * 1e3, 6)) for a, b in b0.segments(jobs)] == [(2, 4), (6, 7)]
    assert hyperperiod(jobs) == pytest.approx(0.060)  # lcm(4, 6, 5) ms
    assert [(round(t * 1e3, 6), m) for t, m in misses(jobs)] == [(6, "B"), (18, "B")]
    paths = draw_timeline(run, tmp_path / "png")
    assert [p.name for p in paths] == ["timeline.png", "timeline_miss.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in paths)


def test_duration_range_is_seeded_and_bounded(driver: Path, tmp_path: Path) -> None:
    # alone on its processor a job runs from release to completion: its drawn duration
    tasks = [RtTask("R", 5000, 3000, 1000, "cpu0", 0)]  # wcet 3 ms, bcet 1 ms
    rows, misses = simulate(driver, tmp_path, tasks, 1_000_000)
    drawn = [round((float(r["completion"]) - float(r["start"])) * 1e6) for r in rows]
    assert not misses and len(drawn) == 200  # released at 0, 5, ..., 995 ms (the one at 1 s runs on)
    assert min(drawn) >= 1000 and max(drawn) <= 3000 and len(set(drawn)) > 100
    again, _ = simulate(driver, tmp_path, tasks, 1_000_000)
    assert [r["completion"] for r in again] == [r["completion"] for r in rows]  # same seed, same draws


def jobs_of(rows: list[dict[str, str]], module: str) -> list[tuple[float, float, float]]:
    return [(ms(r["release"]), ms(r["start"]), ms(r["completion"])) for r in rows if r["module"] == module]


def test_async_sync_reader_waits_for_a_fresh_value(driver: Path, tmp_path: Path) -> None:
    # W (5 ms, 2 ms) below R (10 ms, 1 ms), W -> R async/sync: R's first job waits for W's first
    # value (W 0-2, R 2-3); at 10 ms W has published again (at 7 ms): R runs first, 10-11,
    # then W 11-13
    tasks = [RtTask("W", 5000, 2000, 2000, "cpu0", 1), RtTask("R", 10000, 1000, 1000, "cpu0", 0)]
    rows, misses = simulate(driver, tmp_path, tasks, 14000, links=((0, 1, 1),))
    assert jobs_of(rows, "W") == [(0, 0, 2), (5, 5, 7), (10, 11, 13)]
    assert jobs_of(rows, "R") == [(0, 2, 3), (10, 10, 11)] and not misses


def test_rendezvous_holds_the_writer(driver: Path, tmp_path: Path) -> None:
    # W (5 ms, 1 ms) above R (10 ms, 1 ms), sync/sync: W 0-1, R 1-2; W 5-6; at 10 ms W's value of
    # 5 ms is not taken yet: R 10-11 first, then W 11-12; W's job of 15 ms waits for R (20-21),
    # so its release at 20 ms is a miss; it runs 21-22
    tasks = [RtTask("W", 5000, 1000, 1000, "cpu0", 0), RtTask("R", 10000, 1000, 1000, "cpu0", 1)]
    rows, misses = simulate(driver, tmp_path, tasks, 24000, links=((0, 1, 2),))
    assert jobs_of(rows, "R") == [(0, 1, 2), (10, 10, 11), (20, 20, 21)]
    assert jobs_of(rows, "W") == [(0, 0, 1), (5, 5, 6), (10, 11, 12), (15, 21, 22)]
    assert misses == [("W", 20000)]
