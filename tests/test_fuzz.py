"""Coverage-guided fuzzing of the front end in CI (issue 10, item 7): tests/fuzz/fuzz_frontend.py
under atheris (libFuzzer), seeded from specs/, the diagnostics goldens and the Esterel tests,
for ORC_FUZZ_SECONDS (20 in `make test`, 600 in `make fuzz`); and every input that once crashed
orc, kept in tests/fuzz/regressions/, replayed. The budget's run checks docs/reliability.md's
fuzzing block (tests/doc_blocks.py)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from doc_blocks import check_block

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "tests" / "fuzz" / "fuzz_frontend.py"
REGRESSIONS = sorted((ROOT / "tests" / "fuzz" / "regressions").iterdir())
SEEDS = [ROOT / "specs", ROOT / "tests" / "diagnostics", ROOT / "tests" / "esterel"]
DEFAULT_SECONDS = 20
MIN_INPUTS = 100
LIBFUZZER_LIMITS = ["-timeout=20", "-rss_limit_mb=2048"]  # per input: s; the process: MB


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.name for p in REGRESSIONS])
def test_regression_inputs_give_diagnostics(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sys.path.insert(0, str(TARGET.parent))
    try:
        import fuzz_frontend
    finally:
        sys.path.pop(0)
    for name, value in fuzz_frontend.SMALL_LIMITS.items():
        monkeypatch.setenv(name, value)
    fuzz_frontend.run_one(path.read_bytes())


def test_fuzz_the_front_end_for_a_fixed_budget(tmp_path: Path) -> None:
    seconds = int(os.environ.get("ORC_FUZZ_SECONDS", str(DEFAULT_SECONDS)))
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    cmd = [sys.executable, str(TARGET), f"-max_total_time={seconds}", *LIBFUZZER_LIMITS,
           f"-artifact_prefix={tmp_path}/", str(corpus), *map(str, SEEDS)]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=seconds + 120)
    crashes = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-", "oom-")))
    assert r.returncode == 0 and not crashes, r.stderr[-3000:]
    done = re.search(r"Done (\d+) runs", r.stderr)
    assert done and int(done.group(1)) > MIN_INPUTS
    entries = len(list(corpus.iterdir()))
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "fuzz.txt").write_text(f"{done.group(1)} inputs in {seconds} s, {entries} new corpus entries, no crash\n")
    if seconds == DEFAULT_SECONDS:  # `make fuzz`'s longer budget is not the page's
        _check_doc(int(done.group(1)), entries)


def _check_doc(inputs: int, entries: int) -> None:
    """docs/reliability.md's fuzzing block: the budget, the seeds and the regression inputs
    exactly; the inputs tried, which depend on the machine, written only under ORC_WRITE_DOCS=1
    and otherwise held to the floor this test asserts."""
    seeds = ", ".join(f"`{d.relative_to(ROOT)}/` ({sum(1 for p in d.rglob('*') if p.is_file())} files)" for d in SEEDS)
    body = (f"Budget in `make test`: {DEFAULT_SECONDS} s, no crash, timeout or out-of-memory (libFuzzer's "
            f"`{' '.join(LIBFUZZER_LIMITS)}`). Seed corpora (read recursively by libFuzzer): {seeds}. "
            f"Regression inputs replayed on every run ({len(REGRESSIONS)}, `tests/fuzz/regressions/`): "
            f"{', '.join(f'`{p.name}`' for p in REGRESSIONS)}. On the machine that last wrote this page: "
            f"{{inputs}} inputs tried in the budget, {{entries}} new corpus entries (every run asserts more "
            f"than {MIN_INPUTS} inputs).")
    recorded = check_block("fuzzing", "tests/test_fuzz.py", body, {"inputs": f"{inputs:,}", "entries": str(entries)})
    assert int(recorded["inputs"].replace(",", "")) > MIN_INPUTS
