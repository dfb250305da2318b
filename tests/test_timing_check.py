"""`orc check` on the temporal properties (orc/check_timing.py, orc/check_schedule.py): duration
ranges and offsets, unschedulable modules (error, or warning when a deadline miss is handled),
latency bounds; hand-computed response times and latencies in the messages."""
from __future__ import annotations

from pathlib import Path

from orc.pipeline import check_file

ROOT = Path(__file__).resolve().parents[1]


def check(tmp_path: Path, body: str) -> list[tuple[str, str]]:
    spec = tmp_path / "t.rt"
    spec.write_text(f'use "{ROOT}/specs/shoulder_2.rt";\nrobot_task T extends Shoulder2 {{\n{body}\n}}\n')
    _, _, diags = check_file(str(spec), root="/")
    return [(d.severity.name, d.message) for d in diags]


def test_paper_timing_is_schedulable(tmp_path: Path) -> None:
    assert check(tmp_path, "") == []


def test_unschedulable_is_an_error_with_response_time_and_period(tmp_path: Path) -> None:
    # TG (15 ms, 6 ms) above CO (10 ms, 4.5 ms): R_CO = 4.5 + 6 = 10.5 ms > 10 ms
    got = check(tmp_path, "timing { TG: period 15 ms, duration 6 ms, priority 2; "
                          "CO: period 10 ms, duration 4500 us, priority 1; }")
    assert ("ERROR", "'CO' is not schedulable on 'cpu0': its worst-case response time reaches 10500 us, "
                     "beyond its period 10000 us (utilisation of 'cpu0' 94.0 %, below 'TG')") in got
    assert all(sev == "ERROR" for sev, _ in got)


def test_a_second_processor_makes_it_schedulable(tmp_path: Path) -> None:
    assert check(tmp_path, "timing { processors cpu0, cpu1; TG: period 15 ms, duration 6 ms, priority 2, "
                           "processor cpu1; CO: period 10 ms, duration 4500 us, priority 1; }") == []


def test_handled_overload_is_a_warning(tmp_path: Path) -> None:
    got = check(tmp_path, "timing { CO: period 10 ms, duration 11 ms, priority 1; }\n"
                          "exception CO.deadline_miss : T3;")
    assert got and all(sev == "WARNING" for sev, _ in got)
    assert got[0][1].startswith("'CO' is not schedulable on 'cpu0': its worst-case response time reaches 11090 us")


def test_latency_above_its_bound_is_a_warning(tmp_path: Path) -> None:
    # the worst chain PR -> DIF -> TF -> JD -> JL -> CO -> PR: R_DIF 590 us, TF, JD, JL released
    # with it below it: their responses 690, 790, 890 us; CO above JL: T + R = 10390 us; plant
    # step 1 ms: 14350 us
    got = check(tmp_path, "timing { CO: period 10 ms, duration 300 us, priority 1, latency 14 ms; }")
    assert got == [("WARNING", "the sensing-to-command latency through 'CO' can reach 14350 us "
                               "(PR -> DIF -> TF -> JD -> JL -> CO -> PR), above its bound 14000 us")]
    assert check(tmp_path, "timing { CO: period 10 ms, duration 300 us, priority 1, latency 15 ms; }") == []


def test_ranges_and_offsets(tmp_path: Path) -> None:
    got = check(tmp_path, "timing { default: period 10 ms, duration [50 us, 100 us]; "
                          "CO: period 10 ms, duration [1 ms, 300 us], offset 3 ms; TG: offset 500 us; }")
    assert ("ERROR", "'duration' of 'CO': the range's longest duration (300 us) is shorter than its "
                     "shortest (1000 us)") in got
    assert ("ERROR", "'offset' of 'TG' (500 us) must be a non-negative multiple of the base tick (1000 us)") in got
    assert check(tmp_path, "timing { default: period 10 ms, duration [50 us, 100 us]; CO: offset 2 ms; }") == []


def test_unknown_deadline_event_is_still_an_error(tmp_path: Path) -> None:
    got = check(tmp_path, "exception PR.deadline_miss : T3;")  # the plant is not scheduled
    assert ("ERROR", "no observer emits event 'PR.deadline_miss'") in got
