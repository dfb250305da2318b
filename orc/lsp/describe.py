"""Hover texts (Markdown) from the class registry (orc/classes): what a class, a parameter or a
port is, as its unit declares it. Nothing here is hand-kept: a new class or parameter shows up
as soon as its unit exists."""
from __future__ import annotations

import math

from .. import ir
from ..classes import CLASSES, ClassUnit, ParamSpec

_BOUNDS = {"positive": "> 0", "nonnegative": ">= 0"}
_SIZES = {"dof": "one value per joint"}
_TUNABLE = "tunable: a T1 exception may change it while the task runs"
_MAX_VALUE_CHARS = 120  # a hover shows the start of a long matrix, not all of it


def unit_text(unit: str, kind: str = "") -> str:
    """A declared unit in words; of a list of frames it is the unit of their positions."""
    if kind == "frames":
        return f"`{unit}` for each frame's position p (its rotation R is dimensionless)"
    return "`1` (dimensionless)" if unit == "1" else f"`{unit}`"


def _value_unit(checked: ir.Param) -> str:
    """What follows a parameter's value in this task: its SI unit, if any."""
    if checked.kind == "frames":
        return f" (positions in {checked.unit})"
    return "" if checked.unit == "1" else f" {checked.unit}"


def value_text(value: object) -> str:
    """A parameter's value as a reader would write it (SI numbers, words, lists)."""
    if value is None:
        return "required"
    if callable(value):  # a per-joint default (orc/classes/base.py per_joint)
        return str(value.__doc__)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:g}"
    if isinstance(value, tuple):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    return str(value)


def _short(text: str) -> str:
    return text if len(text) <= _MAX_VALUE_CHARS else text[:_MAX_VALUE_CHARS - 3] + "..."


def param_facts(p: ParamSpec) -> list[str]:
    """kind, SI unit, default, allowed words, size, bound, tunability: one fact a line."""
    facts = [f"kind: {p.kind}", f"SI unit: {unit_text(p.unit, p.kind)}",
             f"default: {_short(value_text(p.default))}"]
    if p.words:
        facts.append("one of: " + ", ".join(f"`{w}`" for w in p.words))
    if p.size:
        facts.append(f"size: {_SIZES.get(p.size, p.size)}")
    if p.bound:
        facts.append(f"bound: {_BOUNDS.get(p.bound, p.bound)}")
    if p.tunable:
        facts.append(_TUNABLE)
    return facts


def param_hover(unit: ClassUnit, p: ParamSpec, checked: ir.Param | None) -> str:
    lines = [f"**{p.name}**: parameter of `{unit.name}` ({unit.doc})", "", p.doc, ""]
    lines += [f"- {fact}" for fact in param_facts(p)]
    if checked is not None:
        lines.append(f"- value in this task: {_short(value_text(checked.value))}{_value_unit(checked)}")
    return "\n".join(lines)


def class_hover(unit: ClassUnit) -> str:
    ports = ", ".join(f"{p.direction} `{p.name}`: {p.kind}" + ("" if p.required else " (optional)")
                      for p in unit.ports)
    params = ", ".join(f"`{p.name}` [{p.unit}]" for p in unit.params)
    lines = [f"**{unit.name}** ({unit.role} class): {unit.doc}", ""]
    if ports:
        lines.append(f"- ports: {ports}")
    if params:
        lines.append(f"- parameters: {params}")
    if unit.max_events:
        lines.append(f"- emits {unit.min_events} to {unit.max_events} events")
    return "\n".join(lines)


def module_hover(role: str, name: str, cls: str) -> str:
    unit = CLASSES.get(cls)
    doc = f": {unit.doc}" if unit is not None else " (a user module: C++ body of its own)"
    return f"{role} **{name}** : `{cls}`{doc}"


def port_hover(module: str, cls: str, direction: str, port: str, type_name: str) -> str:
    unit = CLASSES.get(cls)
    spec = next((p for p in unit.ports if p.name == port), None) if unit is not None else None
    note = "" if spec is None or spec.required else " (optional for the class)"
    doc = "" if spec is None else f"\n\n{spec.doc}"
    return f"{direction} port **{module}.{port}**: {type_name}{note}{doc}"


def event_hover(name: str, emitters: tuple[str, ...]) -> str:
    by = ", ".join(f"`{m}`" for m in emitters) if emitters else "no module"
    return f"event **{name}**, emitted by {by}"


def class_param(cls: str, name: str) -> tuple[ClassUnit, ParamSpec] | None:
    unit = CLASSES.get(cls)
    if unit is None:
        return None
    spec = next((p for p in unit.params if p.name == name), None)
    return None if spec is None else (unit, spec)
