"""`orc sweep` over vector-valued run-time parameters (issue 16, items 3-4): one number of a
vector (`--grid 'PR.q0[5]=...'`), whole vectors (`--grid 'PR.q0=[..],[..]'`) and random
perturbations around the spec's value (`--perturb 'PR.q0=normal(S)'`).

Independent computations: every row equals the run of its values alone (`orc run --set
PR.q0=[...]`, compiled and run one by one: the same cached binary, a parameter file written
by the compiler, not by the study); the drawn values' mean, spread and extent are compared with
the stated distribution's (bounds of 4.5 standard errors); the refused draws are exactly those
outside the robot file's joint range, computed here from the range 2pi/3 of joint 5."""
from __future__ import annotations

import csv
import json
import math
import os
import subprocess
from pathlib import Path

import pytest
from sim_runs import ROOT, orc_sweep

from orc.cache_root import FRONT, ROOT_MARK

SPEC = "specs/shoulder_2.rt"
T_MAX = 1.0  # s per run: the start and the first approach to the singularity
Q0 = [0.0, -1.57, 1.57, 0.0, -1.57, 0.0]  # the spec's PR.q0 (rad)
COMPARED = ("end_reason", "max_pos_err", "max_ori_err", "final_pos_err", "final_ori_err", "t_detect")


def _orc(args: list[str], cache: Path | None = None) -> subprocess.CompletedProcess:
    return orc_sweep(SPEC, args, cache)


def _rows(out: Path) -> list[dict[str, str]]:
    return list(csv.DictReader((out / "sweep.csv").open()))


def _alone(q0: list[float], tmp: Path, sets: tuple[str, ...] = ()) -> dict:
    """The run of one configuration by itself, as `orc run --set PR.q0=[...]` does it."""
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    os.chdir(ROOT)
    c = compile_file(SPEC, [*sets, "PR.q0=[" + ", ".join(repr(x) for x in q0) + "]"])
    binary, cached = build(c.files)
    assert cached  # a run-time parameter: the study's binary
    return simulate(binary, tmp, quiet=True, t_max=T_MAX)


def _same(row: dict[str, str], alone: dict) -> None:
    assert row["end_reason"] == alone["end_reason"]
    for k in COMPARED[1:]:
        assert (float(row[k]) if row[k] else None) == alone[k], k
    assert float(row["max_qd"]) == max(alone["max_qd"])


@pytest.fixture(scope="module")
def studies(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A component study (two numbers of q0, one in degrees) and a whole-vector study."""
    tmp = tmp_path_factory.mktemp("vectors")
    runs = {
        "component": ["--grid", "PR.q0[5]=-0.006:0.006:3", "--grid", "PR.q0[0]=0,0.2 deg",
                      "--axes", "PR.q0[5],PR.q0[0]", "--subject-to", "PR.q0[5]<=0"],
        "whole": ["--grid", "PR.q0=[0.0, -1.57, 1.57, 0.0, -1.57, -0.006] rad,"
                            "[0.2 deg, -1.57, 1.57, 0.0, -1.57, 0.006]", "-j", "2"],
    }
    out = {}
    for name, args in runs.items():
        out[name] = tmp / name
        r = _orc([*args, "--t-max", str(T_MAX), "-o", str(out[name])])
        assert r.returncode == 0, r.stderr
    return out


def test_a_component_axis_equals_the_runs_of_its_values(studies: dict[str, Path], tmp_path: Path) -> None:
    rows = _rows(studies["component"])
    assert list(rows[0])[:3] == ["index", "PR.q0[5]", "PR.q0[0]"]  # one column per swept number
    deg = math.radians(0.2)  # the value in SI (rad), converted here
    expected = [(q5, q1) for q5 in (-0.006, 0.0, 0.006) for q1 in (0.0, deg)]
    assert [(float(r["PR.q0[5]"]), float(r["PR.q0[0]"])) for r in rows] == expected
    for r, (q5, q1) in zip(rows, expected):
        _same(r, _alone([q1, *Q0[1:5], q5], tmp_path / r["index"]))
    assert {r["end_reason"] for r in rows} == {"time_limit"}  # every run started and ran to T_MAX
    # the criterion on a vector's number, and the heatmaps over two of them
    data = json.loads((studies["component"] / "sweep.json").read_text())
    ok = [r for r in rows if float(r["PR.q0[5]"]) <= 0]
    assert data["best"]["index"] == int(min(ok, key=lambda r: float(r["max_pos_err"]))["index"])
    assert (studies["component"] / "heatmap_max_pos_err.png").stat().st_size > 1000
    assert (studies["component"] / "pareto.png").stat().st_size > 1000


def test_a_whole_vector_axis_equals_the_runs_of_its_values(studies: dict[str, Path], tmp_path: Path) -> None:
    rows = _rows(studies["whole"])
    # the position in the list, then the numbers the listed vectors differ in
    assert list(rows[0])[:4] == ["index", "PR.q0#", "PR.q0[0]", "PR.q0[5]"]
    deg = math.radians(0.2)
    assert [(int(r["PR.q0#"]), float(r["PR.q0[0]"]), float(r["PR.q0[5]"])) for r in rows] == \
        [(0, 0.0, -0.006), (1, deg, 0.006)]
    component = {(r["PR.q0[0]"], r["PR.q0[5]"]): r for r in _rows(studies["component"])}
    for r in rows:
        q1, q5 = float(r["PR.q0[0]"]), float(r["PR.q0[5]"])
        _same(r, _alone([q1, *Q0[1:5], q5], tmp_path / r["index"]))
        twin = component[(r["PR.q0[0]"], r["PR.q0[5]"])]  # the same values reached by component axes
        assert all(twin[k] == r[k] for k in COMPARED)
    meta = json.loads((studies["whole"] / "sweep.json").read_text())
    assert meta["axes"][0]["columns"] == ["PR.q0#", "PR.q0[0]", "PR.q0[5]"]
    assert meta["axes"][0]["values"][1] == [deg, *Q0[1:5], 0.006]
    assert (studies["whole"] / "heatmap_max_pos_err.png").is_file()


def _prepare(perturb: list[str], n: int, seed: int, sets: list[str] | None = None):
    from orc.pipeline import compile_file
    from orc.sweep.points import Study
    from orc.sweep.study import Options, prepare

    os.chdir(ROOT)
    compiled = compile_file(SPEC, sets or [])
    plan = prepare(Study(SPEC, compiled, sets or [], str(ROOT)), Options([], n, seed, perturb=perturb))
    assert not isinstance(plan, list), plan
    return plan


def test_a_perturbation_is_reproducible_and_has_its_distribution() -> None:
    sigma, n = 0.002, 400
    perturb = [f"PR.q0=normal([{sigma}, {sigma}, {sigma}, {sigma}, 0, {sigma}] rad)"]
    a = _prepare(perturb + [f"SING.det_s=uniform({0.01})"], n, 7)
    b = _prepare(perturb + [f"SING.det_s=uniform({0.01})"], 20, 7)  # the same stream: its first points
    c = _prepare(perturb + [f"SING.det_s=uniform({0.01})"], 20, 8)
    assert b.cells == a.cells[:20] and b.blocks == a.blocks[:20] and c.cells != b.cells  # the seed decides
    assert list(a.cells[0]) == ["PR.q0[0]", "PR.q0[1]", "PR.q0[2]", "PR.q0[3]", "PR.q0[5]", "SING.det_s"]
    for j in (0, 1, 2, 3, 5):
        d = [cell[f"PR.q0[{j}]"] - Q0[j] for cell in a.cells]
        mean = sum(d) / n
        sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1))
        assert abs(mean) < 4.5 * sigma / math.sqrt(n), j
        assert abs(sd / sigma - 1) < 4.5 / math.sqrt(2 * n), j  # the sample sd's standard error
    det = [cell["SING.det_s"] - 0.025 for cell in a.cells]  # uniform in (-0.01, 0.01) around the spec's
    assert all(abs(x) <= 0.01 for x in det) and max(det) > 0.0095 and min(det) < -0.0095
    assert abs(sum(det) / n) < 4.5 * (0.01 / math.sqrt(3)) / math.sqrt(n)
    assert not a.refused


def test_refused_draws_are_rows_not_runs(tmp_path: Path) -> None:
    """A random point outside the joint range is kept as a row (end_reason refused, the checker's
    message) and not run: exactly the draws below -2pi/3 on joint 5 (the robot file's range)."""
    plan = _prepare(["PR.q0[4]=uniform(0.6)"], 60, 3)
    q5 = [cell["PR.q0[4]"] for cell in plan.cells]
    outside = {i for i, v in enumerate(q5) if v < -2 * math.pi / 3}
    assert outside and set(plan.refused) == outside and len(outside) < 60
    assert all(plan.blocks[i] is None for i in outside)
    assert all("outside the range of joint 'q5'" in plan.refused[i] for i in outside)
    out = tmp_path / "study"
    # PREC.eps (run-time) widened so that the perturbed robot starts: ||e(q0, 0)|| is up to 0.8
    r = _orc(["--random", "12", "--seed", "4", "--perturb", "PR.q0[4]=uniform(0.8)", "--perturb",
              "PR.q0[5]=normal(0.003 rad)", "--set", "PREC.eps=1", "--t-max", "0.3", "-o", str(out)])
    assert r.returncode == 0, r.stderr
    rows = _rows(out)
    assert [int(x["index"]) for x in rows] == list(range(12))
    refused = [x for x in rows if x["end_reason"] == "refused"]
    assert all(float(x["PR.q0[4]"]) < -2 * math.pi / 3 and x["end_by"] == "checker" and not x["max_qd"]
               for x in refused)
    assert all(float(x["PR.q0[4]"]) >= -2 * math.pi / 3 for x in rows if x["end_reason"] != "refused")
    assert refused and f"{12 - len(refused)} runs ({len(refused)} random points refused" in r.stderr
    for ran in (x for x in rows if x["end_reason"] != "refused"):  # a drawn point equals its run alone
        alone = _alone([*Q0[:4], float(ran["PR.q0[4]"]), float(ran["PR.q0[5]"])], tmp_path / ran["index"],
                       ("PREC.eps=1",))
        assert ran["end_reason"] == alone["end_reason"]  # time_limit, T3 near q5's limit, or not started
        if alone["end_reason"] == "precondition_not_met":  # never started: nothing measured, no metric
            assert ran["max_qd"] == ran["max_pos_err"] == ""
        else:
            assert float(ran["max_qd"]) == max(alone["max_qd"]) and float(ran["max_pos_err"]) == alone["max_pos_err"]


BAD = [
    (["--grid", "PR.q0[2]=1.5:9:3"], "--grid[1]:1:14:",
     "'PR.q0[2]' = 9 rad lies outside the range of joint 'q3' [-2.35619, 2.35619] rad"),
    (["--grid", "PR.q0=[0, -1.57, 1.57, 0, -1.57, 0],[0, -1.57, 3, 0, -1.57, 0]"], "--grid[1]:1:37:",
     "'PR.q0[2]' = 3 rad lies outside the range"),
    (["--grid", "PR.q0=[0, 1] rad"], "--grid[1]:1:7:", "must be a list of 6 values"),
    (["--grid", "PR.q0[6]=0,1"], "--grid[1]:1:1:", "'PR.q0' has 6 values (0 to 5): no [6]"),
    (["--grid", "SING.det_s[0]=0,1"], "--grid[1]:1:1:", "'SING.det_s' is a number: no [0]"),
    (["--grid", "PR.q0[2]=1.5,90 m"], "--grid[1]:1:14:", "'PR.q0' must be in 'rad', found 'm'"),
    (["--grid", "SING.det_s=0.01", "--grid", "PR.q0[1]=[0"], "--grid[2]:1:", "syntax error"),
    (["--random", "3", "--perturb", "PR.q0=normal(-0.1)"], "--perturb[1]:1:14:", "a spread is a number not below 0"),
    (["--random", "3", "--perturb", "PR.q0=uniform([1, 2] rad)"], "--perturb[1]:1:15:",
     "one spread for every number of 'PR.q0' (6) or one for all, found 2"),
    (["--random", "3", "--perturb", "PR.q0=normal(0.1 m)"], "--perturb[1]:1:14:", "in 'rad'"),
    (["--random", "3", "--perturb", "PR.q0=gauss(0.1)"], "--perturb[1]:1:7:", "expected MODULE.PARAM=normal(S)"),
    (["--perturb", "PR.q0=normal(0.1)"], "", "--perturb draws points: it needs --random N"),
    (["--grid", "PR.q0[2]=1.5", "--random", "2", "--perturb", "PR.q0=normal(0.1)"], "",
     "'PR.q0[2]' and 'PR.q0' set the same number twice"),
]
BAD_IDS = ["component-range", "whole-range", "whole-size", "index", "scalar-index", "unit", "syntax",
           "negative-spread", "spread-count", "spread-unit", "distribution", "perturb-alone", "twice"]


def _located(text: str, args: list[str], where: str) -> None:
    """A diagnostic `--grid[k]:1:c: error: ...` with the option's text under it, a caret at c."""
    lines = text.splitlines()
    assert lines[0].startswith(where), text
    name, number = where.split("[")[0], int(where.split("[")[1].split("]")[0])
    assert lines[1] == "    1 | " + [args[i + 1] for i, a in enumerate(args) if a == name][number - 1]
    col = where.split(":")[2]
    if col:
        assert lines[2].startswith("      | ") and lines[2].index("^") - 8 == int(col) - 1, text


@pytest.fixture(scope="module")
def study():
    from orc.pipeline import compile_file
    from orc.sweep.points import Study

    os.chdir(ROOT)
    return Study(SPEC, compile_file(SPEC), [], str(ROOT))


@pytest.mark.parametrize("args,where,message", BAD, ids=BAD_IDS)
def test_a_bad_vector_study_is_diagnosed(study, args: list[str], where: str, message: str) -> None:
    from orc.sweep.grid import Located
    from orc.sweep.study import Options, prepare

    opt = Options([a for k, a in zip(args, args[1:]) if k == "--grid"],
                  int(args[args.index("--random") + 1]) if "--random" in args else 0,
                  perturb=[a for k, a in zip(args, args[1:]) if k == "--perturb"])
    problems = prepare(study, opt)
    assert isinstance(problems, list)
    found = [p for p in problems if message in p]
    assert len(found) == 1, problems
    assert isinstance(found[0], Located) == bool(where)
    if where:
        _located(found[0], args, where)


@pytest.mark.parametrize("case", ["component-range", "spread-count", "perturb-alone"])
def test_a_bad_vector_study_is_refused_before_anything_runs(tmp_path: Path, case: str) -> None:
    args, where, message = BAD[BAD_IDS.index(case)]
    cache = tmp_path / "cache"
    r = _orc([*args, "-o", str(tmp_path / "out")], cache)
    assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
    lines = r.stderr.splitlines()
    k = next(i for i, x in enumerate(lines) if message in x)
    if where:
        _located("\n".join(lines[k:k + 3]), args, where)
        assert lines[-1] == "orc: error: 1 error in the study: nothing was built or run"
    else:
        assert lines == [f"orc: error: {message}"]
    built = [p.name for p in cache.iterdir() if p.name not in (*FRONT, ROOT_MARK)] if cache.exists() else []
    assert built == [] and not (tmp_path / "out").exists()


def test_q0_outside_the_joint_range_is_a_checker_error() -> None:
    """The checker itself (orc check, orc run --set): not only the study's front."""
    from orc.pipeline import check_file

    os.chdir(ROOT)
    _, _, diags = check_file(SPEC, ["PR.q0=[0.0, -1.57, 1.57, 0.0, -2.1, 0.0]"])  # 2pi/3 = 2.0944 rad
    assert [(str(d.span), d.message) for d in diags if d.severity.value == "error"] == [
        ("--set[1]:1:7", "'PR.q0[4]' = -2.1 rad lies outside the range of joint 'q5' [-2.0944, 2.0944] rad "
                         "(the robot file)")]
    _, _, ok = check_file(SPEC, ["PR.q0=[0.0, -1.57, 1.57, 0.0, -2.09, 0.0]"])
    assert not [d for d in ok if d.severity.value == "error"]


def test_a_point_is_the_parameter_file_of_its_values_set_alone() -> None:
    """Via frames written from `start` = FK(q0) move with q0: a point's parameter block is the
    file the compiler writes for `--set PR.q0=[...]` (TG's trajectory block included)."""
    from orc.pipeline import compile_file
    from orc.sweep.points import Study
    from orc.sweep.study import Options, prepare

    os.chdir(ROOT)
    spec = "tests/specs/relative_via.rt"
    study = Study(spec, compile_file(spec), [], str(ROOT))
    plan = prepare(study, Options(["PR.q0[0]=0,0.3", "SING.det_s=0.02"]))
    assert not isinstance(plan, list), plan
    assert plan.blocks[0] != plan.blocks[1]
    for q1, block in zip((0.0, 0.3), plan.blocks):
        alone = compile_file(spec, ["PR.q0=[" + ", ".join(repr(x) for x in [q1, *Q0[1:]]) + "]",
                                    "SING.det_s=0.02"])
        assert block == alone.files["params.txt"]
    trajectory = [line for line in plan.blocks[1].splitlines() if line.startswith("TG.trajectory ")]
    assert trajectory and trajectory[0] not in plan.blocks[0]  # the via frames moved with q0


def test_frames_and_durations_points_are_the_files_of_their_sets() -> None:
    """A number of a via frame (p_y of the last one) and whole duration lists: each point's block
    is the parameter file the compiler writes for `--set TG.via=[...] --set TG.durations=[...]`."""
    from orc.pipeline import compile_file
    from orc.sweep.leaves import literal
    from orc.sweep.points import Study
    from orc.sweep.study import Options, prepare

    os.chdir(ROOT)
    study = Study(SPEC, compile_file(SPEC), [], str(ROOT))
    plan = prepare(study, Options(["TG.via[2][1][3]=0.38:0.42:3", "TG.durations=[1.5 s, 1.5 s],[1 s, 2000 ms]"]))
    assert not isinstance(plan, list), plan
    assert plan.columns == ["TG.via[2][1][3]", "TG.durations#", "TG.durations[0]", "TG.durations[1]"]
    assert [c["TG.durations[1]"] for c in plan.cells[:2]] == [1.5, 2.0]
    for i in (0, 5):
        values = study.assignments(plan.points[i], plan.dims)
        alone = compile_file(SPEC, [f"{k}={literal(v)}" for k, v in values.items()])
        assert plan.blocks[i] == alone.files["params.txt"], i
    assert len(set(plan.blocks)) == 6


def test_a_trajectory_perturbation_moves_the_via_positions_only() -> None:
    """`--perturb TG.via=normal(...)` with a spread per number of the frames (2 mm on p, 0 on R):
    one column per position; the blocks are the compiler's files of the drawn frames."""
    from orc.pipeline import compile_file
    from orc.sweep.leaves import literal

    frame = "[[0, 0, 0, 2 mm], [0, 0, 0, 2 mm], [0, 0, 0, 2 mm]]"
    plan = _prepare([f"TG.via=normal([{frame}, {frame}, {frame}])"], 3, 5)
    assert plan.columns == [f"TG.via[{k}][{r}][3]" for k in range(3) for r in range(3)]
    via = plan.points[1]["TG.via"]
    base = plan.perturbations[0].base
    assert all(via[k][r][:3] == base[k][r][:3] and via[k][r][3] != base[k][r][3] for k in range(3) for r in range(3))
    alone = compile_file(SPEC, [f"TG.via={literal(via)}"])
    assert plan.blocks[1] == alone.files["params.txt"]
