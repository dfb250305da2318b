"""The points of a study, checked by the spec's own checker, and their parameter blocks.

The spec is compiled once (its build is the study's binary); each point sets some parameters
(a swept number of a vector is put into the parameter's value in the spec) on top of the user's
`--set`s, each as the `--set` text `M.P=<literal>`. The checker runs once per distinct
combination of one module's values (constraints between a module's parameters are checked with
all of them; the horizon, which depends on the motion parameters, too); a point's block is the
base block with the slots of the modules that check changed replaced (module_context: the
unit's own derivations, e.g. a trajectory's coefficients, or via frames written from `start` =
FK(q0)) and the time limit recomputed. When two modules' values change one same third module,
the point is checked with all its values at once.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from .. import ir
from ..check.bounds import run_end_us
from ..classes import runtime_params
from ..codegen.context import banner
from ..codegen.modules import module_context
from ..context_types import ParamMember
from ..diagnostics import Diagnostic, DiagnosticSink
from ..pipeline import Compilation
from ..syntax.loader import load
from .checking import TaskChecker
from .grid import Axis, AxisText, GridError, Option, Piece, Target, axis_values
from .leaves import Raw, Value, is_number, leaf, literal, shape, with_leaf
from .perturb import Perturbation, PerturbText, spreads

Dim = Any  # an Axis or a Perturbation: key, param, index, columns, cells(), draw()


def value_text(x: float) -> str:
    return repr(float(x))


class Study:
    """A compiled spec, the user's `--set`s, and the checker to validate points with."""

    def __init__(self, path: str, compiled: Compilation, sets: Sequence[str], root: str | None) -> None:
        self.path, self.compiled, self.sets, self.root = path, compiled, list(sets), root
        self.task = compiled.task
        self.loaded = load(path, DiagnosticSink(), root)
        self.base = list(compiled.context.params)
        self._checked: dict[Any, dict[str, ir.Module] | str] = {}
        self._checker = TaskChecker(self.loaded, path, root, self.task.name)

    def check(self, assignments: Sequence[tuple[str, str]]) -> tuple[ir.RobotTask | None, list[Diagnostic]]:
        """The task with `key=text` assignments on top of the user's sets, or the checker's errors
        (the spec compiled with the user's sets: its automata are valid, and a value changes none)."""
        return self._checker.check(self.sets + [f"{k}={t}" for k, t in assignments])

    def param(self, key: str) -> ir.Param | None:
        module, _, name = key.partition(".")
        m = self.task.module(module)
        return m.param(name) if m is not None else None

    def _target(self, opt: Option, t: Target, flag: str) -> tuple[ir.Param | None, list[str]]:
        """The parameter a target names, or why it cannot be swept (unknown, structural, set)."""
        kind = runtime_params.is_runtime(self.task, t.module, t.param)
        where = (t.start, t.end)
        if kind is None:
            return None, [opt.diagnostic(*where, f"'{t.param_key}' is not a parameter of task {self.task.name}")]
        if kind is False:
            return None, [opt.diagnostic(*where, f"'{t.param_key}' is structural (it changes the generated code): a "
                                         "study sweeps run-time parameters only; compare builds with `orc run --set`")]
        if any(s.split("=", 1)[0].strip() == t.param_key for s in self.sets):
            return None, [opt.diagnostic(*where, f"'{t.param_key}' is both set (--set) and {flag}")]
        prm = self.param(t.param_key)
        assert prm is not None
        v = prm.value
        for depth, i in enumerate(t.index):
            if not isinstance(v, tuple) or i >= len(v):
                at = t.param_key + "".join(f"[{j}]" for j in t.index[:depth])
                what = f"has {len(v)} values (0 to {len(v) - 1})" if isinstance(v, tuple) else "is a number"
                return None, [opt.diagnostic(*where, f"'{at}' {what}: no [{i}]")]
            v = v[i]
        if not (is_number(v) or (isinstance(v, tuple) and not t.index)):
            return None, [opt.diagnostic(*where, f"'{t.key}' is not a number: a study's values are numbers "
                                         "(index a list down to one: M.P[i][j])")]
        return prm, []

    def _value(self, opt: Option, t: Target, prm: ir.Param, piece: Piece) -> tuple[Value, list[str]]:
        """One value of an axis through the checker: its SI value, or the checker's errors in
        the option's text (a component's text is put into the parameter's value in the spec)."""
        head = f"{t.param_key}="
        text = literal(with_leaf(prm.value, t.index, Raw("\x00"))) if t.index else "\x00"
        offset = len(head) + text.index("\x00")
        task, errors = self.check([(t.param_key, text.replace("\x00", piece.text))])
        if task is None:
            return None, [self._mapped(opt, piece, offset, d) for d in errors]
        m = task.module(t.module)
        value = m.param(t.param).value if m is not None and m.param(t.param) is not None else None  # type: ignore[union-attr]
        if shape(value) != shape(prm.value):
            return None, [opt.diagnostic(piece.start, piece.end, f"'{t.param_key}' has the shape of the build "
                                         f"({_size(prm.value)}), found {_size(value)}: a size is structural")]
        return leaf(value, t.index), []

    def _mapped(self, opt: Option, piece: Piece, offset: int, d: Diagnostic) -> str:
        """A checker error on the `--set` text of a value, under the value in the option."""
        ours = d.span.path == f"--set[{len(self.sets) + 1}]"
        lo, hi = d.span.col - 1 - offset, d.span.end_col - 1 - offset
        if ours and 0 <= lo and hi <= len(piece.text) and d.span.end_line == d.span.line:
            return opt.diagnostic(piece.start + lo, piece.start + hi, d.message)
        where = "" if ours else f" ({d.span})"
        return opt.diagnostic(piece.start, piece.end, d.message + where)

    def axis(self, a: AxisText) -> tuple[Axis | None, list[str]]:
        """The checked axis, or why it cannot be swept (unknown, structural, a bad value)."""
        prm, problems = self._target(a.option, a.target, "swept (--grid)")
        if prm is None:
            return None, problems
        si = []
        for piece in a.values:
            v, why = self._value(a.option, a.target, prm, piece)
            problems += why
            si.append(v)
        if problems:
            return None, problems
        whole = not a.target.index and isinstance(prm.value, tuple)
        return axis_values(a, si, whole), []

    def perturbation(self, p: PerturbText) -> tuple[Perturbation | None, list[str]]:
        prm, problems = self._target(p.option, p.target, "perturbed (--perturb)")
        if prm is None:
            return None, problems
        # a frame's rotation is dimensionless, its position in the declared unit (a length)
        units = ("1", prm.unit) if prm.kind == "frames" else (prm.unit,)
        return spreads(p, leaf(prm.value, p.target.index), units)

    def assignments(self, point: dict[str, Value], dims: Sequence[Dim]) -> dict[str, Value]:
        """MODULE.PARAM -> its whole value at this point (swept numbers put into the spec's value)."""
        out: dict[str, Value] = {}
        for d in sorted(dims, key=lambda d: len(d.index)):  # whole values first, then their numbers
            prm = self.param(d.param)
            assert prm is not None
            out[d.param] = with_leaf(out.get(d.param, prm.value), d.index, point[d.key])
        return out

    def _changed(self, values: tuple[tuple[str, Value], ...]) -> dict[str, ir.Module] | str:
        """The modules these values change (checked; cached), or the checker's messages."""
        if values not in self._checked:
            task, errors = self.check([(k, literal(v)) for k, v in values])
            if task is None:
                self._checked[values] = "; ".join(f"{d.message}" for d in errors)
            else:
                base = {m.name: m for m in self.task.modules}
                self._checked[values] = {m.name: m for m in task.modules if base.get(m.name) != m}
        return self._checked[values]

    def checked_modules(self, values: dict[str, Value]) -> dict[str, ir.Module]:
        """The modules of the task at these values (GridError: the checker refused them)."""
        by_module: dict[str, list[tuple[str, Value]]] = {}
        for k, v in sorted(values.items()):
            by_module.setdefault(k.split(".", 1)[0], []).append((k, v))
        groups = [self._changed(tuple(vs)) for vs in by_module.values()]
        if any(isinstance(g, dict) for g in groups) and len(groups) > 1:
            names = [n for g in groups if isinstance(g, dict) for n in g]
            if len(names) != len(set(names)):  # two modules' values change one module: check together
                groups = [self._changed(tuple(sorted(values.items())))]
        refused = [g for g in groups if isinstance(g, str)]
        if refused:
            shown = ", ".join(f"{k}={literal(v)}" for k, v in sorted(values.items()))
            raise GridError(f"the point {shown} is refused by the checker: {'; '.join(refused)}")
        return {n: m for g in groups if isinstance(g, dict) for n, m in g.items()}

    def block(self, point: dict[str, Value], dims: Sequence[Dim] | None = None) -> str:
        """The parameter block of one point (runtime_params.file_text)."""
        return self.block_and_end(point, dims)[0]

    def block_and_end(self, point: dict[str, Value], dims: Sequence[Dim] | None = None) -> tuple[str, int]:
        """The parameter block of one point and its run's time limit (us)."""
        values = self.assignments(point, dims) if dims is not None else dict(point)
        replaced = self.checked_modules(values)
        task = dataclasses.replace(self.task, modules=tuple(replaced.get(m.name, m) for m in self.task.modules))
        slots: dict[str, ParamMember] = {s.key: s for s in self.base}
        text = banner(task)
        for m in replaced.values():
            for pm in module_context(task, m, text).tunables:
                if pm.key:
                    slots[pm.key] = pm
        end_us = int(round(run_end_us(task)[0]))
        limit = runtime_params.time_limit(end_us)
        slots[limit.key] = limit
        ordered = [slots[s.key] for s in self.base]
        return runtime_params.file_text(ordered, self.compiled.context.params_shape), end_us


def _size(v: Value) -> str:
    if not isinstance(v, tuple):
        return "a number"
    inner = f" of {len(v[0])}" if v and isinstance(v[0], tuple) else ""
    return f"{len(v)} values{inner}"
