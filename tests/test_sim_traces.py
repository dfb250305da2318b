"""Trace goldens through `orc test`'s code path (orc/project/): the runs of the repository's
orc.toml (every experiment treated, whole run; untreated up to 1 s, the runs being chaotic
after the singular instant; the Robot-procedures of specs/procedures/, whole runs), every 10th control instant, numbers within the file's tolerance,
`state` and `events` exactly. Rewritten by `make golden` (scripts/golden_traces.py)."""
from __future__ import annotations

from pathlib import Path

import pytest
from sim_runs import EXPERIMENTS, ROOT, VARIANTS

from orc.project.config import RunConfig, load_project
from orc.project.runner import check, compile_run, simulate_run

PROJECT = load_project(ROOT / "orc.toml")


@pytest.mark.parametrize("run", PROJECT.runs, ids=[r.name for r in PROJECT.runs])
def test_trace_matches_golden(run: RunConfig, tmp_path: Path) -> None:
    diffs = check(PROJECT, simulate_run(compile_run(PROJECT, run), tmp_path))
    assert not diffs, "\n".join(f"{d.file}: {d.message}" for d in diffs) + \
        "\nrun `make golden` and review git diff"


def test_the_project_lists_every_experiment_and_variant() -> None:
    """orc.toml's runs are the experiments and variants the other golden tests use, and every
    Robot-procedure of specs/procedures/ (whole runs)."""
    want = {(f"{e}{s}", f"specs/{e}.rt", tuple(sets)) for e in EXPERIMENTS for s, sets in VARIANTS.items()}
    want |= {(f"procedure_{p.stem}", f"specs/procedures/{p.name}", ())
             for p in (ROOT / "specs" / "procedures").glob("*.rt")}
    assert {(r.name, r.spec, r.sets) for r in PROJECT.runs} == want
    assert all((r.until_s == 1.0) == bool(r.sets) and r.decimation == 10 for r in PROJECT.runs)
    assert all(PROJECT.golden("trace", r.name) == ROOT / "tests" / "traces" / f"{r.name}.csv"
               for r in PROJECT.runs)


def test_the_project_uses_the_shared_window_and_tolerance() -> None:
    from sim_runs import TRACE_ATOL, TRACE_RTOL, UNTREATED_GOLDEN_T

    run = next(r for r in PROJECT.runs if r.sets)
    assert run.until_s == UNTREATED_GOLDEN_T
    assert PROJECT.tolerance(run, "q1", "rad") == PROJECT.tolerance(run, "detJ", "1")
    assert (PROJECT.units["default"].abs, PROJECT.units["default"].rel) == (TRACE_ATOL, TRACE_RTOL)
