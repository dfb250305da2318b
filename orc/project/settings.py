"""The project root and robot library folders a `use` sees (orc/syntax/loader.py), for the commands
that read a spec (`orc check`, `dump`, `compile`, `run`, `verify`, `graph`, the language server).

`--robots DIR` (repeatable) names the folders, in order, checked here: each a folder inside the
project root. Without it, the `[project]` table of the orc.toml at the project root (the one
`orc test` reads) gives them, and its `root` is the root unless `--root` is given. `orc test`
and the pytest plugin take both from their orc.toml (orc/project/runner.py). The result is
passed down explicitly: `check_file(..., root, robots=...)`, `compile_file(..., robots=...)`.
"""
from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..syntax.loader import PROJECT_FILE, project_root
from .config import ProjectError, load_use_settings


@dataclass(frozen=True)
class UseSettings:
    root: str | None  # the `--root` of the loader (None: its default rule)
    robots: tuple[str, ...]  # robot library folders, relative to the current directory when inside it


class RobotsOptionError(Exception):
    """A `--robots DIR` that is not a folder, or lies outside the project root; a `--root DIR`
    that is not a folder."""


def _shown(path: Path) -> str:
    """Relative to the current directory, as the other files' names are (banners stay portable)."""
    return Path(os.path.relpath(path)).as_posix()


def use_settings(top: str, root: str | None = None, robots: Sequence[str] | None = None) -> UseSettings:
    """The settings for spec `top`; ProjectError (orc.toml's mistakes), RobotsOptionError."""
    if root is not None and not os.path.isdir(root):  # not "outside the project root" on every use
        raise RobotsOptionError(f"--root '{root}' is not a folder")
    base = project_root(top, root)
    if robots is not None:
        for d in robots:
            real = os.path.realpath(d)
            if not os.path.isdir(real):
                raise RobotsOptionError(f"--robots '{d}' is not a folder")
            if os.path.commonpath([base, real]) != base:
                raise RobotsOptionError(f"--robots '{d}' is outside the project root "
                                        f"'{os.path.relpath(base)}' (a `use` could not read it)")
        return UseSettings(root, tuple(robots))
    file = Path(base) / PROJECT_FILE
    if not file.is_file():
        return UseSettings(root, ())
    toml_root, folders = load_use_settings(file)
    return UseSettings(root if root is not None else str(toml_root), tuple(_shown(p) for p in folders))


def settings_of(args: argparse.Namespace, top: str) -> UseSettings | int:
    """use_settings from a command's `--root` and `--robots`; exit status 1, its error printed,
    when orc.toml or an option is wrong."""
    try:
        return use_settings(top, getattr(args, "root", None), getattr(args, "robots", None))
    except ProjectError as err:
        from ..diagnostics import print_diagnostics

        print_diagnostics(list(err.diagnostics), err.sources)
        return 1
    except RobotsOptionError as err:
        from .. import terminal

        return terminal.error(str(err))


def quiet_settings(top: str, root: str | None) -> UseSettings:
    """use_settings, or none from a wrong orc.toml (the language server: `orc test` or `orc
    check` shows its mistakes)."""
    try:
        return use_settings(top, root)
    except ProjectError:
        return UseSettings(root, ())

