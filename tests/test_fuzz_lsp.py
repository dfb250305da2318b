"""Coverage-guided fuzzing of `orc lsp`'s input stream (issue 30, item 18): tests/fuzz/fuzz_lsp.py
under atheris (libFuzzer), seeded with the LSP sessions of tests/fuzz/seeds_lsp/, for
ORC_FUZZ_LSP_SECONDS (5 in `make test`: CI stays fast); and every input that once made the
server fail, kept in tests/fuzz/regressions_lsp/, replayed. The budget's run checks
docs/reliability.md's block "lsp fuzzing" (tests/doc_blocks.py)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from doc_blocks import check_block

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "tests" / "fuzz" / "fuzz_lsp.py"
SEEDS = ROOT / "tests" / "fuzz" / "seeds_lsp"
REGRESSIONS = sorted((ROOT / "tests" / "fuzz" / "regressions_lsp").iterdir())
DEFAULT_SECONDS = 5
MIN_INPUTS = 50
LIBFUZZER_LIMITS = ["-timeout=20", "-rss_limit_mb=2048"]  # per input: s; the process: MB


def _target():  # type: ignore[no-untyped-def]
    sys.path.insert(0, str(TARGET.parent))
    try:
        import fuzz_lsp
    finally:
        sys.path.pop(0)
    return fuzz_lsp


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.name for p in REGRESSIONS])
def test_regression_streams_are_answered(path: Path) -> None:
    _target().run_one(path.read_bytes())


def test_the_seeds_are_valid_sessions() -> None:
    """Each seed, framed as it is, is read without a misframed message and every request in it
    is answered with a result (an error only where the seed means one)."""
    fuzz_lsp = _target()
    for seed in sorted(SEEDS.iterdir()):
        fuzz_lsp.run_one(seed.read_bytes())
    navigation = (SEEDS / "navigation.lsp").read_bytes()
    messages = fuzz_lsp.replay(navigation)
    answers = {m["id"]: m for m in messages if "id" in m and "method" not in m}
    assert all("result" in answers[i] for i in (1, 2, 3, 4, 5, 6, 90)), answers
    assert "SING" in answers[2]["result"]["contents"]["value"]  # the index reached the hover


def test_fuzz_the_stream_for_a_fixed_budget(tmp_path: Path) -> None:
    seconds = int(os.environ.get("ORC_FUZZ_LSP_SECONDS", str(DEFAULT_SECONDS)))
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    cmd = [sys.executable, str(TARGET), f"-max_total_time={seconds}", *LIBFUZZER_LIMITS,
           f"-artifact_prefix={tmp_path}/", str(corpus), str(SEEDS)]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=seconds + 120)
    crashes = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-", "oom-")))
    assert r.returncode == 0 and not crashes, r.stderr[-3000:]
    done = re.search(r"Done (\d+) runs", r.stderr)
    assert done and int(done.group(1)) > MIN_INPUTS
    inputs, entries = int(done.group(1)), len(list(corpus.iterdir()))
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "fuzz_lsp.txt").write_text(
        f"{inputs} inputs in {seconds} s ({inputs / seconds:.0f}/s), {entries} new corpus entries, no crash\n")
    if seconds == DEFAULT_SECONDS:  # a longer budget is not the page's
        _check_doc(inputs, seconds, entries)


def _check_doc(inputs: int, seconds: int, entries: int) -> None:
    """docs/reliability.md's block: the budget, the seeds and the regression streams exactly;
    the inputs tried, which depend on the machine, written only under ORC_WRITE_DOCS=1 and
    otherwise held to the floor this test asserts."""
    seeds = ", ".join(f"`{p.name}`" for p in sorted(SEEDS.iterdir()))
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s, no crash, timeout or out-of-memory (libFuzzer's "
            f"`{' '.join(LIBFUZZER_LIMITS)}`). Seed sessions (`tests/fuzz/seeds_lsp/`, "
            f"{len(list(SEEDS.iterdir()))}): {seeds}. Regression streams replayed on every run "
            f"({len(REGRESSIONS)}, `tests/fuzz/regressions_lsp/`): "
            f"{', '.join(f'`{p.name}`' for p in REGRESSIONS)}. On the machine that last wrote this page: "
            f"{{inputs}} inputs tried in the budget ({{rate}} a second, each run twice), {{entries}} new "
            f"corpus entries (every run asserts more than {MIN_INPUTS} inputs).")
    recorded = check_block("lsp fuzzing", "tests/test_fuzz_lsp.py", body,
                           {"inputs": f"{inputs:,}", "rate": f"{inputs / seconds:.0f}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
