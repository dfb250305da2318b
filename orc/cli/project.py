"""`orc test` and `orc init` (docs/testing.md).

`orc test` exits 0 when every run matches its goldens (or `--update` recorded them), 1 on a
difference or a run that failed, 2 on a usage error (no project, a bad orc.toml, no run
selected).
"""
from __future__ import annotations

import argparse
import fnmatch
import os
import sys
from pathlib import Path

from .. import terminal
from ..diagnostics import render_all
from ..project.compare import Difference
from ..project.config import (
    PROJECT_FILE,
    Project,
    ProjectError,
    RunConfig,
    find_project,
    load_project,
)
from ..project.golden_store import REMOVED, GoldenError
from ..project.runner import Outcome, check, execute, record, temporary_work

USAGE = 2


def _usage(message: str) -> int:
    terminal.error(message)
    return USAGE


def select(project: Project, spec_paths: list[Path], pattern: str | None) -> list[RunConfig]:
    """The runs of `project` whose spec is one of `spec_paths` (all when empty) matching `pattern`
    (a glob when it has * ? or [, else a substring of the run's name)."""
    specs = {p.resolve() for p in spec_paths}
    out = []
    for r in project.runs:
        if specs and (project.root / r.spec).resolve() not in specs:
            continue
        if pattern and not (fnmatch.fnmatchcase(r.name, pattern) if any(c in pattern for c in "*?[")
                            else pattern in r.name):
            continue
        out.append(r)
    return out


def resolve_paths(paths: list[str]) -> tuple[Path, list[Path]] | str:
    """(the project file, the specs named) or the usage error's message."""
    files, specs = set(), []
    for p in map(Path, paths or ["."]):
        if not p.exists():
            return f"'{p}' does not exist"
        found = find_project(p.parent if p.suffix == ".rt" else p)
        if found is None:
            return f"no {PROJECT_FILE} in '{p}' or above it (`orc init` writes one)"
        files.add(found.resolve())
        if p.suffix == ".rt":
            specs.append(p)
    if len(files) > 1:
        return f"the paths belong to {len(files)} projects; test one project at a time"
    return files.pop(), specs


NEW = "no golden recorded"
SHOWN_FILES = 8  # after --update: the files rewritten listed up to this many
SHOWN_DIFFERENCES = 12  # per run on the terminal; --report and --junit hold every one
EXACT = ("events", "state")


def _rank(d: Difference) -> int:
    """The order on the terminal: events and states, generated code, other exact differences,
    numbers beyond tolerance."""
    if d.column in EXACT:
        return 0
    return 1 if d.detail and not d.series else 2 if "beyond tolerance" not in d.message else 3


def _print_result(o: Outcome, diffs: list[Difference], changed: list[str] | None) -> None:
    """PASS / FAIL and the differences; after --update, what was recorded and what changed."""
    if changed is not None and not o.error:
        first = bool(diffs) and all(NEW in d.message for d in diffs)
        what = (f"first recording, {len(changed)} file(s)" if first else
                f"{len(changed)} file(s) rewritten" if changed else "unchanged")
        print(terminal.field(f"RECORDED {o.run.name}: {what}"))
        if first:
            return
        for name in changed[:SHOWN_FILES]:
            verb = "removed" if name.endswith(REMOVED) else "wrote"
            print(terminal.field(f"    {verb} {name.removesuffix(REMOVED)}"))
        if len(changed) > SHOWN_FILES:
            print(f"    ... and {len(changed) - SHOWN_FILES} more")
    else:
        print(terminal.field(f"{'FAIL' if diffs else 'PASS'} {o.run.name}"))
    shown = sorted(diffs, key=_rank)
    for d in shown[:SHOWN_DIFFERENCES]:
        for i, line in enumerate(f"{d.file}: {d.message}".splitlines()):
            print(("    " if i == 0 else "      ") + terminal.field(line))
    if len(diffs) > SHOWN_DIFFERENCES:
        print(f"    ... and {len(diffs) - SHOWN_DIFFERENCES} more difference(s) (all: --report DIR)")


def cmd_test(args: argparse.Namespace) -> int:
    found = resolve_paths(args.paths)
    if isinstance(found, str):
        return _usage(found)
    file, specs = found
    try:
        project = load_project(Path(os.path.relpath(file)) if Path.cwd() in file.parents else file)
    except ProjectError as err:
        print(render_all(err.diagnostics, err.sources), file=sys.stderr)
        return USAGE
    runs = select(project, specs, args.k)
    if not runs:
        return _usage(f"no run of '{os.path.relpath(file)}' matches")
    if args.jobs is not None and args.jobs < 1:
        return _usage("-j must be at least 1")
    try:
        if args.report:
            Path(args.report).mkdir(parents=True, exist_ok=True)
        if args.junit:
            if Path(args.junit).is_dir():  # touch() accepts a folder; the report's write would not
                return _usage(f"--junit {args.junit}: is a folder, give a FILE.xml")
            Path(args.junit).touch()
    except OSError as err:
        return _usage(f"cannot write '{err.filename}': {err.strerror or err}")
    results = _run_all(project, runs, args)
    failed = sum(1 for _, diffs, _ in results if diffs)
    verb = "recorded" if args.update else "passed"
    print(f"orc: {len(results)} run(s): {len(results) - failed} {verb}, {failed} failed")
    if args.junit:
        from ..project.failure_report import junit_xml

        try:
            Path(args.junit).write_text(junit_xml(results, f"orc test {project.file.parent.name}"))
        except OSError as err:  # removed or made read-only while the runs ran
            return _usage(f"cannot write '{args.junit}': {err.strerror or err}")
    return 1 if failed else 0


def _run_all(project: Project, runs: list[RunConfig], args: argparse.Namespace
             ) -> list[tuple[str, list[Difference], float]]:
    results: list[tuple[str, list[Difference], float]] = []
    def done(o: Outcome) -> None:
        diffs = check(project, o, args.update)  # with --update: what changed, listed as written
        changed = None
        if args.update:
            try:
                changed = record(project, o)
            except GoldenError as err:  # a path not the project's to write: nothing written
                o.error = f"cannot record the goldens: {err}"
                diffs = [Difference(o.run.name, o.error)]
        _print_result(o, diffs, changed)
        if args.update:
            diffs = [d for d in diffs if o.error]  # recorded: only a run that failed fails
        elif diffs and args.report:
            from ..project.failure_report import write_run_report

            write_run_report(Path(args.report), o.run.name, diffs)
        results.append((o.run.name, diffs, o.seconds))

    with temporary_work() as work:
        execute(project, runs, Path(work), args.jobs or os.cpu_count() or 1, done)
    return results

