"""Mutated real specs never crash orc: exit 0 or 1, and every diagnostic is well formed.

Mutations of specs/*.rt, the template and the robot files: deleted, duplicated and swapped
tokens, truncations, random bytes, huge numbers and deep nesting. Each mutant is written over
its original in a copy of specs/ (so its `use` lines still resolve) and checked in-process
with `orc.cli.main`; a few mutants also run as real subprocesses.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orc.cli.arguments import main

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs").rglob("*")
                 if p.suffix in (".rt", ".robot"))
TOKEN = re.compile(r"\s+|[A-Za-z_][A-Za-z0-9_]*|\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\"[^\"\n]*\"|//[^\n]*|.",
                   re.DOTALL)
HEADER = re.compile(r"^[^:]+:\d+:\d+: (error|warning|note): ")
GUTTER = re.compile(r"^ +(\d+ )?\| ")
SUMMARY = re.compile(r"^\d+ errors? generated\.$")
# deadline: a hang detector, not a speed test (a loaded 2-core CI machine runs a case 10x slower)
FUZZ = settings(max_examples=500, deadline=30000, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
HUGE = ("1e999", "-1e999", "9" * 400, "1e-400", "0.0", "-0", "123456789012345678901234567890",
        "1e308 * 1e308", "pi/0")


@pytest.fixture(scope="module")
def tree(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A copy of specs/, the current directory while the fuzzed checks run."""
    root = tmp_path_factory.mktemp("fuzz")
    shutil.copytree(ROOT / "specs", root / "specs")
    here = os.getcwd()
    os.chdir(root)
    yield root
    os.chdir(here)


def tokens(text: str) -> list[str]:
    return TOKEN.findall(text)


@st.composite
def mutants(draw: st.DrawFn) -> tuple[str, bytes]:
    """(relative path of a real spec, mutated content)."""
    path = draw(st.sampled_from(SOURCES))
    toks = tokens((ROOT / path).read_text(encoding="utf-8"))
    kind = draw(st.sampled_from(("delete", "duplicate", "swap", "truncate", "bytes", "huge", "nest")))
    i = draw(st.integers(0, len(toks) - 1))
    j = draw(st.integers(0, len(toks) - 1))
    if kind == "delete":
        del toks[i:i + draw(st.integers(1, 3))]
    elif kind == "duplicate":
        toks.insert(i, toks[i])
    elif kind == "swap":
        toks[i], toks[j] = toks[j], toks[i]
    elif kind == "huge":
        numbers = [k for k, t in enumerate(toks) if t[:1].isdigit()] or [i]
        toks[draw(st.sampled_from(numbers))] = draw(st.sampled_from(HUGE))
    elif kind == "nest":
        depth = draw(st.sampled_from((50, 199, 201, 3000)))
        opener, closer = draw(st.sampled_from((("[", "]"), ("(", ")"), ("-", ""), ("{", "}"))))
        toks.insert(i, opener * depth + "1" + closer * depth)
    text = "".join(toks).encode("utf-8")
    if kind == "truncate":
        text = text[:draw(st.integers(0, len(text)))]
    elif kind == "bytes":
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.binary(min_size=1, max_size=8)) + text[at:]
    return path, text


def run_in_process(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


def assert_well_formed(code: int, stderr: str) -> None:
    assert code in (0, 1), stderr
    assert "Traceback" not in stderr
    lines = [line for line in stderr.split("\n") if line]
    for line in lines:
        if not (HEADER.match(line) or GUTTER.match(line) or SUMMARY.match(line)):
            pytest.fail(f"malformed diagnostic line {line!r} in:\n{stderr}")
    has_error = any(HEADER.match(line) and ": error: " in line for line in lines)
    assert code == (1 if has_error else 0), stderr


def _check_mutant(root: Path, path: str, text: bytes) -> None:
    target = root / path
    original = target.read_bytes()
    target.write_bytes(text)
    try:
        tops = [path] if path.endswith(".rt") and "common" not in path else ["specs/shoulder_2.rt"]
        for top in tops:
            assert_well_formed(*run_in_process(["check", top]))
    finally:
        target.write_bytes(original)


@FUZZ
@given(mutants())
def test_mutated_specs_give_diagnostics_not_tracebacks(tree: Path, mutant: tuple[str, bytes]) -> None:
    _check_mutant(tree, *mutant)


@settings(max_examples=40, deadline=30000, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(alphabet=st.sampled_from(list("[](){};:.=-+*/^,\"abTMq01 \n")), max_size=200))
def test_random_text_gives_diagnostics_not_tracebacks(tree: Path, text: str) -> None:
    (tree / "specs" / "random.rt").write_text(text, encoding="utf-8")
    assert_well_formed(*run_in_process(["check", "specs/random.rt"]))


@settings(max_examples=40, deadline=30000, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=40))
def test_random_set_values_give_diagnostics(tree: Path, value: str) -> None:
    code, err = run_in_process(["dump", "--stage", "ir", "specs/wrist_2.rt", "--set", value])
    assert_well_formed(code, err)


@pytest.mark.parametrize("kind", ["truncate", "nest", "bytes"])
def test_mutants_as_real_subprocesses(tmp_path: Path, kind: str) -> None:
    """The console entry point itself (a real process, its exit status and stderr)."""
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    target = tmp_path / "specs" / "shoulder_2.rt"
    text = target.read_bytes()
    mutated = {"truncate": text[: len(text) // 2], "nest": text + b"const z = " + b"[" * 5000 + b";",
               "bytes": text[:100] + b"\xff\xfe\x00" + text[100:]}[kind]
    target.write_bytes(mutated)
    proc = subprocess.run([sys.executable, "-m", "orc", "check", "specs/shoulder_2.rt"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=60, check=False)
    assert proc.returncode == 1
    assert_well_formed(proc.returncode, proc.stderr)
