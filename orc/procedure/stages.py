"""The procedure's hooks in the pipeline: its automaton built at check time (so that what
`orc check` accepts, `orc compile` builds), and `orc dump --stage ir|esterel|automaton|context`."""
from __future__ import annotations

import sys
from pathlib import Path

from .. import ir
from ..diagnostics import CompileError, DiagnosticSink
from .model import Procedure


def check_procedure_automata(program: ir.Program, sink: DiagnosticSink) -> None:
    if not program.procedures:  # the automaton's modules are imported for a procedure only
        return
    from ..esterel.automaton import build
    from .compose import compose

    for proc in program.procedures:
        try:
            build(compose(proc))
        except CompileError as err:
            sink.extend(err.diagnostics)


def chosen_procedures(program: ir.Program, path: str, name: str | None) -> list[Procedure]:
    if name is not None:
        return [p for p in program.procedures if p.name == name]
    here = Path(path).resolve() if path != "-" else None
    return [p for p in program.procedures if here is not None and Path(p.span.path).resolve() == here]


def dump_procedures(stage: str, program: ir.Program, path: str, name: str | None) -> bool:
    """Print the stage of the file's procedures (or of the one named); False: none to print."""
    procs = chosen_procedures(program, path, name)
    if not procs or stage not in ("esterel", "automaton", "context"):
        return False
    from ..codegen.model import to_json
    from ..esterel.automaton import build
    from ..esterel.printer import print_module
    from .codegen import merged_task, procedure_context
    from .compose import compose
    for proc in procs:
        module = compose(proc)
        if stage == "esterel":
            text = print_module(module)
        elif stage == "automaton":
            text = build(module).to_text()
        else:
            text = to_json(procedure_context(proc, merged_task(proc)))
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    return True
