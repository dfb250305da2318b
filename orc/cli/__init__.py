"""Every command of orc: argument parsing (arguments.py), the command table (handlers.py), and one
module per command holding its handler and its printing. The stages (orc/syntax, orc/check,
orc/esterel, orc/codegen, orc/sim, ...) never print; these modules do.

`orc.cli.main` is the console script's entry point (pyproject.toml).
"""
from .arguments import main

__all__ = ["main"]
