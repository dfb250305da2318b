"""Events of a Robot-task: who emits them, pre/postconditions, exceptions T1/T2/T3, handling."""
from __future__ import annotations

from .. import ir
from ..diagnostics import DiagnosticSink
from ..source import Span
from ..syntax import ast
from .params import check_action
from .procedure import declared_robot
from .signals import signals_tested
from .values import Consts

# Signals of the ATR generated from a task (orc.esterel.atr, docs/esterel.md): no event may be one.
ATR_SIGNALS = frozenset({"Activate", "GoodEnd", "KillRT", "SafeStop", "ATR_END"})
ATR_PREFIXES = ("T1_", "T2_", "T3_")


def collect_events(modules: dict[str, ir.Module], decls: dict[str, ast.ModuleDecl],
                   sink: DiagnosticSink) -> dict[str, ir.Event]:
    """Events by name; an event several observers emit is one event with several emitters."""
    events: dict[str, ir.Event] = {}
    idents: dict[str, str] = {}
    for m in modules.values():
        for name in m.raises:
            ident = name.replace(".", "_")
            span = _emit_span(decls[m.name], name)
            if ident in ATR_SIGNALS or ident.startswith(ATR_PREFIXES):
                sink.error(span, f"event '{name}' clashes with the signal '{ident}' of the generated "
                                 "ATR (docs/esterel.md)")
                continue
            if ident in idents and idents[ident] != name:
                sink.error(span, f"event '{name}' clashes with event '{idents[ident]}' (both are "
                                 f"'{ident}' in C++ and Esterel)")
                continue
            idents[ident] = name
            prev = events.get(name)
            emitters = (prev.emitted_by if prev else ()) + (m.name,)
            events[name] = ir.Event(name, ident, emitters, prev.span if prev else span)
    return events


def declared_events(decls: dict[str, ast.ModuleDecl]) -> set[str]:
    """Every event name the declarations mention: `emits` lists and `out` event ports."""
    names = {n for m in decls.values() for em in m.emits for n, _ in em.events}
    return names | {f"{m.name}.{p.name}" for m in decls.values() for p in m.ports
                    if p.direction == "out" and p.type_name == "event"}


def _emit_span(m: ast.ModuleDecl, name: str) -> Span:
    for em in m.emits:
        for n, span in em.events:
            if n == name:
                return span
    return next((p.name_span for p in m.ports if f"{m.name}.{p.name}" == name), m.name_span)


def check_event_refs(decls: list[ast.Precondition] | list[ast.Postcondition], events: dict[str, ir.Event],
                     silent: set[str], sink: DiagnosticSink) -> tuple[str, ...]:
    names: list[str] = []
    for d in decls:
        for ref in d.events:
            if ref.name not in events:
                if ref.name not in silent:
                    sink.error(ref.span, f"unknown event '{ref.name}': no observer or event port emits it")
            elif ref.name not in names:
                names.append(ref.name)
    return tuple(names)


def check_exception(e: ast.ExceptionDecl, modules: dict[str, ir.Module], events: dict[str, ir.Event],
                    robot: ir.Robot, tasks: dict[str, ast.TaskDecl], consts: Consts,
                    sink: DiagnosticSink, silent: set[str]) -> ir.ExceptionHandler | None:
    """T1 changes tunable parameters, T2 names an existing recovery task, T3 has no body."""
    ok = True
    if e.event.name not in events:
        if e.event.name not in silent:
            sink.error(e.event.span, f"no observer emits event '{e.event.name}'")
        ok = False
    if e.kind not in ("T1", "T2", "T3"):
        sink.error(e.kind_span, f"unknown exception type '{e.kind}', expected 'T1', 'T2' or 'T3'")
        return None
    if e.kind == "T1" and not e.actions:
        sink.error(e.kind_span, "a T1 exception changes at least one parameter: 'exception E : T1 { M.p = v; }'")
        ok = False
    if e.kind != "T1" and e.actions:
        sink.error(e.actions[0].span, f"only T1 exceptions change parameters; {e.kind} does not")
        ok = False
    if e.kind == "T2" and e.recovery is None:
        sink.error(e.kind_span, "a T2 exception names its recovery task: 'exception E : T2 recover TASK;'")
        ok = False
    if e.recovery is not None:
        name, span = e.recovery
        if e.kind != "T2":
            sink.error(span, f"only T2 exceptions name a recovery task; {e.kind} does not")
            ok = False
        elif name not in tasks or tasks[name].template:
            sink.error(span, f"unknown recovery robot task '{name}'")
            ok = False
        elif declared_robot(name, tasks) not in (None, robot.name):
            sink.error(span, f"the recovery task '{name}' drives robot '{declared_robot(name, tasks)}', "
                             f"not '{robot.name}' of the task it recovers")
            ok = False
    actions = tuple(a for a in (check_action(a, modules, robot, consts, sink) for a in e.actions) if a)
    if not ok or len(actions) != len(e.actions):
        return None
    return ir.ExceptionHandler(e.event.name, e.kind, actions, e.recovery[0] if e.recovery else None, e.span)


def check_duplicate_handlers(exceptions: tuple[ir.ExceptionHandler, ...], sink: DiagnosticSink) -> None:
    seen: dict[str, ir.ExceptionHandler] = {}
    for x in exceptions:
        if x.event in seen:
            sink.error(x.span, f"event '{x.event}' is already handled by an exception",
                       sink.note(seen[x.event].span, "first handled here"))
        else:
            seen[x.event] = x


def warn_unhandled(events: dict[str, ir.Event], handled: tuple[str, ...],
                   behaviors: list[ast.Behavior], sink: DiagnosticSink) -> None:
    """A warning for each event that no pre/postcondition, exception or `behavior` test reads."""
    tested: set[str] = set()
    for b in behaviors:
        tested |= signals_tested(b.body)
    read = set(handled)  # a set: one lookup per event, not a scan of every handler
    for ev in events.values():
        if ev.name not in read and ev.ident not in tested and ev.name not in tested:
            sink.warning(ev.span, f"event '{ev.name}' is emitted but handled nowhere")
