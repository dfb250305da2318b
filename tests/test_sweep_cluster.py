"""`orc sweep --cluster` (issue 16, item 5): a study on a Dask LocalCluster of 2 worker
processes, one of them killed (SIGKILL) while the study runs: every grid point is in
sweep.csv exactly once, and its row equals the same point run locally."""
from __future__ import annotations

import csv
import os
import signal
from pathlib import Path

import pytest
from sim_runs import ROOT

distributed = pytest.importorskip("distributed")

SPEC = "specs/shoulder_2.rt"
T_MAX = 0.6  # s per run: short, the chunks are what the test is about


def _plan(tmp: Path, cluster: str):
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sweep.points import Study
    from orc.sweep.study import Options, prepare

    os.chdir(ROOT)
    compiled = compile_file(SPEC)
    opt = Options(["SING.det_s=0.01:0.03:6", "TF.lambda_max=0.001,0.01"], t_max=T_MAX, cluster=cluster, chunk=1)
    plan = prepare(Study(SPEC, compiled, [], str(ROOT)), opt)
    assert not isinstance(plan, list), plan
    binary, _ = build(compiled.files)
    return plan, opt, binary


def test_a_lost_worker_loses_no_point(tmp_path: Path) -> None:
    from distributed import LocalCluster

    from orc.sweep.study import execute, finish

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        plan, opt, binary = _plan(tmp_path, cluster.scheduler_address)
        pids = [w.process.process.pid for w in cluster.workers.values()]
        killed: list[int] = []
        after: list[int] = []  # chunks that arrived after the kill

        def kill_one(results: dict) -> None:
            if killed:
                after.append(len(results))
            else:  # after the first chunk: the other chunks are queued or running
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        rows = execute(plan, opt, binary, tmp_path / "study", on_chunk=kill_one)
        finish(plan, opt, rows, tmp_path / "study")
    assert killed and len(after) >= 1  # killed mid-study
    got = [int(r["index"]) for r in csv.DictReader((tmp_path / "study" / "sweep.csv").open())]
    assert got == list(range(12))  # every point once, in index order
    # the rows are the runs' own: the same points run locally
    from orc.sweep.local import run_chunk

    local = run_chunk(str(binary), [(i, b, False) for i, b in enumerate(plan.blocks)], 2, T_MAX)
    by_index = {int(r["index"]): r for r in csv.DictReader((tmp_path / "study" / "sweep.csv").open())}
    for i, s in local.items():
        assert float(by_index[i]["max_pos_err"]) == s["max_pos_err"], i
