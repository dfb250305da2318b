"""docs/reliability.md's list of sanitizer runs, from the registry the runs themselves use
(tests/sanitizers.py): every test or fixture that builds with a sanitizer takes its flags from
there and is registered with what it checks. Nothing is built here: the runs are the tests'
own, each in its file's worker."""
from __future__ import annotations

import ast
import importlib
from pathlib import Path

import sanitizers
from doc_blocks import check_block

TESTS = Path(__file__).resolve().parent
FLAGS = {"ASAN_UBSAN_CXXFLAGS", "ASAN_UBSAN_LDFLAGS", "ASAN_UBSAN_ARGS", "TSAN_ARGS"}


def _sources() -> dict[str, str]:
    return {p.stem: p.read_text(encoding="utf-8") for p in sorted(TESTS.glob("*.py")) if p.name not in ("sanitizers.py", Path(__file__).name)}


def _users(source: str) -> set[str]:
    """The functions of a test file that use a sanitizer's flags, each decorated or not."""
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef) and any(isinstance(n, ast.Name) and n.id in FLAGS for n in ast.walk(node)):
            found.add(node.name)
    return found


def _decorated(source: str) -> set[str]:
    return {node.name for node in ast.walk(ast.parse(source)) if isinstance(node, ast.FunctionDef)
            and any(isinstance(d, ast.Call) and getattr(d.func, "id", "") == "sanitized" for d in node.decorator_list)}


def test_every_sanitizer_build_is_registered() -> None:
    """No test names a sanitizer flag itself, and every function that uses the registry's flags
    is registered: the page's list cannot miss a run."""
    for name, source in _sources().items():
        assert "-fsanitize" not in source, f"tests/{name}.py: take the flags from tests/sanitizers.py"
        assert _users(source) <= _decorated(source), f"tests/{name}.py: register the run with @sanitized(...)"


def test_reliability_doc_sanitizer_runs() -> None:
    """The table of sanitizer runs in docs/reliability.md lists the registry (ORC_WRITE_DOCS=1
    rewrites it: review with git diff)."""
    users = sorted(name for name, source in _sources().items() if "@sanitized(" in source)
    for name in users:
        importlib.import_module(name)  # registers its runs (already imported in its own worker)
    runs = sorted({r.test: r for r in sanitizers.REGISTRY}.values(), key=lambda r: (r.sanitizers, r.test))
    assert {r.test.split("::")[0] for r in runs} == {f"tests/{n}.py" for n in users}
    rows = ["| test | `-fsanitize=` | what is built | what the run checks |", "|---|---|---|---|"]
    rows += [f"| `{r.test}` | {r.sanitizers} | {r.builds} | {r.checks} |" for r in runs]
    flags = (f"Flags (tests/sanitizers.py): `{sanitizers.ASAN_UBSAN_CXXFLAGS}` with orc's toolchain, "
             f"`{' '.join(sanitizers.ASAN_UBSAN_ARGS)}` for a test driver, `{' '.join(sanitizers.TSAN_ARGS)}`.")
    check_block("sanitizer runs", "tests/test_sanitizer_runs.py", "\n".join([flags, "", *rows]))
