"""The arguments of `orc test` and `orc init` (registered by orc/cli/arguments.py)."""
from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..ascii_numbers import argparse_int


def add_test_init(sub: Any, command: Callable[..., argparse.ArgumentParser]) -> None:
    t = command(sub, "test", "run a project's golden-output suite (orc.toml) and compare",
                "orc test -k shoulder --report /tmp/report")
    t.add_argument("paths", nargs="*", metavar="PATH",
                   help="an orc.toml, a folder (its orc.toml or the nearest above) or specs of the "
                        "project, whose runs only are tested (default: the current folder)")
    t.add_argument("--update", action="store_true",
                   help="record the goldens from these runs and list what changed (default: compare)")
    t.add_argument("-k", metavar="PATTERN", help="only the runs whose name holds PATTERN, or matches "
                                                 "it as a glob with * ? [ (default: every run)")
    t.add_argument("-j", "--jobs", type=argparse_int, metavar="N",
                   help="builds and simulations at once (default: the number of cores)")
    t.add_argument("--junit", metavar="FILE", help="also write a JUnit XML report (default: none)")
    t.add_argument("--report", metavar="DIR",
                   help="for each failing run, plots of the differing columns, a summary and the "
                        "diffs of the generated files, under DIR/<run>/ (default: none)")
    i = command(sub, "init", "write a commented orc.toml for the specs found in a folder",
                "orc init my_project")
    i.add_argument("folder", nargs="?", default=".", metavar="DIR",
                   help="the project's folder (default: the current folder); an existing "
                        "orc.toml is never overwritten")
