"""`orc compile --target logical|timed|realtime` (docs/timing.md "Three targets"): each target's
files are the goldens' (generated/<spec>/ and its timed/, realtime/ folders), `--timed` is
`--target timed`, and `orc run --realtime` builds exactly what `orc compile --target realtime`
writes. No C++ build here (the real-time and timed tests build these files)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from sim_runs import OTHER_TARGETS, ROOT, files, golden_tree

SPEC = "specs/shoulder_2.rt"


def orc(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "orc", *args], cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=300)


def written(out: Path) -> dict[str, str]:
    """The files `orc compile` wrote (its manifest aside)."""
    return {p.relative_to(out).as_posix(): p.read_text() for p in out.rglob("*")
            if p.is_file() and not p.name.startswith(".")}


@pytest.mark.parametrize("target", ["logical", *OTHER_TARGETS])
def test_compile_writes_each_targets_golden(target: str, tmp_path: Path) -> None:
    r = orc("compile", SPEC, "--target", target, "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    got = written(tmp_path / "out")
    gold = golden_tree("shoulder_2")  # the logical files, and each other target's differing ones
    own = {name.split("/", 1)[1]: text for name, text in gold.items() if name.startswith(f"{target}/")}
    assert own or target == "logical"
    for name, text in gold.items():
        if "/" in name and name.split("/", 1)[0] in OTHER_TARGETS:
            continue
        assert got[name] == own.get(name, text), name
    assert all(got[name] == text for name, text in own.items())
    assert set(got) == set(files("shoulder_2"))  # the runtime and robot header too, as for every target


def test_timed_is_target_timed_and_both_disagreeing_is_an_error(tmp_path: Path) -> None:
    a, b = orc("compile", SPEC, "--timed", "-o", str(tmp_path / "a")), orc("compile", SPEC, "--target", "timed",
                                                                              "-o", str(tmp_path / "b"))
    assert a.returncode == b.returncode == 0, a.stderr + b.stderr
    assert written(tmp_path / "a") == written(tmp_path / "b")
    assert "orc::TimedScheduler" in written(tmp_path / "a")["task.cpp"]
    r = orc("compile", SPEC, "--timed", "--target", "realtime", "-o", str(tmp_path / "c"))
    assert r.returncode == 1 and "orc: error: --timed is --target timed" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "c").exists()


def test_run_realtime_builds_what_compile_writes(tmp_path: Path) -> None:
    from orc.cli.run_realtime import realtime_files
    from orc.pipeline import compile_file

    r = orc("compile", SPEC, "--target", "realtime", "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    cwd = os.getcwd()
    os.chdir(ROOT)  # the banners name the spec relative to the repository
    try:
        run_files = realtime_files(compile_file(SPEC))
    finally:
        os.chdir(cwd)
    assert run_files == written(tmp_path / "out")
    assert "orc::rt::InstantSorter" in run_files["task.cpp"] and "-pthread" in run_files["Makefile"]
