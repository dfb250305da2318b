"""The precompiled part of a build (orc/sim/precompiled.py): one entry per toolchain, shared by
every task, verified like a binary, and the task's folder without the runtime headers. The
mechanics run on a library of one small header (a real entry costs about 20 s of CPU to build);
the paper's tasks on the real one, in the session's cache."""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from sim_runs import ROOT, files

from orc.codegen.render import content_hash
from orc.sim import build_cache, precompiled
from orc.sim.build import build
from orc.sim.toolchain import toolchain

MAKEFILE = (ROOT / "generated" / "shoulder_2" / "Makefile").read_text()


LIBRARY = {"orc/tiny.hpp": "#pragma once\ninline int tiny_exit() { return 0; }\n"}


ROBOT = """#pragma once
struct robot_Tiny { static int offset() noexcept; };
#if !defined(ORC_ROBOT_EXTERN) || defined(ORC_ROBOT_OBJECT)
#ifdef ORC_ROBOT_OBJECT
#define ORC_ROBOT_FN
#else
#define ORC_ROBOT_FN inline
#endif
ORC_ROBOT_FN int robot_Tiny::offset() noexcept { return 0; }
#endif
"""  # the generated robot headers' scheme (templates/robot/robot.hpp.j2), in small


def tiny(code: int) -> dict[str, str]:
    """A task of four files: the generated Makefile, the library's header, a robot and main."""
    return {"Makefile": MAKEFILE, **LIBRARY, "robot_tiny.hpp": ROBOT,
            "task.cpp": '#include "orc/tiny.hpp"\n#include "robot_tiny.hpp"\n'
                        f'int main() {{ return tiny_exit() + robot_Tiny::offset() + {code}; }}\n'}


@pytest.fixture()
def small_library(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(precompiled, "library_runtime", lambda: LIBRARY)
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path))


def _pre_entries(root: Path) -> list[Path]:
    return sorted(p.parent for p in root.glob("*/orc_pre.o"))


def test_split_keeps_the_task_own_files_apart() -> None:
    f = files("shoulder_2")
    parts = precompiled.split(f)
    assert parts is not None
    shared, own = parts
    assert "orc/se3.hpp" in shared and "orc/run.hpp" in shared and "robot_aid_v5.hpp" not in shared
    assert "task.cpp" in own and "mt_DIF.hpp" in own and "robot_aid_v5.hpp" in own
    assert not any(n.startswith("orc/") for n in own)
    assert all(shared[n] == f[n] for n in f if n.startswith("orc/"))
    umbrella = shared["orc_pre.hpp"]
    assert '#include "orc/se3.hpp"' in umbrella and '#include "orc/plant.hpp"' in umbrella
    assert "alloc_count" not in umbrella  # it replaces operator new: only with ORC_COUNT_ALLOC
    joint = files("shoulder_2")
    joint["orc/se3.hpp"] += "// changed\n"
    assert precompiled.split(joint) is None  # not the library's: one translation unit


@pytest.mark.usefixtures("small_library")
def test_two_tasks_share_one_entry_and_a_damaged_one_is_rebuilt(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    tc = toolchain()
    first, _ = build(tiny(0), tc)
    second, _ = build(tiny(1), tc)
    (entry,) = _pre_entries(tmp_path)
    assert [subprocess.run([str(b)]).returncode for b in (first, second)] == [0, 1]
    assert not (first.parent / "orc").exists()  # headers read from the entry: one copy each
    (robot,) = sorted(p.parent for p in tmp_path.glob("*/robot.o"))  # one robot, one object
    assert build_cache.problem(robot, robot.name, ("robot.o",)) is None
    src = precompiled.sources(LIBRARY)
    assert entry.name == content_hash(src, tc.describe() + precompiled.LAYOUT)
    assert build_cache.problem(entry, entry.name, precompiled.ARTIFACTS) is None
    (entry / "orc_pre.o").write_bytes(b"")
    capsys.readouterr()
    third, cached = build(tiny(2), tc)
    assert not cached and "refused" in capsys.readouterr().err
    assert build_cache.problem(entry, entry.name, precompiled.ARTIFACTS) is None
    assert subprocess.run([str(third)]).returncode == 2


@pytest.mark.usefixtures("small_library")
def test_off_builds_one_translation_unit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ORC_PRECOMPILED", "0")
    binary, _ = build(tiny(3), toolchain())
    assert not _pre_entries(tmp_path) and (binary.parent / "orc" / "tiny.hpp").is_file()
    assert subprocess.run([str(binary)]).returncode == 3


def test_a_task_of_the_paper_uses_the_shared_entry() -> None:
    f = files("shoulder_1")
    binary, _ = build(f)
    tc = toolchain()
    src = precompiled.library_runtime()
    entry = build_cache.cache_root() / content_hash(precompiled.sources(src), tc.describe() + precompiled.LAYOUT)
    assert build_cache.problem(entry, entry.name, precompiled.ARTIFACTS) is None
    assert (binary.parent / "robot_aid_v5.hpp").is_file() and not (binary.parent / "orc").exists()
    header = "robot_aid_v5.hpp"
    robot_src = {header: f[header], "robot.cpp": precompiled.ROBOT_OBJECT.format(header=header)}
    robot = build_cache.cache_root() / content_hash(robot_src, tc.describe() + precompiled.ROBOT_LAYOUT + entry.name)
    assert build_cache.problem(robot, robot.name, ("robot.o",)) is None
