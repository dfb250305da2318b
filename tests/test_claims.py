"""Section 5 of RR-2654 claim by claim (tests/reference/claims.py): each claim that holds is an
assertion that fails when it stops holding; each claim that does not hold is asserted not to
hold, so that a change of verdict also fails here and the docs are updated. The table of
docs/experiments.md is scripts/claims_table.py's output for these very runs.

The runs are those of the suite (tests/sim_runs.py caches them per process): the 14 runs of the
seven experiments plus one run per alternative reading of scripts/claims_table.ALTERNATIVES.
"""
from __future__ import annotations

import functools
import sys

import pytest
from sim_runs import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from claims_table import BEGIN, END, block, document, evaluate  # noqa: E402
from reference.claims import CLAIMS  # noqa: E402

# The verdict of every claim under orc's default readings ("holds", "fails") or the
# alternative reading under which it holds (scripts/claims_table.ALTERNATIVES).
EXPECTED = {
    "s1.detect": "holds", "s1.on_z1": "holds", "s1.no_error": "holds", "s1.x6": "holds",
    "s2.y_flat": "holds", "s2.u_sing": "holds", "s2.u_axes": "holds", "s2.detect": "holds",
    "s2.lambda": "holds", "s2.point_A": "holds", "s2.qd1": "fails", "s2.qd4": "fails",
    "s2.feasible": "holds", "s2.smooth": "path=coordinates",
    "s3.u_excessive": "holds", "s3.detect": "holds", "s3.lambda": "holds", "s3.on_z1": "holds",
    "s3.z_up": "holds", "s3.feasible": "holds", "s3.satisfactory": "orc posture option",
    "w1.q5": "holds", "w1.smooth": "holds",
    "w2.u_axes": "holds", "w2.detect": "holds", "w2.lambda": "holds", "w2.feasible": "holds",
    "w3.u_axes": "holds", "w3.detect": "holds", "w3.lambda": "holds", "w3.detJ": "holds",
    "w3.q5": "holds", "w3.feasible": "holds",
    "el.q3": "fails", "el.q3_settled": "holds", "el.detJ": "fails", "el.detJ_settled": "holds",
    "el.smooth": "holds", "el.tracked": "holds",
}
BY_KEY = {c.key: c for c in CLAIMS}


@functools.cache
def results(key: str) -> dict:
    return evaluate(BY_KEY[key])


def test_every_claim_has_an_expected_verdict() -> None:
    assert sorted(EXPECTED) == sorted(BY_KEY)


@pytest.mark.parametrize("key", list(EXPECTED))
def test_claim_verdict(key: str) -> None:
    res, want = results(key), EXPECTED[key]
    text, ok = res["default"]
    if want == "holds":
        assert ok, f"{key} no longer holds: orc {text} ({BY_KEY[key].tolerance})"
    else:
        assert not ok, f"{key} now holds under the default readings ({text}): update EXPECTED and the docs"
        if want != "fails":
            assert res[want][1], f"{key} no longer holds under {want}: {res[want][0]}"


def test_docs_claims_table_is_the_scripts_output_for_these_runs() -> None:
    doc = (ROOT / "docs" / "experiments.md").read_text()
    assert BEGIN in doc and END in doc
    assert block(document()) in doc, "docs/experiments.md claims table is stale; rerun scripts/claims_table.py --write-docs"
