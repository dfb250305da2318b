"""Values, units and frames: pi expressions, SI conversion, dimensions, projection onto SO(3)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from orc.check.values import Q, as_frame, as_int, as_scalar, as_vector, fold
from orc.diagnostics import DiagnosticSink
from orc.source import SourceFile
from orc.syntax.parser import parse
from orc.syntax.to_ast import value_to_ast
from orc.units import DIMLESS, format_dim, parse_unit_string


def value(text: str, consts: dict[str, Q] | None = None) -> tuple[Q | None, DiagnosticSink]:
    src = SourceFile("<value>", text)
    sink = DiagnosticSink()
    return fold(value_to_ast(parse(src, start="set_value"), src), consts or {}, sink), sink


def si(text: str, unit: str) -> float:
    q, sink = value(text)
    assert q is not None and not sink.items, [d.message for d in sink.items]
    x = as_scalar(q, unit, sink)
    assert x is not None and not sink.items, [d.message for d in sink.items]
    return x


def error_of(text: str, unit: str) -> str:
    q, sink = value(text)
    if q is not None:
        as_scalar(q, unit, sink)
    assert len(sink.items) == 1
    return sink.items[0].message


@pytest.mark.parametrize(("text", "expected"), [
    ("-3pi/4", -3 * math.pi / 4), ("3pi/4", 3 * math.pi / 4), ("2*pi/3", 2 * math.pi / 3),
    ("pi/2", math.pi / 2), ("-pi", -math.pi), ("2pi", 2 * math.pi), ("-(pi - 1)", 1 - math.pi),
    ("1.5 + 2 * 3", 7.5), ("3 * 90 / 210", 3 * 90 / 210), ("1e-3", 0.001), (".5", 0.5),
])
def test_pi_expressions_fold_to_numbers(text: str, expected: float) -> None:
    assert si(text, "rad") == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize(("text", "unit", "expected"), [
    ("600 ms", "s", 0.6), ("90 us", "s", 90e-6), ("1.5 s", "s", 1.5), ("200 mm", "m", 0.2),
    ("90 deg", "rad", math.pi / 2), ("-45 deg", "rad", -math.pi / 4), ("2 g", "kg", 0.002),
    ("0.0256 kg*m^2", "kg*m^2", 0.0256), ("2 N*m*s/rad", "N*m*s/rad", 2.0), ("20 N*s/m", "N*s/m", 20.0),
    ("9.81 m/s^2", "m/s^2", 9.81), ("10 Hz", "1/s", 10.0), ("3pi/4 rad", "rad", 3 * math.pi / 4),
    ("5 N*m", "kg*m^2/s^2", 5.0), ("0.5", "s", 0.5),  # a bare number is in the SI unit expected
])
def test_units_convert_to_si(text: str, unit: str, expected: float) -> None:
    assert si(text, unit) == pytest.approx(expected, rel=1e-12)


def test_dimensions_are_checked_and_named() -> None:
    assert error_of("10 m", "s") == "value must be in 's', found 'm'"
    assert error_of("1 kg", "kg*m^2") == "value must be in 'm^2*kg', found 'kg'"
    assert error_of("2 N*m*s/rad", "N*s/m") == "value must be in 'kg/s', found 'm^2*kg/s/rad'"
    assert error_of("3 furlong", "m").startswith("unknown unit 'furlong', expected one of ")


def test_adding_a_bare_number_to_a_quantity_keeps_the_quantity() -> None:
    q, sink = value("t + 1", {"t": Q(2.0, parse_unit_string("s").dim, None)})  # type: ignore[arg-type]
    assert q is not None and not sink.items
    assert q.data == 3.0 and q.dim == parse_unit_string("s").dim


def test_unit_strings_of_the_library() -> None:
    assert parse_unit_string("N*m*s/rad").dim == (2, 1, -1, -1)
    assert parse_unit_string("kg*m^2").scale == 1.0
    assert format_dim(parse_unit_string("m/s^2").dim) == "m/s^2"
    assert format_dim(DIMLESS) == "1"
    assert parse_unit_string("mm").scale == pytest.approx(1e-3)


def test_a_list_takes_the_unit_of_the_list() -> None:
    q, sink = value("[0, 200] mm")
    assert q is not None
    assert as_vector(q, "m", sink, 2) == pytest.approx((0.0, 0.2))
    q, sink = value("[0, 1] rad")
    assert q is not None and as_vector(q, "m", sink, 2) is None
    assert [d.message for d in sink.items] == ["value must be in 'm', found 'rad'"]  # once, not per entry


@pytest.mark.parametrize("text", ["1e999", "-1e999", "9" * 400, "1e308 * 1e308"])
def test_huge_numbers_are_out_of_range(text: str) -> None:
    assert error_of(text, "1") == "value is out of range"


def test_whole_numbers() -> None:
    q, sink = value("2.5")
    assert q is not None and as_int(q, sink, 0, 10, "'frame'") is None
    assert sink.items[0].message == "'frame' must be a whole number from 0 to 10"
    q, sink = value("4")
    assert q is not None and as_int(q, sink) == 4


def _frame(rows: list[list[float]]) -> tuple[tuple[tuple[float, ...], ...] | None, DiagnosticSink]:
    q, sink = value("[" + ", ".join("[" + ", ".join(repr(x) for x in r) + "]" for r in rows) + "]")
    assert q is not None
    return as_frame(q, sink), sink


def test_a_rounded_frame_is_projected_onto_so3() -> None:
    c = 0.707  # cos 45 degrees as a paper prints it
    f, sink = _frame([[c, -c, 0, 0.1], [c, c, 0, -0.2], [0, 0, 1, 0.3]])
    assert f is not None and not sink.items
    rot = np.array([r[:3] for r in f])
    assert np.allclose(rot.T @ rot, np.eye(3), atol=1e-12)
    assert np.linalg.det(rot) == pytest.approx(1.0, abs=1e-12)
    assert np.allclose(rot, [[math.sqrt(0.5), -math.sqrt(0.5), 0], [math.sqrt(0.5), math.sqrt(0.5), 0],
                             [0, 0, 1]], atol=1e-12)
    assert [r[3] for r in f] == [0.1, -0.2, 0.3]  # the position is kept as given


def test_an_exact_rotation_is_kept() -> None:
    f, _ = _frame([[0, 0, 1, -0.13], [0, 1, 0, 0], [-1, 0, 0, 0.4]])
    assert f is not None
    assert np.allclose([r[:3] for r in f], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-15)


@pytest.mark.parametrize("rows", [
    [[1, 0.2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]],  # columns not orthonormal
    [[-0.99, -0.09, 0, 0], [0.09, 0.99, 0, 0], [0, 0, -1, 0]],  # the paper's elbow misprint
    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0]],  # a reflection: determinant -1
])
def test_a_matrix_far_from_a_rotation_is_rejected(rows: list[list[float]]) -> None:
    f, sink = _frame(rows)
    assert f is None
    assert "is not a rotation matrix" in sink.items[0].message


def test_a_frame_is_three_rows_of_four() -> None:
    f, sink = _frame([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert f is None and "must be a 3x4 matrix" in sink.items[0].message


def test_a_frame_position_may_carry_a_length_unit() -> None:
    q, sink = value("[[1, 0, 0, 100 mm], [0, 1, 0, 0], [0, 0, 1, 0.2 m]]")
    assert q is not None
    f = as_frame(q, sink)
    assert f is not None and (f[0][3], f[2][3]) == pytest.approx((0.1, 0.2))


def test_via_frames_relative_to_the_start_pose() -> None:
    """Issue 9, item 3: `start` is FK(q0) of the tool; translate/rotz and `*` compose frames."""
    import math

    import numpy as np

    from orc.model.numeric import forward_kinematics
    from orc.pipeline import check_file

    program, _, diagnostics = check_file("tests/specs/relative_via.rt")
    assert [d.message for d in diagnostics] == []  # no "does not start on TG.via[0]" warning
    task = next(t for t in program.tasks if t.name == "Relative")
    plant = next(m for m in task.modules if m.role == "plant")
    T0 = forward_kinematics(task.robot, np.asarray(plant.param("q0").value))[-1]
    via = [np.vstack([np.asarray(f), [0, 0, 0, 1]]) for f in next(m for m in task.modules if m.name == "TG").param("via").value]
    down = np.eye(4)
    down[2, 3] = -0.05
    side = np.eye(4)
    side[0, 3], side[2, 3] = 0.05, -0.05
    c, s = math.cos(math.radians(10)), math.sin(math.radians(10))
    rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(via[0], T0, atol=1e-9)
    np.testing.assert_allclose(via[1], T0 @ down, atol=1e-9)
    np.testing.assert_allclose(via[2], T0 @ side @ rz, atol=1e-9)


def test_frame_values_report_their_misuse() -> None:
    from orc.pipeline import check_file

    for value, message in (("[start, start * 2]", "'*' of a frame needs a frame on both sides"),
                           ("[start, translate(0, 0)]", "'translate' takes 3 arguments"),
                           ("[start, rotz(1 m)]", "argument of 'rotz'"),
                           ("[start, translate(0, 0, 1 s)]", "argument of 'translate'")):
        _, _, diagnostics = check_file("specs/shoulder_2.rt", [f"TG.via={value}"])
        assert any(message in d.message for d in diagnostics), (value, [d.message for d in diagnostics])
