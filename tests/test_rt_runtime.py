"""The real-time target's primitives (templates/runtime/orc/rt.hpp) through tests/rt_driver.cpp:
three periodic threads (1, 2, 5 ms) released by clock_nanosleep on absolute instants, chained
by triple buffers, each sending events through its own SPSC queue to an automaton thread, and a
1 kHz plant thread reading the last one. Built once with -Wall -Wextra -Werror, under
ThreadSanitizer when the compiler can (a data race fails the run). On a loaded 2-core machine
releases are late and jobs may miss: lateness and misses are reported, never asserted; what is
asserted holds on any machine: no torn or older value is ever read, no event is lost or
reordered (counted on both sides), every release instant is either run or skipped."""
from __future__ import annotations

import shlex
import subprocess
from pathlib import Path

import pytest
from sanitizers import TSAN_ARGS, sanitized

from orc.sim.toolchain import toolchain

ROOT = Path(__file__).resolve().parents[1]
PERIODS_US = (1000, 2000, 5000)
SECONDS = 1.5
EVENT_EVERY = 3


def _build(out: Path, flags: list[str]) -> subprocess.CompletedProcess[str]:
    tc = toolchain()
    cmd = [tc.cxx, "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", *flags, f"-I{ROOT / 'templates' / 'runtime'}",
           "-isystem", tc.eigen, str(ROOT / "tests" / "rt_driver.cpp"), "-o", str(out), "-pthread",
           *shlex.split(tc.ldflags)]
    return subprocess.run(cmd, capture_output=True, text=True)


@pytest.fixture(scope="module")
@sanitized("thread", "tests/rt_driver.cpp: the real-time primitives, three periodic threads and a plant (-O1), "
           "when the compiler's TSan starts on this kernel (else the plain build)",
           "no data race (a race ends the run with exit 66), no torn or older value, no event lost or reordered")
def driver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The ThreadSanitizer build when it builds and its runtime starts on this kernel (TSan of
    older compilers aborts on some memory layouts before main), else the plain one."""
    out = tmp_path_factory.mktemp("rt_driver")
    if _build(out / "rt_tsan", TSAN_ARGS).returncode == 0:
        smoke = subprocess.run([str(out / "rt_tsan"), "0.01", "1", "1000"], capture_output=True, text=True, timeout=60)
        if smoke.returncode == 0 or "data race" in smoke.stderr:
            return out / "rt_tsan"  # a race fails the test below, with its report
    plain = _build(out / "rt_plain", [])
    assert plain.returncode == 0, plain.stderr
    return out / "rt_plain"


def _facts(driver: Path) -> tuple[dict[str, dict[str, int]], str]:
    args = [str(driver), str(SECONDS), str(EVENT_EVERY), *map(str, PERIODS_US)]
    run = subprocess.run(args, capture_output=True, text=True, timeout=60,
                         env={"TSAN_OPTIONS": "halt_on_error=1 exitcode=66"})
    assert run.returncode == 0, run.stderr  # 66: a data race
    lines = run.stdout.splitlines()
    assert lines[-1] == "done"
    facts: dict[str, dict[str, int]] = {}
    for line in lines[:-1]:
        w = line.split()
        key = w[0] if w[0] != "module" else f"module{w[1]}"
        rest = w[1:] if w[0] != "module" else w[2:]
        facts[key] = {rest[i]: int(rest[i + 1]) for i in range(0, len(rest) - 1, 2)} if len(rest) > 1 else {"": int(rest[0])}
    return facts, run.stderr


def test_ports_lose_nothing_and_tear_nothing(driver: Path) -> None:
    facts, stderr = _facts(driver)
    assert "ThreadSanitizer" not in stderr
    for i, period in enumerate(PERIODS_US):
        m = facts[f"module{i}"]
        instants = -(-round(SECONDS * 1e6) // period)  # release instants before the end
        assert m["releases"] + m["skipped"] == instants, m
        assert m["count"] == m["releases"]  # one lateness sample per release, none dropped
        assert 0 <= m["p50"] <= m["p99"] <= m["max"]
        assert m["misses"] <= m["releases"]
        # every EVENT_EVERY-th job (numbered from release instant 0) sends one event
        assert m["pushed"] + m["lost"] <= -(-instants // EVENT_EVERY)
        assert m["lost"] == 0 and m["received"] == m["pushed"] > 0 and m["disorder"] == 0, m
        assert m["torn"] == 0 and m["backwards"] == 0, m
    plant = facts["plant"]
    assert plant["releases"] > 0 and plant["torn"] == 0 and plant["backwards"] == 0
    assert facts["fifo"][""] in (0, 1)
