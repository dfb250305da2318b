"""`orc run`: compile (orc/compile_cli.py), build (cached), simulate, report.

User errors become diagnostics or `orc: error: ...`, exit 1.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..codegen.runtime_params import rebuild_reason
from ..compile_cli import compile_args, error, spec_stem
from .bounds import sim_arguments, trace_too_large
from .build import BuildError, build
from .outcome import EXIT_BUILD, FailOnError, end_line, exit_code, joints_at_bounds, parse_fail_on
from .run import RunError, read_description, simulate, summary_table
from .trace import read_trace


def cmd_run(args: argparse.Namespace) -> int:
    if getattr(args, "realtime", False):  # the real-time target (orc/sim/realtime.py)
        from .realtime import cmd_run_realtime

        if getattr(args, "inject", None):  # its threads take no injection: said, not ignored
            return error("--inject is not offered with --realtime (the simulated run takes it: "
                         "orc run without --realtime)")

        return cmd_run_realtime(args)
    try:
        fail_on = parse_fail_on(getattr(args, "fail_on", None))
    except FailOnError as err:
        print(f"orc: error: {err}", file=sys.stderr)
        return 2
    compiled = compile_args(args)
    if isinstance(compiled, int):
        return compiled
    out = Path(args.output or Path("runs") / spec_stem(args.file))
    too_large = trace_too_large(compiled.context)
    if too_large:
        return error(too_large)
    extra = sim_arguments(getattr(args, "inject", None), compiled)  # checked before the build
    if isinstance(extra, int):
        return extra
    try:
        binary, cached = build(compiled.files, progress=not args.quiet)
    except BuildError as err:
        print(str(err), file=sys.stderr)
        error(f"the generated code of '{args.file}' did not build (output above)")
        return EXIT_BUILD
    if not args.quiet:
        print(f"orc: {'reusing' if cached else 'built'} {binary}{rebuild_reason(compiled.task, args.set, cached)}",
              file=sys.stderr)
    try:
        timed = compiled.context.timed is not None
        summary = simulate(binary, out, quiet=args.quiet, extra=extra, timeline=timed,
                           seed=getattr(args, "seed", None) if timed else None)
    except RunError as err:
        return error(f"{err}; previous results in {out} left as they were")
    except OSError as err:  # the output folder: a file, read-only, a trace.csv that is a folder
        return error(f"cannot write the results in '{out}': {err.strerror or err}")
    _report(args, summary, compiled.task, out)
    if getattr(args, "timeline", False):
        from ..timing.gantt import draw_timeline  # matplotlib, only for the chart

        for p in draw_timeline(out, out):
            print(f"orc: wrote {p}")
    t1 = frozenset(h.event for h in compiled.task.exceptions if h.kind == "T1")
    defaults = frozenset(h.event for h in compiled.task.exceptions if h.default)
    code = exit_code(summary, fail_on, t1, defaults)
    if code:
        print(f"orc: the run failed (exit {code}): {end_line(summary)}", file=sys.stderr)
    return code


def _report(args: argparse.Namespace, summary: dict[str, Any], task: Any, out: Path) -> None:
    """The printed summary (unless --quiet) and the plots (--plots)."""
    if not args.quiet:
        print(summary_table(summary, read_description(out)))
        for line in _bounds(summary, task.robot.joints, out):
            print(f"  at the event: {line}")
        print(f"orc: wrote {out / 'trace.csv'} and {out / 'summary.json'}")
    if getattr(args, "plots", False):
        # matplotlib: about 0.3 s to import, only for plots
        from ..plot.write import write_run_plots

        for p in write_run_plots(out):
            print(f"orc: wrote {p}")


def _bounds(summary: dict[str, Any], joints: Any, out: Path) -> list[str]:
    """For an exception's end: the joints at a bound of their range at the event instant."""
    if summary.get("t_event") is None or not str(summary["end_reason"]).startswith(("T2:", "T3:")):
        return []
    return joints_at_bounds(read_trace(out / "trace.csv"), joints, float(summary["t_event"]))
