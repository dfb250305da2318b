"""Reading a program: the file named on the command line and every file it `use`s.

Imports resolve relative to the importing file; a file is read once however often it is used;
cycles and missing files are errors at the `use`. Nothing outside the project root is read:
the root is `--root DIR` when given, else the current directory when the top file lies inside it,
else the top file's folder. The file named on the command line is always read.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

from . import ast
from .diagnostics import CompileError, DiagnosticSink
from .parser import parse
from .source import SourceFile, Span
from .to_ast import to_ast

MAX_FILE_BYTES = 4 * 1024 * 1024


@dataclass
class Loaded:
    files: list[ast.File] = field(default_factory=list)  # dependencies first
    sources: dict[str, SourceFile] = field(default_factory=dict)


def project_root(top: str, root: str | None = None) -> str:
    """`--root DIR` when given; else the current directory when `top` lies inside it; else its folder."""
    if root is not None:
        return os.path.realpath(root)
    here = os.path.realpath(os.getcwd())
    top_real = os.path.realpath(top)
    if os.path.commonpath([here, top_real]) == here:
        return here
    return os.path.dirname(top_real)


def read_source(path: str, sink: DiagnosticSink, span: Span | None) -> SourceFile | None:
    where = span or Span(path, 1, 1, 1, 2)
    try:
        if os.path.getsize(path) > MAX_FILE_BYTES:
            sink.error(where, f"cannot read '{path}': larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB")
            return None
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        sink.error(where, f"cannot read '{path}': no such file")
        return None
    except IsADirectoryError:
        sink.error(where, f"cannot read '{path}': is a directory")
        return None
    except (OSError, UnicodeDecodeError) as err:
        sink.error(where, f"cannot read '{path}': {type(err).__name__}")
        return None
    if "\x00" in text:
        sink.error(where, f"cannot read '{path}': not a text file")
        return None
    return SourceFile(path, text)


class _Loader:
    """Depth-first over the `use` graph; `stack` holds the files being read (for cycles)."""

    def __init__(self, top: str, sink: DiagnosticSink, root: str | None = None):
        self.out = Loaded()
        self.root = project_root(top, root)
        self.sink = sink
        self.done: set[str] = set()

    def visit(self, path: str, stack: list[str], span: Span | None) -> None:
        real = os.path.realpath(path)
        if real in stack:
            names = [os.path.basename(p) for p in stack[stack.index(real):]] + [os.path.basename(real)]
            self.sink.error(span or Span(path, 1, 1, 1, 2), f"import cycle: {' -> '.join(names)}")
            return
        if real in self.done:
            return
        if span is not None and os.path.commonpath([self.root, real]) != self.root:
            self.sink.error(span, f"'{path}' is outside the project root '{os.path.relpath(self.root)}'")
            return
        src = read_source(path, self.sink, span)
        if src is None:
            return
        self.out.sources[path] = src
        try:
            file = to_ast(parse(src), src)
        except CompileError as err:
            self.sink.extend(err.diagnostics)
            self.done.add(real)
            return
        self.visit_uses(file, path, stack + [real])
        self.done.add(real)
        self.out.files.append(file)

    def visit_uses(self, file: ast.File, path: str, stack: list[str]) -> None:
        """Each `use` once per file, relative to the importing file."""
        used: dict[str, ast.Use] = {}
        for use in file.uses:
            target = os.path.normpath(os.path.join(os.path.dirname(path), use.path))
            key = os.path.realpath(target)
            if key in used:
                self.sink.error(use.span, f"duplicate import of '{use.path}'",
                                self.sink.note(used[key].span, "first imported here"))
                continue
            used[key] = use
            self.visit(target, stack, use.span)


def load(top: str, sink: DiagnosticSink, root: str | None = None) -> Loaded:
    """Parse `top` and its imports (dependencies first); syntax errors of every file are collected."""
    loader = _Loader(top, sink, root)
    loader.visit(top, [], None)
    return loader.out
