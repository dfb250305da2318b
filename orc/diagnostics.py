"""Diagnostics: user errors as `file:line:col: error: message` with the source line and a caret.

A bug in orc stays a Python exception; a user error is always a Diagnostic.
"""
from __future__ import annotations

import enum
import sys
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


MAX_SPAN_LINES = 3  # a span over more lines shows its first three


def render(d: Diagnostic, sources: dict[str, SourceFile]) -> str:
    """`path:line:col: severity: message`, then the source line and a caret under the span."""
    out = [f"{term(str(d.span))}: {d.severity.value}: {term(d.message)}"]
    src = sources.get(d.span.path)
    if src is not None and 1 <= d.span.line <= len(src.lines):
        last = min(d.span.end_line, d.span.line + MAX_SPAN_LINES - 1, len(src.lines))
        for line in range(d.span.line, max(last, d.span.line) + 1):
            text = src.line_text(line).expandtabs(1)
            col = d.span.col if line == d.span.line else len(text) - len(text.lstrip()) + 1  # from its first non-blank
            end = d.span.end_col if line == d.span.end_line else len(text) + 1
            out.extend(_caret_lines(line, text, col, end, first=line == d.span.line))
    for n in d.notes:
        out.append(render(n, sources))
    return "\n".join(out)


def _caret_lines(line: int, text: str, col: int, end_col: int, first: bool) -> list[str]:
    """One source line and the carets under columns [col, end_col) of it (at least one caret
    on the span's first line; none under an empty rest of a later line)."""
    before = term(text[:col - 1])  # escapes widen the text: the caret follows
    under = term(text[col - 1:max(end_col, col + 1 if first else col) - 1])
    gutter = f"{line:5d} | "
    if not under and not first:
        return [gutter + term(text)]
    return [gutter + term(text), " " * (len(gutter) - 2) + "| " + " " * len(before) + "^" * max(1, len(under))]


def render_all(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    return "\n".join(render(d, sources) for d in diagnostics)


def print_diagnostics(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> None:
    """Each diagnostic rendered gcc-style on stderr, then the count of errors."""
    for d in diagnostics:
        print(render(d, sources), file=sys.stderr)
    errors = sum(d.severity is Severity.ERROR for d in diagnostics)
    if errors:
        print(f"{errors} error{'s' if errors != 1 else ''} generated.", file=sys.stderr)
