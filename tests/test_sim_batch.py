"""Run-time parameters (issue 16, items 1 and 3): the parameter file, one build for every
run-time value, and batch runs on threads equal to single runs exactly.

The batch/single comparison draws 20 random points over (det_s, lambda_max, T_lambda, q0's
first joint), each validated by the spec's own checker (orc.sweep.points.Study), then runs
each point alone (`orc.sim.simulate.simulate`, one process per run) and all of them in one
`--batch` process on 2 threads: every summary (less the wall time) and every kept trace must
be identical, byte for byte.
"""
from __future__ import annotations

import json
import random
import subprocess
from pathlib import Path

import pytest
from sim_runs import ROOT

SPEC = "specs/shoulder_2.rt"
T_MAX = 1.5  # s of simulated time per run: the detection (before 1.1 s here) and the lambda ramp


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory):
    import os

    from orc.pipeline import compile_file
    from orc.sim.build import build

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        compiled = compile_file(SPEC)
    finally:
        os.chdir(cwd)
    binary, _ = build(compiled.files)
    return compiled, binary


def _study(compiled):
    from orc.sweep.points import Study

    return Study(str(ROOT / SPEC), compiled, [], str(ROOT))


def _points(compiled, n: int) -> tuple[list[dict[str, float]], list[str]]:
    """n random points the checker accepts (a draw it refuses is drawn again)."""
    from orc.sweep.grid import GridError

    study = _study(compiled)
    rng = random.Random(16)
    points, blocks = [], []
    while len(points) < n:
        p = {"SING.det_s": rng.uniform(0.012, 0.024), "TF.lambda_max": rng.uniform(0.0005, 0.02),
             "TF.T_lambda": rng.uniform(0.05, 0.6)}
        try:
            blocks.append(study.block(p))
        except GridError:
            continue
        points.append(p)
    return points, blocks


def _without_wall(s: dict) -> dict:
    return {k: v for k, v in s.items() if k not in ("sim_wall_s", "trace_sha256", "trace_bytes")}


def test_batch_equals_single_runs(built, tmp_path: Path) -> None:
    from orc.sim.simulate import simulate
    from orc.sweep.local import run_chunk

    compiled, binary = built
    points, blocks = _points(compiled, 20)
    keep = {0, 7, 19}
    batch = run_chunk(str(binary), [(i, b, i in keep) for i, b in enumerate(blocks)], jobs=2, t_max=T_MAX,
                      traces=str(tmp_path / "traces"))
    assert sorted(batch) == list(range(20))
    for i, block in enumerate(blocks):
        single = simulate(binary, tmp_path / f"single{i}", quiet=True, t_max=T_MAX, params=block)
        assert _without_wall(batch[i]) == _without_wall(single), f"point {i}: {points[i]}"
        if i in keep:
            assert (tmp_path / "traces" / str(i) / "trace.csv").read_bytes() == \
                (tmp_path / f"single{i}" / "trace.csv").read_bytes()
    # the points differ: the study is not 20 copies of one run
    assert len({json.dumps(_without_wall(s), sort_keys=True) for s in batch.values()}) == 20


def test_a_set_value_reaches_the_run(built, tmp_path: Path) -> None:
    """The value in the file is the one the binary uses: det_s = 0 never detects, as the
    untreated spec; a det_s above |det J(q0)| detects at t = 0."""
    from orc.sim.simulate import simulate

    compiled, binary = built
    text = compiled.files["params.txt"]
    assert "SING.det_s 1 0.025\n" in text
    off = simulate(binary, tmp_path / "off", quiet=True, t_max=T_MAX, params=text.replace("SING.det_s 1 0.025", "SING.det_s 1 0.0"))
    on = simulate(binary, tmp_path / "on", quiet=True, t_max=T_MAX, params=text.replace("SING.det_s 1 0.025", "SING.det_s 1 1.0"))
    assert off["t_detect"] is None and on["t_detect"] == 0.0


@pytest.mark.parametrize("edit,message", [
    (lambda t: t.replace("SING.det_s 1 0.025", "SING.det_s 2 0.025"), "fewer values than its count"),
    (lambda t: t.replace("SING.det_s 1 0.025", "SING.det_s 1 0.025 7"), "more values than its count"),
    (lambda t: t.replace("SING.det_s", "SING.det_x"), "expected 'SING.det_s'"),
    (lambda t: t.replace("SING.det_s 1 0.025", "SING.det_s 1 nan"), "is not a number"),
    (lambda t: "orc-params 1 0000000000000000" + t[t.index(" ", 15):], "is not this simulator's"),
    (lambda t: t.replace("\nend\n", "\n"), "expected 'end'"),
    (lambda t: t + "extra\n", "text after 'end'"),
    (lambda t: "\n".join(line for line in t.splitlines() if not line.startswith("PR.q0")) + "\n", "fewer slots"),
], ids=["count-short", "count-long", "key", "nan", "shape", "no-end", "trailing", "missing-slot"])
def test_a_bad_parameter_file_is_refused_before_the_run(built, tmp_path: Path, edit, message) -> None:
    compiled, binary = built
    bad = tmp_path / "params.txt"
    bad.write_text(edit(compiled.files["params.txt"]))
    trace = tmp_path / "trace.csv"
    r = subprocess.run([str(binary), "--params", str(bad), "--trace", str(trace), "--summary",
                        str(tmp_path / "s.json"), "--quiet"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert not trace.exists() and not (tmp_path / "s.json").exists()


def test_run_time_values_share_a_build_structural_ones_do_not() -> None:
    """The build key (orc.sim.build.build_inputs) of every run-time --set is the spec's own;
    a structural --set (a model option that selects code) changes it; `orc run` says which."""
    import os

    from orc.classes.runtime_params import rebuild_reason
    from orc.codegen.render import content_hash
    from orc.pipeline import compile_file
    from orc.sim.build import build_inputs

    os.chdir(ROOT)
    base = compile_file(SPEC)
    key = content_hash(build_inputs(base.files))
    for s in ("SING.det_s=0.01", "TF.lambda_max=0.02", "TF.T_lambda=300ms", "TF.v_max=0.002 rad",
              "CO.k=10", "PR.q0=[0.0, -1.5, 1.5, 0.0, -1.5, 0.0] rad", "TG.durations=[1 s, 2 s]",
              "LIM.margin=0.01 rad", "PREC.eps=0.02"):
        c = compile_file(SPEC, [s])
        assert content_hash(build_inputs(c.files)) == key, s
        assert c.files["params.txt"] != base.files["params.txt"], s
        assert "no rebuild" in rebuild_reason(c.task, [s], True)
    c = compile_file(SPEC, ["TF.y_filter=tick"])
    assert content_hash(build_inputs(c.files)) != key
    assert "TF.y_filter: structural" in rebuild_reason(c.task, ["TF.y_filter=tick"], False)
