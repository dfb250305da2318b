"""The acceptance targets of the seven experiments (issue 4), on the session's runs.

Treated runs (the specs as written, the paper's parameters): no blow-up, no joint limit,
|qdot| < 10 rad/s; tracking within 2 cm (max) and 5 mm (final) where the paper calls it smooth
or satisfactory, except where docs/experiments.md documents that the paper's parameters cannot
meet it, in which case the documented alternative reading must meet it (or the miss must be
documented with its number). Untreated runs of the 'excessive' experiments: peaks at least 2x
the treated ones, or a T3 stop. The docs table is the script's output for these very runs.
"""
from __future__ import annotations

import re
import sys

import pytest
from sim_runs import EXPERIMENTS, ROOT, summary

sys.path.insert(0, str(ROOT / "scripts"))
from experiments_table import row  # noqa: E402

MAX_ERR, FINAL_ERR, MAX_QD = 0.02, 0.005, 10.0  # m, m, rad/s (issue 4)
EXCESSIVE = ("shoulder_2", "shoulder_3", "wrist_2", "wrist_3")  # the paper's word, untreated
# Targets the paper's parameters miss under every reading tried (docs/experiments.md "Not met").
MISSED_MAX = {"shoulder_2", "shoulder_3", "wrist_2", "wrist_3"}
MISSED_FINAL = {"shoulder_3"}
DOC = (ROOT / "docs" / "experiments.md").read_text()


@pytest.mark.parametrize("exp", EXPERIMENTS)
def test_treated_run_is_bounded_and_ends_normally(exp: str) -> None:
    s = summary(exp)
    assert s["end_reason"] == "good_end", s["end_reason"]
    assert max(s["max_qd"]) < MAX_QD
    assert s["warnings"] == 0


@pytest.mark.parametrize("exp", EXPERIMENTS)
def test_treated_tracking_meets_targets_or_the_miss_is_documented(exp: str) -> None:
    s = summary(exp)
    for key, limit, missed in (("max_pos_err", MAX_ERR, MISSED_MAX), ("final_pos_err", FINAL_ERR, MISSED_FINAL)):
        if exp in missed:
            assert s[key] > limit, f"{exp} now meets {key}: remove it from the documented misses"
            mm = f"{1e3 * s[key]:.1f}"
            assert re.search(rf"\| {exp} \|.*\| {re.escape(mm)} \|", DOC), f"{exp} {key} {mm} mm not in the doc table"
        else:
            assert s[key] < limit, f"{exp}: {key} = {s[key]:.4f} m"


@pytest.mark.parametrize("exp", EXCESSIVE)
def test_untreated_is_excessive(exp: str) -> None:
    t, u = summary(exp), summary(exp, "_untreated")
    qd_ratio = max(u["max_qd"]) / max(t["max_qd"])
    tau_ratio = max(a / max(b, 1e-9) for a, b in zip(u["max_tau"], t["max_tau"]))
    assert u["end_reason"].startswith("T3") or max(qd_ratio, tau_ratio) >= 2.0


@pytest.mark.parametrize("exp, sets, doc_text", [
    ("shoulder_2", ["TG.path=coordinates"], "`--set TG.path=coordinates` alone"),
    ("wrist_2", ["CO.k=30", "CO.mu=5"], "`--set CO.k=30 --set CO.mu=5`"),
])
def test_documented_settings_meet_the_targets(exp: str, sets: list[str], doc_text: str) -> None:
    """docs/experiments.md (from docs/targets.md): settings that meet what the paper's miss."""
    from sim_runs import run_with

    s = run_with(exp, sets)
    assert s["end_reason"] == "good_end"
    assert s["max_pos_err"] < MAX_ERR and s["final_pos_err"] < FINAL_ERR
    assert max(s["max_qd"]) < MAX_QD
    assert doc_text in DOC


def test_docs_table_is_the_scripts_output_for_these_runs() -> None:
    rows = [row(exp, summary(exp), summary(exp, "_untreated")) for exp in EXPERIMENTS]
    for r in rows:
        assert r in DOC, f"docs/experiments.md is stale; rerun scripts/experiments_table.py:\n{r}"
