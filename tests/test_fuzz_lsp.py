"""Coverage-guided fuzzing of `orc lsp`'s input stream (issue 30, item 18): tests/fuzz/fuzz_lsp.py
under atheris (libFuzzer), seeded with the LSP sessions of tests/fuzz/seeds_lsp/, for
ORC_FUZZ_LSP_SECONDS (5 in `make test`: CI stays fast); and every input that once made the
server fail, kept in tests/fuzz/regressions_lsp/, replayed. The budget's run checks
docs/reliability.md's block "lsp fuzzing" (tests/doc_blocks.py)."""
from __future__ import annotations

from pathlib import Path

import pytest
from doc_blocks import check_block
from fuzz_budget import budget, fuzz, limits, target

ROOT = Path(__file__).resolve().parents[1]
SEEDS = ROOT / "tests" / "fuzz" / "seeds_lsp"
REGRESSIONS = sorted((ROOT / "tests" / "fuzz" / "regressions_lsp").iterdir())
DEFAULT_SECONDS = 5
MIN_INPUTS = 50


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.name for p in REGRESSIONS])
def test_regression_streams_are_answered(path: Path) -> None:
    target("fuzz_lsp").run_one(path.read_bytes())


def test_the_seeds_are_valid_sessions() -> None:
    """Each seed, framed as it is, is read without a misframed message and every request in it
    is answered with a result (an error only where the seed means one)."""
    fuzz_lsp = target("fuzz_lsp")
    for seed in sorted(SEEDS.iterdir()):
        fuzz_lsp.run_one(seed.read_bytes())
    navigation = (SEEDS / "navigation.lsp").read_bytes()
    messages = fuzz_lsp.replay(navigation)
    answers = {m["id"]: m for m in messages if "id" in m and "method" not in m}
    assert all("result" in answers[i] for i in (1, 2, 3, 4, 5, 6, 90)), answers
    assert "SING" in answers[2]["result"]["contents"]["value"]  # the index reached the hover


def test_fuzz_the_stream_for_a_fixed_budget(tmp_path: Path) -> None:
    run = fuzz("fuzz_lsp", [SEEDS], tmp_path, budget("ORC_FUZZ_LSP_SECONDS", DEFAULT_SECONDS), MIN_INPUTS)
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "fuzz_lsp.txt").write_text(
        f"{run.inputs} inputs in {run.seconds} s ({run.inputs / run.seconds:.0f}/s), {run.entries} new corpus "
        "entries, no crash\n")
    if run.seconds == DEFAULT_SECONDS:  # a longer budget is not the page's
        _check_doc(run.inputs, run.seconds, run.entries)


def _check_doc(inputs: int, seconds: int, entries: int) -> None:
    """docs/reliability.md's block: the budget, the seeds and the regression streams exactly;
    the inputs tried, which depend on the machine, written only under ORC_WRITE_DOCS=1 and
    otherwise held to the floor this test asserts."""
    seeds = ", ".join(f"`{p.name}`" for p in sorted(SEEDS.iterdir()))
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s, no crash, timeout or out-of-memory (libFuzzer's "
            f"`{limits()}`). Seed sessions (`tests/fuzz/seeds_lsp/`, "
            f"{len(list(SEEDS.iterdir()))}): {seeds}. Regression streams replayed on every run "
            f"({len(REGRESSIONS)}, `tests/fuzz/regressions_lsp/`): "
            f"{', '.join(f'`{p.name}`' for p in REGRESSIONS)}. On the machine that last wrote this page: "
            f"{{inputs}} inputs tried in the budget ({{rate}} a second, each run twice), {{entries}} new "
            f"corpus entries (every run asserts more than {MIN_INPUTS} inputs).")
    recorded = check_block("lsp fuzzing", "tests/test_fuzz_lsp.py", body,
                           {"inputs": f"{inputs:,}", "rate": f"{inputs / seconds:.0f}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
