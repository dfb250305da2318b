"""docs/language.md: its generated tables match the code, and its claims name real checks."""
from __future__ import annotations

import importlib.util
import re
from pathlib import Path

from orc.check.robot import JOINT_PROPS
from orc.classes import CLASSES
from orc.units import UNITS

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "language.md"
_spec = importlib.util.spec_from_file_location("language_tables", ROOT / "scripts" / "language_tables.py")
tables = importlib.util.module_from_spec(_spec)  # type: ignore[arg-type]
_spec.loader.exec_module(tables)  # type: ignore[union-attr]


def test_generated_tables_are_up_to_date() -> None:
    doc = DOC.read_text(encoding="utf-8")
    start, end = doc.index(tables.BEGIN), doc.index(tables.END) + len(tables.END) + 1
    assert doc[start:end] == tables.tables(), (
        "docs/language.md is out of date: run `python scripts/language_tables.py --write`")


def test_every_class_port_parameter_unit_and_joint_property_is_documented() -> None:
    doc = DOC.read_text(encoding="utf-8")
    for c in CLASSES.values():
        section = doc[doc.index(f"#### {c.name} ("):]
        section = section[:section.index("####", 5)] if "####" in section[5:] else section
        for name in [p.name for p in c.ports] + [p.name for p in c.params]:
            assert f"| `{name}` |" in section, (c.name, name)
    for name in list(UNITS) + list(JOINT_PROPS):
        assert f"| `{name}` |" in doc, name


def test_every_construct_has_an_example() -> None:
    doc = DOC.read_text(encoding="utf-8")
    blocks = "\n".join(re.findall(r"```\n(.*?)```", doc, re.DOTALL))
    for construct in ("use \"", "const ", "robot ", "joint ", "robot_task ", "template robot_task",
                      "extends ", "module ", "observer ", "plant ", "user \"", "-> ", ": async/async",
                      ": async/sync", ": event", "precondition ", "postcondition ", ": T1 {",
                      ": T2 recover", ": T3;", "timing {", "tick ", "processors ", "default:",
                      "behavior {", "--set ", "3pi/4", "600 ms", "kg*m^2", "N*m*s/rad", "eye(6)"):
        assert construct in blocks, construct


def test_the_diagnostic_examples_quote_real_messages() -> None:
    """Messages the doc quotes in backticks as errors appear in some golden."""
    goldens = "\n".join(p.read_text(encoding="utf-8")
                        for p in (ROOT / "tests" / "diagnostics").glob("*.stderr"))
    doc = " ".join(DOC.read_text(encoding="utf-8").split())
    quoted = ["lacks the required port 'out x: frame' of 'KIN'", "is not tunable",
              "import cycle: ", "is outside the project root '.'", "leaves orc's library 'orc:robots/'", "event 'TG_done' clashes with event 'TG.done'",
              "input port 'C.qd' is not connected", "input 'C.q' is already driven by 'P.q'",
              "'period' of 'TF' must be in 's', found 'm'", "unknown processor 'gpu0'",
              "no observer emits event 'collision'", "duplicate name 'Arm'", "module 'emit' is an Esterel keyword"]
    for q in quoted:
        assert q in doc, q
        if q != "module 'emit' is an Esterel keyword":
            assert q in goldens, q
