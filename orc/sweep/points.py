"""The points of a study, checked by the spec's own checker, and their parameter blocks.

The spec is compiled once (its build is the study's binary); each point is a set of `--set`
texts on top of the user's. The checker runs once per distinct combination of the values of one
module's axes (constraints between a module's parameters are checked with all of them; the
horizon, which depends on the motion parameters, too); a point's block is the base block with
the slots of those modules replaced (module_context: the unit's own derivations, e.g. a
trajectory's coefficients) and the time limit recomputed.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from .. import ir
from ..check_bounds import run_end_us
from ..codegen import runtime_params
from ..codegen.context import banner
from ..codegen.model import ParamMember
from ..codegen.modules import module_context
from ..compiler import Compilation
from ..diagnostics import DiagnosticSink, Severity
from ..loader import load
from ..pipeline import check_loaded
from .grid import Axis, AxisText, GridError, axis_values


def value_text(x: float) -> str:
    return repr(float(x))


class Study:
    """A compiled spec, the user's `--set`s, and the checker to validate points with."""

    def __init__(self, path: str, compiled: Compilation, sets: Sequence[str], root: str | None) -> None:
        self.path, self.compiled, self.sets, self.root = path, compiled, list(sets), root
        self.task = compiled.task
        self.loaded = load(path, DiagnosticSink(), root)
        self.base = list(compiled.context.params)
        self._checked: dict[tuple[str, tuple[tuple[str, float], ...]], ir.Module] = {}

    def check(self, assignments: Sequence[tuple[str, str]]) -> tuple[ir.RobotTask | None, list[str]]:
        """The task with `key=text` assignments on top of the user's sets, or the checker's
        messages."""
        overrides = self.sets + [f"{k}={t}" for k, t in assignments]
        # the spec compiled with the user's sets: its automata are valid, and a value changes none
        program, diagnostics = check_loaded(self.loaded, self.path, overrides, self.root, automata=False)
        errors = [d.message for d in diagnostics if d.severity is Severity.ERROR]
        task = next((t for t in program.tasks if t.name == self.task.name), None)
        return (task if not errors else None), errors

    def si_value(self, key: str, text: str) -> tuple[float | None, list[str]]:
        task, errors = self.check([(key, text)])
        if task is None:
            return None, errors
        module, _, param = key.partition(".")
        m = task.module(module)
        prm = m.param(param) if m is not None else None
        if prm is None or prm.kind not in ("scalar", "int"):
            return None, [f"'{key}' is not a scalar parameter: a study's axes are numbers"]
        return float(prm.value), []  # type: ignore[arg-type]

    def axis(self, a: AxisText) -> tuple[Axis | None, list[str]]:
        """The checked axis, or why it cannot be swept (unknown, structural, a bad value)."""
        kind = runtime_params.is_runtime(self.task, a.module, a.param)
        if kind is None:
            return None, [f"'{a.key}' is not a parameter of task {self.task.name}"]
        if kind is False:
            return None, [f"'{a.key}' is structural (it changes the generated code): a study sweeps "
                          "run-time parameters only; compare builds with `orc run --set`"]
        if any(s.split("=", 1)[0].strip() == a.key for s in self.sets):
            return None, [f"'{a.key}' is both set (--set) and swept (--grid)"]
        si, errors = [], []
        for text in a.values:
            v, why = self.si_value(a.key, text)
            errors += [f"value '{text}': {w}" for w in why]
            si.append(v)
        if errors:
            return None, errors
        return axis_values(a, [float(v) for v in si if v is not None]), []

    def module_for(self, module: str, values: tuple[tuple[str, float], ...]) -> ir.Module:
        """The checked module with these values of its axes (GridError: the checker refused)."""
        key = (module, values)
        if key not in self._checked:
            task, errors = self.check([(k, value_text(v)) for k, v in values])
            if task is None:
                shown = ", ".join(f"{k}={value_text(v)}" for k, v in values)
                raise GridError(f"the point {shown} is refused by the checker: {'; '.join(errors)}")
            m = task.module(module)
            assert m is not None
            self._checked[key] = m
        return self._checked[key]

    def block(self, point: dict[str, float]) -> str:
        """The parameter block of one point (runtime_params.file_text)."""
        by_module: dict[str, list[tuple[str, float]]] = {}
        for k, v in sorted(point.items()):
            by_module.setdefault(k.split(".", 1)[0], []).append((k, v))
        replaced = {name: self.module_for(name, tuple(vs)) for name, vs in by_module.items()}
        task = dataclasses.replace(self.task, modules=tuple(replaced.get(m.name, m) for m in self.task.modules))
        slots: dict[str, ParamMember] = {s.key: s for s in self.base}
        text = banner(task)
        for m in replaced.values():
            for pm in module_context(task, m, text).tunables:
                if pm.key:
                    slots[pm.key] = pm
        limit = runtime_params.time_limit(int(round(run_end_us(task)[0])))
        slots[limit.key] = limit
        ordered = [slots[s.key] for s in self.base]
        return runtime_params.file_text(ordered, self.compiled.context.params_shape)
