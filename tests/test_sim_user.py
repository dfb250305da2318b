"""User modules in the simulator (docs/simulation.md, "User modules"): the body file is copied
into the generated tree and included in the module's struct; a user observer's flags raise its
events. specs/examples/tracking_guard.rt is shoulder 2 plus a user observer on ||TF.e||."""
from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from sim_runs import ROOT, run

SPEC, TASK = "specs/examples/tracking_guard.rt", "TrackingGuard"
LOW = 0.05  # reached during shoulder 2 (max ||e|| about 0.2); the default 1.0 is not


def _files(sets: tuple[str, ...]) -> dict[str, str]:
    from orc.pipeline import compile_file

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        return compile_file(SPEC, sets, TASK).files
    finally:
        os.chdir(cwd)


def _run(tmp: Path, sets: tuple[str, ...] = ()) -> tuple[list[dict[str, str]], dict]:
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    binary, _ = build(_files(sets))
    simulate(binary, tmp, quiet=True)
    return _rows(tmp), json.loads((tmp / "summary.json").read_text())


def _rows(d: Path) -> list[dict[str, str]]:
    with open(d / "trace.csv", newline="") as f:
        return list(csv.DictReader(f))


def _same(a: dict[str, str], b: dict[str, str]) -> bool:
    for k in a:
        try:
            if abs(float(a[k]) - float(b[k])) > 1e-12:
                return False
        except ValueError:
            if a[k] != b[k]:
                return False
    return True


def test_body_is_copied_and_included_in_the_struct() -> None:
    f = _files(())
    assert f["user/tracking_guard.hpp"] == (ROOT / "specs/examples/tracking_guard.hpp").read_text()
    mt = f["mt_GUARD.hpp"]
    assert "struct MT_GUARD {" in mt and '#include "user/tracking_guard.hpp"' in mt
    assert "orc::Vec6 in_e{};" in mt and "double p_threshold{};" in mt and "bool ev_track_err = false;" in mt
    assert "\nGUARD.threshold 1 1.0\n" in f["params.txt"]  # a run-time value, not in the code
    assert "if (S.m_GUARD.ev_track_err) {" in f["task.cpp"]


def test_high_threshold_is_plain_shoulder_2(tmp_path: Path) -> None:
    rows, s = _run(tmp_path)
    plain = _rows(run("shoulder_2"))
    assert s["end_reason"] == "good_end"
    assert list(rows[0]) == list(plain[0]) and len(rows) == len(plain)
    bad = [r["t"] for r, p in zip(rows, plain) if not _same(r, p)]
    assert not bad, f"rows differ from shoulder 2 at t = {bad[:5]}"


def test_low_threshold_stops_at_the_first_instant_above_it(tmp_path: Path) -> None:
    rows, s = _run(tmp_path, (f"GUARD.threshold={LOW}",))
    assert s["end_reason"] == "T3:track_err"
    start = next(i for i, r in enumerate(rows) if "Activate" in r["events"].split())
    first = next(r for r in rows[start:] if float(r["e_norm"]) > LOW)  # from the logged column
    raised = next(r for r in rows if "T3_track_err" in r["events"].split())
    assert "track_err" in raised["events"].split()
    assert 0.0 <= float(raised["t"]) - float(first["t"]) <= 0.010 + 1e-9
    plain = _rows(run("shoulder_2"))  # identical to shoulder 2 up to that instant
    upto = [r for r in rows if float(r["t"]) < float(raised["t"])]
    assert upto and all(_same(r, p) for r, p in zip(upto, plain))


@pytest.mark.parametrize("body", ["missing", "directory"])
def test_unreadable_body_is_a_clean_error(tmp_path: Path, body: str) -> None:
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    h = tmp_path / "specs/examples/tracking_guard.hpp"
    h.unlink()
    if body == "directory":
        h.mkdir()
    r = subprocess.run([sys.executable, "-m", "orc", "compile", SPEC, "--task", TASK, "-o", str(tmp_path / "g")],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
    assert ("specs/examples/tracking_guard.rt:10:3: error: module 'GUARD': cannot read its body "
            "'specs/examples/tracking_guard.hpp'") in r.stderr  # found by the checker, with a span
    assert not (tmp_path / "g").exists()
