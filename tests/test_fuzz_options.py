"""Coverage-guided fuzzing of the command-line option texts (issue 30): tests/fuzz/fuzz_options.py
under atheris (libFuzzer), seeded from tests/fuzz/seeds_options/ (the option texts of the repo's
docs, scripts and tests, and the defects of issue 30), for ORC_FUZZ_SECONDS_OPTIONS (5 by
default: CI stays fast; longer by hand); every seed is also replayed without atheris. The budget's
run checks docs/reliability.md's "option fuzzing" block (tests/doc_blocks.py)."""
from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest
from doc_blocks import check_block
from fuzz_budget import budget, fuzz, limits, target

ROOT = Path(__file__).resolve().parents[1]
SEEDS = ROOT / "tests" / "fuzz" / "seeds_options"
SEED_FILES = sorted(SEEDS.iterdir())
DEFAULT_SECONDS = 5
MIN_INPUTS = 100


@pytest.mark.parametrize("path", SEED_FILES, ids=[p.name for p in SEED_FILES])
def test_every_seed_gives_diagnostics(path: Path) -> None:
    target("fuzz_options").run_one(path.read_bytes())


def test_the_seeds_reach_every_option() -> None:
    options = Counter(p.read_text(encoding="utf-8").partition("\n")[0] for p in SEED_FILES)
    assert set(options) == set(target("fuzz_options").OPTIONS)


def test_fuzz_the_option_texts_for_a_fixed_budget(tmp_path: Path) -> None:
    run = fuzz("fuzz_options", [SEEDS], tmp_path, budget("ORC_FUZZ_SECONDS_OPTIONS", DEFAULT_SECONDS), MIN_INPUTS)
    if run.seconds == DEFAULT_SECONDS:  # a longer budget by hand is not the page's
        _check_doc(run.inputs, run.entries)


def _check_doc(inputs: int, entries: int) -> None:
    """docs/reliability.md's block: the budget and the seeds exactly; the inputs tried, which
    depend on the machine, written only under ORC_WRITE_DOCS=1, else held to the floor."""
    options = Counter(p.read_text(encoding="utf-8").partition("\n")[0] for p in SEED_FILES)
    seeds = ", ".join(f"`{o}` {n}" for o, n in sorted(options.items()))
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s (`ORC_FUZZ_SECONDS_OPTIONS`), no crash, timeout or "
            f"out-of-memory (libFuzzer's `{limits()}`). Seeds: `{SEEDS.relative_to(ROOT)}/` "
            f"({len(SEED_FILES)} files, each replayed on every run: {seeds}). On the machine that last wrote "
            f"this page: {{inputs}} inputs tried in the budget, {{entries}} new corpus entries (every run "
            f"asserts more than {MIN_INPUTS} inputs).")
    recorded = check_block("option fuzzing", "tests/test_fuzz_options.py", body,
                           {"inputs": f"{inputs:,}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
