"""One way through the compiler: a Robot-task file in, the value of every stage out.

`compile_file` is what `orc compile` and `orc run`, the tests and the scripts call. The stages
(README, "The pipeline"): load and check (orc.pipeline) -> the task's ATR as an Esterel module
(orc.esterel.atr) -> its automaton (orc.esterel.automaton) -> the template context
(orc.codegen.context) -> the generated files (orc.codegen.render). Commands that stop earlier
(`orc check`, `orc dump`, `orc verify`) call the stage they need.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from . import ir
from .codegen.context import build_context
from .codegen.model import TaskContext
from .diagnostics import CompileError, Diagnostic, Severity
from .esterel import ast as esterel_ast
from .esterel.atr import generate_atr
from .pipeline import check_file
from .procedure.model import Procedure
from .source import SourceFile

if TYPE_CHECKING:  # the automaton, the templates and jinja2 are imported when a task is generated
    from .esterel.automaton import Automaton


class TaskChoiceError(Exception):
    """The file declares no robot task to compile, or several and none was chosen."""


@dataclass(frozen=True)
class Compilation:
    """Every stage's value for one robot task."""

    program: ir.Program  # the checked program: every robot and task of the file and its imports
    task: ir.RobotTask  # the task compiled
    esterel: esterel_ast.Module  # its ATR (with its `behavior` block)
    automaton: Automaton  # the minimised automaton of `esterel`
    context: TaskContext  # the typed template context (`orc dump --stage context`)
    files: dict[str, str]  # the generated files, relative path -> text
    warnings: tuple[Diagnostic, ...]  # what the checker warned about (no errors: they raise)
    sources: dict[str, SourceFile]  # every file read, to render the warnings with


def compile_file(path: str, overrides: Sequence[str] = (), task: str | None = None,
                 root: str | None = None, horizon_us: int | None = None, timed: bool = False,
                 robots: Sequence[str] = ()) -> Compilation:
    """Compile robot task `task` (default: the file's only one) of `path`.

    overrides: `MODULE.PARAM=VALUE` texts, as `--set` takes them. root: the project root
    (orc/loader.py). robots: the robot library folders a `use` is looked up in, in order
    (orc/loader.py; orc.toml's `[project] robots`). horizon_us: the longest run allowed (orc/check_bounds.py). timed: generate
    the timed simulation of the implementation (docs/timing.md). Raises CompileError (with `.sources`) when the program has errors,
    TaskChoiceError when there is no task to choose, CodegenError when the generator rejects
    the task.
    """
    program, sources, diagnostics = checked_file(path, overrides, root, horizon_us, robots)
    return compile_checked(program, sources, diagnostics, path, task, timed)


def checked_file(path: str, overrides: Sequence[str], root: str | None, horizon_us: int | None,
                 robots: Sequence[str]) -> tuple[ir.Program, dict[str, SourceFile], list[Diagnostic]]:
    """compile_file's check: its program, or CompileError when it has errors."""
    program, sources, diagnostics = check_file(path, overrides, root, horizon_us, robots=robots)
    if any(d.severity is Severity.ERROR for d in diagnostics):
        raise CompileError(diagnostics, sources)
    return program, sources, diagnostics


def compile_checked(program: ir.Program, sources: dict[str, SourceFile], diagnostics: list[Diagnostic],
                    path: str, task: str | None, timed: bool) -> Compilation:
    """compile_file after its check (orc/front/structure.py checks first, then compiles only a
    task whose structure it has not seen)."""
    from .esterel.automaton import build as build_automaton

    proc = choose_procedure(program, path, task)
    if proc is not None:  # docs/procedures.md: one controller for the procedure and its tasks
        from .procedure.codegen import generate_procedure

        try:
            merged, module, aut, ctx, files = generate_procedure(proc, timed)
        except CompileError as err:
            raise CompileError(err.diagnostics, sources) from None
        return Compilation(program, merged, module, aut, ctx, files, tuple(diagnostics), sources)
    chosen = choose_task(program, path, task)
    try:
        esterel = generate_atr(chosen)
        automaton = build_automaton(esterel)
    except CompileError as err:  # the stages after the checker do not know the sources
        raise CompileError(err.diagnostics, sources) from None
    context = build_context(chosen, timed=timed)
    files = generate_files(chosen, context, esterel, automaton)
    return Compilation(program, chosen, esterel, automaton, context, files, tuple(diagnostics), sources)


def generate_files(task: ir.RobotTask, context: TaskContext, esterel: esterel_ast.Module,
                   automaton: Automaton) -> dict[str, str]:
    """The generated files of a task from its context and its ATR (the templates, jinja2)."""
    from .codegen.atr import automaton_files
    from .codegen.render import render_files

    return render_files(task, context, automaton_files(task, context.banner, esterel, automaton))


def choose_procedure(program: ir.Program, path: str, name: str | None) -> Procedure | None:
    """The procedure `name`, or the file's only own procedure when no name is given."""
    if name is not None:
        return next((p for p in program.procedures if p.name == name), None)
    own = [p for p in program.procedures if _same_file(p.span.path, path)]
    if len(own) > 1:
        raise TaskChoiceError(f"'{path}' declares {len(own)} procedures ({', '.join(p.name for p in own)}); "
                              "choose one with --task")
    return own[0] if own else None


def choose_task(program: ir.Program, path: str, name: str | None) -> ir.RobotTask:
    """Task `name` of the program, or its only task when `name` is None."""
    tasks = [t for t in program.tasks if name is None or t.name == name]
    own = [t for t in tasks if _same_file(t.span.path, path)]
    if name is None and len(own) == 1:  # the one task the file itself declares, not its `use`s'
        return own[0]
    if not tasks:
        raise TaskChoiceError(f"no robot task '{name}' in '{path}'" if name
                              else f"'{path}' declares no robot task")
    if len(tasks) > 1:
        names = ", ".join(t.name for t in tasks)
        raise TaskChoiceError(f"'{path}' declares {len(tasks)} robot tasks ({names}); "
                              "choose one with --task")
    return tasks[0]


def _same_file(a: str, b: str) -> bool:
    if b == "-":  # the standard input (orc/loader.py)
        return a == "<stdin>"
    try:
        return Path(a).resolve() == Path(b).resolve()
    except OSError:
        return a == b
