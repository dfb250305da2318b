"""Module classes are units: nothing outside a class's folder names it (issue 8, item 1).

The generic compiler (orc/ outside orc/classes/<unit>/, templates/, grammar/) must not name a
library class: the context builder, the task template and the summary loop over what the
units declare. Docs, specs, tests, scripts and generated goldens may name classes.
"""
from __future__ import annotations

import re
from pathlib import Path

from orc.classes import CLASSES, USER_UNIT

ROOT = Path(__file__).resolve().parents[1]
GENERIC = [p for d in ("orc", "templates", "grammar") for p in (ROOT / d).rglob("*")
           if p.is_file() and p.suffix in (".py", ".j2", ".hpp", ".lark")]


def _own_folder(cls: str) -> Path:
    return CLASSES[cls].folder


def test_no_generic_file_names_a_class() -> None:
    found = []
    for cls in CLASSES:
        word = re.compile(rf"\b{re.escape(cls)}\b")
        for p in GENERIC:
            if _own_folder(cls) in p.parents:
                continue
            if word.search(p.read_text(encoding="utf-8")):
                found.append(f"{p.relative_to(ROOT)} names {cls}")
    assert found == []


def test_every_unit_is_complete() -> None:
    """Each unit's template and its own runtime headers exist beside it; roles are known."""
    for unit in [*CLASSES.values(), USER_UNIT]:
        assert (unit.folder / unit.template).is_file(), unit.name
        for h in unit.runtime:
            assert (unit.folder / h).is_file() or (ROOT / "templates" / "runtime" / "orc" / h).is_file()
        assert unit.role in ("module", "observer", "plant", "any")
        assert (unit.plant is not None) == (unit.role == "plant"), unit.name


def test_the_checker_finds_a_planted_class_name() -> None:
    """The scan itself works: a generic file naming a class is reported."""
    cls = next(iter(CLASSES))
    word = re.compile(rf"\b{re.escape(cls)}\b")
    assert word.search(f"if (m.cls == '{cls}')") and not word.search(f"{cls}X")
