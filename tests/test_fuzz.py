"""Coverage-guided fuzzing of the front end in CI (issue 10, item 7): tests/fuzz/fuzz_frontend.py
under atheris (libFuzzer), seeded from specs/, the diagnostics goldens and the Esterel tests,
for ORC_FUZZ_FRONTEND_SECONDS or ORC_FUZZ_SECONDS (20 in `make test`, 600 in `make fuzz`; tests/fuzz_budget.py); and every input that once crashed
orc, kept in tests/fuzz/regressions/, replayed. The budget's run checks docs/reliability.md's
fuzzing block (tests/doc_blocks.py)."""
from __future__ import annotations

from pathlib import Path

import pytest
from doc_blocks import check_block
from fuzz_budget import budget, fuzz, limits, target

ROOT = Path(__file__).resolve().parents[1]
REGRESSIONS = sorted((ROOT / "tests" / "fuzz" / "regressions").iterdir())
SEEDS = [ROOT / "specs", ROOT / "tests" / "diagnostics", ROOT / "tests" / "esterel"]
DEFAULT_SECONDS = 20
MIN_INPUTS = 100


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.name for p in REGRESSIONS])
def test_regression_inputs_give_diagnostics(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fuzz_frontend = target("fuzz_frontend")
    for name, value in fuzz_frontend.SMALL_LIMITS.items():
        monkeypatch.setenv(name, value)
    fuzz_frontend.run_one(path.read_bytes())


def test_fuzz_the_front_end_for_a_fixed_budget(tmp_path: Path) -> None:
    run = fuzz("fuzz_frontend", SEEDS, tmp_path, budget("ORC_FUZZ_FRONTEND_SECONDS", DEFAULT_SECONDS), MIN_INPUTS)
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "fuzz.txt").write_text(f"{run.inputs} inputs in {run.seconds} s, {run.entries} new corpus "
                                             "entries, no crash\n")
    if run.seconds == DEFAULT_SECONDS:  # `make fuzz`'s longer budget is not the page's
        _check_doc(run.inputs, run.entries)


def _check_doc(inputs: int, entries: int) -> None:
    """docs/reliability.md's fuzzing block: the budget, the seeds and the regression inputs
    exactly; the inputs tried, which depend on the machine, written only under ORC_WRITE_DOCS=1
    and otherwise held to the floor this test asserts."""
    seeds = ", ".join(f"`{d.relative_to(ROOT)}/` ({sum(1 for p in d.rglob('*') if p.is_file())} files)" for d in SEEDS)
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s, no crash, timeout or out-of-memory (libFuzzer's "
            f"`{limits()}`). Seed corpora (read recursively by libFuzzer): {seeds}. "
            f"Regression inputs replayed on every run ({len(REGRESSIONS)}, `tests/fuzz/regressions/`): "
            f"{', '.join(f'`{p.name}`' for p in REGRESSIONS)}. On the machine that last wrote this page: "
            f"{{inputs}} inputs tried in the budget, {{entries}} new corpus entries (every run asserts more "
            f"than {MIN_INPUTS} inputs).")
    recorded = check_block("fuzzing", "tests/test_fuzz.py", body, {"inputs": f"{inputs:,}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
