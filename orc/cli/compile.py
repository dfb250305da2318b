"""`orc compile`, and the step `orc compile` and `orc run` share: user errors become
diagnostics or `orc: error: ...` lines and exit status 1, never tracebacks."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import terminal

if TYPE_CHECKING:
    from ..pipeline import Compilation


def spec_stem(file: str) -> str:
    """The default output folder's name for a spec: its stem; `stdin` for `-`."""
    return "stdin" if file == "-" else Path(file).stem


def error(msg: str) -> int:
    return terminal.error(msg)


def compile_args(args: argparse.Namespace, compile_file: Any = None) -> Compilation | int:
    """The compilation of `args.file` (with --set, --task, --root, --robots); its warnings printed.
    compile_file: orc.pipeline.compile_file or a function like it (orc/result_cache/structure.py).

    An exit status instead when it failed, its diagnostics or error printed.
    """
    # the compiler, imported here: `orc run` of a task whose front end is cached (orc/result_cache/)
    # needs `spec_stem` and `error` only
    from ..check.bounds import parse_duration
    from ..cpp_names import CodegenError
    from ..diagnostics import CompileError, print_diagnostics
    from ..pipeline import TaskChoiceError
    from ..pipeline import compile_file as compile_spec
    from ..project.settings import settings_of

    if args.file != "-" and not Path(args.file).is_file():  # '-': the standard input
        return error(f"cannot read '{args.file}'")
    try:
        horizon = parse_duration(args.horizon) if getattr(args, "horizon", None) else None
    except ValueError as err:
        return error(f"--horizon: {err}")
    use = settings_of(args, args.file)
    if isinstance(use, int):
        return use
    try:
        compiled = (compile_file or compile_spec)(
            args.file, args.set, args.task, use.root, horizon,
            timed=getattr(args, "timed", False) or getattr(args, "timeline", False), robots=use.robots)
    except CompileError as err:
        print_diagnostics(err.diagnostics, err.sources)
        return 1
    except (TaskChoiceError, CodegenError) as err:
        return error(str(err))
    print_diagnostics(list(compiled.warnings), compiled.sources)
    return compiled


def cmd_compile(args: argparse.Namespace) -> int:
    from ..files import write_tree

    compiled = compile_args(args)
    if isinstance(compiled, int):
        return compiled
    out = Path(args.output or Path("generated") / spec_stem(args.file))
    try:
        changed = write_tree(compiled.files, out, manifest=True)  # only over files orc wrote there
    except OSError as err:
        return error(f"cannot write the generated files in '{out}': {err.strerror or err}")
    print(f"orc: {len(compiled.files)} files in {out} ({len(changed)} changed)")
    return 0
