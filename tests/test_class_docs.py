"""Every class parameter and port says what it is (its `doc`), where a reader looks: the editor's
hover and docs/language.md's class tables; and the unit a `frames` parameter declares is the
unit its positions are checked in (a via frame written in mm is converted to m exactly)."""
from __future__ import annotations

import importlib.util
import math
import os
from pathlib import Path

import pytest

from orc.classes import CLASSES, USER_UNIT, MemberSpec, ParamSpec, PortSpec, ValueSpec
from orc.lsp.analysis import analyse
from orc.pipeline import check_file

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("language_tables", ROOT / "scripts" / "language_tables.py")
assert _spec is not None and _spec.loader is not None
tables = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tables)

UNITS = [*CLASSES.values(), USER_UNIT]
SPECS = [(u.name, s) for u in UNITS for s in (*u.params, *u.ports, *u.members, *u.values)]


def test_every_class_declares_its_parameters_and_ports_with_a_doc() -> None:
    assert len([s for _, s in SPECS if isinstance(s, ParamSpec)]) >= 45  # none skipped by the loop
    with pytest.raises(TypeError):
        ParamSpec("x", "scalar")  # type: ignore[call-arg]  # a doc is required
    with pytest.raises(TypeError):
        PortSpec("x", "in", "scalar")  # type: ignore[call-arg]


@pytest.mark.parametrize(("cls", "spec"), SPECS, ids=[f"{c}.{s.name}" for c, s in SPECS])
def test_a_doc_is_one_sentence_in_the_style_of_the_messages(cls: str, spec: ParamSpec | PortSpec | MemberSpec | ValueSpec) -> None:
    """One line, no final period, lower-case start, as orc's messages (a table cell, a line of a
    hover); more than a restatement of the name."""
    doc = spec.doc
    assert doc == doc.strip() and doc and "\n" not in doc
    assert not doc.endswith("."), doc
    assert not doc[0].isupper(), doc
    assert len(doc.split()) >= 3 and doc != spec.name, doc


def test_the_class_tables_show_each_doc_in_its_class_section() -> None:
    for unit in CLASSES.values():
        section = "\n".join(tables.class_section(unit))
        for spec in (*unit.params, *unit.ports):
            row = next(line for line in section.splitlines() if line.startswith(f"| `{spec.name}` |"))
            assert row.endswith(f"| {tables._cell(spec.doc)} |"), row
            assert row.count("|") - row.count("\\|") == (8 if isinstance(spec, ParamSpec) else 6), row


def test_a_table_cell_escapes_what_markdown_would_read() -> None:
    assert tables._cell("|det J| < det_s, N*m") == "\\|det J\\| < det_s, N\\*m"


@pytest.fixture
def shoulder_index(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    monkeypatch.chdir(ROOT / "specs")
    index = analyse("shoulder_2.rt", {}).index
    assert index is not None
    return index


def _at(index, path: str, needle: str, offset: int):  # type: ignore[no-untyped-def]
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    line = next(i for i, t in enumerate(lines, 1) if needle in t)
    symbol = index.at(path, line, lines[line - 1].index(needle) + offset + 1)
    assert symbol is not None, needle
    return symbol.hover


def test_the_hover_of_a_parameter_says_what_it_is(shoulder_index) -> None:  # type: ignore[no-untyped-def]
    """An override (`SING.det_s = 0.025;` in the spec) and a parameter in a module's body (`v_max`
    in the template it extends) both show their class's doc of the parameter."""
    det_s = CLASSES["OBS_SING"].param("det_s")
    v_max = CLASSES["TF_SE3"].param("v_max")
    assert det_s is not None and v_max is not None
    on_override = _at(shoulder_index, "shoulder_2.rt", "SING.det_s", 5)
    assert f"\n{det_s.doc}\n" in on_override and "value in this task: 0.025" in on_override
    on_body = _at(shoulder_index, "common/se3_tracking.rt", "v_max = ", 0)
    assert on_body.startswith("**v_max**") and f"\n{v_max.doc}\n" in on_body


def test_the_hover_of_a_port_says_what_it_carries(shoulder_index) -> None:  # type: ignore[no-untyped-def]
    hover = _at(shoulder_index, "common/se3_tracking.rt", "out detJ", 4)
    doc = CLASSES["DIF"].port("detJ")
    assert doc is not None and hover.endswith(f"\n\n{doc.doc}")


def test_the_hover_of_via_frames_gives_the_unit_of_their_positions(shoulder_index) -> None:  # type: ignore[no-untyped-def]
    hover = _at(shoulder_index, "shoulder_2.rt", "TG.via", 3)
    assert "SI unit: `m` for each frame's position p (its rotation R is dimensionless)" in hover
    assert hover.rstrip().endswith("(positions in m)")


def _via(frame2: str) -> tuple[tuple[float, ...], ...]:
    """TG.via of specs/shoulder_2.rt with its second frame replaced, as checked (SI)."""
    program, _, diagnostics = check_file(os.path.join("specs", "shoulder_2.rt"),
                                         [f"TG.via=[Rd_init, {frame2}, Rd_fin]"])
    errors = [d.message for d in diagnostics if d.severity.name == "ERROR"]
    assert errors == [] and program is not None
    tg = program.tasks[0].module("TG")
    assert tg is not None
    via = tg.param("via")
    assert via is not None and via.unit == CLASSES["TG_SE3"].param("via").unit == "m"  # type: ignore[union-attr]
    return via.value[1]  # type: ignore[index, return-value]


def test_a_via_frame_in_millimetres_is_the_frame_in_metres(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    p_mm = (127.0, -3.5, 401.25)  # positions in mm, rotation a quarter turn about y
    rows = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    in_mm = _via("[" + ", ".join(f"[{r[0]}, {r[1]}, {r[2]}, {p} mm]" for r, p in zip(rows, p_mm)) + "]")
    in_m = _via("[" + ", ".join(f"[{r[0]}, {r[1]}, {r[2]}, {p / 1000!r} m]" for r, p in zip(rows, p_mm)) + "]")
    bare = _via("[" + ", ".join(f"[{r[0]}, {r[1]}, {r[2]}, {p / 1000!r}]" for r, p in zip(rows, p_mm)) + "]")
    for i, p in enumerate(p_mm):
        assert math.isclose(in_mm[i][3], p / 1000, rel_tol=2**-52, abs_tol=0.0)  # within one rounding
        assert in_m[i][3] == bare[i][3] == p / 1000
        assert in_mm[i][:3] == in_m[i][:3] == tuple(float(x) for x in rows[i])


@pytest.mark.parametrize(("frame2", "at", "message"), [
    ("[[0, 0, 1, 0.13], [0, 1, 0, 2 s], [-1, 0, 0, 0.4]]", "2 s",
     "'TG.via' frame 2: its position p must be in 'm', found 's'"),
    ("[[0, 0, 1, 0.13], [0, 1, 0, 0], [-1, 0, 0, 0.4]] mm", "0, 0, 1, 0.13",
     "'TG.via' frame 2: its rotation R is dimensionless, found 'm' (a length unit goes on each "
     "position p, the fourth column)"),
])
def test_a_wrong_unit_in_a_via_frame_is_refused_where_it_is_written(
        monkeypatch: pytest.MonkeyPatch, frame2: str, at: str, message: str) -> None:
    """One error, on the first number in the wrong unit (a unit after the whole frame lands on
    its first rotation entry)."""
    monkeypatch.chdir(ROOT)
    text = f"TG.via=[Rd_init, {frame2}, Rd_fin]"
    _, _, diagnostics = check_file(os.path.join("specs", "shoulder_2.rt"), [text])
    [d] = [d for d in diagnostics if d.severity.name == "ERROR"]
    assert d.message == message
    assert (d.span.path, d.span.line, d.span.col) == ("--set[1]", 1, text.index(at) + 1)


def test_a_default_matrix_is_named_when_it_is_the_identity() -> None:
    eye = tuple(tuple(1.0 if i == j else 0.0 for j in range(3)) for i in range(3))
    assert tables._value(eye) == "identity(3)"
    assert tables._value(((2.0, 0.0), (0.0, 2.0))) == "a matrix"
