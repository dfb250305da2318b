"""`orc run`: compile (orc/compile_cli.py), build (cached), simulate, report.

User errors become diagnostics or `orc: error: ...`, exit 1.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..compile_cli import compile_args, error
from .bounds import trace_too_large
from .build import BuildError, build
from .run import RunError, read_description, simulate, summary_table


def cmd_run(args: argparse.Namespace) -> int:
    compiled = compile_args(args)
    if isinstance(compiled, int):
        return compiled
    out = Path(args.output or Path("runs") / Path(args.file).stem)
    too_large = trace_too_large(compiled.context)
    if too_large:
        return error(too_large)
    try:
        binary, cached = build(compiled.files)
    except BuildError as err:
        print(str(err), file=sys.stderr)
        return error(f"the generated code of '{args.file}' did not build (output above)")
    if not args.quiet:
        print(f"orc: {'reusing' if cached else 'built'} {binary}", file=sys.stderr)
    try:
        summary = simulate(binary, out, quiet=args.quiet)
    except RunError as err:
        return error(f"{err}; previous results in {out} left as they were")
    except OSError as err:  # the output folder: a file, read-only, a trace.csv that is a folder
        return error(f"cannot write the results in '{out}': {err.strerror or err}")
    if not args.quiet:
        print(summary_table(summary, read_description(out)))
        print(f"orc: wrote {out / 'trace.csv'} and {out / 'summary.json'}")
    if getattr(args, "plots", False):
        from .plots import write_plots  # matplotlib: about 0.3 s to import, only for plots

        for p in write_plots(out / "trace.csv", out, summary.get("task", "")):
            print(f"orc: wrote {p}")
    return 0
