"""The timed simulation of generated tasks (orc run --timed, docs/timing.md): with every
duration 0 it writes the logical-time trace of tests/traces exactly; an overloaded module's
deadline miss is counted, written to the timeline at the hand-computed instants and handled
by the task (T3); `orc check` reports the overload."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from orc.pipeline import check_file, compile_file
from orc.sim.build import build
from orc.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
ZERO = "tests/specs/timing_zero.rt"
OVERLOAD = "tests/specs/timing_overload.rt"


def run_timed(spec: str, out: Path, t_max: float | None = None) -> dict:
    c = compile_file(str(ROOT / spec), root=str(ROOT), timed=True)
    assert c.context.timed is not None and "orc/timed.hpp" in c.files
    binary, _ = build(c.files)
    return simulate(binary, out, quiet=True, t_max=t_max, timeline=True)


@pytest.fixture(scope="module")
def zero(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("timing_zero")
    run_timed(ZERO, out)
    return out


def test_zero_durations_reproduce_the_logical_trace(zero: Path) -> None:
    # tests/traces/shoulder_2.csv: every 10th row of the logical-time run of shoulder 2, whose
    # trace does not depend on durations (written by scripts/golden_traces.py)
    lines = (zero / "trace.csv").read_text().splitlines()
    kept = [lines[0]] + [line for i, line in enumerate(lines[1:]) if i % 10 == 0]
    assert kept == (ROOT / "tests" / "traces" / "shoulder_2.csv").read_text().splitlines()


def test_zero_durations_timeline(zero: Path) -> None:
    s = json.loads((zero / "summary.json").read_text())
    assert set(s["deadline_misses"].values()) == {0}
    with open(zero / "trace_timeline.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows and all(r["release"] == r["start"] == r["completion"] for r in rows)
    t_end = s["t_end"]
    co = [r for r in rows if r["module"] == "CO"]  # one job per 10 ms release up to the end
    assert len(co) == int(round(t_end / 0.01)) + 1


def test_overload_is_a_warning_when_handled() -> None:
    _, _, diags = check_file(str(ROOT / OVERLOAD), root=str(ROOT))
    texts = [d.message for d in diags]
    assert any(t.startswith("'LIM' is not schedulable on 'cpu0': its worst-case response time reaches")
               and "beyond its period 10000 us" in t and "handles 'LIM.deadline_miss'" for t in texts), texts
    assert all(d.severity.name == "WARNING" for d in diags)


def test_overloaded_module_misses_at_the_hand_computed_instant(tmp_path: Path) -> None:
    s = run_timed(OVERLOAD, tmp_path, t_max=0.1)
    # t = 0: TG (90 us), then the 10 ms modules in priority then data-flow order, CO (300 us)
    # once its inputs have a value, 100 us each: LIM starts at 1190 us; at 10 ms its 10.5 ms
    # job is still running: a miss, T3; the arm, hardly moving yet, is at rest at once
    assert s["end_reason"] == "T3:LIM.deadline_miss" and s["t_event"] == pytest.approx(0.01)
    assert s["events"]["LIM.deadline_miss"] == pytest.approx(0.01)
    assert s["deadline_misses"]["LIM"] == 1 and s["t_end"] == pytest.approx(0.01)
    with open(tmp_path / "trace_timeline.csv") as f:
        rows = {r["module"]: r for r in csv.DictReader(f) if r["job"] == "0"}
    starts = {m: round(float(r["start"]) * 1e6) for m, r in rows.items()}
    assert starts == {"TG": 0, "KIN": 90, "DIF": 190, "TF": 290, "JD": 390, "JL": 490, "TD": 590,
                      "CO": 690, "PREC": 990, "SING": 1090}
    assert "LIM" not in rows  # its first job never completed
    assert s["worst_response"]["CO"] == pytest.approx(0.00099)


def test_cli_timeline(zero: Path, tmp_path: Path) -> None:
    # the zero-duration build again (cached): orc run --timeline writes the timeline and its chart
    import subprocess
    import sys

    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "orc", "run", ZERO, "--timeline", "--seed", "3", "-o", str(out), "--quiet"],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert (out / "trace_timeline.csv").read_text() == (zero / "trace_timeline.csv").read_text()
    assert f"orc: wrote {out / 'timeline.png'}" in proc.stdout
    assert (out / "timeline.png").read_bytes()[:4] == b"\x89PNG"


def test_synchronised_waits_are_in_the_analysis(tmp_path: Path) -> None:
    """tests/specs/rt_sync.rt: R and S wait (async/sync, sync/sync) for W's 3 ms job of the same
    release. In the timed simulation their worst responses include that wait; the analysis
    (orc/check/schedulability.py, holistic) bounds every module's, R's and S's above W's, where the
    analysis without the waits (Joseph & Pandya alone) gave them a tenth of what they take."""
    from orc.check.schedulability import response_times
    from orc.check.schedule import analyse

    s = run_timed("tests/specs/rt_sync.rt", tmp_path, t_max=1.0)
    with open(tmp_path / "trace_timeline.csv") as f:
        jobs = list(csv.DictReader(f))
    # the jobs after each module's first: a first job also waits for the first value of every
    # async/async writer earlier in the data flow (docs/timing.md), a start-up the analysis of
    # the periodic regime leaves out (A's first job: 3.1 ms, waiting for W's)
    measured: dict[str, int] = {}
    for m in s["worst_response"]:
        mine = [j for j in jobs if j["module"] == m]
        measured[m] = max(round((float(j["completion"]) - float(j["release"])) * 1e6) for j in mine[1:])
    c = compile_file(str(ROOT / "tests/specs/rt_sync.rt"), root=str(ROOT))
    bound = {r.task.name: r.response for r in analyse(c.task).responses}
    assert all(bound[m] is not None and measured[m] <= bound[m] for m in measured), (measured, bound)
    assert measured["R"] >= 3000 and measured["S"] >= 3000 and bound["R"] >= bound["W"]
    alone = {r.task.name: r.response for r in response_times(analyse(c.task).tasks)}
    assert alone["R"] is not None and alone["R"] < measured["R"] / 10  # what the analysis said before
