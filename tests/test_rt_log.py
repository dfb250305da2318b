"""The real-time target's runtime library (templates/runtime/orc/rt_log.hpp, rt_threads.hpp)
through tests/rt_log_driver.cpp: the event log, the automaton's by-instant drain, the trace's
events column and the threads' part of summary.json, each against a model written here from
the rules the headers state. Built with the project's flags (-Wall -Wextra -Werror
-ffp-contract=off) and under AddressSanitizer and UBSan."""
from __future__ import annotations

import csv
import json
import random
import shlex
import subprocess
from pathlib import Path

import pytest
from sanitizers import ASAN_UBSAN_ARGS, sanitized

from orc.sim.toolchain import toolchain

ROOT = Path(__file__).resolve().parents[1]
THREADS = 4  # the driver's: threads 0..2 are modules, 3 the plant
PENDING = 4  # the driver's InstantSorter<4>
EVENTS_TEXT = 512  # EventColumn's buffer, with its terminating NUL


def _build(out: Path, flags: list[str]) -> Path:
    tc = toolchain()
    cmd = [tc.cxx, "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", *flags,
           f"-I{ROOT / 'templates' / 'runtime'}", "-isystem", tc.eigen, str(ROOT / "tests" / "rt_log_driver.cpp"),
           "-o", str(out), "-pthread", *shlex.split(tc.ldflags)]
    built = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def driver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _build(tmp_path_factory.mktemp("rt_log") / "driver", [])


def _run(driver: Path, script: str, cut: str | None = "") -> list[str]:
    """The driver's answers; cut: what it must print on stderr (a trace's cut), None: anything
    but a sanitizer's report."""
    got = subprocess.run([str(driver)], input=script, capture_output=True, text=True, timeout=120,
                         env={"ASAN_OPTIONS": "detect_leaks=0"})
    assert got.returncode == 0, got.stderr[-2000:]
    if cut is None:  # any lines but a sanitizer's report
        assert "Sanitizer" not in got.stderr and "runtime error" not in got.stderr, got.stderr[-2000:]
    else:
        assert got.stderr == cut, got.stderr[-2000:]
    return got.stdout.splitlines()


def _log_case(rng: random.Random) -> tuple[int, list[tuple[int, str]]]:
    entries = [(rng.randrange(0, 6) * 1000, f"e{k}") for k in range(rng.randrange(0, 40))]
    return rng.randrange(0, 45), entries


def test_event_log_keeps_its_capacity_and_sorts_by_instant_stably(driver: Path) -> None:
    rng = random.Random(3)
    for _ in range(20):
        cap, entries = _log_case(rng)
        script = f"log {cap}\n" + "".join(f"add {t} {n}\n" for t, n in entries) + "sort\n"
        kept = sorted(entries[:cap], key=lambda e: e[0])  # Python's sort is stable
        expected = [f"entry {t} {n}" for t, n in kept] + [f"overflow {max(0, len(entries) - cap)}"]
        assert _run(driver, script)[:-1] == expected


def _drain_model(queues: list[list[tuple[int, int]]]) -> tuple[list[str], int]:
    """What InstantSorter<PENDING>::drain must print until it takes nothing: per drain, the
    plant's queue first then the modules' in order, at most PENDING messages, each queue in its
    order; sorted by instant, stable; one reaction per instant; an instant before the last one
    reacted at counts as out of order."""
    heads, lines, reacted, out_of_order = [0] * THREADS, [], -1, 0
    while True:
        taken: list[tuple[int, int, int]] = []
        for th in [THREADS - 1, *range(THREADS - 1)]:
            while len(taken) < PENDING and heads[th] < len(queues[th]):
                t, mask = queues[th][heads[th]]
                heads[th] += 1
                taken.append((th, t, mask))
        taken.sort(key=lambda m: m[1])
        for k, (th, t, mask) in enumerate(taken):
            if k == 0 or taken[k - 1][1] != t:
                out_of_order += t < reacted
                reacted = t
            lines.append(f"deliver {th} {mask} {t}")
            if k + 1 == len(taken) or taken[k + 1][1] != t:
                lines.append(f"react {t}")
        lines.append(f"taken {int(bool(taken))}")
        if not taken:
            return lines, out_of_order


def test_drain_reacts_once_per_instant_in_time_order_the_plant_first(driver: Path) -> None:
    rng = random.Random(5)
    for _ in range(30):
        queues: list[list[tuple[int, int]]] = [[] for _ in range(THREADS)]
        for th in range(THREADS):
            t = 0
            for _ in range(rng.randrange(0, 6)):
                t += rng.choice((0, 1000, 2000))  # a queue is in order: its thread's instants
                queues[th].append((t, rng.randrange(1, 1 << 20)))
        script = "".join(f"msg {th} {t} {m}\n" for th in range(THREADS) for t, m in queues[th])
        n = sum(map(len, queues))
        script += "drain\n" * (n + 1)
        lines, out_of_order = _drain_model(queues)
        got = _run(driver, script)
        assert got[-1] == f"out_of_order {out_of_order}"
        # the model stops at its first empty drain: the driver's further drains take nothing too
        assert got[:len(lines)] == lines and set(got[len(lines):-1]) <= {"taken 0"}
        assert sum(x.startswith("deliver") for x in got) == n  # every message delivered once


def _events_column(rows: list[int], log: list[tuple[int, str]]) -> list[str]:
    """Each row lists the (sorted) log's events of its own instant; the last row every event
    after the row before it; a name that does not fit the buffer is left out whole."""
    out = []
    for k, t in enumerate(rows):
        last = k == len(rows) - 1
        names = [n for te, n in log if (te > rows[k - 1] if k else True)] if last else [n for te, n in log if te == t]
        text = ""
        for n in names:
            piece = (" " if text else "") + n
            if len(text) + len(piece) < EVENTS_TEXT:
                text += piece
        out.append(text)
    return out


def test_trace_lists_each_rows_events_and_the_rest_on_the_last_row(driver: Path, tmp_path: Path) -> None:
    rng = random.Random(11)
    for case in range(12):
        # instants below 50 ms: the columns t and 2 t print as integers (1e+05 is shorter than 100000)
        rows = [5000 * k for k in range(rng.randrange(1, 8))]
        log = [(rng.randrange(0, 40) * 1000, f"ev{k}") for k in range(rng.randrange(0, 30))]
        if case == 0:  # one instant with more names than the 512-byte text holds
            log = [(rows[0], f"event_{k:03d}_" + "x" * 20) for k in range(40)]
        log.sort(key=lambda e: e[0])
        path = tmp_path / f"t{case}.csv"
        script = f"log {len(log)}\n" + "".join(f"add {t} {n}\n" for t, n in log)
        script += "sort\n" + "".join(f"row {t} s{t}\n" for t in rows) + f"trace {path} -1\n"
        assert f"rows {len(rows)} ok 1" in _run(driver, script)
        table = list(csv.reader(path.open()))
        assert table[0] == ["t", "twice", "state", "events"]
        assert [r[:3] for r in table[1:]] == [[str(t), str(2 * t), f"s{t}"] for t in rows]
        assert [r[3] for r in table[1:]] == _events_column(rows, log)
    assert 0 < len(_events_column([0], [(0, f"event_{k:03d}_" + "x" * 20) for k in range(40)])[0]) < EVENTS_TEXT


def test_trace_stops_after_the_row_that_crosses_max_bytes(driver: Path, tmp_path: Path) -> None:
    rows = [1000 * k for k in range(50)]  # 2 t below 100000: printed as integers
    lines = ["t,twice,state,events\n"] + [f"{t},{2 * t},s,\n" for t in rows]
    sizes = [sum(len(x) for x in lines[:k + 1]) for k in range(len(lines))]  # bytes after line k
    for cap in (0, 100, 400, sizes[-2], sizes[-1]):
        crossing = next((k for k in range(1, len(lines)) if sizes[k] > cap), len(lines) - 1)  # its line
        kept = crossing if crossing < len(rows) else len(rows)
        path = tmp_path / f"cap{cap}.csv"
        script = "log 1\n" + "".join(f"row {t} s\n" for t in rows) + f"trace {path} {cap}\n"
        cut = f"orc: the trace reached --max-trace-bytes {cap}: {kept} of {len(rows)} rows written\n"
        assert f"rows {kept} ok 1" in _run(driver, script, cut if kept < len(rows) else "")
        assert path.read_text() == "".join(lines[:kept + 1])


SUMMARY_KEYS = ["scheduling", "release_jitter_us", "deadline_misses", "skipped_releases", "releases", "processors",
                "waited_releases", "events_emitted", "events_received", "events_lost", "instants_out_of_order",
                "trace_rows", "warnings"]  # the real-time summary's order, as its template wrote it


def test_thread_facts_in_summary(driver: Path, tmp_path: Path) -> None:
    """The driver's fixed counts (rt_log_driver.cpp `summary`): module A's lateness 10, 20, 30 us,
    B's 11, 21, 31, the plant's 4; B sends 10 messages into a queue of 8."""
    path = tmp_path / "s.json"
    assert "closed 1" in _run(driver, f"summary {path}\n")
    s = json.loads(path.read_text())
    assert list(s) == SUMMARY_KEYS
    assert s["scheduling"] == "default (SCHED_FIFO not permitted)"
    # nearest rank: the 0.5-quantile of 3 samples is the 2nd, the 0.99- and 1-quantiles the 3rd
    assert s["release_jitter_us"] == {"A": [20, 30, 30], "B": [21, 31, 31], "P": [4, 4, 4]}
    assert s["deadline_misses"] == {"A": 0, "B": 1, "P": 0} and s["skipped_releases"] == {"A": 0, "B": 2, "P": 0}
    assert s["releases"] == {"A": 3, "B": 4, "P": 9}
    assert s["processors"] == {"A": {"declared": "cpu1", "cpu": -1, "off_cpu_jobs": 0},
                               "B": {"declared": "cpu0", "cpu": 0, "off_cpu_jobs": 3}}
    assert s["waited_releases"] == {"A": 5, "B": 6}
    assert s["events_emitted"] == {"A": 2, "B": 10, "P": 1}  # popcount of A's 0b101
    assert s["events_received"] == {"A": 2, "B": 8, "P": 1}
    assert s["events_lost"] == 4 + (10 - 8)  # the log's overflow and B's full queue
    assert (s["instants_out_of_order"], s["trace_rows"], s["warnings"]) == (6, 11, 7 + 8)


def test_automaton_loop_drains_until_the_modules_end_and_the_queues_are_empty(driver: Path) -> None:
    """run_automaton: every release instant of its span is run or skipped (on a loaded machine
    some are skipped), one drain per release run, then drains until one takes nothing after the
    modules' end: the backlog left then is taken whole."""
    tick, offset, span, backlog = 1000, 500, 20_000, 3
    line = _run(driver, f"automaton {tick} {offset} {span} {backlog}\n")[0].split()
    got = {line[k]: int(line[k + 1]) for k in range(1, len(line), 2)}
    instants = -(-(span + 1 - offset) // tick)  # releases before t0 + span + 1
    assert got["releases"] + got["skipped"] == instants == 20
    assert got["left"] == 0
    assert got["drains"] >= got["releases"] + backlog + 1  # the periodic ones, the backlog's, the empty last


@sanitized("address,undefined", "tests/rt_log_driver.cpp: the real-time target's event log, by-instant drain, "
           "trace writer and thread summary (-O1)",
           "no memory error or undefined behaviour over random logs, queues and traces")
def test_rt_log_under_sanitizers(tmp_path: Path) -> None:
    driver = _build(tmp_path / "driver_asan", ASAN_UBSAN_ARGS)
    rng = random.Random(13)
    script = ""
    for _ in range(10):
        cap, entries = _log_case(rng)
        script += f"log {cap}\n" + "".join(f"add {t} {n}\n" for t, n in entries) + "sort\n"
    script += "".join(f"msg {rng.randrange(THREADS)} {1000 * k} {rng.randrange(1, 9)}\n" for k in range(40))
    script += "drain\n" * 12
    script += "".join(f"row {1000 * k} s\n" for k in range(30))
    script += "".join(f"add {rng.randrange(0, 40) * 1000} " + "y" * 60 + "\n" for _ in range(20))
    script += f"trace {tmp_path / 't.csv'} 300\nsummary {tmp_path / 's.json'}\n"
    rows_kept = 300 // len("1000,2000,s,\n")  # every row has at least that many bytes
    lines = _run(driver, script, None)
    assert lines[-1].startswith("out_of_order") and "closed 1" in lines
    assert 0 < int(next(x for x in lines if x.startswith("rows")).split()[1]) <= rows_kept + 1
