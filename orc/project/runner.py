"""Running a project's runs and checking or recording their goldens (what `orc test` and the
pytest plugin share).

Compiles happen one after the other in the calling thread with the project root as the
current directory (spec paths in banners stay relative, so a project can move); builds and
simulations, subprocesses, go in parallel over `jobs` threads into a temporary folder.
"""
from __future__ import annotations

import contextlib
import json
import tempfile
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..codegen.names import CodegenError
from ..codegen.render import content_hash
from ..compiler import TaskChoiceError, compile_file
from ..diagnostics import CompileError, render_all
from ..files import ReadError, read_text_file, write_tree
from ..sim.build import BuildError, build
from ..sim.run import RunError, simulate
from .compare import (
    Difference,
    compare_code,
    compare_events,
    compare_summary,
    compare_trace,
    decimate,
    event_sequence,
    summary_view,
)
from .config import Project, RunConfig


@dataclass
class Outcome:
    """The new results of one run (or the error that stopped it)."""

    run: RunConfig
    error: str = ""
    files: dict[str, str] = field(default_factory=dict)
    code_hash: str = ""
    trace: str = ""  # decimated as the run declares
    events: str = ""  # the state and event sequence of the whole trace
    summary: dict[str, Any] = field(default_factory=dict)
    described: dict[str, Any] = field(default_factory=dict)  # trace.json
    seconds: float = 0.0  # wall time of its compile, build and simulation


def compile_run(project: Project, run: RunConfig) -> Outcome:
    start = time.monotonic()
    with contextlib.chdir(project.root):  # this thread only: compiles are not parallel
        try:
            c = compile_file(run.spec, run.sets, run.task, str(project.root), run.horizon_us,
                             robots=project.use_robots())
        except CompileError as err:
            return Outcome(run, error=render_all(err.diagnostics, err.sources))
        except (TaskChoiceError, CodegenError) as err:
            return Outcome(run, error=f"orc: error: {err}")
    return Outcome(run, files=c.files, code_hash=content_hash(c.files),
                   described=json.loads(c.files.get("trace.json", "{}")), seconds=time.monotonic() - start)


_LOCKS: dict[str, threading.Lock] = {}
_LOCKS_GUARD = threading.Lock()


def _build_once(files: dict[str, str], code_hash: str) -> Path:
    """Two runs with the same code (a different `until` or tolerance) in two threads of this
    process would share the build's temporary folder (`<key>.tmp-<pid>`): one builds, the
    other then finds it in the cache."""
    with _LOCKS_GUARD:
        lock = _LOCKS.setdefault(code_hash, threading.Lock())
    with lock:
        return build(files)[0]


def simulate_run(outcome: Outcome, work: Path) -> Outcome:
    if outcome.error:
        return outcome
    start = time.monotonic()
    try:
        binary = _build_once(outcome.files, outcome.code_hash)
        summary = simulate(binary, work, quiet=True)
    except BuildError as err:
        outcome.error = f"the generated code did not build:\n{err}"
        return outcome
    except (RunError, OSError) as err:
        outcome.error = str(err)
        return outcome
    full = (work / "trace.csv").read_text()
    outcome.trace = decimate(full, outcome.run.decimation, outcome.run.until_s)
    outcome.events = event_sequence(full, outcome.run.until_s)
    outcome.summary = summary
    outcome.seconds += time.monotonic() - start
    return outcome


def execute(project: Project, runs: list[RunConfig], work: Path, jobs: int = 1,
            done: Callable[[Outcome], None] | None = None) -> list[Outcome]:
    """Every run's outcome, in the order given; `done` is called as each one finishes."""
    compiled = [compile_run(project, r) for r in runs]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(simulate_run, o, work / o.run.name) for o in compiled]
        out = []
        for f in futures:
            out.append(f.result())
            if done is not None:
                done(out[-1])
    return out


def _shown(project: Project, p: Path) -> str:
    try:
        return p.relative_to(project.file.parent).as_posix()
    except ValueError:
        return str(p)


GOLDEN_LIMIT = 1024 * 1024 * 1024  # bytes of one golden file


def _text(p: Path) -> str:
    """A golden's text; ReadError for a named pipe, a device, a folder, a file too large or not
    UTF-8 (refused before reading: orc/files.py read_text_file, never waited on)."""
    try:
        return read_text_file(str(p), GOLDEN_LIMIT)
    except ReadError as err:
        raise ReadError(f"'{p}': {err}") from None


def _read(p: Path | None) -> str | None:
    return _text(p).strip() if p is not None and p.is_file() else None


def _code(p: Path) -> dict[str, str]:
    return {f.relative_to(p).as_posix(): _text(f) for f in sorted(p.rglob("*")) if f.is_file()}


def check(project: Project, o: Outcome) -> list[Difference]:
    """Every difference between a run's outcome and its goldens (empty: it passes)."""
    if o.error:
        return [Difference(o.run.spec, o.error)]
    name, out = o.run.name, []
    tol = lambda col, unit: project.tolerance(o.run, col, unit)
    units = {c["name"]: c["unit"] for c in o.described.get("columns", [])}
    parts = {part: project.golden(part, name) for part in ("trace", "summary", "code")}
    missing = [(_shown(project, p)) for p in parts.values()
               if p is not None and not p.exists()]
    if missing:
        return [Difference(m, "no golden recorded (run `orc test --update` and review it)") for m in missing]
    try:
        out += _compare_goldens(project, o, parts, units, tol)
    except (ReadError, ValueError) as err:  # a golden that is a pipe, a folder, not JSON
        return [Difference(name, f"cannot read a golden: {err}")]
    return [d for d in out if d.message.strip()]


def _compare_goldens(project: Project, o: Outcome, parts: dict[str, Path | None], units: dict[str, str],
                     tol: Callable[[str, str], Any]) -> list[Difference]:
    out: list[Difference] = []
    if (p := parts["trace"]) is not None:
        out += compare_trace(_text(p), o.trace, units, tol, _shown(project, p))
        events = p.with_name("events.csv")
        if p.name == "trace.csv" and events.exists():
            out += compare_events(_text(events), o.events, _shown(project, events))
    if (p := parts["summary"]) is not None:
        out += compare_summary(json.loads(_text(p)), o.summary, o.described, tol, _shown(project, p))
    if (p := parts["code"]) is not None:
        out += compare_code(_code(p), o.files, _read(p.with_name(p.name + ".sha256")),
                            o.code_hash, _shown(project, p))
    return out


def record(project: Project, o: Outcome) -> list[str]:
    """Write a run's goldens; the names of the files that changed (nothing when it failed)."""
    if o.error:
        return []
    changed: list[str] = []
    texts: dict[Path, str] = {}
    if (p := project.golden("trace", o.run.name)) is not None:
        texts[p] = o.trace
        if p.name == "trace.csv":  # a folder of its own: the event sequence beside the trace
            texts[p.with_name("events.csv")] = o.events
    if (p := project.golden("summary", o.run.name)) is not None:
        texts[p] = json.dumps(summary_view(o.summary), indent=1) + "\n"
    if (p := project.golden("code", o.run.name)) is not None:
        changed += [_shown(project, p / n) for n in write_tree(o.files, p, prune=True)]
        texts[p.with_name(p.name + ".sha256")] = o.code_hash + "\n"
    for path, text in texts.items():
        changed += [_shown(project, path)] if write_tree({path.name: text}, path.parent) else []
    return changed


def temporary_work() -> tempfile.TemporaryDirectory[str]:
    return tempfile.TemporaryDirectory(prefix="orc-test-")
