"""The front end's result cache (orc/result_cache/): a hit prints and writes exactly what a miss does,
every input invalidates an entry, a damaged entry is rebuilt, and ORC_FRONT_CACHE=0 is off.

Hits and misses are told apart by counting calls of the full path (the compiler), never by time.
"""
from __future__ import annotations

import importlib.util
import json
import os
import shutil
from pathlib import Path
from typing import Any

import pytest
from front_projects import shoulder_project

from orc import memo_store, resources
from orc.cli import arguments as cli
from orc.cli import check as front_check
from orc.result_cache import key as front_key
from orc.result_cache import record
from orc.result_cache import run_plan as front_plan

ROOT = Path(__file__).resolve().parent.parent
SPEC = "specs/shoulder_2.rt"


@pytest.fixture()
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    return shoulder_project(tmp_path, monkeypatch)


class Spy:
    """Counts the calls of a module's full path (the compiler) and passes them on."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, module: Any) -> None:
        self.calls = 0
        real = module._full

        def counted(*args: Any) -> Any:
            self.calls += 1
            return real(*args)

        monkeypatch.setattr(module, "_full", counted)


def orc(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = cli.main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


# ---------------------------------------------------------------- orc check
def test_check_hit_prints_what_the_miss_printed(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    spy = Spy(monkeypatch, front_check)
    first = orc(["check", SPEC, "--schedule"], capsys)
    second = orc(["check", SPEC, "--schedule"], capsys)
    assert spy.calls == 1
    assert first == second and first[0] == 0 and "Shoulder2" in first[1]


def test_diagnostics_goldens_are_replayed_byte_for_byte(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every wrong spec of tests/diagnostics: the miss and the hit both print its golden."""
    spec = importlib.util.spec_from_file_location("golden_diagnostics", ROOT / "scripts" / "golden_diagnostics.py")
    golden = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(golden)  # type: ignore[union-attr]
    monkeypatch.delenv("ORC_FRONT_CACHE", raising=False)
    monkeypatch.setattr(memo_store, "folder", lambda: tmp_path / "cache" / "front")
    checked = kept = 0
    for case in golden.cases():
        if golden.command_of(case)[0] != "check":
            continue
        expected = golden.golden_path(case).read_text(encoding="utf-8")
        miss, hit = golden.run_case(case), golden.run_case(case)
        assert miss[0] == expected and hit == miss, case.name
        checked += 1
        kept += miss[1] == 0  # warnings only: kept, the second run was a hit
    assert checked >= 30 and kept >= 3
    assert len(list((tmp_path / "cache" / "front").glob("*.json"))) == kept


def test_a_failure_is_checked_again_every_time(project: Path, monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """Errors are not kept (one may come from a bound that is not an input: the automaton's time)."""
    spy = Spy(monkeypatch, front_check)
    (project / "specs/bad.rt").write_text((project / SPEC).read_text().replace("SING.det_s = 0.025;",
                                                                               "SING.det_s = -1;"))
    first, second = orc(["check", "specs/bad.rt"], capsys), orc(["check", "specs/bad.rt"], capsys)
    assert first == second and first[0] == 1 and "specs/bad.rt:" in first[2]
    assert spy.calls == 2 and not _entries(tmp_path)


# ---------------------------------------------------------------- what invalidates an entry
def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))


@pytest.mark.parametrize("edit", [
    ("specs/shoulder_2.rt", "SING.det_s = 0.025;", "SING.det_s = -0.025;"),  # the spec itself
    ("specs/common/se3_tracking.rt", "robot_task", "robot_task_typo"),  # a `use`d file
    ("specs/robots/aid_v5.robot", "robot ", "robot_typo "),  # the robot file
], ids=["spec", "used-file", "robot-file"])
def test_a_changed_file_read_is_checked_again(project: Path, monkeypatch: pytest.MonkeyPatch,
                                              capsys: pytest.CaptureFixture[str], edit: tuple[str, str, str]) -> None:
    spy = Spy(monkeypatch, front_check)
    assert orc(["check", SPEC], capsys)[0] == 0
    _edit(project / edit[0], edit[1], edit[2])
    code, _, err = orc(["check", SPEC], capsys)
    assert spy.calls == 2 and code == 1 and "error:" in err


def test_a_file_appearing_in_an_earlier_robot_library_is_seen(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    """`--robots A --robots B`: the robot found in B; once A holds it too, the entry is stale."""
    spy = Spy(monkeypatch, front_check)
    for lib in ("libA", "libB"):
        (project / lib).mkdir()
    shutil.copy(project / "specs/robots/aid_v5.robot", project / "libB/arm.robot")
    _edit(project / "specs/common/se3_tracking.rt", '"../robots/aid_v5.robot"', '"arm.robot"')
    argv = ["check", SPEC, "--robots", "libA", "--robots", "libB"]
    assert orc(argv, capsys) == (0, "", "")
    assert orc(argv, capsys) == (0, "", "") and spy.calls == 1
    shutil.copy(project / "specs/robots/aid_v5.robot", project / "libA/arm.robot")
    code, _, err = orc(argv, capsys)
    assert spy.calls == 2 and code == 0 and "robot libraries" in err


def test_a_changed_orc_toml_is_read_again(project: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    spy = Spy(monkeypatch, front_check)
    (project / "orc.toml").write_text("[project]\n")
    assert orc(["check", SPEC], capsys)[0] == 0
    (project / "orc.toml").write_text("[project]\nrobots = 3\n")
    code, _, err = orc(["check", SPEC], capsys)
    assert spy.calls == 2 and code == 1 and "orc.toml" in err


@pytest.mark.parametrize("change", ["options", "cwd", "environment", "version"])
def test_the_key_changes_with_every_other_input(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                change: str) -> None:
    options = {"set": ["SING.det_s=0.01"], "horizon": None}
    before = front_key.front_key("run", options, [SPEC])
    if change == "options":
        options = {"set": ["SING.det_s=0.012"], "horizon": None}
        assert front_key.front_key("run", {"set": ["SING.det_s=0.01"], "horizon": "3 h"}, [SPEC]) != before
    elif change == "cwd":
        (project / "specs/specs").mkdir()
        shutil.copy(project / SPEC, project / "specs" / SPEC)
        monkeypatch.chdir(project / "specs")
    elif change == "environment":
        monkeypatch.setenv("ORC_MAX_STATES", "10")
    else:
        monkeypatch.setattr(front_key, "__version__", "9.9.9")
    assert front_key.front_key("run", options, [SPEC]) != before


@pytest.mark.parametrize("folder", ["package", "grammar", "templates"])
def test_orc_own_files_are_in_the_key(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, folder: str) -> None:
    """orc's sources, grammar and templates: an edit (even of the same size) changes the key."""
    assert str(resources.GRAMMAR) in front_key.orc_folders() and str(resources.TEMPLATES) in front_key.orc_folders()
    monkeypatch.setattr(memo_store, "folder", lambda: tmp_path / "cache" / "front")
    monkeypatch.setattr(front_key, "_memo_folder", lambda: tmp_path / "memo")
    copies = {name: tmp_path / name for name in ("package", "grammar", "templates")}
    for copy in copies.values():
        (copy / "sub").mkdir(parents=True)
        (copy / "sub" / "file.txt").write_text("abc\n")
    monkeypatch.setattr(front_key, "orc_folders", lambda: tuple(str(c) for c in copies.values()))
    before = front_key.front_key("check", {}, [])
    assert front_key.front_key("check", {}, []) == before  # the memo gives the same digest
    target = copies[folder] / "sub" / "file.txt"
    stat = target.stat()
    target.write_text("abd\n")
    os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1000))
    assert front_key.front_key("check", {}, []) != before


def test_stdin_and_the_switch_bypass_the_cache(project: Path, monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    monkeypatch.setenv("ORC_FRONT_CACHE", "0")
    spy = Spy(monkeypatch, front_check)
    assert orc(["check", SPEC], capsys)[0] == 0 and orc(["check", SPEC], capsys)[0] == 0
    assert spy.calls == 2 and not (tmp_path / "cache" / "front").exists()


# ---------------------------------------------------------------- damaged entries
def _entries(tmp_path: Path) -> list[Path]:
    return sorted((tmp_path / "cache" / "front").glob("*.json"))


@pytest.mark.parametrize("damage", ["truncated", "not-json", "checksum", "other-key", "reads"])
def test_a_damaged_entry_is_ignored_and_rewritten(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                                  damage: str) -> None:
    spy = Spy(monkeypatch, front_check)
    argv = ["check", SPEC, "--schedule"]
    first = orc(argv, capsys)
    assert first[0] == 0 and first[1]
    (entry,) = _entries(tmp_path)
    text = entry.read_text()
    data = json.loads(text)
    if damage == "truncated":
        entry.write_text(text[: len(text) // 2])
    elif damage == "not-json":
        entry.write_text("\x80 not json")
    elif damage == "checksum":
        data["payload"]["output"] = [["stdout", "forged\n"]]
        entry.write_text(json.dumps(data))
    elif damage == "other-key":
        data["key"] = "0" * 64
        entry.write_text(json.dumps(data))
    else:  # a well-formed entry whose reads are garbage: checksum recomputed by a forger
        data["payload"]["reads"] = {"files": 3}
        data["sha256"] = memo_store._checksum(data["payload"])
        entry.write_text(json.dumps(data))
    assert orc(argv, capsys) == first and spy.calls == 2
    assert memo_store.read(entry.stem) is not None  # rewritten, sound
    assert orc(argv, capsys) == first and spy.calls == 2


def test_recorded_reads_see_a_missing_file_appear(tmp_path: Path) -> None:
    probe = tmp_path / "later.robot"
    with record.recording(()) as reads:
        assert not probe.is_file()
        assert os.path.isdir(tmp_path)
        (tmp_path / "x").write_text("1")
        assert (tmp_path / "x").read_text() == "1"
    data = reads.to_json()
    assert record.still_holds(data)
    assert str(tmp_path / "x") in dict(data["files"])
    probe.write_text("robot")
    assert not record.still_holds(data)


# ---------------------------------------------------------------- orc run
def _outputs(out: Path) -> dict[str, Any]:
    summary = json.loads((out / "summary.json").read_text())
    summary.pop("sim_wall_s")  # the loop's wall time: the one value that differs run to run
    return {"trace": (out / "trace.csv").read_bytes(), "params": (out / "params.txt").read_bytes(),
            "described": (out / "trace.json").read_bytes(), "summary": summary}


def test_run_hit_writes_what_the_miss_wrote(project: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spy = Spy(monkeypatch, front_plan)
    base = ["run", SPEC, "--set", "SING.det_s=0.012"]
    miss = orc(base + ["-o", str(tmp_path / "a")], capsys)
    hit = orc(base + ["-o", str(tmp_path / "b")], capsys)
    assert spy.calls == 1 and miss[0] == hit[0] == 0
    assert _outputs(tmp_path / "a") == _outputs(tmp_path / "b")
    assert b"SING.det_s 1 0.012" in (tmp_path / "b" / "params.txt").read_bytes()
    monkeypatch.setenv("ORC_FRONT_CACHE", "0")
    shutil.rmtree(tmp_path / "cache" / "front")
    assert orc(base + ["-o", str(tmp_path / "c")], capsys)[0] == 0 and spy.calls == 2
    assert _outputs(tmp_path / "c") == _outputs(tmp_path / "a")
    assert not (tmp_path / "cache" / "front").exists()  # off: nothing written


def test_run_with_another_value_is_checked_by_the_checker(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spy = Spy(monkeypatch, front_plan)
    assert orc(["run", SPEC, "--set", "SING.det_s=0.02", "-o", str(tmp_path / "a"), "--quiet"], capsys)[0] == 0
    code, _, err = orc(["run", SPEC, "--set", "SING.det_s=-0.02", "-o", str(tmp_path / "a"), "--quiet"], capsys)
    again = orc(["run", SPEC, "--set", "SING.det_s=-0.02", "-o", str(tmp_path / "a"), "--quiet"], capsys)
    assert spy.calls == 3 and code == 1 and "--set[1]:1:" in err and again == (code, "", err)
    assert b"SING.det_s 1 0.02" in (tmp_path / "a" / "params.txt").read_bytes()  # kept


def test_a_lost_code_store_sends_the_run_down_the_full_path(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                            capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spy = Spy(monkeypatch, front_plan)
    argv = ["run", SPEC, "-o", str(tmp_path / "a"), "--quiet"]
    assert orc(argv, capsys)[0] == 0
    (code,) = (tmp_path / "cache" / "front" / "code").glob("*.json")
    code.write_text(code.read_text().replace("orc", "cro", 1))
    assert orc(argv, capsys)[0] == 0 and spy.calls == 2
    assert orc(argv, capsys)[0] == 0 and spy.calls == 2


def test_the_build_names_the_parameter_file_as_the_generator_does() -> None:
    """orc/sim/build.py spells the name out (importing the generator would load the IR)."""
    from orc.classes.runtime_params import PARAMS_FILE
    from orc.sim import build

    assert build.PARAMS_FILE == PARAMS_FILE


def test_a_cached_run_imports_no_compiler(project: Path) -> None:
    """The modules a cache hit of `orc run` loads: no parser, checker, generator, jinja2, numpy."""
    import subprocess
    import sys

    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # the shared build cache; the project's folder
    env.pop("ORC_FRONT_CACHE", None)  # (in the key) keeps this test's front entries its own
    argv = [sys.executable, "-c", "import sys; from orc import cli; cli.main(sys.argv[1:]); "
            "print(' '.join(sorted(sys.modules)))", "run", SPEC, "-o", str(project / "out"), "--quiet"]
    first = subprocess.run(argv, cwd=project, env=env, capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    second = subprocess.run(argv, cwd=project, env=env, capture_output=True, text=True, timeout=600)
    loaded = set(second.stdout.split())
    assert "orc.result_cache.run_plan" in loaded and "orc.sim.build" in loaded
    for heavy in ("numpy", "lark", "jinja2", "orc.check.program", "orc.syntax.parser", "orc.codegen.context", "orc.ir"):
        assert heavy not in loaded, heavy
    assert "lark" in set(first.stdout.split())  # the miss did compile



def test_the_store_keeps_a_bounded_number_of_entries(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(memo_store, "folder", lambda: tmp_path / "front")
    monkeypatch.setattr(memo_store, "MAX_ENTRIES", 4)
    for i in range(5):
        memo_store.write(f"{i:064x}", {"n": i})
        os.utime(tmp_path / "front" / f"{i:064x}.json", ns=(i * 10**9, i * 10**9))
    memo_store.write("f" * 64, {"n": 5})
    kept = sorted(p.stem for p in (tmp_path / "front").glob("*.json"))
    assert len(kept) <= 4 and "f" * 64 in kept and f"{0:064x}" not in kept
    assert memo_store.read("f" * 64) == {"n": 5}


def test_the_horizon_is_part_of_the_key(project: Path, monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """A run allowed by one `--horizon` and refused by another: the second is checked, not replayed."""
    spy = Spy(monkeypatch, front_plan)
    argv = ["run", SPEC, "-o", str(tmp_path / "a"), "--quiet", "--horizon"]
    assert orc(argv + ["1 h"], capsys)[0] == 0
    code, _, err = orc(argv + ["1 s"], capsys)
    assert spy.calls == 2 and code == 1 and "horizon" in err
