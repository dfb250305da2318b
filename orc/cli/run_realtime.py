"""`orc run --realtime [--duration S]`: the real-time target (docs/timing.md "Real-time target").

The same compilation as `orc run`; task.cpp is replaced by the real-time entry point
(templates/task/realtime.cpp.j2, orc/codegen/realtime.py) and built with -pthread; the run's
trace and summary are written as the simulator's are, and its jitter is printed. `--inject`
is checked as for `orc run` (orc/sim/trace_bounds.py, orc/sim/inject.py) before the build, and the
exit code is `orc run`'s (orc/sim/outcome.py: 8 for a fault orc's default T3 stopped).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from ..codegen.realtime import realtime_context
from ..codegen.render import environment
from ..cpp_names import CodegenError
from ..pipeline import Compilation
from ..sim.build import BuildError, build
from ..sim.outcome import EXIT_BUILD, FailOnError, end_line, exit_code, parse_fail_on
from ..sim.simulate import RunError, read_description, simulate, summary_table
from ..sim.toolchain import Toolchain, toolchain
from ..sim.trace_bounds import sim_arguments, trace_too_large
from .compile import compile_args, error, spec_stem


def realtime_files(compiled: Compilation) -> dict[str, str]:
    """The generated files, task.cpp the real-time entry point."""
    ctx = compiled.context
    files = dict(compiled.files)
    text = environment().get_template("task/realtime.cpp.j2").render(**vars(ctx), rt=realtime_context(compiled.task, ctx))
    files["task.cpp"] = text
    return files


def realtime_toolchain() -> Toolchain:
    """The simulators' toolchain with -pthread (and the user's LDFLAGS)."""
    return toolchain("-pthread", (os.environ.get("LDFLAGS", "") + " -pthread").strip())


def processor_line(summary: dict[str, Any]) -> str:
    """Where the module threads ran: each declared processor and the CPU its threads were pinned to."""
    placed = summary.get("processors", {})
    cpus = {p["declared"]: p["cpu"] for p in placed.values()}
    shown = ", ".join(f"{d} -> CPU {c}" if c >= 0 else f"{d} -> not pinned" for d, c in sorted(cpus.items()))
    if not any(c >= 0 for c in cpus.values()):
        shown += " (the threads float: --pin pins them)"
    moved = sum(p["off_cpu_jobs"] for p in placed.values())
    return f"  processors: {shown}" + (f"; {moved} jobs ran on another CPU" if moved else "")


def jitter_table(summary: dict[str, Any]) -> str:
    """Release jitter (us: p50, p99, max) and deadline misses per thread."""
    jit, miss, skip = summary["release_jitter_us"], summary["deadline_misses"], summary["skipped_releases"]
    lines = [f"  {'thread':<8} {'p50 us':>8} {'p99 us':>8} {'max us':>8} {'misses':>7} {'skipped':>8}"]
    for name, (p50, p99, mx) in jit.items():
        lines.append(f"  {name:<8} {p50:>8.0f} {p99:>8.0f} {mx:>8.0f} {miss[name]:>7} {skip[name]:>8}")
    return "\n".join(lines)


def cmd_run_realtime(args: argparse.Namespace) -> int:
    duration = getattr(args, "duration", None)
    if duration is not None and not 0 < duration <= 3600:
        return error(f"--duration: {duration:g} is not a time in seconds above 0 and at most 3600")
    try:
        fail_on = parse_fail_on(getattr(args, "fail_on", None))
    except FailOnError as err:
        print(f"orc: error: {err}", file=sys.stderr)
        return 2
    compiled = compile_args(args)
    if isinstance(compiled, int):
        return compiled
    too_large = trace_too_large(compiled.context, None if duration is None else round(duration * 1e6))
    if too_large:
        return error(too_large)
    extra = sim_arguments(getattr(args, "inject", None), compiled, _stop(duration, compiled))  # before the build
    if isinstance(extra, int):
        return extra
    if getattr(args, "pin", False):
        extra = [*extra, "--pin"]
    out = Path(args.output or Path("runs") / (spec_stem(args.file) + "_rt"))
    try:
        files = realtime_files(compiled)
    except CodegenError as err:
        return error(str(err))
    try:
        binary, cached = build(files, tc=realtime_toolchain(), progress=not args.quiet)
    except BuildError as err:
        print(str(err), file=sys.stderr)
        error(f"the real-time target of '{args.file}' did not build (output above)")
        return EXIT_BUILD
    if not args.quiet:
        print(f"orc: {'reusing' if cached else 'built'} {binary}", file=sys.stderr)
    try:
        summary = simulate(binary, out, quiet=True, t_max=duration, extra=extra)
    except RunError as err:
        return error(f"{err}; previous results in {out} left as they were")
    except OSError as err:
        return error(f"cannot write the results in '{out}': {err.strerror or err}")
    if summary.get("scheduling") != "SCHED_FIFO":
        print("orc: SCHED_FIFO not permitted here: the threads ran under the default policy", file=sys.stderr)
    if not args.quiet:
        print(summary_table(summary, read_description(out)))
        print(jitter_table(summary))
        print(processor_line(summary))
        print(f"orc: wrote {out / 'trace.csv'} and {out / 'summary.json'}")
        print(f"orc: real-time run: {end_line(summary)}; events lost {summary['events_lost']}", file=sys.stderr)
    if getattr(args, "plots", False):  # the trace and trace.json are the simulators': the same figures
        from ..plot.write import write_run_plots

        for p in write_run_plots(out):
            print(f"orc: wrote {p}")
    return _exit_code(summary, compiled, fail_on) or _idle(args, compiled, summary)


def _stop(duration: float | None, compiled: Compilation) -> tuple[int, str] | None:
    """The run's last instant (us) when --duration comes before the task's own limit, else None."""
    if duration is None or round(duration * 1e6) >= compiled.context.t_max_us:
        return None
    return round(duration * 1e6), "--duration"


def _idle(args: argparse.Namespace, compiled: Compilation, summary: dict[str, Any]) -> int:
    from .inject_report import idle_injections

    return idle_injections(getattr(args, "inject", None), compiled.context, summary)


def _exit_code(summary: dict[str, Any], compiled: Compilation, fail_on: frozenset[str]) -> int:
    """`orc run`'s exit code for the run (orc/cli/run.py does the same for the simulators)."""
    t1 = frozenset(h.event for h in compiled.task.exceptions if h.kind == "T1")
    defaults = frozenset(h.event for h in compiled.task.exceptions if h.default)
    code = exit_code(summary, fail_on, t1, defaults)
    if code:
        print(f"orc: the run failed (exit {code}): {end_line(summary)}", file=sys.stderr)
    return code
