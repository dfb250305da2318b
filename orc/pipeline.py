"""The stages in order: load (parse + AST) -> check (IR) -> later stages. The only module besides
the CLI that does I/O; every stage it calls is a pure function of its inputs.
"""
from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence

from . import ast, ir, terminal
from .check_bounds import check_horizon
from .checker import check_program
from .classes.user import check_body
from .diagnostics import CompileError, Diagnostic, DiagnosticSink, Severity, render, sort_key
from .dump import dump
from .esterel import ast as esterel_ast
from .esterel.atr import generate_atr
from .front.memo import memoized
from .loader import Loaded, load, project_root, read_source
from .parser import _lark, parse
from .procedure.stages import check_procedure_automata, dump_procedures
from .project.settings import settings_of
from .source import SourceFile, Span, blanked
from .to_ast import value_to_ast


def parse_set(text: str, index: int, sink: DiagnosticSink,
              sources: dict[str, SourceFile]) -> ast.Override | None:
    """`MODULE.PARAM=VALUE` from the command line, parsed with the language's value syntax."""
    path = f"--set[{index}]"
    src = SourceFile(path, text)
    sources[path] = src
    target, eq, value_text = text.partition("=")
    parts = target.strip().split(".")
    whole = Span(path, 1, 1, 1, len(text) + 1)
    if not eq or len(parts) != 2 or not all(p.isidentifier() for p in parts):
        sink.error(whole, "expected MODULE.PARAM=VALUE")
        return None
    offset = len(target) + 1
    value_src = SourceFile(path, blanked(text[:offset]) + value_text)
    try:
        value = value_to_ast(parse(value_src, start="set_value"), value_src)
    except CompileError as err:
        sink.extend(err.diagnostics)
        return None
    ep = ast.Endpoint(parts[0], parts[1], Span(path, 1, 1, 1, len(target) + 1))
    return ast.Override(ep, value, whole)


def _dedupe(items: list[Diagnostic]) -> list[Diagnostic]:
    """A template's error shows once, not once per task that extends it."""
    seen: set[tuple[Severity, Span, str]] = set()
    out = []
    for d in sorted(items, key=sort_key):
        key = (d.severity, d.span, d.message)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def load_ast(path: str, root: str | None = None,
             robots: Sequence[str] = ()) -> tuple[Loaded, list[Diagnostic]]:
    sink = DiagnosticSink()
    loaded = load(path, sink, root, robots=robots)
    return loaded, _dedupe(sink.items)


def load_program(path: str, overrides: Sequence[str] = (), root: str | None = None,
                 robots: Sequence[str] = ()) -> tuple[ir.Program, dict[str, SourceFile]]:
    """Parse and check `path` and its imports; raise CompileError (with warnings too) on errors.

    Warnings of a successful check are available from `check_file`.
    """
    program, sources, diagnostics = check_file(path, overrides, root, robots=robots)
    if any(d.severity is Severity.ERROR for d in diagnostics):
        raise CompileError(diagnostics, sources)
    return program, sources


def check_file(path: str, overrides: Sequence[str] = (), root: str | None = None,
               horizon_us: int | None = None, unsaved: Mapping[str, str] | None = None,
               robots: Sequence[str] = ()) -> tuple[ir.Program, dict[str, SourceFile], list[Diagnostic]]:
    """Load, then check with every well-formed `--set`: a malformed one does not hide spec errors.
    horizon_us: the longest run allowed (orc/check_bounds.py; default 2 h); unsaved: real path ->
    text read instead of that file (an editor's buffers, orc/lsp); robots: the robot library
    folders a `use` is looked up in (orc/loader.py)."""
    load_sink = DiagnosticSink()
    loaded = load(path, load_sink, root, unsaved, robots)
    if load_sink.has_errors:
        set_sink = DiagnosticSink()
        for i, text in enumerate(overrides, start=1):
            parse_set(text, i, set_sink, loaded.sources)
        return ir.Program((), ()), loaded.sources, _dedupe(load_sink.items + set_sink.items)
    program, diagnostics = check_loaded(loaded, path, overrides, root, horizon_us)
    return program, loaded.sources, _dedupe(load_sink.items + diagnostics)


def check_loaded(loaded: Loaded, path: str, overrides: Sequence[str] = (), root: str | None = None,
                 horizon_us: int | None = None, automata: bool = True) -> tuple[ir.Program, list[Diagnostic]]:
    """The checks of `check_file` on files already loaded (a study checks many `--set`s of one
    spec, orc/sweep/); the diagnostics of the sets and the checker, deduplicated. automata=False:
    the tasks' automata are not rebuilt (a study whose spec compiled: parameter values do not
    change events, exceptions or behaviours)."""
    set_sink = DiagnosticSink()
    sets = [parse_set(text, i, set_sink, loaded.sources) for i, text in enumerate(overrides, start=1)]
    check_sink = DiagnosticSink()
    program = check_program(loaded.files, check_sink, [s for s in sets if s is not None])
    _check_user_bodies(program, project_root(path, root), check_sink)
    if automata:
        _check_behaviors(program, check_sink)
        check_procedure_automata(program, check_sink)
    for task in program.tasks:
        check_horizon(task, check_sink, horizon_us)
    return program, _dedupe(set_sink.items + check_sink.items)


def _check_behaviors(program: ir.Program, sink: DiagnosticSink) -> None:
    """A `behavior` block is Esterel: its errors (an instantaneous loop, an unknown signal, a
    non-constructive program) are found by building the task's automaton, here at check time
    so that what checks also compiles. Tasks without one get the generated ATR, always valid."""
    for task in program.tasks:  # the generated ATR too: its size is bounded (automaton.Limits)
        try:
            memoized(automaton_builds, generate_atr(task))
        except CompileError as err:
            sink.extend(err.diagnostics)


def automaton_builds(module: esterel_ast.Module) -> bool:
    """True when the module's automaton builds; CompileError (its diagnostics) otherwise. A kernel
    of the checker (orc/front/memo.py): a module that built once is not built again by a rerun
    (an error raises, so it is never kept)."""
    from .esterel.automaton import build

    build(module)
    return True


def _check_user_bodies(program: ir.Program, root: str, sink: DiagnosticSink) -> None:
    """A user module's C++ body is read like a `use`d file: only from inside the project root."""
    for task in program.tasks:
        for m in task.modules:
            if m.user_source is None:
                continue
            body = os.path.realpath(os.path.join(os.path.dirname(m.span.path), m.user_source))
            if os.path.commonpath([root, body]) != root:
                sink.error(m.span, f"the body '{m.user_source}' of user module '{m.name}' is outside "
                                   f"the project root '{os.path.relpath(root)}'")
            else:
                check_body(m, sink)


def print_diagnostics(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> None:
    for d in diagnostics:
        print(render(d, sources), file=sys.stderr)
    errors = sum(d.severity is Severity.ERROR for d in diagnostics)
    if errors:
        print(f"{errors} error{'s' if errors != 1 else ''} generated.", file=sys.stderr)


# ---------------------------------------------------------------- commands
def cmd_check(args: argparse.Namespace) -> int:
    from .check_bounds import parse_duration

    try:
        horizon = parse_duration(args.horizon) if getattr(args, "horizon", None) else None
    except ValueError as err:
        print(f"orc: error: --horizon: {err}", file=sys.stderr)
        return 1
    status = 0
    for path in args.files:
        use = settings_of(args, path)
        if isinstance(use, int):
            status = 1
            continue
        program, sources, diagnostics = check_file(path, getattr(args, "set", ()), use.root, horizon,
                                                   robots=use.robots)
        print_diagnostics(diagnostics, sources)
        if any(d.severity is Severity.ERROR for d in diagnostics):
            status = 1
        elif getattr(args, "schedule", False) and program.tasks:
            from .check_schedule import schedule_report  # docs/timing.md

            print("\n".join(schedule_report(t) for t in program.tasks))
    return status


def select_tasks(program: ir.Program, name: str | None) -> tuple[ir.RobotTask, ...] | None:
    if name is None:
        return program.tasks
    chosen = tuple(t for t in program.tasks if t.name == name)
    return chosen or None


def cmd_dump(args: argparse.Namespace) -> int:
    if args.stage in ("tokens", "tree", "ast"):
        return _dump_syntax(args)
    use = settings_of(args, args.file)
    if isinstance(use, int):
        return use
    program, sources, diagnostics = check_file(args.file, args.set, use.root, robots=use.robots)
    if any(d.severity is Severity.ERROR for d in diagnostics):
        print_diagnostics(diagnostics, sources)
        return 1
    if dump_procedures(args.stage, program, args.file, args.task):  # docs/procedures.md
        return 0
    tasks = select_tasks(program, args.task)
    if tasks is None:
        terminal.error(f"no robot task '{args.task}' in '{args.file}'")
        return 1
    if args.stage == "ir":
        sys.stdout.write(dump(ir.Program(program.robots, tasks), spans=False))
        return 0
    from .stages import dump_later_stage  # the code generator: not loaded by `orc check`

    return dump_later_stage(args.stage, program, tasks)


def _dump_syntax(args: argparse.Namespace) -> int:
    sink = DiagnosticSink()
    if args.stage == "ast":
        use = settings_of(args, args.file)
        if isinstance(use, int):
            return use
        loaded, diagnostics = load_ast(args.file, use.root, use.robots)
        if diagnostics:
            print_diagnostics(diagnostics, loaded.sources)
        if any(d.severity is Severity.ERROR for d in diagnostics):
            return 1
        for f in loaded.files:
            sys.stdout.write(dump(f))
        return 0
    src = read_source(args.file, sink, None)
    if src is None:
        print_diagnostics(sink.items, {})
        return 1
    try:
        tree = parse(src)
    except CompileError as err:
        print_diagnostics(err.diagnostics, {src.path: src})
        return 1
    if args.stage == "tree":
        sys.stdout.write(tree.pretty())
    else:
        for tok in _lark().lex(src.text, dont_ignore=False):
            sys.stdout.write(f"{tok.line}:{tok.column} {tok.type} {tok!r}\n")
    return 0
