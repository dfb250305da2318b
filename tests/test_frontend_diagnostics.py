"""Every wrong spec of tests/diagnostics gives exactly its golden `.stderr` and exit status.

The goldens are written by scripts/golden_diagnostics.py (`make golden`), never by hand; this
test regenerates them in memory and compares.
"""
from __future__ import annotations

import difflib
import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("golden_diagnostics", ROOT / "scripts" / "golden_diagnostics.py")
golden = importlib.util.module_from_spec(_spec)  # type: ignore[arg-type]
_spec.loader.exec_module(golden)  # type: ignore[union-attr]

CASES = golden.cases()
HEADER = re.compile(r"^[^ :][^:]*:\d+:\d+: (error|warning|note): \S")


def _id(case: Path) -> str:
    return case.name


def test_there_are_enough_cases() -> None:
    assert len(CASES) >= 35


def test_every_golden_has_its_case() -> None:
    stale = {p.name for p in golden.CASE_DIR.glob("*.stderr")} - {golden.golden_path(c).name for c in CASES}
    assert not stale, f"goldens without a case: {sorted(stale)}"


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_diagnostics_match_golden(case: Path) -> None:
    text, code = golden.run_case(case)
    target = golden.golden_path(case)
    expected = target.read_text(encoding="utf-8") if target.exists() else ""
    if text != expected:
        diff = "".join(difflib.unified_diff(expected.splitlines(True), text.splitlines(True),
                                            str(target.relative_to(ROOT)), "orc check (now)"))
        pytest.fail(f"{diff}\nrun `make golden` and review git diff")
    has_error = any(re.match(r"^\S+:\d+:\d+: error: ", line) for line in text.splitlines())
    assert code == (1 if has_error else 0)


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_diagnostics_are_well_formed(case: Path) -> None:
    """Headers `path:line:col: severity: message`, a source line and a caret under each."""
    lines = golden.golden_path(case).read_text(encoding="utf-8").splitlines()
    assert lines, "a wrong spec must produce at least one diagnostic"
    headers = [i for i, line in enumerate(lines) if HEADER.match(line)]
    assert headers and headers[0] == 0
    for i in headers:
        message = lines[i].split(": ", 2)[2]
        assert not message.endswith("."), lines[i]
        assert message[0].islower() or message[0] in "'-", lines[i]
        assert re.match(r"^ +\d+ \| ", lines[i + 1]) and re.match(r"^ +\| *\^+$", lines[i + 2]), lines[i]
    summary = [line for line in lines if line.endswith("generated.")]
    assert len(summary) <= 1
    assert "Traceback" not in "\n".join(lines) and "/work/" not in "\n".join(lines)


def test_warning_alone_exits_zero() -> None:
    text, code = golden.run_case(golden.CASE_DIR / "events_unhandled_warning.rt")
    assert code == 0 and ": warning: " in text and ": error: " not in text


def test_cases_cover_every_check() -> None:
    """One wrong spec per check the front end promises (the issue's list)."""
    texts = "\n".join(golden.golden_path(c).read_text(encoding="utf-8") for c in CASES)
    for needle in ("syntax error: unexpected", "expected ';'", "unexpected end of file",
                   "duplicate module", "duplicate port", "duplicate event", "duplicate parameter",
                   "duplicate name 'AID_V5'", "duplicate import", "unknown module 'KINE'",
                   "has no port 'err'", "unknown event", "unknown robot 'R4'",
                   "lacks the required port", "lacks the required parameter",
                   "has no parameter 'gain'", "must be true or false", "is not connected",
                   "is already driven by", "jointvec (7), 'C.v' is vec6 (6)",
                   "event ports connect only", "'sync/sync' is a rendezvous",
                   "must be a multiple of", "'period' of 'A' must be positive",
                   "is not a multiple of the base tick", "is longer than its period",
                   "unknown processor", "no observer emits event", "handled nowhere",
                   "names its recovery task", "unknown recovery robot task",
                   "has no parameter 'stiffness'", "is not tunable", "empty joint range",
                   "'mass' must not be negative", "not symmetric", "not positive definite",
                   "'period' of 'TF' must be in 's', found 'm'", "import cycle", "no such file",
                   "outside the project root", "is a C++ keyword", "is not a valid identifier",
                   "clashes with event", "unknown module class"):
        assert needle in texts, needle
