"""orc.syntax.esterel_ast -> Esterel v5 source text (the `atr.strl` a reader, or the Esterel tools, use).

Layout: two-space indentation, long closings (`end loop`, `end trap`, ...), every parallel
bracketed with `||` on its own line, compound signal expressions bracketed. Parsing the output
again gives the same AST (tests check it).
"""
from __future__ import annotations

from collections.abc import Callable

from ..syntax import esterel_ast as ast

_IND = "  "


def print_module(module: ast.Module) -> str:
    lines = [f"module {module.name}:"]
    lines += [f"% {d}" if d else "%" for d in module.doc]
    if module.inputs:
        lines += _decl("input", module.input_names)
    if module.outputs:
        lines += _decl("output", module.output_names)
    lines.append("")
    lines += _indent(print_stmt(module.body))
    lines.append("end module")
    return "\n".join(lines) + "\n"


def _decl(word: str, names: tuple[str, ...]) -> list[str]:
    """`input a, b, c;`, wrapped before 92 columns."""
    out, line = [], word
    for i, n in enumerate(names):
        piece = n + ("," if i < len(names) - 1 else ";")
        if len(line) + 1 + len(piece) > 92 and line.strip() != word:
            out.append(line)
            line = _IND * 3 + piece
        else:
            line += " " + piece
    return out + [line]


def _indent(lines: list[str]) -> list[str]:
    return [(_IND + ln) if ln else ln for ln in lines]


def print_stmt(s: ast.Stmt) -> list[str]:
    return _RULES[type(s)](s)


def expr_text(e: ast.SigExpr) -> str:
    """A compound expression is always bracketed, as v5 requires where a statement follows."""
    if isinstance(e, ast.SigRef):
        return e.name
    if isinstance(e, ast.SigNot):
        return f"not {expr_text(e.arg)}"
    op = " and " if isinstance(e, ast.SigAnd) else " or "
    return "[" + op.join(expr_text(a) for a in e.args) + "]"


def delay_text(d: ast.Delay) -> str:
    words = (["immediate"] if d.immediate else []) + ([str(d.count)] if d.count != 1 else [])
    return " ".join(words + [expr_text(d.test)])


def _seq(s: ast.Seq) -> list[str]:
    out: list[str] = []
    for i, item in enumerate(s.items):
        lines = print_stmt(item)
        if i < len(s.items) - 1:
            lines[-1] += ";"
        out += lines
    return out


def _par(s: ast.Par) -> list[str]:
    out = ["["]
    for i, b in enumerate(s.branches):
        if i:
            out.append("||")
        out += _indent(print_stmt(b))
    return out + ["]"]


def _present(s: ast.Present) -> list[str]:
    head = f"present {expr_text(s.test)}"
    out: list[str] = []
    if s.then is not None:
        out += [head + " then"] + _indent(print_stmt(s.then))
    else:
        out.append(head)
    if s.orelse is not None:
        out += ["else"] + _indent(print_stmt(s.orelse))
    return out + ["end present"]


def _abort(s: ast.Abort) -> list[str]:
    head = "weak abort" if s.weak else "abort"
    out = [head] + _indent(print_stmt(s.body))
    if s.handler is None:
        return out + [f"when {delay_text(s.delay)}"]
    return out + [f"when {delay_text(s.delay)} do"] + _indent(print_stmt(s.handler)) + ["end abort"]


def _trap(s: ast.Trap) -> list[str]:
    out = [f"trap {', '.join(s.names)} in"] + _indent(print_stmt(s.body))
    for h in s.handlers:
        out += [f"handle {h.trap} do"] + _indent(print_stmt(h.body))
    return out + ["end trap"]


def _await(s: ast.Await) -> list[str]:
    if s.body is None:
        return [f"await {delay_text(s.delay)}"]
    return [f"await {delay_text(s.delay)} do"] + _indent(print_stmt(s.body)) + ["end await"]


_RULES: dict[type, Callable[..., list[str]]] = {
    ast.Nothing: lambda s: ["nothing"],
    ast.Pause: lambda s: ["pause"],
    ast.Halt: lambda s: ["halt"],
    ast.Emit: lambda s: [f"emit {s.signal}"],
    ast.Sustain: lambda s: [f"sustain {s.signal}"],
    ast.Exit: lambda s: [f"exit {s.trap}"],
    ast.Seq: _seq,
    ast.Par: _par,
    ast.Present: _present,
    ast.Loop: lambda s: ["loop"] + _indent(print_stmt(s.body)) + ["end loop"],
    ast.LoopEach: lambda s: ["loop"] + _indent(print_stmt(s.body)) + [f"each {delay_text(s.delay)}"],
    ast.Await: _await,
    ast.Abort: _abort,
    ast.Suspend: lambda s: ["suspend"] + _indent(print_stmt(s.body)) + [f"when {delay_text(s.delay)}"],
    ast.Trap: _trap,
    ast.Signal: lambda s: [f"signal {', '.join(s.names)} in"] + _indent(print_stmt(s.body)) + ["end signal"],
    ast.Every: lambda s: [f"every {delay_text(s.delay)} do"] + _indent(print_stmt(s.body)) + ["end every"],
}
