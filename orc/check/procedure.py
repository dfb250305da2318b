"""Checks of a Robot-procedure (docs/procedures.md), with spans; AST -> model.Procedure.

Resources: a procedure drives one robot; every task it runs (and every recovery task) must be
on it, and all of them share one plant (same class and parameters). Two tasks may never drive
the robot in the same instant, so the branches of `||` may not both run tasks.
"""
from __future__ import annotations

from collections.abc import Iterator

from .. import ir
from ..classes import unit_of
from ..diagnostics import DiagnosticSink
from ..identifiers import check_identifier
from ..syntax import ast
from ..syntax.procedure_ast import (
    PAbort,
    PAwait,
    PEvent,
    PHandled,
    PLoopEach,
    PPar,
    PPresent,
    ProcedureDecl,
    PRun,
    PSeq,
    PStmt,
)
from .procedure_ir import Procedure


def declared_robot(name: str, decls: dict[str, ast.TaskDecl]) -> str | None:
    """The robot a task declaration names, itself or through its `extends` chain (None: none)."""
    seen: set[str] = set()
    while name in decls and name not in seen:
        seen.add(name)
        d = decls[name]
        if d.robot is not None:
            return d.robot[0]
        if d.extends is None:
            return None
        name = d.extends[0]
    return None


def children(s: PStmt) -> Iterator[PStmt]:
    if isinstance(s, (PSeq,)):
        yield from s.items
    elif isinstance(s, PPar):
        yield from s.branches
    elif isinstance(s, (PAbort, PLoopEach)):
        yield s.body
    elif isinstance(s, PPresent):
        yield s.then
        if s.orelse is not None:
            yield s.orelse
    elif isinstance(s, PHandled):
        yield s.body
        yield from (h.body for h in s.handlers)


def runs(s: PStmt) -> Iterator[PRun]:
    """Every `run` in s, in source order."""
    if isinstance(s, PRun):
        yield s
    for c in children(s):
        yield from runs(c)


def events(s: PStmt) -> Iterator[PEvent]:
    if isinstance(s, (PAwait, PAbort, PLoopEach, PPresent)):
        yield s.event
    for c in children(s):
        yield from events(c)


def _plant_key(plant: ir.Module) -> tuple[object, ...]:
    """What must be equal for two tasks to share their plant: all but the initial configuration
    (the robot starts at the first task's; a later task's is where its spec is written from)."""
    iface = unit_of(plant.cls).plant
    initial = iface.initial if iface is not None else ""
    return (plant.cls, plant.timing.period_us, tuple((p.name, p.value) for p in plant.params if p.name != initial))


class _Checker:
    def __init__(self, decl: ProcedureDecl, robot: ir.Robot, tasks: dict[str, ir.RobotTask],
                 decls: dict[str, ast.TaskDecl], sink: DiagnosticSink):
        self.decl, self.robot, self.tasks, self.decls, self.sink = decl, robot, tasks, decls, sink
        self.used: dict[str, ir.RobotTask] = {}

    def run_targets(self) -> bool:
        ok = True
        for r in runs(self.decl.body):
            ok &= self._task(r.task, r.name_span, "run") is not None
        return ok

    def _task(self, name: str, span: object, what: str) -> ir.RobotTask | None:
        sink = self.sink
        d = self.decls.get(name)
        if d is None or d.template:
            sink.error(span, f"unknown robot task '{name}'" if d is None  # type: ignore[arg-type]
                       else f"'{name}' is a template; a procedure runs robot tasks")
            return None
        robot = declared_robot(name, self.decls)
        if robot is not None and robot != self.robot.name:
            sink.error(span, f"robot task '{name}' drives robot '{robot}', which procedure "  # type: ignore[arg-type]
                             f"'{self.decl.name}' lacks: it drives '{self.robot.name}'")
            return None
        task = self.tasks.get(name)
        if task is None:  # its own errors are reported already
            return None
        if name not in self.used:
            self.used[name] = task
            self._recoveries(task)
        return task

    def _recoveries(self, task: ir.RobotTask) -> None:
        for x in task.exceptions:
            robot = declared_robot(x.recovery, self.decls) if x.recovery else None
            if robot is not None and robot != self.robot.name:
                self.sink.error(x.span, f"the recovery task '{x.recovery}' of task '{task.name}' drives "
                                        f"robot '{robot}', which procedure '{self.decl.name}' lacks")

    def one_plant(self) -> None:
        first: tuple[str, ir.Module] | None = None
        for r in runs(self.decl.body):
            task = self.used.get(r.task)
            plant = next((m for m in task.modules if m.role == "plant"), None) if task else None
            if plant is None:
                continue
            if first is None:
                first = (r.task, plant)
            elif _plant_key(plant) != _plant_key(first[1]):
                self.sink.error(r.name_span, f"the tasks of a procedure share one plant: '{plant.name}' of "
                                             f"'{r.task}' differs from '{first[1].name}' of '{first[0]}'")

    def shared_limits(self) -> None:
        """The plant's fault bounds (`limit saturation`, `limit velocity`) guard the one shared
        plant: the tasks that declare one must declare the same value."""
        first: dict[str, tuple[str, object]] = {}
        for r in runs(self.decl.body):
            task = self.used.get(r.task)
            if task is None:
                continue
            for kind, value in (("saturation", task.limits.saturation_us), ("velocity", task.limits.velocity)):
                if value is None:
                    continue
                seen = first.setdefault(kind, (r.task, value))
                if seen[1] != value:
                    self.sink.error(r.name_span, f"the tasks of a procedure share one plant: 'limit {kind}' "
                                                 f"of '{r.task}' differs from that of '{seen[0]}'")

    def statement(self, s: PStmt) -> None:
        if isinstance(s, PPar):
            self._parallel(s)
        if isinstance(s, PHandled):
            for h in s.handlers:
                self._handler(s.body, h)
        for c in children(s):
            self.statement(c)

    def _parallel(self, s: PPar) -> None:
        driving = [(b, next(runs(b), None)) for b in s.branches]
        driving = [(b, r) for b, r in driving if r is not None]
        for (_, a), (_, b) in zip(driving, driving[1:]):
            assert a is not None and b is not None
            self.sink.error(b.span, f"tasks '{a.task}' and '{b.task}' would drive robot '{self.robot.name}' "
                                    "in the same instant: the branches of '||' must use disjoint resources",
                            self.sink.note(a.span, "the other branch runs it here"))

    def _handler(self, body: PStmt, h: object) -> None:
        from ..syntax.procedure_ast import PHandler
        assert isinstance(h, PHandler)
        if h.kind != "T2":
            self.sink.error(h.kind_span, f"'on' handles T2 exceptions, found '{h.kind}' (a T3 always "
                                         "stops the application)")
            return
        if not any(r.task == h.task for r in runs(body)):
            self.sink.error(h.task_span, f"task '{h.task}' is not run by the statement this handler guards")
            return
        task = self.used.get(h.task)
        if task is None:
            return
        if not any(x.kind == "T2" and x.event == h.event for x in task.exceptions):
            t2 = ", ".join(f"'{x.event}'" for x in task.exceptions if x.kind == "T2") or "none"
            self.sink.error(h.event_span, f"'{h.event}' is not a T2 exception of task '{h.task}' (its T2: {t2})")

    def merged_names(self) -> None:
        """The controller names module M of task T `T_M` (orc/codegen/procedure_controller.py): unique."""
        seen: dict[str, str] = {}
        for t in self.used.values():
            for m in t.modules:
                name = f"{t.name}_{m.name}"
                if m.role != "plant" and name in seen:
                    self.sink.error(self.decl.name_span, f"procedure '{self.decl.name}': module '{m.name}' of "
                                    f"task '{t.name}' and a module of task '{seen[name]}' are both '{name}' in "
                                    "its controller; rename one")
                seen.setdefault(name, t.name)

    def event_refs(self) -> None:
        inputs = {n for n, _ in self.decl.inputs}
        for e in events(self.decl.body):
            if e.name in inputs:
                continue
            task_name, _, ev = e.name.partition(".")
            task = self.used.get(task_name)
            if task is None:
                self.sink.error(e.span, f"unknown event '{e.name}': neither an input of procedure "
                                        f"'{self.decl.name}' nor 'TASK.EVENT' of a task it runs")
            elif task.event(ev) is None:
                self.sink.error(e.span, f"task '{task_name}' has no event '{ev}'")


def check_procedure(decl: ProcedureDecl, robots: dict[str, ir.Robot], tasks: dict[str, ir.RobotTask],
                    decls: dict[str, ast.TaskDecl], sink: DiagnosticSink) -> Procedure | None:
    check_identifier(decl.name, decl.name_span, "procedure", sink)
    robot = robots.get(decl.robot[0])
    if robot is None:
        sink.error(decl.robot[1], f"unknown robot '{decl.robot[0]}'")
        return None
    for name, span in decl.inputs:
        check_identifier(name, span, "procedure input", sink)
    before = len(sink.items)
    c = _Checker(decl, robot, tasks, decls, sink)
    if next(runs(decl.body), None) is None:
        sink.error(decl.name_span, f"procedure '{decl.name}' runs no robot task")
        return None
    if not c.run_targets():
        return None
    c.one_plant()
    c.shared_limits()
    c.statement(decl.body)
    c.event_refs()
    c.merged_names()
    if any(d.severity.name == "ERROR" for d in sink.items[before:]):
        return None
    return Procedure(decl.name, robot, tuple(n for n, _ in decl.inputs), tuple(c.used.values()),
                     decl.body, decl.span, decl.span.path)
