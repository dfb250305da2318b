"""Coverage-guided fuzzing of what orc reads back of a project (issue 30): tests/fuzz/fuzz_project.py
under atheris (libFuzzer) for ORC_FUZZ_PROJECT_SECONDS (5 by default), seeded from
tests/fuzz/seeds_project/ (copies of the repo's orc.toml files, a summary, a trace, a manifest)
and examples/golden_suite/ (its orc.toml and goldens); the inputs that once crashed orc, kept in
tests/fuzz/seeds_project/crashes/, replayed. The budget's run checks docs/reliability.md's
"project fuzzing" block (tests/doc_blocks.py), as tests/test_fuzz.py does for the front end.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from doc_blocks import check_block
from fuzz_budget import budget, fuzz, limits, target

ROOT = Path(__file__).resolve().parents[1]
SEED_DIR = ROOT / "tests" / "fuzz" / "seeds_project"
CRASHES = sorted((SEED_DIR / "crashes").iterdir())
SEEDS = [SEED_DIR, ROOT / "examples" / "golden_suite"]
DEFAULT_SECONDS = 5
MIN_INPUTS = 50
EXTRA_LIMITS = ("-max_len=16384",)  # bytes an input


@pytest.mark.parametrize("path", CRASHES, ids=[p.name for p in CRASHES])
def test_inputs_that_crashed_are_diagnostics_now(path: Path) -> None:
    target("fuzz_project").run_one(path.read_bytes())


def test_fuzz_the_project_files_for_a_fixed_budget(tmp_path: Path) -> None:
    run = fuzz("fuzz_project", SEEDS, tmp_path, budget("ORC_FUZZ_PROJECT_SECONDS", DEFAULT_SECONDS), MIN_INPUTS,
               EXTRA_LIMITS)
    if run.seconds == DEFAULT_SECONDS:  # a longer budget is not the page's
        _check_doc(run.inputs, run.entries)


def _files(d: Path) -> int:
    return sum(1 for p in d.rglob("*") if p.is_file())


def _check_doc(inputs: int, entries: int) -> None:
    """docs/reliability.md's project fuzzing block: the budget, the seeds and the crash inputs
    exactly; the inputs tried (machine-dependent) written only under ORC_WRITE_DOCS=1."""
    seeds = (f"`{SEED_DIR.relative_to(ROOT)}/` ({_files(SEED_DIR)} files), `{SEEDS[1].relative_to(ROOT)}/` "
             "(its orc.toml, specs and goldens: not counted here, they change with the goldens)")
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s, no crash, timeout or out-of-memory (libFuzzer's "
            f"`{limits(EXTRA_LIMITS)}`). Seed corpora (read recursively): {seeds}. Inputs that "
            f"crashed orc, replayed on every run ({len(CRASHES)}, `tests/fuzz/seeds_project/crashes/`): "
            f"{', '.join(f'`{p.name}`' for p in CRASHES)}. On the machine that last wrote this page: "
            f"{{inputs}} inputs tried in the budget, {{entries}} new corpus entries (every run asserts more "
            f"than {MIN_INPUTS} inputs).")
    recorded = check_block("project fuzzing", "tests/test_fuzz_project.py", body,
                           {"inputs": f"{inputs:,}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
