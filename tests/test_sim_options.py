"""The option texts of `orc sweep` (issue 30, items 13 and 14, and the other members of their
classes): every study option is checked before anything is built or run, and every number in an
option's text is read from ASCII digits only. Most cases go through `prepare` (the checks
`orc sweep` makes before its build) on specs/shoulder_2.rt; the exit codes through the command,
on studies that are refused before the build (no C++ is compiled here)."""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
SPEC = "specs/shoulder_2.rt"
DET = "SING.det_s=0.01,0.02"
LAM = "TF.lambda_max=0.001,0.01"


@pytest.fixture(scope="module")
def study() -> Any:
    from orc.pipeline import compile_file
    from orc.sweep.points import Study

    os.chdir(ROOT)
    return Study(SPEC, compile_file(SPEC), [], str(ROOT))


def _problems(study: Any, grids: list[str], **options: Any) -> list[str]:
    from orc.sweep.study import Options, prepare

    plan = prepare(study, Options(grids, **options))
    return plan if isinstance(plan, list) else []


def _sweep(*args: str, cache: Path | None) -> subprocess.CompletedProcess[str]:
    """`orc sweep ARGS`; `cache`: its own build cache (None: the shared one, a build reused)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), **({"ORC_CACHE_DIR": str(cache)} if cache else {}))
    return subprocess.run([sys.executable, "-m", "orc", "sweep", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("grids, perturb, message", [
    (["TF.lambda_max=0.001,0.01", "TF.lambda_max=0.02"], [],
     "'TF.lambda_max' and 'TF.lambda_max' set the same number twice (--grid[1] and --grid[2])"),
    ([DET, "SING.det_s = 0.03:0.04:2"], [], "(--grid[1] and --grid[2])"),
    (["PR.q0[2]=1.5,1.6", "PR.q0=[0, -1.57, 1.57, 0, -1.57, 0]"], [], "'PR.q0[2]' and 'PR.q0' set the same"),
    (["PR.q0[ 2 ]=1.5", "PR.q0[2]=1.6"], [], "'PR.q0[2]' and 'PR.q0[2]' set the same"),
    (["TG.via[1]=Rd_int", "TG.via[1][0][3]=0.1"], [], "'TG.via[1]' and 'TG.via[1][0][3]' set the same"),
    ([DET], ["SING.det_s=normal(0.001)"], "(--grid[1] and --perturb[1])"),
], ids=["twice", "twice-spaced", "whole-and-number", "index-spaced", "row-and-number", "grid-and-perturb"])
def test_one_option_per_swept_number(study: Any, grids: list[str], perturb: list[str], message: str) -> None:
    """Item 13: two --grid on one parameter were accepted; the first axis's values never ran and
    the second's points ran twice. Said once, for the later option."""
    problems = _problems(study, grids, random=2 if perturb else 0, perturb=perturb)
    assert [p for p in problems if "set the same number twice" in p] == [p for p in problems if message in p]
    assert len([p for p in problems if message in p]) == 1, problems


def test_options_on_other_numbers_are_not_overlaps(study: Any) -> None:
    assert _problems(study, ["PR.q0[2]=1.5,1.6", "PR.q0[1]=-1.57,-1.5", DET]) == []


@pytest.mark.parametrize("options, message", [
    ({"axes": "end_reason,end_by"}, "--axes 'end_reason,end_by': expected two different columns of SING.det_s, TF.lambda_max"),
    ({"axes": "SING.det_s,SING.det_s"}, "--axes 'SING.det_s,SING.det_s': expected two different columns"),
    ({"axes": "SING.det_s,max_qd"}, "--axes 'SING.det_s,max_qd': expected two different columns of SING.det_s, TF"),
    ({"axes": "SING.det_s"}, "--axes 'SING.det_s': expected two"),
    ({"metric": "end_reason"}, "--metric 'end_reason': expected one of SING.det_s, TF.lambda_max, t_end, t_event"),
    ({"metric": "end_by"}, "--metric 'end_by': expected one of"),
    ({"pareto": "max_qd,max_qd"}, "--pareto 'max_qd,max_qd': expected two different columns"),
    ({"pareto": "max_qd,end_reason"}, "--pareto 'max_qd,end_reason': expected two different columns"),
    ({"subject_to": ["max_qd<５"]}, "--subject-to 'max_qd<５': '５' is not a number (a finite number in ASCII digits"),
    ({"subject_to": ["max_qd<١٫٥"]}, "is not a number"),
    ({"subject_to": ["max_qd<1_0"]}, "'1_0' is not a number"),
    ({"subject_to": ["max_qd<nan"]}, "'nan' is not a number"),
    ({"subject_to": ["max_qd<inf"]}, "'inf' is not a number"),
    ({"subject_to": ["max_qd=fast"]}, "'fast' is not a number"),
    ({"subject_to": ["end_reason<5"]}, "'end_reason' is a column of text: compare it with = or !="),
    ({"subject_to": ["max_qd\u3000<5"]}, "expected NAME<V"),
    ({"subject_to": ["speed<5"]}, "'speed' is none of the study's columns"),
], ids=["axes-text", "axes-same", "axes-metric", "axes-one", "metric-text", "metric-end-by", "pareto-same",
        "pareto-text", "fullwidth-digit", "arabic-digits", "underscore", "nan", "inf", "number-column-text",
        "text-column-less", "ideographic-space", "unknown-column"])
def test_a_criterion_or_figure_that_cannot_work_is_refused_before_the_runs(study: Any, options: dict[str, Any],
                                                                          message: str) -> None:
    """Item 14: --axes on text columns crashed after the runs (results written, figures not);
    --metric end_reason was accepted (no point could be best); `max_qd<５` read as 5."""
    problems = _problems(study, [DET, LAM], **options)
    assert len(problems) == 1 and message in problems[0], problems


def test_the_criteria_that_work_are_accepted(study: Any) -> None:
    for options in ({"axes": "TF.lambda_max,SING.det_s"}, {"metric": "t_event"}, {"metric": "SING.det_s"},
                    {"pareto": "t_end,max_qd"},
                    {"subject_to": ["max_qd<5", "max_qd<=.5e1", "end_reason=good_end", "end_by!=TG", "warnings<1",
                                    "SING.det_s=0.01", "t_event>=-1"]}):
        assert _problems(study, [DET, LAM], **options) == [], options


def test_a_condition_on_numbers_compares_numbers() -> None:
    """`max_qd=5` compared the text '5.0' with '5' (never met); a row without a number there (a
    diverged run, an event that never came, a refused point's warnings) meets no condition on it."""
    from orc.sweep.results import TEXT_COLUMNS, parse_condition

    numeric = ["max_qd", "t_event", "warnings"]
    eq = parse_condition("max_qd=5", numeric, list(TEXT_COLUMNS))
    assert eq.holds({"max_qd": 5.0}) and not eq.holds({"max_qd": 5.5}) and not eq.holds({"max_qd": None})
    ne = parse_condition("t_event!=1", numeric, list(TEXT_COLUMNS))
    assert ne.holds({"t_event": 2.0}) and not ne.holds({"t_event": None})
    assert not parse_condition("warnings<1", numeric, list(TEXT_COLUMNS)).holds({"warnings": "refused: why"})
    text = parse_condition("end_reason!=good_end", numeric, list(TEXT_COLUMNS))
    assert text.number is None and text.holds({"end_reason": "T3:orc_nan"}) and not text.holds({"end_reason": "good_end"})


def test_a_traced_point_the_checker_refuses_is_named(study: Any) -> None:
    """A --trace point that is not run keeps no trace: said before the runs (was: nothing)."""
    from orc.sweep.study import Options, Plan, _trace_problems

    plan = Plan(study, [], [{}, {}, {}], ["b", None, "b"], [], [], {}, refused={1: "outside the range"})
    assert _trace_problems([0, 2], plan) == []
    assert _trace_problems([2, 1], plan) == ["--trace: point 1 is refused by the checker, it is not run: "
                                             "outside the range"]
    assert _trace_problems([3], plan) == ["--trace: no point 3 (points 0 to 2)"]
    assert Options([]).seed == 0


def test_an_injection_is_checked_against_the_points_last_instant(study: Any, capsys: pytest.CaptureFixture[str]) -> None:
    """A study's runs end at their own time limits (a longer motion: a later one) or --t-max:
    a fault after the task's own limit but before a point's is accepted; one after --t-max is not."""
    from orc.sim.trace_bounds import inject_arguments
    from orc.sweep.study import Options, prepare

    plan = prepare(study, Options(["TG.durations[0]=1.5 s,3 s"]))
    assert not isinstance(plan, list), plan
    assert study.compiled.context.t_max_us == 5_000_000 and plan.ends_us == [5_000_000, 6_500_000]
    assert plan.last_us(None) == (6_500_000, "the longest time limit of the study's points")
    assert plan.last_us(1.0) == (1_000_000, "orc sweep's --t-max")
    assert plan.last_us(9.0) == (6_500_000, "the longest time limit of the study's points")
    accepted = inject_arguments(["nan:TF.e@6s"], study.compiled, plan.last_us(None))
    assert isinstance(accepted, list) and accepted[0] == "--inject" and re.fullmatch(r"nan:[0-9]+:6000000:-1", accepted[1])
    assert inject_arguments(["nan:TF.e@6.6s"], study.compiled, plan.last_us(None)) == 1
    assert inject_arguments(["nan:TF.e@1.5s"], study.compiled, plan.last_us(1.0)) == 1
    err = capsys.readouterr().err
    assert "t = 6.5 s (the longest time limit of the study's points)" in err and "t = 1 s (orc sweep's --t-max)" in err


@pytest.mark.parametrize("args, code, message", [
    (["--random", "５"], 2, "argument --random: expected a whole number in ASCII digits, got '５'"),
    (["--random", "2", "--seed", "1_0"], 2, "argument --seed: expected a whole number in ASCII digits"),
    (["-j", "٢"], 2, "argument -j/--jobs: expected a whole number in ASCII digits"),
    (["--t-max", "１"], 2, "argument --t-max: expected a finite number in ASCII digits"),
    (["--trace", "٣"], 1, "orc: error: --trace '٣': expected point indices, e.g. 0,5"),
    (["--seed", "3"], 1, "orc: error: --seed draws the points of --random: give --random N with it"),
    (["-j", "2", "--cluster", "local:1"], 1, "orc: error: -j sets the threads of a local study: with --cluster"),
    (["--inject", "nan:TF.e@1 h"], 2, "--inject:1:10: error: '1 h' is not an instant or an interval"),
    (["--inject", "torque_pulse:3:0Nm@1s..2s"], 2, "--inject:1:16: error: a pulse's amount is not 0"),
    (["--grid", LAM, "--grid", "TF.lambda_max=0.02"], 2, "orc: error: 'TF.lambda_max' and 'TF.lambda_max' set the same"),
    (["--subject-to", "max_qd<５"], 2, "orc: error: --subject-to 'max_qd<５': '５' is not a number"),
    (["--subject-to", "max_qd<<5"], 2, "orc: error: --subject-to 'max_qd<<5': '<5' is not a number"),
], ids=["random", "seed", "jobs", "t-max", "trace", "seed-without-random", "jobs-with-cluster", "inject-instant",
        "inject-zero", "twice", "fullwidth", "no-number"])
def test_an_option_text_is_refused_before_the_spec_is_read(tmp_path: Path, args: list[str], code: int,
                                                          message: str) -> None:
    """Usage errors (the text alone is wrong) exit 2, before the spec is read: it does not exist."""
    r = _sweep("specs/no_such.rt", "--grid", DET, *args, "-o", str(tmp_path / "out"), cache=tmp_path / "cache")
    assert r.returncode == code and message in r.stderr, r.stderr
    assert "no_such" not in r.stderr and "Traceback" not in r.stderr and not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, message", [
    (["--grid", LAM, "--axes", "end_reason,end_by"], "orc: error: --axes 'end_reason,end_by': expected two"),
    (["--grid", LAM, "--metric", "end_reason"], "orc: error: --metric 'end_reason': expected one of"),
    (["--grid", LAM, "--subject-to", "max_qd=５"], "orc: error: --subject-to 'max_qd=５': '５' is not a number"),
    (["--grid", LAM, "--inject", "nan:TF.e@1.5s", "--t-max", "1"], "--inject:1:10: error: the run's last instant is "
                                                                   "t = 1 s (orc sweep's --t-max)"),
], ids=["axes", "metric", "fullwidth-equal", "inject-after-t-max"])
def test_a_study_option_is_refused_before_anything_is_built(tmp_path: Path, args: list[str], message: str) -> None:
    r = _sweep(SPEC, *args, "-o", str(tmp_path / "out"), cache=tmp_path / "cache")
    assert r.returncode == 1 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
    built = [p.name for p in (tmp_path / "cache").iterdir() if len(p.name) > 20] if (tmp_path / "cache").exists() else []
    assert built == [] and not (tmp_path / "out").exists()


@pytest.mark.parametrize("text", ["５", "١٢", "1_0", " 1", "1 ", "", "+", ".", "e3", "0x10", "nan", "inf", "-Infinity",
                                  "1e400", "1" * 5000])
def test_numbers_are_ascii_digits_only(text: str) -> None:
    from orc.ascii_numbers import argparse_float, argparse_int, parse_float, parse_int

    assert parse_float(text) is None and parse_int(text) is None
    for parse in (argparse_int, argparse_float):
        with pytest.raises(argparse.ArgumentTypeError):
            parse(text)


def test_ascii_numbers_read_as_written() -> None:
    from orc.ascii_numbers import argparse_ranged, parse_float, parse_int

    assert [parse_int(t) for t in ("0", "-3", "+12", "007")] == [0, -3, 12, 7]
    assert [parse_float(t) for t in ("12", "-0.5", ".5", "5.", "1e-3", "2E+2")] == [12.0, -0.5, 0.5, 5.0, 1e-3, 200.0]
    assert parse_int("1.5") is None and parse_int("1e3") is None
    assert argparse_ranged("nan") != argparse_ranged("nan") and argparse_ranged("-inf") == float("-inf")


def test_a_study_names_the_injections_that_changed_nothing(tmp_path: Path) -> None:
    """tests/specs/faults.rt, its first segment 1.5 s or 2.5 s, a NaN at 3.5 s: the short motion
    ends well before it (a warning: a study's points end at their own instants), the long one
    ends by the NaN's T3; a NaN at 4.9 s changes nothing in either: the study is exit 1."""
    args = ["tests/specs/faults.rt", "--grid", "TG.durations[0]=1.5 s,2.5 s", "--metric", "max_qd",
            "--pareto", "max_qd,max_tau"]
    r = _sweep(*args, "--inject", "nan:TF.e@3.5s", "-o", str(tmp_path / "some"), cache=None)
    assert r.returncode == 0, r.stderr
    assert "orc: warning: --inject 'nan:TF.e@3.5s' changed nothing in 1 of 2 runs (e.g. point 0: the run ended at " \
           "t = 3.225 s (good_end) before it)" in r.stderr.splitlines()
    r = _sweep(*args, "--inject", "nan:TF.e@4.9s", "-o", str(tmp_path / "every"), cache=None)
    assert r.returncode == 1 and "orc: error: --inject 'nan:TF.e@4.9s' changed nothing in 2 of 2 runs" in r.stderr
    assert (tmp_path / "every" / "sweep.csv").exists()  # the results are the study's: kept, with the error


@pytest.mark.parametrize("value", ["４", "1_0", "-1", "4 GiB"])
def test_a_trace_bound_in_other_digits_is_one_error(value: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """ORC_MAX_TRACE_BYTES=４ read as 4 bytes (every run cut at its first row); a text that is no
    number fell back to the default without a word."""
    from orc.envvars import EnvironmentValueError
    from orc.sim.trace_bounds import max_trace_bytes

    monkeypatch.setenv("ORC_MAX_TRACE_BYTES", value)
    with pytest.raises(EnvironmentValueError, match=r"ORC_MAX_TRACE_BYTES=.* is not a whole number of bytes \(0 or more"):
        max_trace_bytes()
    monkeypatch.setenv("ORC_MAX_TRACE_BYTES", "100000")
    assert max_trace_bytes() == 100000


def test_a_real_time_fault_after_the_duration_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    """`orc run --realtime --duration 1`: a fault at 1.5 s would never come (was: accepted, ran,
    exit 0); a --duration past the task's own limit changes nothing of the check."""
    from orc.cli.run_realtime import _stop
    from orc.pipeline import compile_file
    from orc.sim.trace_bounds import sim_arguments

    compiled = compile_file(str(ROOT / "tests" / "specs" / "faults.rt"))
    assert _stop(1.0, compiled) == (1_000_000, "--duration") and _stop(60.0, compiled) is None and _stop(None, compiled) is None
    assert sim_arguments(["nan:TF.e@1.5s"], compiled, _stop(1.0, compiled)) == 1
    assert "--inject:1:10: error: the run's last instant is t = 1 s (--duration)" in capsys.readouterr().err
    accepted = sim_arguments(["nan:TF.e@0.5s"], compiled, _stop(1.0, compiled))
    assert isinstance(accepted, list) and "--inject" in accepted


def test_a_study_without_metric_minimises_the_tasks_tracking_error() -> None:
    """The default metric and Pareto pair come from the task's metrics: `max_pos_err` was the
    default of every task, and a joint-space task (which has none) had every study refused."""
    from orc.sweep.study import Options, default_metrics

    joint, task_space = Options([]), Options([])
    default_metrics(joint, ["max_qd", "max_tau", "max_joint_err", "final_joint_err"])
    default_metrics(task_space, ["max_qd", "max_tau", "max_pos_err", "max_ori_err", "final_pos_err"])
    assert (joint.metric, joint.pareto) == ("max_joint_err", "max_qd,max_joint_err")
    assert (task_space.metric, task_space.pareto) == ("max_pos_err", "max_qd,max_pos_err")
    given = Options([], metric="max_tau", pareto="max_tau,max_qd")
    default_metrics(given, ["max_qd", "max_tau", "max_pos_err"])
    assert (given.metric, given.pareto) == ("max_tau", "max_tau,max_qd")
    bare = Options([])
    default_metrics(bare, [])
    assert (bare.metric, bare.pareto) == ("t_end", "warnings,t_end")  # two different columns


@pytest.mark.parametrize("content", [None, b"", b"[]", b"null", b"{\"t_end\": 1", b"\xff\xfe"])
def test_a_point_without_a_readable_summary_is_the_chunks_error(tmp_path: Path, content: bytes | None) -> None:
    """Was a FileNotFoundError or JSONDecodeError traceback after the study's runs."""
    from orc.sweep.local import ChunkError, _summary

    path = tmp_path / "3.summary.json"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(ChunkError, match="no readable summary for point 3"):
        _summary(path, 3)
    path.write_text('{"t_end": 1.5}')
    assert _summary(path, 3) == {"t_end": 1.5}
