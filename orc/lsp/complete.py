"""Completion from the class registry: module classes after `module NAME :` (those of the role
written), a class's parameters inside its module's braces, and after `M.` the ports and
parameters of module M. Works on the text before the cursor, which rarely parses while typing."""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..classes import CLASSES
from . import describe

_CLASS_AT = re.compile(r"\b(module|observer|plant)\s+[A-Za-z_]\w*\s*:\s*([A-Za-z_]\w*)?$")
_MEMBER_AT = re.compile(r"\b([A-Za-z_]\w*)\s*\.\s*([A-Za-z_]\w*)?$")
_BODY_START = re.compile(r"^\s*([A-Za-z_]\w*)?$")  # a statement's first word
_OPENERS = re.compile(r"\b(?:module|observer|plant)\s+[A-Za-z_]\w*\s*:\s*([A-Za-z_]\w*)\s*\{|\{|\}")
_COMMENT = re.compile(r"//[^\n]*")


@dataclass(frozen=True, slots=True)
class Item:
    label: str
    kind: str  # "class" | "param" | "port"
    detail: str
    doc: str


def _classes(role: str) -> list[Item]:
    return [Item(name, "class", f"{unit.role} class", describe.class_hover(unit))
            for name, unit in CLASSES.items() if unit.role == role]


def _params(cls: str) -> list[Item]:
    unit = CLASSES.get(cls)
    if unit is None:
        return []
    return [Item(p.name, "param", f"{p.kind} [{p.unit}]", describe.param_hover(unit, p, None))
            for p in unit.params]


def enclosing_class(before: str) -> str | None:
    """The class of the module declaration whose braces hold the end of `before`."""
    stack: list[str | None] = []
    for m in _OPENERS.finditer(_COMMENT.sub("", before)):
        if m.group(0) == "}":
            if stack:
                stack.pop()
        else:
            stack.append(m.group(1))
    return stack[-1] if stack else None


def complete(before: str, modules: dict[str, str]) -> list[Item]:
    """Items for a cursor at the end of `before` (the document's text up to the cursor);
    `modules`: module name -> class of the modules the document's tasks see."""
    line = before.rsplit("\n", 1)[-1]
    at_class = _CLASS_AT.search(line)
    if at_class:
        return _classes(at_class.group(1))
    at_member = _MEMBER_AT.search(line)
    if at_member:
        cls = modules.get(at_member.group(1), "")
        unit = CLASSES.get(cls)
        ports = [Item(p.name, "port", f"{p.direction} {p.kind}", f"{p.direction} port of `{cls}`: {p.doc}")
                 for p in unit.ports] if unit is not None else []
        return ports + _params(cls)
    enclosing = enclosing_class(before) if _BODY_START.match(line) else None
    return _params(enclosing) if enclosing is not None else []
