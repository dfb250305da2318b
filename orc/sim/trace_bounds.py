"""The size of a run's trace, bounded before anything is built or run.

The trace has one row per control instant up to the run's time limit; a row holds at most
25 characters per number (`%.17g` of a negative double with a 3-digit exponent, and a comma),
the longest state name and every event and automaton output name. That upper bound must stay
under `ORC_MAX_TRACE_BYTES` (default 4 GiB): beyond it `orc run` stops with an error naming the
rows and columns, before the build.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..diagnostics import DiagnosticSink
from ..source import SourceFile

if TYPE_CHECKING:
    from ..context_types import TaskContext

DEFAULT_MAX_TRACE_BYTES = 4 * 1024**3
NUMBER_CHARS = 25


def trace_bound(ctx: TaskContext, t_max_us: int | None = None) -> tuple[int, int, int]:
    """(bytes at most, rows, numeric columns) of the trace of a run to its time limit (or to
    `t_max_us` if that is shorter: the real-time target's `--duration`)."""
    rows = _limit_us(ctx, t_max_us) // ctx.trace_period_us + 1
    text = sum(len(e) + 1 for e in ctx.event_names) + sum(len(o["name"]) + 1 for o in ctx.atr["outputs"])
    row = len(ctx.columns) * NUMBER_CHARS + 64 + text  # 64: the state's name
    return rows * row, rows, len(ctx.columns)


def max_trace_bytes() -> int:
    """ORC_MAX_TRACE_BYTES (a whole number of bytes in ASCII digits: `int` would read `４` as 4
    and `1_0` as 10), else DEFAULT_MAX_TRACE_BYTES; another text is one error line (it fell back
    to the default without a word)."""
    from ..envvars import env_int

    return env_int("ORC_MAX_TRACE_BYTES", DEFAULT_MAX_TRACE_BYTES, 0, "bytes")


def trace_too_large(ctx: TaskContext, t_max_us: int | None = None) -> str | None:
    """The error message when the trace could exceed the limit, else None."""
    return bound_too_large(trace_bound(ctx, t_max_us), _limit_us(ctx, t_max_us))


def _limit_us(ctx: TaskContext, t_max_us: int | None) -> int:
    """The run's end (us): the task's limit, or t_max_us when that is shorter."""
    return ctx.t_max_us if t_max_us is None else min(ctx.t_max_us, t_max_us)


def bound_too_large(bound: tuple[int, int, int], t_max_us: int) -> str | None:
    """trace_too_large from the numbers of trace_bound and the run's time limit (us): what a
    cached front end keeps of the context (orc/result_cache/run_plan.py)."""
    size, rows, cols = bound
    limit = max_trace_bytes()
    if size <= limit:
        return None
    return (f"the trace of this run could take {size / 1e6:.0f} MB ({rows} rows of {cols} numbers, "
            f"to t = {t_max_us / 1e6:g} s), more than the limit of {limit / 1e6:.0f} MB "
            "(ORC_MAX_TRACE_BYTES); shorten the run or lengthen the command's period")


def sim_arguments(inject: list[str] | str | None, compiled: Any, end: tuple[int, str] | None = None) -> list[str] | int:
    """The simulator's bounded-run arguments: the trace cap it enforces itself (end reason
    `trace_limit`), and the validated `--inject`s (orc/sim/inject.py, one simulator `--inject`
    each; `end`: as inject_arguments'); exit status 1 after printing the diagnostics of a bad
    `--inject`."""
    out = ["--max-trace-bytes", str(max_trace_bytes())]
    extra = inject_arguments([inject] if isinstance(inject, str) else list(inject or []), compiled, end)
    return extra if isinstance(extra, int) else out + extra


def inject_arguments(texts: list[str], compiled: Any, end: tuple[int, str] | None = None) -> list[str] | int:
    """`--inject N` simulator arguments of the `orc run/sweep --inject` texts, or 1 after printing
    their diagnostics; `end`: the runs' last instant (us) and what sets it (default: the task's
    time limit)."""
    if not texts:
        return []
    from ..diagnostics import print_diagnostics
    from .inject import parse_injections

    sink = DiagnosticSink()
    sources: dict[str, SourceFile] = {}
    injections = parse_injections(texts, compiled.context, sink, sources, end)
    if injections is None:
        print_diagnostics(sink.items, sources)
        return 1
    return [a for i in injections for a in ("--inject", i.argument())]
