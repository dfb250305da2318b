"""The real-time target carries up to 64 events per thread (one std::uint64_t mask; it was 32
bits, so a module raising a 33rd event failed to build or lost it), and refuses more with an
`orc: error:` line before the build."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from sim_runs import ROOT


def _spec(tmp: Path, events: int) -> Path:
    """Shoulder 2 plus an observer MANY raising event e<k> at its job at t = 10 k ms."""
    names = [f"e{k}" for k in range(1, events + 1)]
    (tmp / "many.hpp").write_text("int compute(orc::Micros t_us) noexcept {\n" + "".join(
        f"  if (t_us == {10_000 * k}) ev_e{k} = true;\n" for k in range(1, events + 1)) + "  return orc::kOk;\n}\n")
    (tmp / "many.rt").write_text(
        f'use "{ROOT}/specs/shoulder_2.rt";\n'
        "robot_task Many extends Shoulder2 {\n"
        f'  observer MANY : user "many.hpp" {{ in e: vec6; emits {", ".join(names)}; }}\n'
        "  TF.e -> MANY.e : async/async;\n"
        "  timing { MANY: period 10 ms, duration 50 us; }\n"
        "}\n")
    return tmp / "many.rt"


def _run(spec: Path, out: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "orc", "run", str(spec), "--task", "Many", "--realtime",
                           "--duration", "0.6", "-o", str(out), "--quiet", "--root", "/"],
                          capture_output=True, text=True, cwd=spec.parent, timeout=600,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def test_forty_events_of_one_module_all_arrive(tmp_path: Path) -> None:
    proc = _run(_spec(tmp_path, 40), tmp_path / "r")
    assert proc.returncode == 6, proc.stderr  # 6: ended by --duration
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert {k: summary["events"][f"e{k}"] for k in range(1, 41)} == {k: round(0.01 * k, 2) for k in range(1, 41)}
    assert summary["events_lost"] == 0 and summary["events_emitted"] == summary["events_received"]


def test_more_than_sixty_four_is_an_error_before_the_build(tmp_path: Path) -> None:
    proc = _run(_spec(tmp_path, 70), tmp_path / "r")
    assert proc.returncode == 1, proc.stderr
    assert "orc: error: module 'MANY' raises 7" in proc.stderr and "at most 64 a thread" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "r").exists()
