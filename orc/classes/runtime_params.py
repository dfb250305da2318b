"""Run-time parameters: values read by the built simulator at start, never compiled in.

A parameter whose value does not change the structure of the generated code (its class unit
declares it `tunable` or `runtime`, orc/classes/base.py) becomes a member of its module struct
without an initialiser, and a *slot* of the task's parameter file: key `M.P` (or a block a unit
derives from its parameters, e.g. `TG.trajectory` from `TG.via` and `TG.durations`), kind and
count. orc writes the file (`params.txt`) from the checked program; the simulator checks its
shape (the hash of every slot's key, kind and count), each key and count in order, and every
number, and refuses a mismatch before it runs (templates/runtime/orc/params.hpp). Since the
generated sources hold no run-time value, the build cache key does not change with them
(orc/sim/build.py leaves `params.txt` and `context.json` out of the build).
"""
from __future__ import annotations

import hashlib

from .. import cpp_names, ir
from ..context_types import ModuleContext, ParamMember

PARAMS_FILE = "params.txt"
FORMAT = "orc-params 1"
TIME_LIMIT_KEY = "run.time_limit"  # s: the end of the commanded motion plus the margin


def number(x: float) -> str:
    """A value as the file writes it: shortest round-trip text (strtod reads it back exactly)."""
    x = float(x)
    if x != x:
        raise ValueError("a run-time parameter is not a number")
    return repr(x) if x != 0.0 else "0.0"


def key(module: str, param: str) -> str:
    return cpp_names.event_text(f"{module}.{param}")


def scalar(m: ir.Module, prm: ir.Param, ctype: str) -> ParamMember:
    """A scalar or boolean parameter as a run-time member."""
    member = cpp_names.param_member(prm.name)
    value = (1.0 if prm.value else 0.0) if ctype == "bool" else float(prm.value)  # type: ignore[arg-type]
    return ParamMember(member, ctype, "", f"{prm.name} ({prm.unit})", key(m.name, prm.name),
                       "bool" if ctype == "bool" else "double", [number(value)])


def matrix(m: ir.Module, prm: ir.Param, ctype: str, values: list[float]) -> ParamMember:
    """A vector (one column) or matrix parameter (row by row) as a run-time Eigen member."""
    return ParamMember(cpp_names.param_member(prm.name), ctype, "", f"{prm.name} ({prm.unit})",
                       key(m.name, prm.name), "matrix", [number(v) for v in values])


def array(module: str, name: str, values: list[float], comment: str) -> ParamMember:
    """A block a unit derives from its run-time parameters: a std::array<double, N> member."""
    return ParamMember(cpp_names.param_member(name), f"std::array<double, {len(values)}>", "", comment,
                       key(module, name), "array", [number(v) for v in values])


def add_block(mc: ModuleContext, module: str, name: str, values: list[float], comment: str) -> None:
    """Adds a derived block (`array`) to the module's run-time members; its template reads it as
    `{{ m.p.<name> }}`, like a parameter, so its name must be none of the class's parameters."""
    if name in mc.p:
        raise RuntimeError(f"module {module}: the derived block '{name}' has a parameter's name")
    mc.tunables.append(array(module, name, values, comment))
    mc.p[name] = mc.tunables[-1].member


def shape(slots: list[ParamMember]) -> str:
    """The file's shape: what the binary was built to read (keys, kinds, counts, in order)."""
    text = "\n".join(f"{s.key} {s.kind} {len(s.values)}" for s in slots)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def file_text(slots: list[ParamMember], shape_hash: str) -> str:
    """The parameter file: a header naming the shape, one line per slot, `end`."""
    lines = [f"{FORMAT} {shape_hash} {len(slots)}"]
    lines += [f"{s.key} {len(s.values)} {' '.join(s.values)}" for s in slots]
    return "\n".join(lines + ["end"]) + "\n"


def time_limit(t_end_us: int) -> ParamMember:
    return ParamMember("t_limit_us", "orc::Micros", "", "s: the run's time limit", TIME_LIMIT_KEY,
                       "micros", [number(t_end_us * 1e-6)])


def is_runtime(task: ir.RobotTask, module: str, param: str) -> bool | None:
    """Whether `module.param` is read at run time (True), structural (False), or not a
    parameter of the task (None). Generic: the class unit's declaration decides."""
    from . import unit_of

    m = task.module(module)
    if m is None or m.param(param) is None:
        return None
    prm = m.param(param)
    assert prm is not None
    unit = unit_of(m.cls)
    if unit.adapt is not None and unit.ports_from_spec:  # user modules: every number is a member
        return prm.kind in ("bool", "scalar", "int", "vector")
    spec = unit.param(param)
    return bool(prm.tunable or (spec is not None and spec.runtime))


def structural_sets(task: ir.RobotTask, sets: list[str]) -> list[str]:
    """The `--set M.P=V` texts that change the generated code (the others are run-time)."""
    out = []
    for text in sets:
        target = text.split("=", 1)[0].strip()
        module, _, param = target.partition(".")
        if is_runtime(task, module, param) is False:
            out.append(target)
    return out


def rebuild_reason(task: ir.RobotTask, sets: list[str] | None, cached: bool) -> str:
    """What `orc run` adds to its 'built'/'reusing' line: which `--set`s are structural."""
    structural = structural_sets(task, list(sets or []))
    if structural:
        return f" ({', '.join(structural)}: structural, {'built once before' if cached else 'rebuilt'})"
    if sets:  # run-time values only; a rebuild then means a size changed (a via point more)
        return " (--set of run-time parameters only: no rebuild)" if cached else " (a size changed: rebuilt)"
    return ""
