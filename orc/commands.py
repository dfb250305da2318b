"""Command name -> handler: a function of the parsed arguments returning the exit status.

Each handler's module is imported only when its command runs: `orc check` never loads the code
generator, jinja2 or the simulator driver (docs/performance.md, the front end's budget).
"""
from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable

_WHERE = {
    "check": ("orc.front.check", "cmd_check"),  # through the front-end cache (orc/front/)
    "dump": ("orc.pipeline", "cmd_dump"),
    "compile": ("orc.compile_cli", "cmd_compile"),
    "run": ("orc.sim.cli", "cmd_run"),
    "model": ("orc.model.cli", "cmd_model"),
    "esterel": ("orc.esterel.cli", "cmd_esterel"),
    "verify": ("orc.esterel.cli", "cmd_verify"),
    "cache": ("orc.sim.cache", "cmd_cache"),
    "plot": ("orc.plot.cli", "cmd_plot"),
    "graph": ("orc.plot.cli", "cmd_graph"),
    "report": ("orc.plot.cli", "cmd_report"),
    "lsp": ("orc.lsp.cli", "cmd_lsp"),
    "test": ("orc.project.cli", "cmd_test"),
    "init": ("orc.project.init", "cmd_init"),
    "sweep": ("orc.sweep.cli", "cmd_sweep"),
}


def _lazy(module: str, func: str) -> Callable[[argparse.Namespace], int]:
    def handler(args: argparse.Namespace) -> int:
        run: Callable[[argparse.Namespace], int] = getattr(importlib.import_module(module), func)
        return run(args)

    handler.__name__ = func
    return handler


HANDLERS: dict[str, Callable[[argparse.Namespace], int]] = {
    name: _lazy(module, func) for name, (module, func) in _WHERE.items()}
