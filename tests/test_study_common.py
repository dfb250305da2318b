"""Fast tests of the parameter-study code (scripts/study_*.py, docs/studies.md): the pure
helpers on synthetic data, the study grids, the study specs (`orc check`, and equal to what
`scripts/study_timing.py --write-specs` writes), and the generated blocks of docs/studies.md.
No simulation is run here."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

import study_common as sc  # noqa: E402
import study_singularity  # noqa: E402
import study_timing  # noqa: E402


def test_pareto_front_minimises_both_coordinates() -> None:
    pts = [(1.0, 5.0), (2.0, 3.0), (3.0, 4.0), (4.0, 1.0), (2.0, 3.0), (5.0, 1.0), (0.5, 9.0)]
    # (3, 4) is dominated by (2, 3); (5, 1) by (4, 1); the duplicate (2, 3) is kept
    assert sc.pareto_front(pts) == [6, 0, 1, 4, 3]


def test_pareto_front_ignores_non_finite_and_handles_ties() -> None:
    pts = [(math.nan, 0.0), (1.0, math.inf), (1.0, 2.0), (1.0, 3.0)]
    assert sc.pareto_front(pts) == [2]
    assert sc.pareto_front([]) == []
    assert sc.pareto_front([(1.0, 1.0)]) == [0]


def test_pareto_front_against_brute_force() -> None:
    import random

    rng = random.Random(3)
    for _ in range(50):
        pts = [(rng.randint(0, 6) * 1.0, rng.randint(0, 6) * 1.0) for _ in range(12)]
        front = set(sc.pareto_front(pts))
        for i, p in enumerate(pts):
            dominated = any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in pts)
            assert (i in front) == (not dominated)


def test_crossing_threshold_fires_first_at_the_index() -> None:
    v = [0.20, 0.19, 0.195, 0.18, 0.10, 0.05, 0.12]
    thr = sc.crossing_threshold(v, 4)
    assert thr == pytest.approx(0.14)
    first = next(i for i, x in enumerate(v) if x < thr)
    assert first == 4
    with pytest.raises(ValueError):
        sc.crossing_threshold(v, 2)  # 0.195 is not below min(0.20, 0.19)
    with pytest.raises(ValueError):
        sc.crossing_threshold(v, 0)


def test_max_abs_error_matches_instants_by_microsecond() -> None:
    ref = {0: (0.0, 0.0, 0.0), 10000: (1.0, 0.0, 0.0), 20000: (2.0, 0.0, 0.0)}
    t = [0.0, 0.01, 0.015, 0.02]
    xyz = [(0.0, 0.0, 0.0), (1.0, 0.003, 0.0), (9.0, 9.0, 9.0), (2.0, 0.0, 0.004)]
    emax, efin, n = sc.max_abs_error(t, xyz, ref)  # 0.015 s is not in ref: skipped
    assert n == 3
    assert emax == pytest.approx(0.004)
    assert efin == pytest.approx(0.004)
    assert math.isnan(sc.max_abs_error([0.5], [(0, 0, 0)], ref)[0])


def test_table_and_number_formatting() -> None:
    t = sc.md_table(["a", "b"], [[1, "x"], ["2.50", None]])
    assert t.splitlines() == ["| a | b |", "|---|---|", "| 1 | x |", "| 2.50 | None |"]
    with pytest.raises(ValueError):
        sc.md_table(["a"], [[1, 2]])
    assert sc.fmt(None) == "-" and sc.fmt(math.nan) == "-" and sc.fmt(1.236) == "1.24"
    assert sc.fmt_g(0.0) == "0" and sc.fmt_g(1e-4) == "0.0001" and sc.fmt_g(0.05) == "0.05"
    assert sc.mm(0.0462) == "46.2"


def test_replace_block_keeps_markers_and_the_rest() -> None:
    doc = "intro\n<!-- BEGIN x -->\nold\n<!-- END x -->\nafter\n<!-- BEGIN y -->\n<!-- END y -->\n"
    new = sc.replace_block(doc, "x", "new 1\nnew 2\n")
    assert new == ("intro\n<!-- BEGIN x -->\nnew 1\nnew 2\n<!-- END x -->\nafter\n"
                   "<!-- BEGIN y -->\n<!-- END y -->\n")
    assert sc.replace_block(new, "y", "z") .endswith("<!-- BEGIN y -->\nz\n<!-- END y -->\n")
    with pytest.raises(ValueError):
        sc.replace_block(doc, "missing", "z")


def test_event_times_match_whole_words() -> None:
    tr = {"t": [0.0, 0.01, 0.02], "events": ["start sing_in", "", "sing_in_x T1_sing_in"]}
    assert sc.event_times(tr, "sing_in") == [0.0]


def test_singularity_grid_includes_the_paper_setting_and_stays_small() -> None:
    for exp, (lam, ds, _) in study_singularity.PAPER.items():
        g = study_singularity.grid(exp)
        assert (lam, ds) in g and (0.0, ds) in g
        assert len(g) == len(set(g)) <= 20
        assert sum(1 for la, _ in g if la == 0) == 1  # lambda_max = 0: det_s plays no role


def test_timing_specs_are_the_generated_ones_and_check() -> None:
    for exp in study_timing.EXPS:
        path = study_timing.spec_path(exp)
        assert path.read_text() == study_timing.spec_text(exp), \
            f"{path} is stale: run scripts/study_timing.py --write-specs"
    # study_timing's own specs (specs/studies/timing_implementation.rt, of scripts/study_implementation.py,
    # overloads a processor on purpose: its warnings are the point)
    specs = sorted(str(study_timing.spec_path(e).relative_to(ROOT)) for e in study_timing.EXPS)
    assert specs
    proc = subprocess.run([sys.executable, "-m", "orc", "check", *specs], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "warning" not in proc.stdout + proc.stderr


def test_docs_have_every_generated_block() -> None:
    doc = sc.DOCS.read_text()
    names = [f"singularity_{e}" for e in study_singularity.PAPER] + ["robustness", "detection",
                                                                       "timing"]
    for name in names:
        assert f"<!-- BEGIN {name} -->" in doc and f"<!-- END {name} -->" in doc, name
    for png in sc.PNG_DIR.glob("*.png"):
        assert png.stat().st_size < 120_000, png
