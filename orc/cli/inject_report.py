"""The `--inject` texts of `orc run`, its real-time target and `orc sweep`, as the commands
report them: malformed on their own (a usage error, exit 2, before the spec is read), or taking
no effect in the run (exit 1 after it). One module for the three commands, so that none imports
another's (orc/cli/run.py and orc/cli/run_realtime.py did, in a circle)."""
from __future__ import annotations

from typing import Any

from .compile import error


def inject_usage(texts: list[str] | None) -> int:
    """2 after printing the diagnostics of `--inject` texts malformed on their own (a usage
    error, found before the spec is compiled), else 0."""
    if not texts:  # a run without --inject imports nothing of the compiler (a cached run)
        return 0
    from ..diagnostics import DiagnosticSink, print_diagnostics
    from ..sim.inject import usage_errors

    sink, sources = DiagnosticSink(), {}  # type: ignore[var-annotated]
    if usage_errors(list(texts), sink, sources):
        print_diagnostics(sink.items, sources)
        return 2
    return 0


def idle_injections(texts: list[str] | None, ctx: Any, summary: dict[str, Any]) -> int:
    """1 after naming each --inject that changed nothing (a run that looked fault-free only
    because its fault came too early or too late), else 0."""
    if not texts or ctx is None:
        return 0
    from ..sim.inject import without_effect

    idle = without_effect(list(texts), ctx, summary)
    for line in idle:
        error(line)
    return 1 if idle else 0
