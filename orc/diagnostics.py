"""Diagnostics: user errors as `file:line:col: error: message` with the source line and a caret.

A bug in orc stays a Python exception; a user error is always a Diagnostic.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field

from .source import SourceFile, Span
from .terminal import field as term


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    severity: Severity
    span: Span
    message: str
    notes: tuple[Diagnostic, ...] = ()


class CompileError(Exception):
    """Raised by a pipeline stage that reported errors; carries what was collected.

    `sources` holds the files read (path -> SourceFile) when the raiser had them, so that the
    diagnostics can be rendered with their source lines (`render_all(err.diagnostics, err.sources)`).
    """

    def __init__(self, diagnostics: list[Diagnostic], sources: dict[str, SourceFile] | None = None):
        first = f": {diagnostics[0].span}: {diagnostics[0].message}" if diagnostics else ""
        super().__init__(f"{len(diagnostics)} diagnostic(s){first}")
        self.diagnostics = diagnostics
        self.sources: dict[str, SourceFile] = dict(sources or {})


@dataclass
class DiagnosticSink:
    """Collects every diagnostic of a stage; the pipeline stops between stages on errors."""

    items: list[Diagnostic] = field(default_factory=list)

    def error(self, span: Span, message: str, *notes: Diagnostic) -> None:
        self.items.append(Diagnostic(Severity.ERROR, span, message, tuple(notes)))

    def warning(self, span: Span, message: str, *notes: Diagnostic) -> None:
        self.items.append(Diagnostic(Severity.WARNING, span, message, tuple(notes)))

    @staticmethod
    def note(span: Span, message: str) -> Diagnostic:
        return Diagnostic(Severity.NOTE, span, message)

    def extend(self, diagnostics: list[Diagnostic]) -> None:
        self.items.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for d in self.items)

    def raise_if_errors(self) -> None:
        if self.has_errors:
            raise CompileError(list(self.items))


def sort_key(d: Diagnostic) -> tuple[str, int, int]:
    return (d.span.path, d.span.line, d.span.col)


def render(d: Diagnostic, sources: dict[str, SourceFile]) -> str:
    """`path:line:col: severity: message`, then the source line and a caret under the span."""
    out = [f"{term(str(d.span))}: {d.severity.value}: {term(d.message)}"]
    src = sources.get(d.span.path)
    if src is not None and d.span.line >= 1:
        text = src.line_text(d.span.line).expandtabs(1)
        if d.span.line <= len(src.lines):
            width = (d.span.end_col - d.span.col) if d.span.end_line == d.span.line else len(text) - d.span.col + 1
            width = max(1, width)
            before = term(text[:d.span.col - 1])  # escapes widen the text: the caret follows
            under = term(text[d.span.col - 1:d.span.col - 1 + width])
            gutter = f"{d.span.line:5d} | "
            out.append(gutter + term(text))
            out.append(" " * (len(gutter) - 2) + "| " + " " * len(before) + "^" * max(1, len(under)))
    for n in d.notes:
        out.append(render(n, sources))
    return "\n".join(out)


def render_all(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    return "\n".join(render(d, sources) for d in diagnostics)
