"""`orc check` is bounded and linear in the size of a task (issue 30, finding 17).

The bounds of orc/check/size.py each give one diagnostic, at the first item past them, and
stop the work there. Linearity is checked by counting, never by timing: the lines of orc's
own code executed (a trace function counting `line` events in orc/) for tasks of 0, N and 2N
items; the second N items cost as many lines as the first for linear work, up to three times
as many for quadratic (each loop fixed here, a scan of every module per module, made it more
than 1.25 at these sizes). bench/bench_check_scaling.py measures the times of the same tasks
(`make bench`).
"""
from __future__ import annotations

import importlib.util
import os
import re
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any

import pytest

from orc.check import size as check_size
from orc.diagnostics import DiagnosticSink, render_all
from orc.pipeline import check_file, check_loaded, load
from orc.project.config import ProjectError, load_project

ROOT = Path(__file__).resolve().parents[1]
ORC = str(ROOT / "orc")
_spec = importlib.util.spec_from_file_location("bench_check_scaling", ROOT / "bench" / "bench_check_scaling.py")
assert _spec is not None and _spec.loader is not None
bench: Any = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)
LINEAR = 1.25  # the largest growth (below) that passes as linear: 1 is linear, 3 quadratic


@pytest.fixture(autouse=True)
def _checker_not_its_cache(monkeypatch: pytest.MonkeyPatch) -> None:
    """The lines counted are the checker's: a front-end cache hit would run none of them."""
    monkeypatch.setenv("ORC_FRONT_CACHE", "0")


@contextmanager
def counted_lines() -> Iterator[list[int]]:
    """Count the lines of orc's code run inside the block (frames of other code not traced)."""
    count = [0]

    def local(frame: FrameType, event: str, arg: object) -> Callable[..., object] | None:
        if event == "line":
            count[0] += 1
        return local

    def trace(frame: FrameType, event: str, arg: object) -> Callable[..., object] | None:
        return local if frame.f_code.co_filename.startswith(ORC) else None

    sys.settrace(trace)
    try:
        yield count
    finally:
        sys.settrace(None)


def _checked_lines(folder: Path, spec: str) -> int:
    """Lines of orc run to check `spec` once loaded (its automaton not built: orc/esterel's growth
    is bounded by MAX_EVENTS, not linear), with no diagnostic but warnings."""
    bench.write_project(folder, spec)
    here = os.getcwd()
    os.chdir(folder)
    try:
        sink = DiagnosticSink()
        loaded = load("task.rt", sink, None)  # the parser's work, linear, outside the count
        with counted_lines() as count:
            _program, diagnostics = check_loaded(loaded, "task.rt", automata=False)
            render_all(diagnostics, loaded.sources)
    finally:
        os.chdir(here)
    assert not sink.has_errors and all(d.severity.value == "warning" for d in diagnostics), diagnostics[:2]
    return count[0]


def growth(lines: Callable[[int], int], n: int) -> float:
    """(L(2n) - L(n)) / (L(n) - L(0)) for L(k), the lines run for k items: 1 for linear work
    (a + b k), towards 3 for quadratic (a + b k + c k^2); the task's own part, a, cancels."""
    base, small, large = lines(0), lines(n), lines(2 * n)
    return (large - small) / (small - base)


@pytest.mark.parametrize("make, n", [("plain_spec", 100), ("module_spec", 100), ("via_spec", 100)],
                         ids=["modules", "events", "via points"])
def test_check_work_is_linear_in_the_items(make: str, n: int, tmp_path: Path) -> None:
    fewest = 2 if make == "via_spec" else 0  # a trajectory goes through 2 frames at least

    def lines(k: int) -> int:
        return _checked_lines(tmp_path / str(k), getattr(bench, make)(max(k, fewest)))

    ratio = growth(lines, n)
    assert ratio < LINEAR, f"{make}: {ratio:.2f} times the lines for the second {n} items than for the first"


def _toml_lines(folder: Path, n: int) -> tuple[int, int]:
    bench.write_project(folder, bench.module_spec(0), bench.toml_errors(n))
    with counted_lines() as count:
        with pytest.raises(ProjectError) as err:
            load_project(folder / "orc.toml")
        text = render_all(err.value.diagnostics, err.value.sources)
    return count[0], text.count(": error: unknown key 'bogus")


def test_orc_toml_errors_are_located_and_rendered_in_linear_work(tmp_path: Path) -> None:
    counts = {k: _toml_lines(tmp_path / str(k), k) for k in (1, 150, 300)}
    assert [errors for _, errors in counts.values()] == [1, 150, 300]
    ratio = (counts[300][0] - counts[150][0]) / (counts[150][0] - counts[1][0])
    assert ratio < LINEAR, f"{ratio:.2f} times the lines for the second 150 errors than for the first"


def _checked(spec: str, folder: Path) -> tuple[Any, dict[str, Any], list[Any]]:
    bench.write_project(folder, spec)
    here = os.getcwd()
    os.chdir(folder)
    try:
        return check_file("task.rt")
    finally:
        os.chdir(here)


def _first_error(spec: str, folder: Path) -> tuple[str, list[str]]:
    """The one error of `spec`, rendered, and the spec's lines."""
    _program, sources, diagnostics = _checked(spec, folder)
    errors = [d for d in diagnostics if d.severity.value == "error"]
    assert len(errors) == 1, [d.message for d in errors[:3]]
    return render_all(errors, sources), spec.split("\n")


def test_a_task_past_the_module_bound_is_one_error_at_the_first_module_past_it(tmp_path: Path) -> None:
    spec = bench.plain_spec(check_size.MAX_MODULES)  # the template's own modules come first
    lines = spec.split("\n")
    declared = [m.group(2) for t in lines if (m := re.match(r"\s*(module|plant|observer) (\w+) :", t))]
    name = declared[check_size.MAX_MODULES]
    at = next(i for i, t in enumerate(lines, 1) if t.startswith(f"  module {name} "))
    text, _ = _first_error(spec, tmp_path)
    assert text.split("\n")[:3] == [
        f"task.rt:{at}:10: error: a robot task has at most {check_size.MAX_MODULES} modules: '{name}' is one "
        f"more (here {len(declared)}; split the task)", f"{at:5d} | {lines[at - 1]}", "      |          " + "^" * len(name)]


def test_a_task_past_the_event_bound_is_one_error_and_no_automaton(tmp_path: Path,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    import orc.pipeline

    extra = check_size.MAX_EVENTS + 5
    monkeypatch.setattr(check_size, "MAX_EVENTS", 10**6)
    program, _, _ = _checked(bench.module_spec(extra), tmp_path / "lifted")
    # the template's own events, then lim0, lim1, ... (orc's built-in fault events not counted)
    total = sum(1 for e in program.tasks[0].events if not e.name.startswith("orc_"))
    monkeypatch.undo()
    built: list[object] = []
    monkeypatch.setattr(orc.pipeline, "automaton_builds", lambda module: built.append(module))
    text, lines = _first_error(bench.module_spec(extra), tmp_path / "bounded")
    name = f"lim{check_size.MAX_EVENTS - (total - extra)}"
    at = next(i for i, t in enumerate(lines, 1) if f"emits {name};" in t)
    col = lines[at - 1].index(f"emits {name};") + len("emits ") + 1
    assert text.split("\n")[0] == (f"task.rt:{at}:{col}: error: a robot task has at most {check_size.MAX_EVENTS} "
                                   f"events: '{name}' is one more (here {total}; combine them, or split the task)")
    assert built == []  # the task's automaton, which grows with its events, is not built


def test_a_list_past_the_bound_is_one_error_at_its_first_element_past_it(tmp_path: Path,
                                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(check_size, "MAX_LIST_ITEMS", 44)  # the real bound, 10,000 frames, parses for seconds
    text, lines = _first_error(bench.via_spec(45), tmp_path)
    at = next(i for i, t in enumerate(lines, 1) if t.startswith("  TG.via = ["))
    frames = lines[at - 1]
    col = frames.index("[[", len("  TG.via = [") + 1)
    for _ in range(43):
        col = frames.index("[[", col + 2)
    assert text.split("\n")[0] == (f"task.rt:{at}:{col + 1}: error: a list holds at most 44 elements "
                                   "(here 45): this is the first one past the bound")


def test_a_task_past_the_bound_on_same_release_waits_is_one_error_at_the_first_past_it(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each `async/sync` link between modules of one period is a release jitter of the holistic
    analysis; three of them with the bound lowered to 2: the error is at the third."""
    spec = bench.plain_spec(0)
    for link in ("KIN.x -> TF.x", "KIN.x -> JD.x", "DIF.J -> TF.J"):
        assert f"  {link} : async/async;" in spec
        spec = spec.replace(f"  {link} : async/async;", f"  {link} : async/sync;")
    _program, _sources, diagnostics = _checked(spec, tmp_path / "within")
    assert not [d for d in diagnostics if d.severity.value == "error"]  # 3 waits, the bound 64
    monkeypatch.setattr(check_size, "MAX_SYNC_WAITS", 2)
    text, lines = _first_error(spec, tmp_path / "past")
    at = next(i for i, t in enumerate(lines, 1) if t.startswith("  DIF.J -> TF.J"))
    assert text.split("\n")[:2] == [
        f"task.rt:{at}:3: error: a robot task has at most 2 same-release waits ('async/sync' or 'sync/sync' "
        "links between modules of one period and offset): this is one more (here 3; use 'async/async', "
        "or split the task)", f"{at:5d} | {lines[at - 1]}"]
