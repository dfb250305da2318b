"""The command line of the front end: shipped specs, canonical dumps, `--set`, exit codes."""
from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from orc import __version__
from orc.cli.arguments import main

ROOT = Path(__file__).resolve().parent.parent
SPECS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs").glob("*.rt"))


@pytest.fixture(autouse=True)
def at_root() -> Iterator[None]:
    here = os.getcwd()
    os.chdir(ROOT)
    yield
    os.chdir(here)


def orc(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:  # argparse: --help, --version, usage errors
            code = int(exc.code or 0)
    return code, out.getvalue(), err.getvalue()


def orc_process(*argv: str, seed: str = "0") -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    return subprocess.run([sys.executable, "-m", "orc", *argv], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120, check=False)


def test_the_paper_has_seven_specs() -> None:
    assert len(SPECS) == 7


def test_every_shipped_spec_checks_clean() -> None:
    proc = orc_process("check", *SPECS)
    assert proc.returncode == 0, proc.stderr
    assert "error" not in proc.stderr


@pytest.mark.parametrize("spec", SPECS)
def test_ir_dump_is_identical_across_runs(spec: str) -> None:
    first, second = orc_process("dump", "--stage", "ir", spec, seed="1"), orc_process(
        "dump", "--stage", "ir", spec, seed="2")
    assert first.returncode == second.returncode == 0, first.stderr + second.stderr
    assert first.stdout == second.stdout
    assert first.stdout.startswith("Program\n") and "RobotTask" in first.stdout
    assert "/work/" not in first.stdout and str(ROOT) not in first.stdout  # no absolute paths


@pytest.mark.parametrize("spec", SPECS)
def test_ast_dump_lists_every_file_of_the_spec(spec: str) -> None:
    code, out, err = orc("dump", "--stage", "ast", spec)
    assert code == 0, err
    assert f"path: '{spec}'" in out
    assert "path: 'specs/robots/aid_v5.robot'" in out and "RobotDecl" in out and "TaskDecl" in out
    assert "@" in out  # spans are part of the AST dump


def _param_lines(dump: str, module: str, param: str) -> list[str]:
    """The lines of `param` of `module` in an IR dump."""
    lines = dump.splitlines()
    start = lines.index(next(line for line in lines if line.strip() == f"name: '{module}'"))
    at = next(i for i in range(start, len(lines)) if lines[i].strip() == f"name: '{param}'")
    return lines[at:at + 4]


def test_set_changes_one_parameter_and_nothing_else() -> None:
    code, plain, _ = orc("dump", "--stage", "ir", "specs/wrist_2.rt")
    code_set, changed, err = orc("dump", "--stage", "ir", "specs/wrist_2.rt", "--set", "SING.det_s=0")
    assert code == code_set == 0, err
    assert "value: 0.018" in _param_lines(plain, "SING", "det_s")[2]
    assert _param_lines(changed, "SING", "det_s")[2].strip() == "value: 0.0"
    differing = [(a, b) for a, b in zip(plain.splitlines(), changed.splitlines(), strict=True) if a != b]
    assert len(differing) == 1


def test_set_accepts_units_and_the_last_one_wins() -> None:
    code, out, err = orc("dump", "--stage", "ir", "specs/wrist_2.rt", "--set", "TF.T_lambda=900 ms",
                         "--set", "TF.T_lambda=0.8 s", "--set", "TG.durations=[1.5s, 1.5s]")
    assert code == 0, err
    assert _param_lines(out, "TF", "T_lambda")[2].strip() == "value: 0.8"
    assert _param_lines(out, "TG", "durations")[2].strip() == "value: [1.5, 1.5]"


@pytest.mark.parametrize("value", ["SING.det_s=0 m", "SING.nope=1", "NOPE.det_s=1", "det_s=1",
                                   "SING.det_s=", "SING.det_s=[1,", "TF.singular=3"])
def test_bad_set_is_a_diagnostic_and_exit_1(value: str) -> None:
    code, out, err = orc("dump", "--stage", "ir", "specs/wrist_2.rt", "--set", value)
    assert code == 1 and out == ""
    assert err.startswith("--set[1]:1:") and ": error: " in err and "Traceback" not in err


def test_check_takes_set_and_horizon_as_run_does(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`orc check --set/--horizon`: a value checked before a run or a study, with the run's
    diagnostics; the front-end cache tells the settings apart (a good value after a bad one)."""
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path / "cache"))
    for _ in range(2):  # the second round answered from the cache
        code, out, err = orc("check", "specs/wrist_2.rt", "--set", "SING.det_s=-1")
        assert code == 1 and err.startswith("--set[1]:1:12: error: 'SING.det_s' must not be negative"), err
        assert orc("check", "specs/wrist_2.rt", "--set", "SING.det_s=0.02")[0] == 0
        code, _, err = orc("check", "specs/wrist_2.rt", "--horizon", "1 s")
        assert code == 1 and "would end after the horizon of 1 s" in err, err
        assert orc("check", "specs/wrist_2.rt", "--horizon", "1 h")[0] == 0
    code, _, err = orc("check", "specs/wrist_2.rt", "--horizon", "soon")
    assert code == 1 and err.startswith("orc: error: --horizon: 'soon' is not a duration"), err


def test_a_derived_task_overrides_its_template() -> None:
    code, out, err = orc("dump", "--stage", "ir", "specs/shoulder_2.rt")
    assert code == 0, err
    assert _param_lines(out, "TF", "T_lambda")[2].strip() == "value: 0.6"  # 600 ms in the spec
    assert _param_lines(out, "TF", "v_max")[2].strip() == "value: 0.0015"  # from the template
    assert _param_lines(out, "CO", "k")[2].strip() == "value: 15.0"  # from the template


def test_exit_codes() -> None:
    assert orc("check", *SPECS)[0] == 0
    assert orc("check", "specs/no_such.rt")[0] == 1
    assert orc("check", "tests/diagnostics/syntax_missing_semicolon.rt")[0] == 1
    assert orc("check", "tests/diagnostics/events_unhandled_warning.rt")[0] == 0
    assert orc()[0] == 2
    assert orc("check")[0] == 2
    assert orc("dump", "--stage", "nonsense", SPECS[0])[0] == 2
    assert orc("frobnicate")[0] == 2


def test_a_missing_file_is_reported_where_it_was_named() -> None:
    code, _, err = orc("check", "specs/no_such.rt")
    assert code == 1
    assert err.startswith("specs/no_such.rt:1:1: error: cannot read 'specs/no_such.rt': no such file")


def test_check_continues_with_the_next_file() -> None:
    code, _, err = orc("check", "tests/diagnostics/names_duplicate_port.rt",
                       "tests/diagnostics/names_duplicate_module.rt")
    assert code == 1
    assert "duplicate port" in err and "duplicate module" in err


def test_version_and_help() -> None:
    proc = orc_process("--version")
    lines = proc.stdout.splitlines()  # issue 9, item 6: the compiler and Eigen a build uses
    assert proc.returncode == 0 and lines[0] == f"orc {__version__}"
    assert lines[1].startswith("C++ compiler: ") and lines[2].startswith("Eigen: 3.")
    proc = orc_process("--help")
    assert proc.returncode == 0
    for command in ("check", "dump"):
        assert command in proc.stdout
    code, out, _ = orc("dump", "--help")
    assert code == 0 and "--stage" in out and "--set" in out


def test_set_on_a_file_without_robot_tasks_is_an_error() -> None:
    code, _, err = orc("dump", "--stage", "ir", "specs/common/se3_tracking.rt", "--set", "SING.det_s=0")
    assert code == 1
    assert "'--set' applies to the robot tasks of 'specs/common/se3_tracking.rt', and it declares none" in err


def test_every_option_has_a_help_line_and_every_command_an_example() -> None:
    """Issue 9, item 6: `--help` of every command documents each option and ends with an example."""
    import argparse

    from orc.cli.arguments import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        for action in parser._actions:
            if not isinstance(action, argparse._HelpAction):
                assert action.help, (name, action.dest)
                if action.option_strings and not action.required and action.nargs != 0:
                    assert "default" in action.help or action.choices, (name, action.dest)
        text = parser.format_help().rstrip()
        assert text.rsplit("\n", 2)[-2:][0] == "example:" and f"orc {name}" in text.rsplit("\n", 1)[-1], name


def test_a_dash_reads_the_spec_from_stdin() -> None:
    text = (ROOT / "specs" / "shoulder_2.rt").read_text().replace('use "common/', 'use "specs/common/')
    proc = subprocess.run([sys.executable, "-m", "orc", "dump", "--stage", "ir", "-"], cwd=ROOT, input=text,
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "Shoulder2" in proc.stdout
    bad = subprocess.run([sys.executable, "-m", "orc", "check", "-"], cwd=ROOT, input="robot R {\n",
                         capture_output=True, text=True, timeout=120, check=False)
    assert bad.returncode == 1 and bad.stderr.startswith("<stdin>:1:10: error: syntax error"), bad.stderr


def test_verify_takes_set() -> None:
    code, _, err = orc("verify", "specs/shoulder_2.rt", "--set", "SING.det_z=0")
    assert code == 1 and "--set[1]:1:1: error:" in err


def test_compile_from_stdin_writes_generated_stdin(tmp_path: Path) -> None:
    text = (ROOT / "specs" / "shoulder_2.rt").read_text().replace('use "common/', f'use "{ROOT}/specs/common/')
    proc = subprocess.run([sys.executable, "-m", "orc", "compile", "-", "--root", str(ROOT)], cwd=tmp_path, input=text,
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "generated" / "stdin" / "task.cpp").is_file()
