"""Checker behaviour the goldens do not show on their own: inheritance, behavior, roots, parsing."""
from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from orc.check.signals import signals_tested
from orc.diagnostics import CompileError, Severity
from orc.pipeline import check_file
from orc.source import SourceFile
from orc.syntax.esterel_parser import parse_statement
from orc.syntax.parser import MAX_DEPTH, parse

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def project(tmp_path: Path) -> Iterator[Path]:
    """A copy of specs/ as the current directory (the project root)."""
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    here = os.getcwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(here)


def write(project: Path, name: str, body: str) -> str:
    """specs/NAME: the trajectory constants of shoulder_2.rt, then `body`."""
    (project / "specs" / name).write_text(SHOULDER + body, encoding="utf-8")
    return f"specs/{name}"


SHOULDER = (ROOT / "specs" / "shoulder_2.rt").read_text(encoding="utf-8").split("robot_task")[0]
VALID = """robot_task Mine extends SE3Tracking {
  TG.via = [Rd_init, Rd_int, Rd_fin]; TG.durations = [1.5 s, 1.5 s];
  PR.q0 = [0.0, -1.57, 1.57, 0.0, -1.57, 0.0] rad; SING.det_s = 0.025;
"""


def check(path: str, *overrides: str):  # type: ignore[no-untyped-def]
    program, _, diagnostics = check_file(path, overrides)
    return program, diagnostics


def messages(diagnostics: list) -> list[str]:  # type: ignore[type-arg]
    return [d.message for d in diagnostics]


def test_a_derived_timing_block_overrides_the_template_entry(project: Path) -> None:
    path = write(project, "t.rt", VALID + "  timing { TG: period 20 ms; }\n}\n")
    program, diagnostics = check(path)
    assert not [d for d in diagnostics if d.severity is Severity.ERROR], messages(diagnostics)
    (task,) = program.tasks
    assert task.module("TG").timing.period_us == 20_000  # type: ignore[union-attr]
    assert task.module("CO").timing.period_us == 10_000  # type: ignore[union-attr]


def test_set_overrides_come_last(project: Path) -> None:
    path = write(project, "t.rt", VALID + "  TF.lambda_max = 0.002;\n}\n")
    program, _ = check(path, "TF.lambda_max=0.004")
    param = program.tasks[0].module("TF").param("lambda_max")  # type: ignore[union-attr]
    assert param is not None and param.value == 0.004


def test_a_behavior_test_handles_an_event_port_by_its_identifier(project: Path) -> None:
    for body in ("u.hpp", "w.hpp"):  # user bodies are read by the checker
        (project / "specs" / body).write_text("int compute(orc::Micros) noexcept { return orc::kOk; }\n")
    path = write(project, "t.rt", VALID + (
        '  module U : user "u.hpp" { out done: event; }\n'
        '  observer W : user "w.hpp" { in q: jointvec; emits slow, fast; }\n'
        "  PR.q -> W.q : async/async;\n"
        "  behavior { await U_done; emit note || await slow }\n}\n"))
    _, diagnostics = check(path)
    assert [(d.severity, d.message) for d in diagnostics] == [
        (Severity.WARNING, "event 'fast' is emitted but handled nowhere")]


def test_signals_tested_walks_the_esterel_ast() -> None:
    stmt = parse_statement(SourceFile("<b>", (
        "present a then emit b end; await [c and not d]; abort halt when 2 e;"
        "signal f in present f then emit g end end; suspend pause when immediate h;"
        "every k do nothing end; loop pause each l; emit m")))
    assert signals_tested(stmt) == {"a", "c", "d", "e", "h", "k", "l"}  # not emitted b, g, m; f local


def test_errors_do_not_cascade(project: Path) -> None:
    path = write(project, "t.rt", VALID + (
        "  observer VEL : OBS_VEL { in qd: jointvec; emits too_fast; }\n"
        "  PR.qd -> VEL.qd : async/async; exception too_fast : T3; TF.singular = 3;\n}\n"))
    _, diagnostics = check(path)
    assert [d.message.split(":")[0].split(",")[0] for d in diagnostics if d.severity is Severity.ERROR] == [
        "unknown module class 'OBS_VEL'", "'TF.singular' must be true or false"]


def test_expected_tokens_are_the_ones_really_accepted() -> None:
    with pytest.raises(CompileError) as err:
        parse(SourceFile("x.rt", "robot R { joint a : revolute { range = [-1, 1] } }\n"))
    message = err.value.diagnostics[0].message
    assert "';'" in message and "')'" not in message and "']'" not in message


def test_end_of_file_points_after_the_last_token() -> None:
    with pytest.raises(CompileError) as err:
        parse(SourceFile("x.rt", "robot R {\n  joint a : revolute { range = [-1, 1]; }\n\n\n// end\n"))
    d = err.value.diagnostics[0]
    assert (d.span.line, d.span.col) == (2, 42) and "unexpected end of file" in d.message


def test_nesting_deeper_than_the_limit_is_a_diagnostic() -> None:
    ok = "const a = " + "[" * (MAX_DEPTH // 2 - 10) + "1" + "]" * (MAX_DEPTH // 2 - 10) + ";"
    parse(SourceFile("x.rt", ok))
    with pytest.raises(CompileError) as err:
        parse(SourceFile("x.rt", "const a = " + "[" * 5000 + "1" + "]" * 5000 + ";"))
    assert "nested too deeply" in err.value.diagnostics[0].message


def test_imports_stay_inside_the_project_root(project: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    outside = tmp_path_factory.mktemp("elsewhere")
    (outside / "x.robot").write_text("robot X { joint a : revolute { range = [-1, 1]; rotor_inertia = 0.01 kg*m^2; } }\n")
    rel = os.path.relpath(outside / "x.robot", project / "specs")
    (project / "specs" / "t.rt").write_text(f'use "{rel}";\n')
    path = "specs/t.rt"
    _, diagnostics = check(path)
    assert any("is outside the project root '.'" in m for m in messages(diagnostics))
    # named explicitly on the command line, a file outside the root is read
    _, diagnostics = check(str(outside / "x.robot"))
    assert diagnostics == []


def test_the_root_is_the_top_files_folder_when_run_from_elsewhere(project: Path) -> None:
    os.chdir(project / "specs" / "robots")
    _, diagnostics = check("../shoulder_2.rt")  # outside the current directory: root is specs/
    assert diagnostics == []


def test_a_spec_in_a_subfolder_finds_the_project_root_by_its_robots_or_marker(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 9, item 5: run from the spec's own folder, `use "../../robots/..."` resolves."""
    for marker in ("robots", ".orc-project"):
        proj = tmp_path / ("p_" + marker.strip("."))
        (proj / "lib").mkdir(parents=True)
        (proj / "lib" / "x.robot").write_text("robot X { joint a : revolute { range = [-1, 1]; rotor_inertia = 0.01 kg*m^2; } }\n")
        if marker == "robots":
            (proj / "robots").mkdir()
            (proj / "robots" / "x.robot").write_text("robot X { joint a : revolute { range = [-1, 1]; rotor_inertia = 0.01 kg*m^2; } }\n")
            used = "../../robots/x.robot"
        else:
            (proj / ".orc-project").write_text("")
            used = "../../lib/x.robot"
        (proj / "tasks" / "arm").mkdir(parents=True)
        (proj / "tasks" / "arm" / "t.rt").write_text(f'use "{used}";\n')
        monkeypatch.chdir(proj / "tasks" / "arm")
        _, diagnostics = check("t.rt")
        assert diagnostics == [], marker
    bare = tmp_path / "bare" / "sub"  # no marker up to the filesystem root: the root stays here
    bare.mkdir(parents=True)
    (tmp_path / "bare" / "x.robot").write_text("robot X { joint a : revolute { range = [-1, 1]; rotor_inertia = 0.01 kg*m^2; } }\n")
    (bare / "t.rt").write_text('use "../x.robot";\n')
    monkeypatch.chdir(bare)
    _, diagnostics = check("t.rt")
    assert any("is outside the project root" in m for m in messages(diagnostics))
