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
    """A signal's presence."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class SigNot:
    """`not e`."""

    arg: SigExpr
    span: Span


@dataclass(frozen=True, slots=True)
class SigAnd:
    """`e1 and e2 ...`."""

    args: tuple[SigExpr, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class SigOr:
    """`e1 or e2 ...`."""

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
    """`nothing`: terminates at once."""

    span: Span


@dataclass(frozen=True, slots=True)
class Pause:
    """`pause`: waits for the next instant."""

    span: Span


@dataclass(frozen=True, slots=True)
class Emit:
    """`emit S`."""

    signal: str
    span: Span


@dataclass(frozen=True, slots=True)
class Present:
    """`present e then p else q end`."""

    test: SigExpr
    then: Stmt | None
    orelse: Stmt | None
    span: Span


@dataclass(frozen=True, slots=True)
class Suspend:
    """`suspend p when d`."""

    body: Stmt
    delay: Delay
    span: Span


@dataclass(frozen=True, slots=True)
class Handler:
    """`handle T do p` of a trap."""

    trap: str
    body: Stmt
    span: Span


@dataclass(frozen=True, slots=True)
class Trap:
    """`trap T1, T2 in p handle ... end trap`."""

    names: tuple[str, ...]
    body: Stmt
    handlers: tuple[Handler, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Exit:
    """`exit T`."""

    trap: str
    span: Span


@dataclass(frozen=True, slots=True)
class Loop:
    """`loop p end`."""

    body: Stmt
    span: Span


@dataclass(frozen=True, slots=True)
class Seq:
    """`p; q; ...`."""

    items: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Par:
    """`p || q || ...`."""

    branches: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Signal:
    """`signal S1, S2 in p end`: local signals."""

    names: tuple[str, ...]
    body: Stmt
    span: Span


# --------------------------------------------------------------------------- derived statements
@dataclass(frozen=True, slots=True)
class Halt:
    """`halt`: never terminates."""

    span: Span


@dataclass(frozen=True, slots=True)
class Sustain:
    """`sustain S`: emits S at every instant."""

    signal: str
    span: Span


@dataclass(frozen=True, slots=True)
class Await:
    """`await d [do p end await]`."""

    delay: Delay
    body: Stmt | None  # `await S do p end await`
    span: Span


@dataclass(frozen=True, slots=True)
class Abort:
    """`[weak] abort p when d [do q end abort]`."""

    body: Stmt
    delay: Delay
    weak: bool
    handler: Stmt | None  # `abort p when S do q end abort`: q runs only when aborted
    span: Span


@dataclass(frozen=True, slots=True)
class LoopEach:
    """`loop p each d`."""

    body: Stmt
    delay: Delay
    span: Span


@dataclass(frozen=True, slots=True)
class Every:
    """`every d do p end every`."""

    delay: Delay
    body: Stmt
    span: Span


Stmt = (Nothing | Pause | Emit | Present | Suspend | Trap | Exit | Loop | Seq | Par | Signal
        | Halt | Sustain | Await | Abort | LoopEach | Every)


# --------------------------------------------------------------------------- modules
@dataclass(frozen=True, slots=True)
class SignalDecl:
    """An input or output signal of a module."""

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
