"""Dumps of the stages after the IR (Esterel source, automaton, template context)."""
from __future__ import annotations

import sys

from . import ir
from .codegen import context
from .diagnostics import CompileError, render_all
from .esterel import atr, automaton, printer


def dump_later_stage(stage: str, program: ir.Program, tasks: tuple[ir.RobotTask, ...]) -> int:
    try:
        return _dump(stage, tasks)
    except CompileError as err:  # an automaton past its limits (checked already: not expected)
        print(render_all(err.diagnostics, err.sources), file=sys.stderr)
        return 1


def _dump(stage: str, tasks: tuple[ir.RobotTask, ...]) -> int:
    for task in tasks:
        if stage in ("esterel", "automaton"):
            module = atr.generate_atr(task)
            text = printer.print_module(module) if stage == "esterel" else automaton.build(module).to_text()
        else:
            text = context.dump_context(task)
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    return 0
