"""Deadline-miss events: `M.deadline_miss` exists for a module M as soon as the task names it
(an exception, a pre/postcondition or a `behavior` test), emitted by the timed simulation when
a job of M has not completed by M's next release. Naming it adds nothing to the logical-time
simulation (where no job takes time, so no deadline is ever missed)."""
from __future__ import annotations

from collections.abc import Sequence

from .. import ir
from ..syntax import ast
from .signals import signals_tested

DEADLINE_SUFFIX = ".deadline_miss"


def _references(items: Sequence[object]) -> list[tuple[str, object]]:
    """(event name, span) of every event an exception or pre/postcondition names."""
    out: list[tuple[str, object]] = []
    for i in items:
        if isinstance(i, ast.ExceptionDecl):
            out.append((i.event.name, i.event.span))
        elif isinstance(i, (ast.Precondition, ast.Postcondition)):
            out += [(r.name, r.span) for r in i.events]
    return out


def deadline_events(items: Sequence[object], modules: dict[str, ir.Module],
                    known: dict[str, ir.Event]) -> dict[str, ir.Event]:
    """The deadline-miss events `items` refer to, of modules that are scheduled (not the plant)."""
    refs: dict[str, object] = {}
    for n, s in _references(items):
        refs.setdefault(n, s)  # the first reference's span, found by name (not a scan per module)
    tested: set[str] = set()
    for b in items:
        if isinstance(b, ast.Behavior):
            tested |= signals_tested(b.body)
    out: dict[str, ir.Event] = {}
    for m in modules.values():
        name = m.name + DEADLINE_SUFFIX
        ident = name.replace(".", "_")
        if m.role == "plant" or name in known:
            continue
        span = refs.get(name)
        if span is None and (ident in tested or name in tested):
            span = m.span
        if span is not None:
            out[name] = ir.Event(name, ident, (m.name,), span)  # type: ignore[arg-type]
    return out


def overloaded(items: Sequence[object]) -> frozenset[str]:
    """Modules whose deadline miss the task names (an exception, a pre/postcondition, a
    `behavior` test): they may be overloaded on purpose (unschedulable: a warning, not an
    error; a duration longer than the period)."""
    names = {n for n, _ in _references(items)}
    for b in items:
        if isinstance(b, ast.Behavior):
            names |= {s.replace("_deadline_miss", DEADLINE_SUFFIX) for s in signals_tested(b.body)}
    return frozenset(n.removesuffix(DEADLINE_SUFFIX) for n in names if n.endswith(DEADLINE_SUFFIX))
