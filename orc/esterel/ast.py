"""Source-level Esterel AST: the statements as written, derived ones included.

The kernel (orc.esterel.kernel) expands the derived statements; the printer prints these nodes
back as Esterel v5. Every node keeps the span of the text it came from (for a generated ATR, the
span of the Robot-task declaration that produced it), so later stages can point at the source.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..source import Span


# --------------------------------------------------------------------------- signal expressions
@dataclass(frozen=True, slots=True)
class SigRef:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class SigNot:
    arg: SigExpr
    span: Span


@dataclass(frozen=True, slots=True)
class SigAnd:
    args: tuple[SigExpr, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class SigOr:
    args: tuple[SigExpr, ...]
    span: Span


SigExpr = SigRef | SigNot | SigAnd | SigOr


@dataclass(frozen=True, slots=True)
class Delay:
    """`[immediate] [count] expr`; count 1 when not written."""

    test: SigExpr
    immediate: bool
    count: int
    span: Span
    count_span: Span | None = None  # where the count is written (its diagnostics point there)
    count_whole: bool = True  # False: the count was written with a fraction (`await 2.5 S`), refused

    @property
    def count_at(self) -> Span:
        return self.count_span or self.span


# --------------------------------------------------------------------------- kernel statements
@dataclass(frozen=True, slots=True)
class Nothing:
    span: Span


@dataclass(frozen=True, slots=True)
class Pause:
    span: Span


@dataclass(frozen=True, slots=True)
class Emit:
    signal: str
    span: Span


@dataclass(frozen=True, slots=True)
class Present:
    test: SigExpr
    then: Stmt | None
    orelse: Stmt | None
    span: Span


@dataclass(frozen=True, slots=True)
class Suspend:
    body: Stmt
    delay: Delay
    span: Span


@dataclass(frozen=True, slots=True)
class Handler:
    trap: str
    body: Stmt
    span: Span


@dataclass(frozen=True, slots=True)
class Trap:
    names: tuple[str, ...]
    body: Stmt
    handlers: tuple[Handler, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Exit:
    trap: str
    span: Span


@dataclass(frozen=True, slots=True)
class Loop:
    body: Stmt
    span: Span


@dataclass(frozen=True, slots=True)
class Seq:
    items: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Par:
    branches: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Signal:
    names: tuple[str, ...]
    body: Stmt
    span: Span


# --------------------------------------------------------------------------- derived statements
@dataclass(frozen=True, slots=True)
class Halt:
    span: Span


@dataclass(frozen=True, slots=True)
class Sustain:
    signal: str
    span: Span


@dataclass(frozen=True, slots=True)
class Await:
    delay: Delay
    body: Stmt | None  # `await S do p end await`
    span: Span


@dataclass(frozen=True, slots=True)
class Abort:
    body: Stmt
    delay: Delay
    weak: bool
    handler: Stmt | None  # `abort p when S do q end abort`: q runs only when aborted
    span: Span


@dataclass(frozen=True, slots=True)
class LoopEach:
    body: Stmt
    delay: Delay
    span: Span


@dataclass(frozen=True, slots=True)
class Every:
    delay: Delay
    body: Stmt
    span: Span


Stmt = (Nothing | Pause | Emit | Present | Suspend | Trap | Exit | Loop | Seq | Par | Signal
        | Halt | Sustain | Await | Abort | LoopEach | Every)


# --------------------------------------------------------------------------- modules
@dataclass(frozen=True, slots=True)
class SignalDecl:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Module:
    """`module NAME: input ...; output ...; body end module`.

    `doc` lines are printed as `%` comments after the header (the ATR names its recovery tasks
    there); they carry no meaning.
    """

    name: str
    inputs: tuple[SignalDecl, ...]
    outputs: tuple[SignalDecl, ...]
    body: Stmt
    span: Span
    doc: tuple[str, ...] = ()

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(d.name for d in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(d.name for d in self.outputs)
