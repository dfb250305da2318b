"""`orc compile` / `orc run`: outputs, the build cache, user errors, atomic results, and the
generated code's hygiene (no allocation in the loop; clean under ASan/UBSan)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from sanitizers import ASAN_UBSAN_CXXFLAGS, ASAN_UBSAN_LDFLAGS, sanitized
from sim_runs import ROOT, files

from orc.sim.build import build
from orc.sim.simulate import RunError, simulate
from orc.sim.toolchain import toolchain

PY = sys.executable


def orc(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([PY, "-m", "orc", *args], cwd=cwd, capture_output=True, text=True,
                          env={**os.environ, "ORC_CACHE_DIR": str(ROOT / "build" / "cache")})


def test_run_twice_reuses_the_binary_and_writes_results(tmp_path: Path) -> None:
    out = tmp_path / "run"
    first = orc("run", "specs/shoulder_1.rt", "-o", str(out))
    assert first.returncode == 0, first.stderr
    second = orc("run", "specs/shoulder_1.rt", "-o", str(out))
    assert second.returncode == 0 and "reusing" in second.stderr
    assert "singular region detected" in second.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["end_reason"] == "good_end" and (out / "trace.csv").stat().st_size > 10000


def test_compile_writes_the_golden_tree_and_only_changed_files(tmp_path: Path) -> None:
    out = tmp_path / "gen"
    r = orc("compile", "specs/shoulder_2.rt", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert (out / "task.cpp").read_text() == (ROOT / "generated/shoulder_2/task.cpp").read_text()
    again = orc("compile", "specs/shoulder_2.rt", "-o", str(out))
    assert "(0 changed)" in again.stdout


def test_bad_set_is_a_diagnostic_and_keeps_previous_results(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text("previous")
    r = orc("run", "specs/shoulder_2.rt", "--set", "SING.det_z=0", "-o", str(out))
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "--set[1]:1:1: error:" in r.stderr
    assert (out / "summary.json").read_text() == "previous"
    r = orc("run", "specs/missing.rt")
    assert r.returncode == 1 and "Traceback" not in r.stderr and "error" in r.stderr


def test_failed_run_leaves_previous_results(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / "trace.csv").write_text("old")
    with pytest.raises(RunError):
        simulate(Path("/bin/false"), out, quiet=True)
    assert (out / "trace.csv").read_text() == "old"
    assert sorted(p.name for p in out.iterdir()) == ["trace.csv"]


def test_failed_build_is_reported_without_traceback(tmp_path: Path) -> None:
    env = {**os.environ, "CXXFLAGS": "-O0 -DORC_BREAK_BUILD -include nonexistent_header.h",
           "ORC_CACHE_DIR": str(tmp_path / "cache")}
    r = subprocess.run([PY, "-m", "orc", "run", "specs/shoulder_1.rt", "-o", str(tmp_path / "r")],
                       cwd=ROOT, capture_output=True, text=True, env=env)
    assert r.returncode == 3 and "did not build" in r.stderr and "Traceback" not in r.stderr  # EXIT_BUILD
    assert not (tmp_path / "r" / "summary.json").exists()


def test_no_heap_allocation_in_the_control_loop(tmp_path: Path) -> None:
    binary, _ = build(files("shoulder_2"), toolchain("-DORC_COUNT_ALLOC"))
    s = simulate(binary, tmp_path, quiet=True)
    assert s["allocations_in_loop"] == 0


@sanitized("address,undefined", "wrist 3 without the singularity treatment (the simulator at -O1)",
           "the run (the wrist through its singular configuration, untreated) ends with an end reason, "
           "no report (any report aborts it)")
def test_clean_under_address_and_undefined_sanitizers(tmp_path: Path) -> None:
    tc = toolchain(ASAN_UBSAN_CXXFLAGS, ASAN_UBSAN_LDFLAGS)
    tc = type(tc)(tc.cxx, tc.cxxflags.replace("-O2", "-O1"), tc.ldflags, tc.eigen)
    binary, _ = build(files("wrist_3", "_untreated"), tc)
    s = simulate(binary, tmp_path, quiet=True)
    assert s["end_reason"]
