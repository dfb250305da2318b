"""Trace goldens: every experiment, treated (whole run) and untreated (up to
UNTREATED_GOLDEN_T, the runs being chaotic after the singular instant), every 10th control
instant, compared numerically (rtol TRACE_RTOL, atol TRACE_ATOL; text columns exactly).
Rewritten by `make golden` (scripts/golden_traces.py)."""
from __future__ import annotations

import numpy as np
import pytest
from sim_runs import EXPERIMENTS, ROOT, TRACE_ATOL, TRACE_RTOL, VARIANTS, run

CASES = [(e, s) for e in EXPERIMENTS for s in VARIANTS]


@pytest.mark.parametrize("exp,suffix", CASES, ids=[f"{e}{s}" for e, s in CASES])
def test_trace_matches_golden(exp: str, suffix: str) -> None:
    import sys

    sys.path.insert(0, str(ROOT / "scripts"))
    from golden_traces import golden_rows

    gold = (ROOT / "tests" / "traces" / f"{exp}{suffix}.csv").read_text().splitlines()
    new = golden_rows(run(exp, suffix) / "trace.csv", suffix).splitlines()
    assert gold[0] == new[0], "columns changed; run `make golden` and review git diff"
    assert len(gold) == len(new), "row count changed; run `make golden` and review git diff"
    for a, b in zip(gold[1:], new[1:]):
        fa, fb = a.split(","), b.split(",")
        assert fa[-2:] == fb[-2:], f"state/events differ at t={fa[0]}"
        x, y = np.array(fa[:-2], float), np.array(fb[:-2], float)
        assert np.allclose(x, y, rtol=TRACE_RTOL, atol=TRACE_ATOL), \
            f"t={fa[0]}: max diff {np.abs(x - y).max()}; run `make golden` and review git diff"
