"""The public API: `orc.compile_file` returns every stage's value; `import orc` stays cheap."""
from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

import orc
from orc.cli.arguments import build_parser
from orc.cli.handlers import HANDLERS
from orc.esterel import printer

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True)
def in_repository() -> Iterator[None]:
    here = os.getcwd()
    os.chdir(ROOT)  # spec paths (banners) relative to the repository, as the goldens hold them
    yield
    os.chdir(here)


def test_every_public_name_resolves_and_is_listed() -> None:
    assert set(orc.__all__) == {"__version__", *orc._EXPORTS}
    for name in orc.__all__:
        assert getattr(orc, name) is not None, name
    with pytest.raises(AttributeError):
        orc.no_such_name  # noqa: B018


def test_import_orc_loads_no_compiler() -> None:
    code = "import sys, orc, orc.cli; print(sorted(m for m in ('lark', 'numpy', 'jinja2', 'orc.pipeline') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_compile_file_holds_every_stage_of_the_golden_task() -> None:
    c = orc.compile_file("specs/shoulder_2.rt")
    assert c.task.name == "Shoulder2" and c.task in c.program.tasks
    assert c.esterel == orc.generate_atr(c.task)
    assert printer.print_module(c.esterel).startswith("module Shoulder2")
    assert c.automaton.to_text() == orc.build_automaton(c.esterel).to_text()
    assert c.context.task_name == "Shoulder2" and c.context.steps  # the typed context
    assert c.files["task.cpp"] == (ROOT / "generated" / "shoulder_2" / "task.cpp").read_text()
    assert c.warnings == () and "specs/shoulder_2.rt" in c.sources


def test_overrides_and_warnings_come_through() -> None:
    c = orc.compile_file("specs/shoulder_2.rt", ["CO.perturbation=0.1", "SING.det_s=0"])
    assert [w.message for w in c.warnings] == [
        "'CO.perturbation' has no effect unless 'CO.model' is 'perturbed'"]
    plain = orc.compile_file("specs/shoulder_2.rt")
    assert c.context != plain.context and c.files != plain.files  # det_s=0 reached the code


def test_errors_carry_their_sources() -> None:
    with pytest.raises(orc.CompileError) as err:
        orc.compile_file("specs/shoulder_2.rt", ["SING.det_z=0"])
    assert "--set[1]" in err.value.sources
    assert "--set[1]:1:1: error:" in orc.render_diagnostics(err.value.diagnostics, err.value.sources)


def test_no_task_and_several_tasks_are_clear_errors() -> None:
    with pytest.raises(orc.TaskChoiceError, match="'specs/robots/aid_v5.robot' declares no robot task"):
        orc.compile_file("specs/robots/aid_v5.robot")
    with pytest.raises(orc.TaskChoiceError, match=r"declares 3 robot tasks \(.*\); choose one"):
        orc.compile_file("tests/specs/two_tasks.rt")  # two of its own, one of the file it uses
    # a file `use`-ing a file with tasks compiles the one task it declares (issue 9, item 5)
    assert orc.compile_file("specs/examples/tracking_guard.rt").task.name == "TrackingGuard"
    with pytest.raises(orc.TaskChoiceError, match="no robot task 'Nope' in"):
        orc.compile_file("specs/shoulder_2.rt", task="Nope")
    assert orc.compile_file("specs/examples/tracking_guard.rt", task="TrackingGuard").task.name == "TrackingGuard"


def test_every_command_has_a_handler() -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) == set(HANDLERS)  # type: ignore[arg-type]


def test_the_version_is_written_once_more_in_pyproject():
    import tomllib
    from pathlib import Path

    project = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())
    assert project["project"]["version"] == orc.__version__
