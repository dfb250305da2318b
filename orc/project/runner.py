"""Running a project's runs and checking or recording their goldens (what `orc test` and the
pytest plugin share).

Compiles happen one after the other in the calling thread with the project root as the
current directory (spec paths in banners stay relative, so a project can move); builds and
simulations, subprocesses, go in parallel over `jobs` threads into a temporary folder.
"""
from __future__ import annotations

import contextlib
import json
import os
import tempfile
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..codegen.render import content_hash
from ..cpp_names import CodegenError
from ..diagnostics import CompileError, render_all
from ..files import ReadError
from ..pipeline import TaskChoiceError, compile_file
from ..release import __version__
from ..sim.build import BuildError, build
from ..sim.simulate import RunError, simulate
from . import golden_store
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
from .config import GOLDEN_PARTS, Project, RunConfig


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


ORC_OWN = "orc/"  # orc's runtime folder in the generated tree: its headers and the classes' verbatim copies


def user_files(files: dict[str, str]) -> dict[str, str]:
    """The generated files that are the project's: orc's own runtime headers (`orc/*.hpp`,
    orc/codegen/render.py runtime_files) change with orc, not with the project, and are left
    out of the goldens."""
    return {n: t for n, t in files.items() if not n.startswith(ORC_OWN)}


def version_line() -> str:
    return f"orc {__version__}"


def _shown(project: Project, p: Path) -> str:
    return golden_store.shown(project.file.parent, p)


def check(project: Project, o: Outcome, update: bool = False) -> list[Difference]:
    """Every difference between a run's outcome and its goldens (empty: it passes). Goldens of
    another orc version: one line saying so, and with `update` (listing what changed) the rest."""
    if o.error:
        return [Difference(o.run.spec, o.error)]
    parts = {k: p for k in GOLDEN_PARTS if (p := project.golden(k, o.run.name)) is not None}
    for p in parts.values():  # not even whether it exists, through a link
        try:
            golden_store.check_path(project.file.parent, p)
        except golden_store.GoldenError as err:
            return [Difference(_shown(project, p), f"cannot read the golden: {err}")]
    missing = {k: p for k, p in parts.items() if not os.path.lexists(p)}
    if missing and len(missing) == len(parts):  # a first recording
        return [Difference(_shown(project, p), NO_GOLDEN) for p in missing.values()]
    out = _part(project, parts["version"], lambda p: _version(project, p)) if "version" in parts else []
    if out and not update:
        return out
    out += [Difference(_shown(project, p), NO_GOLDEN) for k, p in missing.items() if k != "version"]
    out += _compare_goldens(project, o, {k: p for k, p in parts.items() if k not in missing})
    return [d for d in out if d.message.strip()]


NO_GOLDEN = "no golden recorded (run `orc test --update` and review it)"


def _version(project: Project, p: Path) -> list[Difference]:
    """One line when the goldens were recorded by another orc (or one before versions were kept)."""
    base, now = project.file.parent, version_line()
    recorded = golden_store.read(base, p, golden_store.SMALL_LIMIT).strip() if os.path.lexists(p) else ""
    if recorded == now:
        return []
    was = recorded.splitlines()[0][:60] if recorded else "an orc that kept no version"
    return [Difference(_shown(project, p), f"recorded with {was}, now {now}: review with --update")]


def _compare_goldens(project: Project, o: Outcome, parts: dict[str, Path]) -> list[Difference]:
    base, out = project.file.parent, []
    tol = lambda col, unit: project.tolerance(o.run, col, unit)
    units = {c["name"]: c["unit"] for c in o.described.get("columns", [])}
    def trace(p: Path) -> list[Difference]:
        return compare_trace(golden_store.read(base, p), o.trace, units, tol, _shown(project, p))
    def events(p: Path) -> list[Difference]:
        return compare_events(golden_store.read(base, p), o.events, _shown(project, p))
    def summary(p: Path) -> list[Difference]:
        return compare_summary(golden_store.read_json(base, p), o.summary, o.described, tol, _shown(project, p))
    def code(p: Path) -> list[Difference]:
        return compare_code(_golden_code(base, p), user_files(o.files), _shown(project, p), project.ulps)
    if "trace" in parts:
        out += _part(project, parts["trace"], trace)
        beside = parts["trace"].with_name("events.csv")
        if parts["trace"].name == "trace.csv" and os.path.lexists(beside):
            out += _part(project, beside, events)
    for key, compare in (("summary", summary), ("code", code)):
        if key in parts:
            out += _part(project, parts[key], compare)
    return out


def _part(project: Project, p: Path, compare: Callable[[Path], list[Difference]]) -> list[Difference]:
    """One part's differences, or one line naming its file when it cannot be read."""
    try:
        return compare(p)
    except (ReadError, ValueError) as err:
        message = str(err)
        prefix = f"'{_shown(project, p)}': "  # store's messages name the file already
        return [Difference(_shown(project, p), f"cannot read the golden: {message.removeprefix(prefix)}")]


def _golden_code(base: Path, folder: Path) -> dict[str, str]:
    """The files a code golden's manifest lists; before manifests, every file but orc's own."""
    golden_store.check_path(base, folder)
    if not folder.is_dir():
        raise golden_store.GoldenError(f"'{golden_store.shown(base, folder)}' is not a folder")
    names = golden_store.listed(base, folder.with_name(folder.name + ".sha256"))
    if names is None:
        names = [n for n in golden_store.legacy_names(base, folder, "") if not n.startswith(ORC_OWN)]
    return golden_store.read_code(base, folder, names)


def record(project: Project, o: Outcome) -> list[str]:
    """Write a run's goldens; the names of the files that changed (nothing when it failed).
    GoldenError, before anything is written, when a path is not the project's to write."""
    if o.error:
        return []
    base, texts = project.file.parent, {}
    if (p := project.golden("trace", o.run.name)) is not None:
        texts[p] = o.trace
        if p.name == "trace.csv":  # a folder of its own: the event sequence beside the trace
            texts[p.with_name("events.csv")] = o.events
    if (p := project.golden("summary", o.run.name)) is not None:
        texts[p] = json.dumps(summary_view(o.summary), indent=1) + "\n"
    code = project.golden("code", o.run.name)
    files = user_files(o.files)
    if code is not None:
        texts[code.with_name(code.name + ".sha256")] = golden_store.manifest(files)
    if (p := project.golden("version", o.run.name)) is not None:
        texts[p] = version_line() + "\n"
    for path in texts:  # every file checked before any is written
        golden_store.check_file(base, path)
    if code is not None:
        golden_store.check_path(base, code)
    changed = [] if code is None else [_shown(project, code / n)
                                       for n in golden_store.write_code(base, code, files, _previous(base, code))]
    return changed + [_shown(project, path) for path, text in texts.items() if golden_store.write(base, path, text)]


def _previous(base: Path, code: Path) -> list[str]:
    """What the code golden's previous recording wrote (its manifest; before manifests: orc's
    runtime headers, now left out)."""
    names = golden_store.listed(base, code.with_name(code.name + ".sha256"))
    if names is not None:
        return names
    return golden_store.legacy_names(base, code, ORC_OWN) if os.path.isdir(code) else []


def temporary_work() -> tempfile.TemporaryDirectory[str]:
    return tempfile.TemporaryDirectory(prefix="orc-test-")
