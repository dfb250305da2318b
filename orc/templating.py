"""The one jinja2 environment factory: templates under templates/ (or beside a class's code).

Generated code is not HTML (no autoescape); a name missing from a context is an error, never an
empty string (StrictUndefined); a template's last newline is kept, so files end as written.
"""
from __future__ import annotations

import functools
import os
from pathlib import Path

import jinja2

from . import resources


@functools.cache
def environment(*extra_dirs: Path, trim: bool = False) -> jinja2.Environment:
    """Templates named relative to templates/ first, then to each of `extra_dirs`.

    trim: drop the newline after a block tag and the indentation before it (the robot model
    template is written for it; the others lay out their lines by hand).
    """
    search = [str(resources.TEMPLATES), *(str(d) for d in extra_dirs)]
    return jinja2.Environment(loader=jinja2.FileSystemLoader(search), undefined=jinja2.StrictUndefined,
                              keep_trailing_newline=True, trim_blocks=trim, lstrip_blocks=trim,
                              autoescape=False, bytecode_cache=_bytecode_cache())


def _bytecode_cache() -> jinja2.BytecodeCache | None:
    """Compiled templates kept in the build cache (`<cache>/jinja/`): compiling orc's templates
    costs about 0.1 s per run; jinja2 checks each against its source's checksum before use.
    None (compile every time) when `ORC_FRONT_CACHE=0` or the folder cannot be made, or a
    `jinja` folder there is not orc's (orc/cache_root.py front_folder: a user's is left alone)."""
    if os.environ.get("ORC_FRONT_CACHE", "1") == "0":
        return None
    from .cache_root import front_folder

    folder = front_folder("jinja")
    return None if folder is None else jinja2.FileSystemBytecodeCache(str(folder))
