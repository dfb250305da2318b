"""Source files and spans (1-based lines and columns, end exclusive)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class Span:
    """A region of one source file: 1-based line/col, end column exclusive."""

    path: str
    line: int
    col: int
    end_line: int
    end_col: int

    @staticmethod
    def point(path: str, line: int, col: int) -> Span:
        return Span(path, line, col, line, col + 1)

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.col}"


NO_SPAN = Span("<builtin>", 0, 0, 0, 0)


def blanked(text: str) -> str:
    """`text` with every character but its line breaks replaced by a space: put before a part of
    a text parsed alone, it keeps the part's lines and columns those of the whole."""
    return "".join(c if c == "\n" else " " for c in text)


@dataclass(frozen=True, slots=True)
class SourceFile:
    """The text of one file, with the path as the user gave it (never made absolute)."""

    path: str
    text: str
    lines: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "lines", tuple(self.text.split("\n")))

    def line_text(self, line: int) -> str:
        if 1 <= line <= len(self.lines):
            return self.lines[line - 1].rstrip("\r")
        return ""

    def span_at(self, start: int, end: int) -> Span:
        """The span of text[start:end] (0-based character offsets; at least one character), its
        line and column counted as the renderer counts them: a command-line value holding a line
        break is shown at the right line."""
        return Span(self.path, *self._position(start), *self._position(max(end, start + 1)))

    def offset(self, line: int, col: int) -> int:
        """The 0-based character offset of (line, col), the inverse of span_at's positions."""
        starts = [0, *(k + 1 for k, c in enumerate(self.text) if c == "\n")]
        return starts[min(max(line, 1), len(starts)) - 1] + col - 1

    def _position(self, offset: int) -> tuple[int, int]:
        offset = max(0, offset)
        line_start = self.text.rfind("\n", 0, offset) + 1
        return self.text.count("\n", 0, offset) + 1, offset - line_start + 1

    def span_of(self, meta: object) -> Span:
        """Span from a lark node or token's position attributes."""
        line = getattr(meta, "line", None) or 1
        col = getattr(meta, "column", None) or 1
        end_line = getattr(meta, "end_line", None) or line
        end_col = getattr(meta, "end_column", None) or col + 1
        return Span(self.path, line, col, end_line, end_col)
