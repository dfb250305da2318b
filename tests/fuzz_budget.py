"""A fuzz target of tests/fuzz/ run for a fixed budget under atheris (libFuzzer), shared by
tests/test_fuzz*.py: the budget is the target's own variable, else ORC_FUZZ_SECONDS (`make
fuzz`), else its default (`make test`); any crash, timeout or out-of-memory libFuzzer reports,
or fewer inputs tried than the floor, fails the test."""
from __future__ import annotations

import importlib
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]
FUZZ = ROOT / "tests" / "fuzz"
LIBFUZZER_LIMITS = ("-timeout=20", "-rss_limit_mb=2048")  # per input: s; the process: MB


@dataclass(frozen=True)
class Outcome:
    inputs: int  # tried in the budget
    entries: int  # new corpus entries
    seconds: int


def target(name: str) -> ModuleType:
    """tests/fuzz/<name>.py, imported (its run_one replays an input without atheris)."""
    sys.path.insert(0, str(FUZZ))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.pop(0)


def budget(variable: str, default: int) -> int:
    return int(os.environ.get(variable) or os.environ.get("ORC_FUZZ_SECONDS") or default)


def limits(extra: tuple[str, ...] = ()) -> str:
    """The libFuzzer limits as docs/reliability.md quotes them."""
    return " ".join((*LIBFUZZER_LIMITS, *extra))


def fuzz(name: str, corpora: list[Path], tmp_path: Path, seconds: int, min_inputs: int,
         extra: tuple[str, ...] = ()) -> Outcome:
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    cmd = [sys.executable, str(FUZZ / f"{name}.py"), f"-max_total_time={seconds}", *LIBFUZZER_LIMITS, *extra,
           f"-artifact_prefix={tmp_path}/", str(corpus), *map(str, corpora)]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=seconds + 180)
    crashes = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-", "oom-")))
    assert r.returncode == 0 and not crashes, r.stderr[-3000:]
    done = re.search(r"Done (\d+) runs", r.stderr)
    assert done and int(done.group(1)) > min_inputs, r.stderr[-3000:]
    return Outcome(int(done.group(1)), len(list(corpus.iterdir())), seconds)
