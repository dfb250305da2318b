"""C++ names and literals: every identifier that reaches the generated code is decided here.

Spec names (modules, ports, parameters, events) were checked by the front end
(orc.identifiers.check_identifier); they are checked again here and only ever used as parts of
prefixed identifiers (`m_TG`, `in_q`, `p_det_s`, `c_inside`) or inside validated string literals.
"""
from __future__ import annotations

import json
import math
import re

from .identifiers import CPP_KEYWORDS, IDENT

_EVENT_TEXT = re.compile(r"^[A-Za-z][A-Za-z0-9_.]*$")


class CodegenError(Exception):
    """A task the simulator cannot generate (reported as `orc: error: ...`)."""


def ident(name: str, what: str) -> str:
    if not IDENT.match(name) or name in CPP_KEYWORDS:
        raise CodegenError(f"{what} '{name}' is not a valid C++ identifier")
    return name


def module_var(name: str) -> str:
    return "m_" + ident(name, "module name")


def module_class(name: str) -> str:
    return "MT_" + ident(name, "module name")


def module_file(name: str) -> str:
    return "mt_" + ident(name, "module name") + ".hpp"


def port_member(direction: str, port: str) -> str:
    return ("in_" if direction == "in" else "out_") + ident(port, "port name")


def param_member(param: str) -> str:
    return "p_" + ident(param, "parameter name")


CLASS_MEMBER_PREFIX = "c_"  # no other member (in_, out_, p_, ev, ev_) and no template local has it


def class_member(name: str) -> str:
    """A member a class unit declares (`MemberSpec`): `c_<name>`."""
    return CLASS_MEMBER_PREFIX + ident(name, "class member name")


def event_text(name: str) -> str:
    """An event name as it appears in C++ string literals and the trace (`TG.done`)."""
    if not _EVENT_TEXT.match(name):
        raise CodegenError(f"event name '{name}' cannot appear in the trace")
    return name


def task_class(name: str) -> str:
    return "ATR_" + ident(name, "robot task name")


def robot_struct(name: str) -> str:
    """The robot model's struct in namespace orc::robots: prefixed, so that no robot name meets
    a C macro (`errno`, `EOF`) or a name of orc's."""
    return "robot_" + ident(name, "robot name")


def robot_header(name: str) -> str:
    """The robot model's header file: prefixed, so that it never replaces one of orc's own files
    (`atr.hpp`, `task.cpp`, the `mt_*.hpp` of the modules)."""
    return "robot_" + ident(name, "robot name").lower() + ".hpp"


def dbl(x: float) -> str:
    """A C++ double literal that round-trips (repr), infinities spelled out."""
    x = float(x)
    if math.isinf(x):
        return "std::numeric_limits<double>::infinity()" if x > 0 else "-std::numeric_limits<double>::infinity()"
    if math.isnan(x):
        raise CodegenError("a parameter is not a number")
    if x == 0.0:
        return "0.0"
    s = repr(x)
    return s if any(c in s for c in ".en") else s + ".0"


def boolean(b: bool) -> str:
    return "true" if b else "false"


# ---------------------------------------------------------------- sinks: one function each
# Text from a spec (paths, names) reaches a generated file only through the function of its sink.

def comment_text(text: str) -> str:
    """Text for a one-line comment: no line break, control character or backslash survives
    (each becomes Python's escape of it, `\\xNN`, `\\uNNNN` or `\\UNNNNNNNN`: fixed width, so
    the text cannot end the comment or splice the next line and reads back unambiguously)."""
    return "".join(c if c.isprintable() and c != "\\" else _escape(c) for c in text)


def _escape(c: str) -> str:
    code = ord(c)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def cpp_comment(text: str) -> str:
    """Text inside a C++ `//` comment (no line splice, no line break)."""
    return comment_text(text)


def make_comment(text: str) -> str:
    """Text inside a Makefile `#` comment: no line break, no backslash continuation; `$` kept
    (make does not expand comments)."""
    return comment_text(text)


def json_string(text: str) -> str:
    """A JSON string literal (ASCII only: every other character as a \\u escape)."""
    return json.dumps(text, ensure_ascii=True)


def json_in_c_string(text: str) -> str:
    """A C string literal whose content is the JSON string literal of `text` without its quotes
    (what the generated summary writer prints between quotes)."""
    return c_string(json_string(text)[1:-1])


def c_string(text: str) -> str:
    """A C string literal holding `text` (octal escapes: never a trigraph or a hex run-on)."""
    out = []
    for c in text:
        if c in '"\\?':
            out.append("\\" + c)
        elif " " <= c <= "~":
            out.append(c)
        else:
            out.extend(f"\\{b:03o}" for b in c.encode("utf-8"))
    return '"' + "".join(out) + '"'
