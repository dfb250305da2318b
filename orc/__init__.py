"""orc: ORCCAD rebuilt. Robot-tasks in, checked IR, Esterel-style automata and C++17/Eigen out.

    import orc
    c = orc.compile_file("specs/shoulder_2.rt", ["SING.det_s=0"])
    c.task, c.automaton, c.files["task.cpp"]

The names below are loaded on first use: `import orc` (which `orc --help` does) costs about a
millisecond instead of the compiler's quarter of a second (lark, numpy, jinja2).
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .release import __version__

# public name -> (module, name in it)
_EXPORTS: dict[str, tuple[str, str]] = {
    "compile_file": ("orc.pipeline", "compile_file"),
    "Compilation": ("orc.pipeline", "Compilation"),
    "TaskChoiceError": ("orc.pipeline", "TaskChoiceError"),
    "CompileError": ("orc.diagnostics", "CompileError"),
    "Diagnostic": ("orc.diagnostics", "Diagnostic"),
    "Severity": ("orc.diagnostics", "Severity"),
    "render_diagnostics": ("orc.diagnostics", "render_all"),
    "CodegenError": ("orc.cpp_names", "CodegenError"),
    # the stages, for callers that stop early or look at one
    "check_file": ("orc.pipeline", "check_file"),
    "load_program": ("orc.pipeline", "load_program"),
    "generate_atr": ("orc.esterel.atr", "generate_atr"),
    "build_automaton": ("orc.esterel.automaton", "build"),
    "build_context": ("orc.codegen.context", "build_context"),
    "generate_files": ("orc.codegen.render", "generate"),
    "write_tree": ("orc.files", "write_tree"),
}

__all__ = [  # the same names as _EXPORTS (tests/test_api.py), spelt out for linters and readers
    "__version__", "compile_file", "Compilation", "TaskChoiceError", "CompileError", "Diagnostic",
    "Severity", "render_diagnostics", "CodegenError", "check_file", "load_program", "generate_atr",
    "build_automaton", "build_context", "generate_files", "write_tree",
]

if TYPE_CHECKING:
    from .codegen.context import build_context
    from .codegen.render import generate as generate_files
    from .cpp_names import CodegenError
    from .diagnostics import CompileError, Diagnostic, Severity
    from .diagnostics import render_all as render_diagnostics
    from .esterel.atr import generate_atr
    from .esterel.automaton import build as build_automaton
    from .files import write_tree
    from .pipeline import Compilation, TaskChoiceError, check_file, compile_file, load_program


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'orc' has no attribute '{name}'")
    module, attr = _EXPORTS[name]
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
