"""`orc sweep` (issue 16, item 4): bad grids are diagnostics before anything is built or run;
a small study writes one row per point equal to the point's own run, and its best row is the
least metric among the rows meeting the conditions (computed here from sweep.csv)."""
from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest
from sim_runs import ROOT, orc_sweep

from orc.cache_root import FRONT, ROOT_MARK

SPEC = "specs/shoulder_2.rt"


def _orc(args: list[str], cache: Path | None = None) -> subprocess.CompletedProcess:
    return orc_sweep(SPEC, args, cache)


@pytest.mark.parametrize("grid,message", [
    (["--grid", "SING.det_x=0:1:3"], "'SING.det_x' is not a parameter of task Shoulder2"),
    (["--grid", "TF.y_filter=tick,plant"], "'TF.y_filter' is structural"),
    (["--grid", "SING.det_s=-1:0.01:3"], "--grid[1]:1:12: error: 'SING.det_s' must not be negative"),
    (["--grid", "TF.T_lambda=0:1s:3"], "must be positive"),
    (["--grid", "SING.det_s=0:0.1"], "a range is A:B:N"),
    (["--grid", "SING.det_s=0:0.1:x"], "the count N"),
    (["--grid", "det_s=0.1"], "expected MODULE.PARAM"),
    (["--grid", "SING.det_s=0.01", "--subject-to", "max_qd<<5"], "--subject-to 'max_qd<<5'"),
    (["--grid", "SING.det_s=0.01", "--metric", "speed"], "--metric 'speed'"),
    (["--grid", "SING.det_s=0.01", "--set", "SING.det_s=0.02"], "both set (--set) and swept"),
], ids=["unknown", "structural", "checker-bound", "checker-positive", "syntax-range", "syntax-count",
        "syntax-target", "condition", "metric", "set-and-swept"])
def test_a_bad_study_is_refused_before_anything_runs(tmp_path: Path, grid: list[str], message: str) -> None:
    """A text wrong on its own (syntax, a comparison of none) is a usage error, exit 2; one the
    task refuses (its parameters, checker, columns) exit 1."""
    cache = tmp_path / "cache"
    r = _orc([*grid, "-o", str(tmp_path / "out")], cache)
    usage = any(w in message for w in ("a range is", "the count N", "expected MODULE.PARAM", "<<"))
    assert r.returncode == (2 if usage else 1) and "orc: error:" in r.stderr and message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    # nothing built (the front end's own caches, grammar/ and jinja/, and the cache root's marker may be), nothing written
    built = [p.name for p in cache.iterdir() if p.name not in (*FRONT, ROOT_MARK)] if cache.exists() else []
    assert built == [] and not (tmp_path / "out").exists()


def test_every_error_is_reported_at_once(tmp_path: Path) -> None:
    r = _orc(["--grid", "SING.det_x=0:1:3", "--grid", "TF.y_filter=tick", "--grid", "TF.T_lambda=-1s,1s",
              "-o", str(tmp_path / "out")], tmp_path / "cache")
    # three diagnostics in the options' texts (`--grid[k]:1:c: error:`), then the one summary line
    assert r.returncode == 1 and r.stderr.count(": error:") == 4, r.stderr
    assert [line.split(":")[0] for line in r.stderr.splitlines() if ": error:" in line] == \
        ["--grid[1]", "--grid[2]", "--grid[3]", "orc"], r.stderr


def test_a_small_study(tmp_path: Path) -> None:
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    out = tmp_path / "study"
    r = _orc(["--grid", "SING.det_s=0.015:0.025:2", "--grid", "TF.T_lambda=300ms,600ms", "--t-max", "1.5",
              "--metric", "max_pos_err", "--subject-to", "max_qd<5", "--subject-to", "t_detect>0.6",
              "-j", "2", "--trace", "3", "-o", str(out)])
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [int(x["index"]) for x in rows] == [0, 1, 2, 3]
    assert [(float(x["SING.det_s"]), float(x["TF.T_lambda"])) for x in rows] == \
        [(0.015, 0.3), (0.015, 0.6), (0.025, 0.3), (0.025, 0.6)]
    # each row is the run of its point alone (orc run --set, one process)
    os.chdir(ROOT)
    c = compile_file(SPEC, ["SING.det_s=0.025", "TF.T_lambda=600ms"])
    binary, cached = build(c.files)
    assert cached  # the study built the same binary
    alone = simulate(binary, tmp_path / "alone", quiet=True, t_max=1.5)
    assert float(rows[3]["max_pos_err"]) == alone["max_pos_err"]
    assert float(rows[3]["max_qd"]) == max(alone["max_qd"])  # a per-joint metric: its largest joint
    assert (out / "traces" / "3" / "trace.csv").read_bytes() == (tmp_path / "alone" / "trace.csv").read_bytes()
    ok = [x for x in rows if float(x["max_qd"]) < 5 and x["t_detect"] and float(x["t_detect"]) > 0.6]
    expected = min(ok, key=lambda x: float(x["max_pos_err"]))
    data = json.loads((out / "sweep.json").read_text())
    assert data["best"]["index"] == int(expected["index"])
    assert f"(point {expected['index']})" in r.stdout
    assert len(data["points"]) == 4 and (out / "pareto.png").stat().st_size > 1000
    assert (out / "heatmap_max_pos_err.png").is_file() and not (out / "sweep.partial.jsonl").exists()
    assert "\r" not in r.stderr  # piped: no progress bar
