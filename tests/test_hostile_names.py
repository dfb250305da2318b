"""Hostile names (issue 10, item 1): text from a spec reaches a generated file or the terminal
only through the escaping function of its sink (orc/codegen/names.py, orc/terminal.py), and a
name from a spec never becomes one of orc's own file names or a C macro.

One spec, a robot and their folders carry newlines, `$(...)`, quotes, backslashes, `*/`, escape
codes and reserved names; it is compiled, built with -Wall -Wextra -Werror and run."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from sim_runs import ROOT

from orc.codegen import names
from orc.diagnostics import Diagnostic, Severity, render
from orc.source import SourceFile, Span
from orc.terminal import field

PY = sys.executable
HOSTILE = 'w\n$(error PWNED)\n"q\\\x1b[31m\x07\u202e*'
ESC = "\x1b"


def orc(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    cache = os.environ.get("ORC_CACHE_DIR", str(ROOT / "build" / "cache"))
    return subprocess.run([PY, "-m", "orc", *args], cwd=cwd, capture_output=True, text=True,
                          env={**os.environ, "ORC_CACHE_DIR": cache})


def _project(tmp: Path, robot: str) -> Path:
    """tmp/<hostile dir>/<hostile spec>, extending the shared template, on a robot renamed
    `robot` read from a folder named with `$(...)`, a backslash and `*/`."""
    rdir = tmp / "r$(error R)\\*" / "x"
    rdir.mkdir(parents=True)
    text = (ROOT / "specs/robots/aid_v5.robot").read_text().replace("robot AID_V5", f"robot {robot}")
    (rdir / "aid.robot").write_text(text)
    (tmp / "common").mkdir()
    tpl = (ROOT / "specs/common/se3_tracking.rt").read_text()
    tpl = tpl.replace('"../robots/aid_v5.robot"', '"../r$(error R)\\*/x/aid.robot"')
    (tmp / "common" / "se3_tracking.rt").write_text(tpl.replace("on AID_V5", f"on {robot}"))
    sdir = tmp / "d\n*"
    sdir.mkdir()
    spec = sdir / (HOSTILE + ".rt")
    spec.write_text((ROOT / "specs/wrist_2.rt").read_text().replace('use "common/', 'use "../common/'))
    return spec


def test_sinks_escape_everything() -> None:
    for text in (HOSTILE, "a*/b", "x\\", "\0", "??/"):
        for sink in (names.cpp_comment, names.make_comment):
            out = sink(text)
            assert out.isprintable() and "\n" not in out and not out.endswith("\\")
            assert "\\" not in out.replace("\\x", "")  # every backslash starts an escape
        lit = names.c_string(text)
        assert lit.isprintable() and lit.startswith('"') and '"' not in lit[1:-1].replace('\\"', "")
        assert json.loads(names.json_string(text)) == text
        assert field(text).isprintable()
    assert json.loads('"' + bytes(names.json_in_c_string(HOSTILE)[1:-1], "ascii").decode("unicode_escape") + '"') == HOSTILE


def test_reserved_robot_names_get_prefixed_files_and_structs() -> None:
    for robot in ("ATR", "errno", "task", "EOF"):
        assert names.robot_header(robot).startswith("robot_")
        assert names.robot_struct(robot) == "robot_" + robot


def test_a_diagnostic_prints_no_control_character() -> None:
    bad = f"robot X {{ {ESC}[31m oops }}"
    src = SourceFile(HOSTILE, f"// {ESC}[2J\0 here\n{bad}\n")
    col = bad.index("oops") + 1
    d = Diagnostic(Severity.ERROR, Span(src.path, 2, col, 2, col + 4), f"bad '{ESC}[31m'")
    text = render(d, {src.path: src})
    assert ESC not in text and "\0" not in text and "\u202e" not in text
    first, line, caret = text.split("\n")
    assert first.startswith("w\\x0a$(error PWNED)") and ": error: bad '\\x1b[31m'" in first
    assert caret.index("^") - caret.index("|") == line.index("oops") - line.index("|")
    assert caret.count("^") == 4


def test_hostile_names_compile_build_and_run(tmp_path: Path) -> None:
    spec = _project(tmp_path, "errno")
    rel = os.path.relpath(spec, tmp_path)
    gen = tmp_path / "gen"
    r = orc("compile", rel, "-o", str(gen), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "robot_errno.hpp" in os.listdir(gen) and "errno.hpp" not in os.listdir(gen)
    for f in ("Makefile", "task.cpp", "robot_errno.hpp", "atr.hpp"):
        text = (gen / f).read_text()
        assert ESC not in text and "\u202e" not in text
        assert text.splitlines()[0].endswith(". Do not edit.")
    out = tmp_path / "out"
    r = orc("run", rel, "-o", str(out), "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr  # `$(error PWNED)` in the Makefile would stop the build
    s = json.loads((out / "summary.json").read_text())
    assert s["spec"] == rel and s["end_reason"] == "good_end"


def test_a_robot_named_atr_keeps_the_automaton_header(tmp_path: Path) -> None:
    spec = _project(tmp_path, "ATR")
    r = orc("compile", os.path.relpath(spec, tmp_path), "-o", "gen", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "gen" / "atr.hpp").read_text().count("ATR_Wrist2") >= 1
    assert (tmp_path / "gen" / "robot_atr.hpp").read_text().count("struct robot_ATR") == 1


@pytest.mark.parametrize("args", [["check"], ["compile"], ["dump", "--stage", "ir"]])
def test_errors_about_a_hostile_path_print_no_control_character(tmp_path: Path, args: list[str]) -> None:
    bad = tmp_path / (HOSTILE + ".rt")
    bad.write_text(f"robot_task {ESC}[31m X\n")
    r = orc(*args, bad.name, cwd=tmp_path)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert ESC not in r.stderr and "\x07" not in r.stderr and "PWNED)\n" not in r.stderr
    assert "w\\x0a$(error PWNED)" in r.stderr
