"""Robot library folders (orc.toml's `[project] robots`, `--robots DIR`): a `use` not found next
to its file is looked up in them, in order, inside the project root only (docs/language.md).

A temporary project: the example's SCARA move (`specs/move.rt`) with `use "scara_rrpr.robot";`
and the robot in `libs/arms/` (a second library `libs/spare/` declared after it). `orc test`
records and passes, and so does its pytest plugin (one build, cached); the rest are checks.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from orc.cli.arguments import main
from orc.lsp.analysis import analyse
from orc.pipeline import check_file

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE_SPEC = ROOT / "examples" / "golden_suite" / "specs" / "move.rt"
SCARA = ROOT / "specs" / "robots" / "scara_rrpr.robot"
TOML = """[project]
root = "."
robots = ["libs/arms", "libs/spare"]

[run.move]
spec = "specs/move.rt"
"""
# A robot named as the SCARA's file, with other joints: which of the two was read shows.
ONE_JOINT = "robot SCARA_RRPR { joint a : revolute { range = [-pi, pi]; mass = 1 kg; rotor_inertia = 0.1 kg*m^2; } }\n"


def orc(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out + out.err


def _project(d: Path) -> Path:
    (d / "libs" / "arms").mkdir(parents=True)
    (d / "libs" / "spare").mkdir()
    (d / "specs").mkdir()
    shutil.copy(SCARA, d / "libs" / "arms" / "scara_rrpr.robot")
    text = EXAMPLE_SPEC.read_text(encoding="utf-8")
    assert 'use "orc:robots/scara_rrpr.robot";' in text
    (d / "specs" / "move.rt").write_text(text.replace("orc:robots/scara_rrpr.robot", "scara_rrpr.robot"))
    (d / "orc.toml").write_text(TOML)
    return d


@pytest.fixture(scope="module")
def project(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _project(tmp_path_factory.mktemp("robots") / "p")


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    return _project(tmp_path / "p")


def test_orc_test_records_and_passes_with_the_robot_from_a_library(
        project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out = orc(capsys, "test", "--update", str(project))
    assert code == 0, out
    code, out = orc(capsys, "test", str(project))
    assert code == 0 and "PASS move" in out, out
    code_dir = project / "goldens" / "move" / "code"
    robot_header = (code_dir / "robot_scara_rrpr.hpp").read_text()
    assert "libs/arms/scara_rrpr.robot" in robot_header  # the library's file, named relatively
    assert not any(str(project) in p.read_text() for p in code_dir.rglob("*") if p.is_file())


def test_the_pytest_plugin_passes_the_same_run(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from importlib.metadata import entry_points

    assert orc(capsys, "test", "--update", str(project))[0] == 0  # whatever the test order
    registered = any(e.name == "orc" for e in entry_points(group="pytest11"))
    plugin = [] if registered else ["-p", "orc.project.pytest_plugin"]
    proc = subprocess.run([sys.executable, "-m", "pytest", *plugin, "-v", "-p", "no:cacheprovider"],
                          cwd=project, capture_output=True, text=True, timeout=600,
                          env=os.environ | {"PYTHONPATH": str(ROOT)})
    assert proc.returncode == 0 and "orc.toml::move PASSED" in proc.stdout, proc.stdout + proc.stderr


def test_orc_check_finds_it_from_the_root_and_from_the_spec_folder(
        project: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(project)
    assert orc(capsys, "check", "specs/move.rt") == (0, "")
    assert orc(capsys, "dump", "--stage", "ast", "specs/move.rt")[0] == 0
    monkeypatch.chdir(project / "specs")  # the orc.toml above marks the root
    assert orc(capsys, "check", "move.rt") == (0, "")
    monkeypatch.chdir(project / "specs")
    assert not analyse("move.rt", {}).diagnostics  # the language server reads orc.toml too


def test_without_the_library_the_use_is_an_error_naming_where_it_looked(
        project: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(project)
    code, err = orc(capsys, "check", "specs/move.rt", "--robots", "libs/spare")  # replaces orc.toml's
    assert code == 1
    assert ("specs/move.rt:3:1: error: cannot find 'scara_rrpr.robot': looked next to this file "
            "('specs/scara_rrpr.robot') and in the robot libraries ('libs/spare/scara_rrpr.robot')") in err


def test_a_name_in_two_libraries_is_read_from_the_first_with_a_warning(
        copy: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(copy)
    (copy / "libs" / "spare" / "scara_rrpr.robot").write_text(ONE_JOINT)
    (copy / "specs" / "only.rt").write_text('use "scara_rrpr.robot";\n')
    for order, joints in ((("libs/arms", "libs/spare"), 4), (("libs/spare", "libs/arms"), 1)):
        program, sources, diagnostics = check_file("specs/only.rt", (), None, robots=order)
        assert [(d.severity.value, d.message) for d in diagnostics] == [(
            "warning", f"'scara_rrpr.robot' is in 2 robot libraries: '{order[0]}/scara_rrpr.robot' "
                       f"is read, not '{order[1]}/scara_rrpr.robot' (the first folder declared wins)")]
        assert len(program.robots[0].joints) == joints and f"{order[1]}/scara_rrpr.robot" not in sources


def test_a_file_next_to_the_spec_wins_and_dotdot_names_are_not_searched(
        copy: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(copy)
    shutil.copy(SCARA, copy / "specs" / "scara_rrpr.robot")
    (copy / "libs" / "arms" / "scara_rrpr.robot").write_text(ONE_JOINT)
    program, sources, diagnostics = check_file("specs/move.rt", (), None, robots=("libs/arms",))
    assert not diagnostics and "specs/scara_rrpr.robot" in sources and "libs/arms/scara_rrpr.robot" not in sources
    spec = copy / "specs" / "move.rt"
    spec.write_text(spec.read_text().replace('"scara_rrpr.robot"', '"../scara_rrpr.robot"'))
    _, _, diagnostics = check_file("specs/move.rt", (), None, robots=("libs/arms",))
    assert [d.message for d in diagnostics] == ["cannot read 'scara_rrpr.robot': no such file"]


def test_a_library_outside_the_root_is_rejected(copy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    shutil.copy(SCARA, outside / "scara_rrpr.robot")
    monkeypatch.chdir(copy)
    code, err = orc(capsys, "check", "specs/move.rt", "--robots", "../elsewhere")
    assert (code, err) == (1, "orc: error: --robots '../elsewhere' is outside the project root '.' "
                              "(a `use` could not read it)\n")
    (copy / "orc.toml").write_text(TOML.replace('"libs/spare"', '"../elsewhere"'))
    code, err = orc(capsys, "check", "specs/move.rt")
    assert code == 1 and err.startswith("orc.toml:3:")
    assert "robot library '../elsewhere' is outside the project root" in err
    # the loader itself never searches it (an API caller that skipped the checks above)
    _, sources, diagnostics = check_file("specs/move.rt", (), ".", robots=("../elsewhere",))
    assert not any("elsewhere" in s for s in sources)
    assert [d.message for d in diagnostics] == [
        "robot library '../elsewhere' is outside the project root '.' (not searched)"]
    assert os.path.isfile(outside / "scara_rrpr.robot")


def test_orc_init_declares_the_library_and_finds_the_spec_that_uses_it(
        copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import tomllib

    (copy / "orc.toml").unlink()
    assert orc(capsys, "init", str(copy))[0] == 0
    data = tomllib.loads((copy / "orc.toml").read_text())
    assert data["project"]["robots"] == ["libs/arms"]
    assert data["run"] == {"move": {"spec": "specs/move.rt", "task": "Move"}}
