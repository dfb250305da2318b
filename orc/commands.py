"""Command name -> handler: a function of the parsed arguments returning the exit status."""
from __future__ import annotations

import argparse
from collections.abc import Callable

from .compile_cli import cmd_compile
from .esterel.cli import cmd_esterel, cmd_verify
from .model.cli import cmd_model
from .pipeline import cmd_check, cmd_dump
from .sim.cache import cmd_cache
from .sim.cli import cmd_run
from .sweep.cli import cmd_sweep

HANDLERS: dict[str, Callable[[argparse.Namespace], int]] = {
    "check": cmd_check,
    "dump": cmd_dump,
    "compile": cmd_compile,
    "run": cmd_run,
    "model": cmd_model,
    "esterel": cmd_esterel,
    "verify": cmd_verify,
    "cache": cmd_cache,
    "sweep": cmd_sweep,
}
