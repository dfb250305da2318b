"""Module classes are units: nothing outside a class's folder names it, and a unit declares
everything its template and the generic code read from it.

The generic compiler (orc/ outside orc/classes/<unit>/, templates/, grammar/) must not name a
library class: the context builder, the task template and the summary loop over what the
units declare. Docs, specs, tests, scripts and generated goldens may name classes. A unit's
omission (an observer's event count, a doc, a member its template reads) is reported as the
class author's, here, before any spec meets it (tests/unit_completeness.py).
"""
from __future__ import annotations

import dataclasses
import re
import shutil
from pathlib import Path

import pytest

from orc.classes import CLASSES, USER_UNIT, ClassUnit, MemberSpec
from orc.codegen.modules import module_context
from orc.diagnostics import Severity
from orc.pipeline import check_file

try:
    from unit_completeness import omissions
except ImportError:  # tests/ imported as a package
    from tests.unit_completeness import omissions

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
    """Each unit's template and its own runtime headers exist; its role, event counts, docs,
    members and values are declared, and its template reads no undeclared one."""
    units = [*CLASSES.values(), USER_UNIT]
    assert len(units) >= 17  # none skipped by the loop
    assert [line for unit in units for line in omissions(unit)] == []


def _observer() -> ClassUnit:
    return next(u for u in CLASSES.values() if u.role == "observer" and u.members)


def test_an_observer_without_its_event_counts_is_its_authors_omission() -> None:
    unit = dataclasses.replace(_observer(), min_events=0, max_events=0)
    assert f"class {unit.name}: min_events missing: an observer emits at least one event (min_events >= 1)" \
        in omissions(unit)
    unit = dataclasses.replace(_observer(), min_events=2, max_events=1)
    assert f"class {unit.name}: max_events missing: it must be at least min_events (2)" in omissions(unit)


def test_a_port_or_member_without_a_doc_is_named() -> None:
    base = _observer()
    port = dataclasses.replace(base.ports[0], doc="")
    member = MemberSpec(base.members[0].name, doc=" ")
    unit = dataclasses.replace(base, ports=(port, *base.ports[1:]), members=(member, *base.members[1:]))
    found = omissions(unit)
    assert f"class {unit.name}: port {port.name}: doc missing" in found
    assert f"class {unit.name}: member {member.name}: doc missing" in found


def test_a_member_declared_but_unused_or_used_but_undeclared_is_named() -> None:
    base = _observer()
    unused = dataclasses.replace(base, members=(*base.members, MemberSpec("spare", doc="a member no template reads")))
    assert omissions(unused) == [f"class {base.name}: member spare is declared but {base.template} never uses it"]
    first = base.members[0].name
    missing = dataclasses.replace(base, members=base.members[1:])
    assert f"class {base.name}: member {first} is used by {base.template} but its declaration is missing" \
        in omissions(missing)


def test_a_template_local_with_a_generated_members_prefix_is_named(tmp_path: Path) -> None:
    """The way a local could still meet a member: writing the generated name itself (a local
    `c_load` beside the member `{{ m.member.load }}`, or a local `ev`)."""
    base = _observer()
    folder = tmp_path / base.folder.name
    shutil.copytree(base.folder, folder)
    template = folder / base.template
    text = template.read_text(encoding="utf-8")
    body = text.index("int compute(")
    template.write_text(text[:body] + "double c_load = 0.0;  // shadows\n  bool ev = false;\n  " + text[body:],
                        encoding="utf-8")
    found = omissions(dataclasses.replace(base, folder=folder))
    assert [line.split("`")[1] for line in found] == ["c_load", "ev"]


def test_an_observer_that_never_clears_its_flags_is_named(tmp_path: Path) -> None:
    base = _observer()
    folder = tmp_path / base.folder.name
    shutil.copytree(base.folder, folder)
    template = folder / base.template
    text = template.read_text(encoding="utf-8")
    assert "{{ m.ev_member }}.fill(false);" in text
    template.write_text(text.replace("{{ m.ev_member }}.fill(false);", ""), encoding="utf-8")
    assert omissions(dataclasses.replace(base, folder=folder)) == [
        f"class {base.name}: {base.template} never clears its event flags: the scheduler does not, so write "
        "{{ m.ev_member }}.fill(false); first in compute"]


def test_a_fault_flag_must_be_a_declared_member() -> None:
    unit = next(u for u in CLASSES.values() if u.faults)
    event, flag = unit.faults[0]
    assert f"class {unit.name}: fault {event}: its flag member {flag} is not declared in `members`" \
        in omissions(dataclasses.replace(unit, members=()))


def test_a_spec_using_an_observer_class_without_event_counts_is_told_the_class_is_incomplete(
        monkeypatch: pytest.MonkeyPatch) -> None:
    spec = str(ROOT / "specs" / "elbow.rt")
    program, _, _ = check_file(spec, root=str(ROOT))
    cls = next(m.cls for m in program.tasks[0].modules if m.role == "observer" and m.cls in CLASSES)
    monkeypatch.setitem(CLASSES, cls, dataclasses.replace(CLASSES[cls], min_events=0, max_events=0))
    _, _, diags = check_file(spec, root=str(ROOT))
    errors = [d.message for d in diags if d.severity is Severity.ERROR]
    assert errors == [f"class '{cls}' is incomplete: its unit declares no event count (min_events, max_events), "
                      "so no spec can use it"]


def test_a_value_build_returns_undeclared_is_its_authors_error(monkeypatch: pytest.MonkeyPatch) -> None:
    program, _, diags = check_file(str(ROOT / "specs" / "elbow.rt"), root=str(ROOT))
    assert not [d for d in diags if d.severity is Severity.ERROR]
    task = program.tasks[0]
    m = next(m for m in task.modules if CLASSES.get(m.cls) is not None and CLASSES[m.cls].values)
    unit = CLASSES[m.cls]
    monkeypatch.setitem(CLASSES, m.cls, dataclasses.replace(unit, values=unit.values[1:]))
    with pytest.raises(RuntimeError, match=rf"^class {m.cls}: build returned {unit.values[0].name}, "
                                           r"not declared in its `values`$"):
        module_context(task, m, "")


def test_class_members_get_a_prefix_no_generic_member_has() -> None:
    """`c_<name>`: never an in_/out_ port, a p_ parameter, the ev array or a user's ev_ flag."""
    program, _, _ = check_file(str(ROOT / "specs" / "elbow.rt"), root=str(ROOT))
    task = program.tasks[0]
    for m in task.modules:
        mc = module_context(task, m, "")
        generic = set(mc.io.values()) | set(mc.p.values()) | {mc.ev_member} | {e.member for e in mc.events}
        assert all(name.startswith("c_") for name in mc.member.values()), m.name
        assert not set(mc.member.values()) & generic, m.name


def test_the_checker_finds_a_planted_class_name() -> None:
    """The scan itself works: a generic file naming a class is reported."""
    cls = next(iter(CLASSES))
    word = re.compile(rf"\b{re.escape(cls)}\b")
    assert word.search(f"if (m.cls == '{cls}')") and not word.search(f"{cls}X")
