"""Where a run's goldens live: `[goldens]` layouts of orc.toml (docs/testing.md).

A layout is a path relative to orc.toml's folder in which `{run}` stands for the run's name.
It is not a Python format string: `{run}` is the only placeholder, with no format spec, index or
attribute, and every other brace is an error, so a layout can neither raise nor allocate more
than its bounded text. A layout is a plain relative path: no `..`, no
`.`, no empty or absolute part, no backslash or control character, so that what it names lies
inside the project by construction (finding 1); the folders it passes through are checked not
to be symbolic links when the project is read and again before anything is written
(orc/project/golden_store.py, finding 2).
"""
from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterable
from pathlib import Path

PLACEHOLDER = "{run}"
TEMPLATE_LIMIT = 512  # characters of a layout
PATH_LIMIT = 4096  # characters of an expanded layout (PATH_MAX on Linux)
NAME_LIMIT = 255  # bytes of one path component (NAME_MAX)
_BRACE = re.compile(r"[{}]")
_CONTROL = re.compile(r"[\x00-\x1f\x7f\\]")


def template_error(text: str) -> str | None:
    """Why `text` is not a layout (None: it is one)."""
    if len(text) > TEMPLATE_LIMIT:
        return f"is {len(text)} characters long (at most {TEMPLATE_LIMIT})"
    if (m := _BRACE.search(text.replace(PLACEHOLDER, ""))) is not None:
        return (f"has a '{m.group()}' that is not part of {{run}} (the only placeholder: no "
                "other name, index or format spec)")
    if PLACEHOLDER not in text:
        return "must hold {run} (the run's name), or be false"
    if (m := _CONTROL.search(text)) is not None:
        return f"holds the character U+{ord(m.group()):04X} (a path of '/'-separated folder names)"
    if text.startswith("/") or text.startswith("~"):
        return "must be relative to orc.toml's folder (it is absolute)"
    parts = text.split("/")
    if any(p in ("", ".", "..") for p in parts):
        return "must name folders inside the project: no '..', '.' or empty part"
    return None


def expand(text: str, run: str) -> str:
    """The layout for `run` (a valid template and run name: bounded by their checks)."""
    return text.replace(PLACEHOLDER, run)


def expansion_error(text: str) -> str | None:
    """Why an expanded layout cannot be a path on disk (None: it can)."""
    if len(text) > PATH_LIMIT:
        return f"names a path of {len(text)} characters (at most {PATH_LIMIT})"
    long = next((p for p in text.split("/") if len(p.encode()) > NAME_LIMIT), None)
    if long is not None:
        return f"names a folder or file of {len(long.encode())} bytes (at most {NAME_LIMIT})"
    return None


def symlink_on(base: Path, rel: str) -> str | None:
    """The first part of `base/rel` (relative, as given) that is a symbolic link, or None."""
    here = base
    for i, part in enumerate(rel.split("/")):
        here = here / part
        try:
            if here.is_symlink():
                return "/".join(rel.split("/")[:i + 1])
            if not here.is_dir():
                return None  # the rest does not exist yet (or is the file itself)
        except OSError:
            return None
    return None


def default_version(code: str | None) -> str | None:
    """Where orc's version is recorded when orc.toml does not say: beside the code golden, in
    the run's own folder (`goldens/{run}/orc-version`), or `<code>.orc-version` when the code
    folder's parent is shared by the runs; no version without a code golden."""
    if code is None:
        return None
    parent = code.rpartition("/")[0]
    return f"{parent}/orc-version" if PLACEHOLDER in parent else f"{code}.orc-version"


def overlaps(paths: Iterable[tuple[str, str, str]], code: dict[str, str],
             others: Iterable[tuple[str, str]], report: Callable[[str, str], None]) -> None:
    """Every golden path (part, run, path) distinct and outside every run's code folder but its
    own code files, and no code folder holding a file of the project (orc.toml, a spec, a robot
    library: `others`, (what, path)) -- a code folder is pruned on --update. `report(part,
    message)` is called for each conflict."""
    seen: dict[str, tuple[str, str]] = {}
    folders = {folder: run for run, folder in code.items()}
    for part, run, path in paths:
        if path in seen and seen[path] != (part, run):
            report(part, f"the {part} golden of run '{run}' is '{path}', which is also the "
                         f"{seen[path][0]} golden of run '{seen[path][1]}'")
        seen[path] = (part, run)
        owner = _inside(path, folders)
        if owner is not None and not (part == "code" and owner == path and folders[owner] == run):
            report(part, f"the {part} golden of run '{run}' ('{path}') lies in the code folder of "
                         f"run '{folders[owner]}' ('{owner}'), which --update prunes")
    for what, path in others:
        owner = _inside(path, folders)
        if owner is not None:
            report("code", f"the code folder of run '{folders[owner]}' ('{owner}') holds {what} "
                           f"'{path}' (--update prunes it)")


def _inside(path: str, folders: dict[str, str]) -> str | None:
    """The folder of `folders` that `path` is or lies under (paths relative, '/'-separated)."""
    parts = path.split("/")
    for i in range(len(parts), 0, -1):
        prefix = "/".join(parts[:i])
        if prefix in folders:
            return prefix
    return None


def relative_to(base: Path, p: Path) -> str | None:
    """`p` relative to `base` as a '/' path when inside it (lexically, both resolved), else None."""
    rel = os.path.relpath(p, base)
    return None if rel == ".." or rel.startswith("../") else Path(rel).as_posix()
