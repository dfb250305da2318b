"""The checked Robot-procedure: its tasks resolved (ir.RobotTask), its body the checked syntax.

The body keeps the statements of orc/syntax/procedure_ast.py (they hold only names and spans);
every name in it is checked: each `run T` names a task of `tasks`, each event a procedure input
or an event of a task the procedure runs, each handler a T2 exception of a task run inside it.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import ir
from ..source import Span
from ..syntax.procedure_ast import PStmt


@dataclass(frozen=True, slots=True)
class Procedure:
    name: str
    robot: ir.Robot
    inputs: tuple[str, ...]  # external events: tested, never raised by the simulator
    tasks: tuple[ir.RobotTask, ...]  # every task the procedure runs, in order of first `run`
    body: PStmt
    span: Span
    source_path: str

    def task(self, name: str) -> ir.RobotTask | None:
        return next((t for t in self.tasks if t.name == name), None)
