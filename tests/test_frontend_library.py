"""`use "orc:robots/..."`: orc's robot library from any folder, and never a way out of it."""
from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from orc import resources
from orc.diagnostics import Severity
from orc.pipeline import check_file
from orc.syntax.loader import LibraryError, library_file

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def elsewhere(tmp_path: Path) -> Iterator[Path]:
    """An empty folder outside the repository as the current directory."""
    here = os.getcwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(here)


@pytest.fixture
def library(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A robot library of our own in place of orc's (files added by the test)."""
    lib = tmp_path / "lib"
    lib.mkdir()
    monkeypatch.setitem(resources.LIBRARIES, "robots", lib)
    return lib


def errors(path: str) -> list[str]:
    return [d.message for d in check_file(path)[2] if d.severity is Severity.ERROR]


def test_the_library_is_found_from_a_folder_outside_the_repository(elsewhere: Path) -> None:
    (elsewhere / "t.rt").write_text('use "orc:robots/puma560.robot";\n')
    program, sources, diagnostics = check_file("t.rt")
    assert not diagnostics
    (robot,) = program.robots
    assert robot.name == "PUMA560"
    # named as written, not by where orc happens to be installed (banners stay reproducible)
    assert robot.source_path == "orc:robots/puma560.robot"
    assert set(sources) == {"t.rt", "orc:robots/puma560.robot"}


def test_a_library_file_and_its_relative_path_are_one_file(elsewhere: Path) -> None:
    # with the library inside the project root, both ways name one file: declared once, not twice
    relative = os.path.relpath(resources.ROBOTS / "aid_v5.robot", elsewhere)
    (elsewhere / "t.rt").write_text(f'use "{relative}";\nuse "orc:robots/aid_v5.robot";\n')
    diagnostics = check_file("t.rt", root="/")[2]
    assert [d.message for d in diagnostics] == ["duplicate import of 'orc:robots/aid_v5.robot'"]


def test_library_names_are_normalised_and_stay_inside() -> None:
    name, real = library_file("orc:robots/./sub/../aid_v5.robot")
    assert name == "orc:robots/aid_v5.robot"
    assert real == os.path.realpath(resources.ROBOTS / "aid_v5.robot")
    for escape in ("orc:robots/../grammar/orc.lark", "orc:robots/..", "orc:robots//etc/passwd"):
        with pytest.raises(LibraryError, match="leaves orc's library 'orc:robots/'"):
            library_file(escape)
    with pytest.raises(LibraryError, match="is not in orc's library"):
        library_file("orc:templates/task/task.cpp.j2")


def test_relative_uses_inside_the_library_stay_in_it(elsewhere: Path, library: Path) -> None:
    (library / "arm.robot").write_text('use "parts.robot";\n')
    (library / "parts.robot").write_text("")
    (library / "bad.robot").write_text('use "../secret.robot";\n')
    (library / ".." / "secret.robot").write_text("")
    (elsewhere / "ok.rt").write_text('use "orc:robots/arm.robot";\n')
    (elsewhere / "bad.rt").write_text('use "orc:robots/bad.robot";\n')
    assert errors("ok.rt") == []
    assert errors("bad.rt") == ["'orc:robots/../secret.robot' leaves orc's library 'orc:robots/'"]


def test_a_symlink_out_of_the_library_is_refused(elsewhere: Path, library: Path) -> None:
    (elsewhere / "outside.robot").write_text("")
    (library / "link.robot").symlink_to(elsewhere / "outside.robot")
    (elsewhere / "t.rt").write_text('use "orc:robots/link.robot";\n')
    assert errors("t.rt") == ["'orc:robots/link.robot' leaves orc's library 'orc:robots/'"]


def test_the_project_root_does_not_apply_to_the_library(elsewhere: Path) -> None:
    # the root is the current directory (the tmp folder): a relative way to the same file is refused
    relative = os.path.relpath(resources.ROBOTS / "aid_v5.robot", elsewhere)
    (elsewhere / "t.rt").write_text(f'use "{relative}";\n')
    assert errors("t.rt") == [f"'{relative}' is outside the project root '.'"]
    (elsewhere / "t.rt").write_text('use "orc:robots/aid_v5.robot";\n')
    assert errors("t.rt") == []
