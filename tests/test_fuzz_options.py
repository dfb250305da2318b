"""Coverage-guided fuzzing of the command-line option texts (issue 30): tests/fuzz/fuzz_options.py
under atheris (libFuzzer), seeded from tests/fuzz/seeds_options/ (the option texts of the repo's
docs, scripts and tests, and the defects of issue 30), for ORC_FUZZ_SECONDS_OPTIONS (5 by
default: CI stays fast; longer by hand); every seed is also replayed without atheris. The budget's
run checks docs/reliability.md's "option fuzzing" block (tests/doc_blocks.py)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from doc_blocks import check_block

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "tests" / "fuzz" / "fuzz_options.py"
SEEDS = ROOT / "tests" / "fuzz" / "seeds_options"
SEED_FILES = sorted(SEEDS.iterdir())
DEFAULT_SECONDS = 5
MIN_INPUTS = 100
LIBFUZZER_LIMITS = ["-timeout=20", "-rss_limit_mb=2048"]  # per input: s; the process: MB


def _target():  # type: ignore[no-untyped-def]
    sys.path.insert(0, str(TARGET.parent))
    try:
        import fuzz_options
    finally:
        sys.path.pop(0)
    return fuzz_options


@pytest.mark.parametrize("path", SEED_FILES, ids=[p.name for p in SEED_FILES])
def test_every_seed_gives_diagnostics(path: Path) -> None:
    _target().run_one(path.read_bytes())


def test_the_seeds_reach_every_option() -> None:
    options = Counter(p.read_text(encoding="utf-8").partition("\n")[0] for p in SEED_FILES)
    assert set(options) == set(_target().OPTIONS)


def test_fuzz_the_option_texts_for_a_fixed_budget(tmp_path: Path) -> None:
    seconds = int(os.environ.get("ORC_FUZZ_SECONDS_OPTIONS", str(DEFAULT_SECONDS)))
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    cmd = [sys.executable, str(TARGET), f"-max_total_time={seconds}", *LIBFUZZER_LIMITS,
           f"-artifact_prefix={tmp_path}/", str(corpus), str(SEEDS)]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=seconds + 180)
    crashes = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-", "oom-")))
    assert r.returncode == 0 and not crashes, r.stderr[-3000:]
    done = re.search(r"Done (\d+) runs", r.stderr)
    assert done and int(done.group(1)) > MIN_INPUTS, r.stderr[-3000:]
    if seconds == DEFAULT_SECONDS:  # a longer budget by hand is not the page's
        _check_doc(int(done.group(1)), len(list(corpus.iterdir())))


def _check_doc(inputs: int, entries: int) -> None:
    """docs/reliability.md's block: the budget and the seeds exactly; the inputs tried, which
    depend on the machine, written only under ORC_WRITE_DOCS=1, else held to the floor."""
    options = Counter(p.read_text(encoding="utf-8").partition("\n")[0] for p in SEED_FILES)
    seeds = ", ".join(f"`{o}` {n}" for o, n in sorted(options.items()))
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s (`ORC_FUZZ_SECONDS_OPTIONS`), no crash, timeout or "
            f"out-of-memory (libFuzzer's `{' '.join(LIBFUZZER_LIMITS)}`). Seeds: `{SEEDS.relative_to(ROOT)}/` "
            f"({len(SEED_FILES)} files, each replayed on every run: {seeds}). On the machine that last wrote "
            f"this page: {{inputs}} inputs tried in the budget, {{entries}} new corpus entries (every run "
            f"asserts more than {MIN_INPUTS} inputs).")
    recorded = check_block("option fuzzing", "tests/test_fuzz_options.py", body,
                           {"inputs": f"{inputs:,}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
