"""C++ names and literals: every identifier that reaches the generated code is decided here.

Spec names (modules, ports, parameters, events) were checked by the front end
(orc.names.check_identifier); they are checked again here and only ever used as parts of
prefixed identifiers (`m_TG`, `in_q`, `p_det_s`) or inside validated string literals.
"""
from __future__ import annotations

import math
import re

from ..names import CPP_KEYWORDS, IDENT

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


def event_text(name: str) -> str:
    """An event name as it appears in C++ string literals and the trace (`TG.done`)."""
    if not _EVENT_TEXT.match(name):
        raise CodegenError(f"event name '{name}' cannot appear in the trace")
    return name


def task_class(name: str) -> str:
    return "ATR_" + ident(name, "robot task name")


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


def comment_text(text: str) -> str:
    """Text for a `//` or `#` comment: no line break or control character survives."""
    return "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in text)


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
