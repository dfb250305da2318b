"""Coverage-guided fuzzing of the front end in CI (issue 10, item 7): tests/fuzz/fuzz_frontend.py
under atheris (libFuzzer), seeded from specs/, the diagnostics goldens and the Esterel tests,
for ORC_FUZZ_SECONDS (20 in `make test`, 600 in `make fuzz`); and every input that once crashed
orc, kept in tests/fuzz/regressions/, replayed."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "tests" / "fuzz" / "fuzz_frontend.py"
REGRESSIONS = sorted((ROOT / "tests" / "fuzz" / "regressions").iterdir())
SEEDS = [ROOT / "specs", ROOT / "tests" / "diagnostics", ROOT / "tests" / "esterel"]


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
    seconds = int(os.environ.get("ORC_FUZZ_SECONDS", "20"))
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    cmd = [sys.executable, str(TARGET), f"-max_total_time={seconds}", "-timeout=20", "-rss_limit_mb=2048",
           f"-artifact_prefix={tmp_path}/", str(corpus), *map(str, SEEDS)]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=seconds + 120)
    crashes = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-", "oom-")))
    assert r.returncode == 0 and not crashes, r.stderr[-3000:]
    done = re.search(r"Done (\d+) runs", r.stderr)
    assert done and int(done.group(1)) > 100
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "fuzz.txt").write_text(f"{done.group(1)} inputs in {seconds} s, "
                                             f"{len(list(corpus.iterdir()))} new corpus entries, no crash\n")
