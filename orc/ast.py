"""The syntax tree: frozen dataclasses built by orc.to_ast, every node with its span. No semantics."""
from __future__ import annotations

from dataclasses import dataclass

from .esterel import ast as es
from .procedure.syntax import ProcedureDecl
from .source import Span


# ---------------------------------------------------------------- values
@dataclass(frozen=True, slots=True)
class Number:
    value: float
    span: Span


@dataclass(frozen=True, slots=True)
class Bool:
    value: bool
    span: Span


@dataclass(frozen=True, slots=True)
class String:
    value: str
    span: Span


@dataclass(frozen=True, slots=True)
class NameRef:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class BinOp:
    op: str  # + - * /
    left: Expr
    right: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Neg:
    operand: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class ListExpr:
    items: tuple[Value, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Call:
    func: str
    args: tuple[Value, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class UnitFactor:
    name: str
    power: int
    span: Span


@dataclass(frozen=True, slots=True)
class UnitExpr:
    factors: tuple[tuple[str, UnitFactor], ...]  # (operator "*" or "/", factor); first operator "*"
    span: Span


@dataclass(frozen=True, slots=True)
class Value:
    expr: Expr
    unit: UnitExpr | None
    span: Span


Expr = Number | Bool | String | NameRef | BinOp | Neg | ListExpr | Call


# ---------------------------------------------------------------- declarations
@dataclass(frozen=True, slots=True)
class Prop:
    name: str
    value: Value
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class Use:
    path: str
    span: Span


@dataclass(frozen=True, slots=True)
class Const:
    name: str
    value: Value
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class JointDecl:
    name: str
    kind: str  # as written: revolute | prismatic (checked later)
    props: tuple[Prop, ...]
    span: Span
    name_span: Span
    kind_span: Span


@dataclass(frozen=True, slots=True)
class RobotDecl:
    name: str
    joints: tuple[JointDecl, ...]
    props: tuple[Prop, ...]
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class PortDecl:
    direction: str
    name: str
    type_name: str
    span: Span
    name_span: Span
    type_span: Span


@dataclass(frozen=True, slots=True)
class Emits:
    events: tuple[tuple[str, Span], ...]
    span: Span


@dataclass(frozen=True, slots=True)
class ModuleDecl:
    role: str  # module | observer | plant
    name: str
    cls: str  # library class name, or "USER"
    user_source: str | None
    ports: tuple[PortDecl, ...]
    props: tuple[Prop, ...]
    emits: tuple[Emits, ...]
    span: Span
    name_span: Span
    cls_span: Span


@dataclass(frozen=True, slots=True)
class Endpoint:
    module: str
    port: str
    span: Span


@dataclass(frozen=True, slots=True)
class ConnectionDecl:
    src: Endpoint
    dst: Endpoint
    sync: str  # as written, e.g. "async/sync" or "event"
    span: Span
    sync_span: Span


@dataclass(frozen=True, slots=True)
class Override:
    target: Endpoint
    value: Value
    span: Span


@dataclass(frozen=True, slots=True)
class EventRef:
    name: str  # "sing_in" or "TG.done"
    span: Span


@dataclass(frozen=True, slots=True)
class Precondition:
    events: tuple[EventRef, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Postcondition:
    events: tuple[EventRef, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class TraceDecl:
    """`trace M.p, ...;`: ports added to the trace as columns."""

    ports: tuple[Endpoint, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class LimitDecl:
    """`limit saturation = 100 ms;`, `limit tracking TF.e = 0.05;`: a numerical fault's bound."""

    kind: str  # saturation | velocity | tracking (orc/check_faults.py)
    kind_span: Span
    port: Endpoint | None  # tracking: the error port
    value: Value
    span: Span


@dataclass(frozen=True, slots=True)
class HorizonDecl:
    """`horizon 30 s;`: the longest run of the task (orc/check_bounds.py)."""

    value: Value
    span: Span


@dataclass(frozen=True, slots=True)
class ExceptionDecl:
    event: EventRef
    kind: str  # as written: T1 | T2 | T3
    actions: tuple[Override, ...]
    recovery: tuple[str, Span] | None
    span: Span
    kind_span: Span


@dataclass(frozen=True, slots=True)
class TimingAttr:
    name: str
    value: Value
    span: Span


@dataclass(frozen=True, slots=True)
class ModuleTiming:
    module: str  # a module name, or "default"
    attrs: tuple[TimingAttr, ...]
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class TimingBlock:
    tick: Value | None
    processors: tuple[tuple[str, Span], ...]
    modules: tuple[ModuleTiming, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Behavior:
    mode: str  # parallel | replace
    body: es.Stmt
    span: Span


@dataclass(frozen=True, slots=True)
class PropertyDecl:
    module: es.Module  # an observer emitting `violation`
    span: Span


TaskItem = (PropertyDecl | ModuleDecl | ConnectionDecl | Override | Precondition | Postcondition | ExceptionDecl
            | TimingBlock | Behavior | TraceDecl | LimitDecl | HorizonDecl)


@dataclass(frozen=True, slots=True)
class TaskDecl:
    name: str
    template: bool
    robot: tuple[str, Span] | None
    extends: tuple[str, Span] | None
    items: tuple[TaskItem, ...]
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class File:
    path: str
    uses: tuple[Use, ...]
    consts: tuple[Const, ...]
    robots: tuple[RobotDecl, ...]
    tasks: tuple[TaskDecl, ...]
    span: Span
    procedures: tuple[ProcedureDecl, ...] = ()  # orc/procedure/syntax.py
