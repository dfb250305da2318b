"""`orc compile` and `orc run`: user errors become diagnostics or `orc: error: ...`, exit 1."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .. import ir
from ..codegen.names import CodegenError
from ..codegen.render import generate, write_tree
from ..diagnostics import CompileError


def _error(msg: str) -> int:
    print(f"orc: error: {msg}", file=sys.stderr)
    return 1


def load_task(path: str, overrides: list[str], name: str | None) -> ir.RobotTask:
    """The task to build; raises CompileError (diagnostics printed by the caller) or CodegenError."""
    from ..pipeline import load_program

    program, _ = load_program(path, overrides)
    tasks = [t for t in program.tasks if name is None or t.name == name]
    if not tasks:
        raise CodegenError(f"no robot task '{name}' in '{path}'" if name else f"'{path}' declares no robot task")
    if len(tasks) > 1:
        raise CodegenError(f"'{path}' declares {len(tasks)} robot tasks; choose one with --task")
    return tasks[0]


def _generate(args: argparse.Namespace) -> dict[str, str] | int:
    from ..pipeline import print_diagnostics

    if not Path(args.file).is_file():
        return _error(f"cannot read '{args.file}'")
    try:
        task = load_task(args.file, list(args.set), args.task)
        return generate(task)
    except CompileError as err:
        print_diagnostics(err.diagnostics, getattr(err, "sources", {}))
        return 1
    except CodegenError as err:
        return _error(str(err))


def cmd_compile(args: argparse.Namespace) -> int:
    files = _generate(args)
    if isinstance(files, int):
        return files
    out = Path(args.output or Path("generated") / Path(args.file).stem)
    changed = write_tree(files, out)
    print(f"orc: {len(files)} files in {out} ({len(changed)} changed)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from .build import BuildError, build
    from .run import RunError, simulate, summary_table

    files = _generate(args)
    if isinstance(files, int):
        return files
    out = Path(args.output or Path("runs") / Path(args.file).stem)
    try:
        binary, cached = build(files)
    except BuildError as err:
        print(str(err), file=sys.stderr)
        return _error(f"the generated code of '{args.file}' did not build (output above)")
    if not args.quiet:
        print(f"orc: {'reusing' if cached else 'built'} {binary}", file=sys.stderr)
    try:
        summary = simulate(binary, out, quiet=args.quiet)
    except RunError as err:
        return _error(f"{err}; previous results in {out} left as they were")
    if not args.quiet:
        described = out / "trace.json"  # units follow the joint types (prismatic: m, m/s, N)
        print(summary_table(summary, json.loads(described.read_text()) if described.is_file() else None))
        print(f"orc: wrote {out / 'trace.csv'} and {out / 'summary.json'}")
    if getattr(args, "plots", False):
        from .plots import write_plots

        for p in write_plots(out / "trace.csv", out, summary.get("task", "")):
            print(f"orc: wrote {p}")
    return 0
