"""`module X : user "FILE"` / `observer X : user "FILE"`: the user's body inside orc's struct.

The body (docs/simulation.md, "User modules") is pasted inside the struct orc generates:
`#include "user/<file>"` in the struct's body, after the ports, parameters and event flags.
Python reads the file as text (never runs it) and copies it into the output tree. Its ports
come from the spec; every parameter is a member (numbers and vectors assignable, names and
strings read-only constants); each emitted event has its own flag `ev_<event>`.
"""
from __future__ import annotations

import os
import re
from typing import Any

from ... import cpp_names, ir
from ...context_types import ModuleContext, ModuleEvent, ParamMember
from ...cpp_names import CodegenError
from ...files import ReadError, read_text_file
from .. import runtime_params
from ..base import ClassUnit, Contribution, ValueSpec, floats

_BODY_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*\.(hpp|h|hh|hxx|inc)$")
_WORD_TEXT = re.compile(r"^[A-Za-z0-9_ ./+:-]*$")
USER_BODY_BYTES = 1 << 20  # 1 MiB


class BodyError(CodegenError):
    """A user body that cannot be read or named (reported by the checker)."""


def body_path(m: ir.Module) -> str:
    """The body file as a path relative to the working directory (the spec's directory + FILE)."""
    return os.path.normpath(os.path.join(os.path.dirname(m.span.path), m.user_source or ""))


def _read(path: str) -> str:
    try:
        text = read_text_file(path, USER_BODY_BYTES)
    except ReadError as err:
        raise BodyError(f"cannot read its body '{path}': {err}") from None
    if "\0" in text:
        raise BodyError(f"cannot read its body '{path}': not a text file")
    return text if text.endswith("\n") else text + "\n"


def user_body(m: ir.Module) -> tuple[str, str]:
    """(path in the generated tree, text) of a user module's body; BodyError when unusable."""
    src = m.user_source or ""
    base = os.path.basename(src)
    if not _BODY_NAME.match(base):
        raise BodyError(f"body file '{src}' must be named like NAME.hpp (letters, digits, '_', '.', "
                        "'-'; suffix .hpp, .h, .hh, .hxx or .inc)")
    return "user/" + base, _read(body_path(m))


def check_body(m: ir.Module, sink: Any) -> None:
    """The body can be read and copied (called once its path is known to be inside the root)."""
    try:
        user_body(m)
    except BodyError as err:
        sink.error(m.span, f"module '{m.name}': {err}")


def _check(m: ir.Module, robot: ir.Robot, sink: Any) -> None:
    for prm in m.params:
        if prm.kind in ("word", "string") and not _WORD_TEXT.match(str(prm.value)):
            sink.error(prm.span, f"'{m.name}.{prm.name}' = '{prm.value}' cannot appear in the generated "
                                 "code (letters, digits, space and _ . / + : - only)")


def check_task_bodies(task: ir.RobotTask, sink: Any) -> None:
    """Two user modules whose different bodies share a basename, or basenames differing only by
    letter case (one file on a case-insensitive file system), would overwrite each other."""
    seen: dict[str, tuple[ir.Module, str]] = {}
    for m in task.modules:
        if m.user_source is None:
            continue
        try:
            name, text = user_body(m)
        except BodyError:
            continue  # reported by _check
        key = name.casefold()  # one file on a case-insensitive file system
        if key in seen and seen[key][1] != text:
            sink.error(m.span, f"module '{m.name}': two different body files are named "
                               f"'{name.removeprefix('user/')}' (letter case aside); rename one",
                       sink.note(seen[key][0].span, "the other one is used here"))
        seen.setdefault(key, (m, text))


def _param(m: ir.Module, prm: ir.Param) -> tuple[ParamMember, bool]:
    """(member, read-only) of one user parameter: numbers are run-time, strings literals."""
    if prm.kind == "bool":
        return runtime_params.scalar(m, prm, "bool"), False
    if prm.kind in ("scalar", "int"):
        return runtime_params.scalar(m, prm, "double"), False
    if prm.kind == "vector":
        xs = floats(m, prm.name)
        return runtime_params.matrix(m, prm, f"Eigen::Matrix<double, {len(xs)}, 1>", xs), False
    member, comment = cpp_names.param_member(prm.name), f"{prm.name} ({prm.unit})"
    return ParamMember(member, "const char*", cpp_names.c_string(str(prm.value)), comment), True  # checked by _check


def adapt(task: ir.RobotTask, m: ir.Module, mc: ModuleContext) -> ModuleContext:
    """Every parameter a member; one flag per emitted event (its `out` event ports are ports)."""
    mc.tunables, mc.consts, mc.p = [], [], {}
    for prm in m.params:
        pm, const = _param(m, prm)
        (mc.consts if const else mc.tunables).append(pm)
        mc.p[prm.name] = pm.member
    mc.events = [ModuleEvent(e.index, e.event, e.ident, "ev_" + cpp_names.ident(m.written_name(e.event), "event name"))
                 for e in mc.events]
    mc.doc = cpp_names.cpp_comment(f"user {m.role}, body {user_body(m)[0]}")
    return mc


def _build(task: ir.RobotTask, m: ir.Module, mc: ModuleContext) -> dict[str, Any]:
    clears = [e.member for e in mc.events] + [mc.io[q.name] for q in m.ports
                                             if q.type.kind == "event" and q.direction == "out"]
    return {"body": user_body(m)[0], "clears": clears}


def _contribute(task: ir.RobotTask, m: ir.Module, mc: ModuleContext) -> Contribution:
    return Contribution(files=(user_body(m),))


UNIT = ClassUnit(
    "USER", "any", (), (), "a user module: ports and parameters from the spec, body from FILE",
    "USER.hpp.j2", check=_check, build=_build, contribute=_contribute, adapt=adapt,
    check_task=check_task_bodies,
    ports_from_spec=True,
    values=(ValueSpec("body", doc="the body file's path in the generated tree"),
            ValueSpec("clears", doc="the flags and out event ports cleared before each release of the body")))
