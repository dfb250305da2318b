"""Text -> lark parse tree. Syntax errors become Diagnostics listing the expected tokens."""
from __future__ import annotations

import functools
from pathlib import Path

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from .diagnostics import CompileError, Diagnostic, Severity
from .source import SourceFile, Span

GRAMMAR_DIR = Path(__file__).resolve().parent.parent / "grammar"
START_RULES = ("start", "set_value", "es_module_file")

# How terminals are named in "expected ..." messages.
_TOKEN_NAMES = {
    "NAME": "a name", "NUMBER": "a number", "STRING": "a string", "SEMICOLON": "';'",
    "LBRACE": "'{'", "RBRACE": "'}'", "LSQB": "'['", "RSQB": "']'", "LPAR": "'('", "RPAR": "')'",
    "COMMA": "','", "COLON": "':'", "EQUAL": "'='", "DOT": "'.'", "SLASH": "'/'", "STAR": "'*'",
    "PLUS": "'+'", "MINUS": "'-'", "CIRCUMFLEX": "'^'", "SIGNED_INT": "an integer",
    "UNIT_OP": "'*' or '/'", "ROLE": "'module', 'observer' or 'plant'", "PORT_DIR": "'in' or 'out'",
    "TEMPLATE": "'template'", "BEHAVIOR_MODE": "'parallel' or 'replace'", "$END": "end of file",
}


def grammar_text() -> str:
    parts = [(GRAMMAR_DIR / "common.lark").read_text(), (GRAMMAR_DIR / "orc.lark").read_text()]
    esterel = GRAMMAR_DIR / "esterel.lark"
    parts.append(esterel.read_text() if esterel.exists() else 'es_stmt: "nothing"\nes_module_file: "module"\n')
    return "\n".join(parts)


@functools.cache
def _lark() -> Lark:
    return Lark(grammar_text(), parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=False, start=list(START_RULES))


def _describe(name: str) -> str:
    if name in _TOKEN_NAMES:
        return _TOKEN_NAMES[name]
    if name.startswith("__ANON") or name.startswith("ES_"):
        return name.lower()
    try:
        pattern = _lark().get_terminal(name).pattern
        if pattern.type == "str":
            return f"'{pattern.value}'"
    except KeyError:
        pass
    return name.lower()


def _found(err: UnexpectedInput, source: SourceFile) -> str:
    if isinstance(err, UnexpectedToken):
        tok = err.token
        if tok.type == "$END":
            return "end of file"
        return f"'{tok}'"
    if isinstance(err, UnexpectedCharacters):
        line = source.line_text(err.line)
        return f"'{line[err.column - 1:err.column]}'" if line else "a character"
    return "end of file"


def syntax_diagnostic(err: UnexpectedInput, source: SourceFile) -> Diagnostic:
    line = getattr(err, "line", None) or 1
    col = getattr(err, "column", None) or 1
    if isinstance(err, UnexpectedEOF) or (isinstance(err, UnexpectedToken) and err.token.type == "$END"):
        line = max(1, len(source.lines) if source.text.endswith("\n") is False else len(source.lines) - 1)
        line = max(1, line)
        col = len(source.line_text(line)) + 1
    width = 1
    if isinstance(err, UnexpectedToken) and err.token.type != "$END":
        width = max(1, len(str(err.token)))
    expected = sorted({_describe(t) for t in (getattr(err, "expected", None) or getattr(err, "allowed", None) or ())})
    message = f"syntax error: unexpected {_found(err, source)}"
    if expected:
        shown = expected if len(expected) <= 8 else expected[:8] + ["..."]
        message += ", expected " + ", ".join(shown)
    return Diagnostic(Severity.ERROR, Span(source.path, line, col, line, col + width), message)


def parse(source: SourceFile, start: str = "start") -> Tree[Token]:
    """Parse `source` from rule `start`; raise CompileError with one syntax diagnostic."""
    try:
        return _lark().parse(source.text, start=start)
    except UnexpectedInput as err:
        raise CompileError([syntax_diagnostic(err, source)]) from None
    except RecursionError:
        span = Span(source.path, 1, 1, 1, 2)
        raise CompileError([Diagnostic(Severity.ERROR, span, "input nested too deeply")]) from None
