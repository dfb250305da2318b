"""The syntax of a Robot-procedure (docs/procedures.md): AST nodes with spans, and the
transformer methods orc.syntax.to_ast mixes in. Pure structure: no name resolution, no checks."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from lark import Token, Transformer, v_args

from ..source import Span


@dataclass(frozen=True, slots=True)
class PEvent:
    """An event a procedure tests: a procedure input `go`, or a task's event `Track.TG.done`."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class PRun:
    task: str
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class PNothing:
    span: Span


@dataclass(frozen=True, slots=True)
class PAwait:
    event: PEvent
    span: Span


@dataclass(frozen=True, slots=True)
class PAbort:
    body: PStmt
    event: PEvent
    span: Span


@dataclass(frozen=True, slots=True)
class PLoopEach:
    body: PStmt
    event: PEvent
    span: Span


@dataclass(frozen=True, slots=True)
class PPresent:
    event: PEvent
    then: PStmt
    orelse: PStmt | None
    span: Span


@dataclass(frozen=True, slots=True)
class PSeq:
    items: tuple[PStmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class PPar:
    branches: tuple[PStmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class PHandler:
    """`on T2(TASK, EVENT) do BODY`: BODY runs when TASK, run inside the handled statement,
    ends by its T2 exception EVENT."""

    kind: str  # as written (checked: T2)
    task: str
    event: str
    body: PStmt
    span: Span
    kind_span: Span
    task_span: Span
    event_span: Span


@dataclass(frozen=True, slots=True)
class PHandled:
    body: PStmt
    handlers: tuple[PHandler, ...]
    span: Span


PStmt = PRun | PNothing | PAwait | PAbort | PLoopEach | PPresent | PSeq | PPar | PHandled


@dataclass(frozen=True, slots=True)
class ProcedureDecl:
    name: str
    robot: tuple[str, Span]
    inputs: tuple[tuple[str, Span], ...]  # external (user) events, never raised by the simulator
    body: PStmt
    span: Span
    name_span: Span


@v_args(meta=True)
class ProcedureTransformer(Transformer[Token, Any]):
    """Transformer methods for the `procedure_decl` rules (mixed into orc.syntax.to_ast._ToAst)."""

    # provided by the transformer this is mixed into (orc/syntax/to_ast.py _ToAst): declared, not defined
    _span: Callable[[Any], Span]
    _tspan: Callable[[Token], Span]

    def p_event(self, meta: Any, c: list[Token]) -> PEvent:
        return PEvent(".".join(str(t) for t in c), self._span(meta))

    def p_run(self, meta: Any, c: list[Token]) -> PRun:
        return PRun(str(c[0]), self._span(meta), self._tspan(c[0]))

    def p_nothing(self, meta: Any, c: list[Any]) -> PNothing:
        return PNothing(self._span(meta))

    def p_await(self, meta: Any, c: list[Any]) -> PAwait:
        return PAwait(c[0], self._span(meta))

    def p_abort(self, meta: Any, c: list[Any]) -> PAbort:
        return PAbort(c[0], c[1], self._span(meta))

    def p_loop_each(self, meta: Any, c: list[Any]) -> PLoopEach:
        return PLoopEach(c[0], c[1], self._span(meta))

    def p_present(self, meta: Any, c: list[Any]) -> PPresent:
        return PPresent(c[0], c[1], c[2] if len(c) > 2 else None, self._span(meta))

    def p_seq(self, meta: Any, c: list[Any]) -> PSeq:
        return PSeq(tuple(c), self._span(meta))

    def p_par(self, meta: Any, c: list[Any]) -> PPar:
        return PPar(tuple(c), self._span(meta))

    def p_handler(self, meta: Any, c: list[Any]) -> PHandler:
        kind, task, event, body = c
        return PHandler(str(kind), str(task), event.name, body, self._span(meta),
                        self._tspan(kind), self._tspan(task), event.span)

    def p_handled(self, meta: Any, c: list[Any]) -> PHandled:
        return PHandled(c[0], tuple(c[1:]), self._span(meta))

    def p_input(self, meta: Any, c: list[Token]) -> tuple[str, Any]:
        return ("p_input", tuple((str(t), self._tspan(t)) for t in c))

    def procedure_decl(self, meta: Any, c: list[Any]) -> ProcedureDecl:
        name, robot, *rest = c
        inputs = tuple(i for x in rest[:-1] for i in x[1])
        return ProcedureDecl(str(name), (str(robot), self._tspan(robot)), inputs, rest[-1],
                             self._span(meta), self._tspan(name))
