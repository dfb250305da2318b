"""What a class unit must declare, checked on the unit alone (no spec uses it yet).

Each finding reads "class X: ... missing" (or names the slip), so a class author sees their own
omission instead of an error in every spec that uses the class. tests/test_class_units.py runs it
over the library; tests/test_class_walkthrough.py over a class written by the book.
"""
from __future__ import annotations

import re
from pathlib import Path

from orc.classes import ClassUnit
from orc.cpp_names import CLASS_MEMBER_PREFIX

ROOT = Path(__file__).resolve().parents[1]
RUNTIME = ROOT / "templates" / "runtime" / "orc"
ROLES = ("module", "observer", "plant", "any")

_JINJA = re.compile(r"\{\{.*?\}\}|\{%.*?%\}|\{#.*?#\}", re.S)
_COMMENT = re.compile(r"//[^\n]*")
# a literal identifier with the prefix of a member the generic code names: written in a
# template, it would be a local shadowing (or a second declaration of) such a member
_GENERIC_NAME = re.compile(rf"(?<![\w.:])(?:{CLASS_MEMBER_PREFIX}|in_|out_|p_|ev_)\w+|(?<![\w.:])ev(?!\w)")


def template_refs(text: str, key: str) -> set[str]:
    """The names a template reads as `m.<key>.<name>`."""
    return set(re.findall(rf"\bm\.{key}\.(\w+)", text))


def literal_generic_names(text: str) -> set[str]:
    """Identifiers written in the template's C++ (outside Jinja and comments) that only the
    generic code may name."""
    return set(_GENERIC_NAME.findall(_COMMENT.sub("", _JINJA.sub(" ", text))))


def omissions(unit: ClassUnit) -> list[str]:
    """Every declaration the unit lacks or contradicts, one line each."""
    out = _layout(unit) + _events(unit) + _docs(unit)
    template = unit.folder / unit.template
    if template.is_file():
        out += _template(unit, template.read_text(encoding="utf-8"))
    return [f"class {unit.name}: {line}" for line in out]


def _layout(unit: ClassUnit) -> list[str]:
    out = []
    if not (unit.folder / unit.template).is_file():
        out.append(f"its template {unit.template} is missing beside {unit.folder.name}/__init__.py")
    for h in unit.runtime:
        if not (unit.folder / h).is_file() and not (RUNTIME / h).is_file():
            out.append(f"the runtime header {h} is missing (beside its template or in templates/runtime/orc/)")
    if unit.role not in ROLES:
        out.append(f"role '{unit.role}' is none of {', '.join(ROLES)}")
    if (unit.plant is not None) != (unit.role == "plant"):
        out.append("a plant class needs its `plant` interface, and only a plant class has one")
    return out


def _events(unit: ClassUnit) -> list[str]:
    if unit.role == "observer" and unit.min_events < 1:
        return ["min_events missing: an observer emits at least one event (min_events >= 1)"]
    if unit.role == "observer" and unit.max_events < unit.min_events:
        return [f"max_events missing: it must be at least min_events ({unit.min_events})"]
    if unit.role in ("module", "plant") and (unit.min_events or unit.max_events):
        return [f"min_events/max_events declared on a {unit.role}: only observers have `emits`"]
    return []


def _docs(unit: ClassUnit) -> list[str]:
    out = [] if unit.doc.strip() else ["its doc is missing"]
    for what, specs in (("port", unit.ports), ("parameter", unit.params), ("member", unit.members),
                        ("value", unit.values)):
        out += [f"{what} {s.name}: doc missing" for s in specs if not s.doc.strip()]
        names = [s.name for s in specs]
        out += [f"{what} {n} declared twice" for n in sorted({n for n in names if names.count(n) > 1})]
    return out


def _template(unit: ClassUnit, text: str) -> list[str]:
    out = []
    for key, specs in (("member", unit.members), ("value", unit.values)):
        declared, used = {s.name for s in specs}, template_refs(text, key)
        out += [f"{key} {n} is used by {unit.template} but its declaration is missing" for n in sorted(used - declared)]
        out += [f"{key} {n} is declared but {unit.template} never uses it" for n in sorted(declared - used)]
    out += [f"{unit.template} writes `{n}` itself: a local or member with a generated member's prefix "
            f"(declare a member and write {{{{ m.member.<name> }}}})" for n in sorted(literal_generic_names(text))]
    if unit.role == "observer" and not re.search(r"\{\{\s*m\.ev_member\s*\}\}\.fill\(false\)", text):
        out.append(f"{unit.template} never clears its event flags: the scheduler does not, so write "
                   f"{{{{ m.ev_member }}}}.fill(false); first in compute")
    if re.search(r"\bm\.k\b", text):
        out.append(f"{unit.template} reads m.k: members are `m.member.<name>`, values `m.value.<name>`")
    declared = {s.name for s in unit.members}
    out += [f"fault {event}: its flag member {flag} is not declared in `members`"
            for event, flag in unit.faults if flag not in declared]
    return out
