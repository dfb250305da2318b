"""The module-class library: one unit per class, discovered from this package's sub-packages.

`CLASSES` maps a class name to its `ClassUnit` (orc/classes/base.py). Each sub-package defines
`UNIT`; its template (and any runtime header of its own) sits beside it. Adding a class is
adding a folder here and a row to the class table of docs/language.md; nothing else names it.
`user "FILE"` modules go through the `user` unit (`USER`), whose ports come from the spec.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import replace
from pathlib import Path

from .base import (
    COLUMN_GROUPS,
    ClassUnit,
    Column,
    Contribution,
    MemberSpec,
    Metric,
    ParamSpec,
    PlantInterface,
    PortSpec,
    ValueSpec,
)

__all__ = ["CLASSES", "COLUMN_GROUPS", "USER", "USER_UNIT", "ClassUnit", "Column", "Contribution", "MemberSpec",
           "Metric", "ParamSpec", "PlantInterface", "PortSpec", "ValueSpec", "unit_of"]

USER = "USER"  # the class name the front end gives `user "FILE"` modules


def _discover() -> tuple[dict[str, ClassUnit], ClassUnit]:
    library: dict[str, ClassUnit] = {}
    user: ClassUnit | None = None
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if not info.ispkg:
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        unit: ClassUnit = replace(mod.UNIT, folder=Path(mod.__file__ or "").parent)
        if unit.name == USER:
            user = unit
        elif unit.name in library:
            raise RuntimeError(f"two class units are named {unit.name}")
        else:
            library[unit.name] = unit
    if user is None:
        raise RuntimeError("the user-module unit is missing from orc/classes")
    return dict(sorted(library.items())), user


CLASSES, USER_UNIT = _discover()


def unit_of(cls: str) -> ClassUnit:
    """The unit of a checked module's class (library or user)."""
    return USER_UNIT if cls == USER else CLASSES[cls]
