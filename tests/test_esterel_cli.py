"""`orc esterel FILE.strl`: traces, --states, --dot, rejections as diagnostics (exit 1)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from orc.cli.arguments import main

HERE = Path(__file__).parent / "esterel"
ABRO = str(HERE / "abro.strl")


def test_abro_trace_one_line_per_instant(capsys):
    assert main(["esterel", ABRO, "--inputs", "; A B; A; R"]) == 0
    assert capsys.readouterr().out == "0:\n1: O\n2:\n3:\n"


def test_outputs_of_an_instant_are_sorted(tmp_path, capsys):
    f = tmp_path / "two.strl"
    f.write_text("module Two: input A; output Z, B; every immediate A do emit Z; emit B end end module\n")
    assert main(["esterel", str(f), "--inputs", "A; ; A"]) == 0
    assert capsys.readouterr().out == "0: B Z\n1:\n2: B Z\n"


def test_states_prints_the_automaton(capsys):
    assert main(["esterel", ABRO, "--states"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("automaton ABRO\ninputs A B R\noutputs O\nstates 5 (5 before minimisation)\n")
    assert "  A & B & !R / O -> s4\n" in out


def test_dot_is_a_digraph(capsys):
    assert main(["esterel", ABRO, "--dot"]) == 0
    out = capsys.readouterr().out
    assert out.startswith('digraph "ABRO" {') and out.rstrip().endswith("}")
    assert out.count(" -> s") >= 13 + 1  # 13 transitions and the start arrow


def test_rejected_program_prints_its_diagnostic_and_exits_1(capsys):
    path = str(HERE / "not_constructive.strl")
    assert main(["esterel", path, "--inputs", ";"]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:5:1: error: non-constructive program: the status of 'O'")
    assert "    5 | present O else emit O end present" in err


def test_instantaneous_loop_is_reported(capsys):
    path = str(HERE / "instantaneous.strl")
    assert main(["esterel", path]) == 1
    assert capsys.readouterr().err.startswith(f"{path}:4:1: error: instantaneous loop")


def test_unknown_input_is_an_error(capsys):
    assert main(["esterel", ABRO, "--inputs", "; A X"]) == 1
    assert "--inputs:1:5: error: unknown input 'X'" in capsys.readouterr().err


def test_missing_file_is_an_error_not_a_traceback(capsys):
    assert main(["esterel", "no/such.strl"]) == 1
    assert capsys.readouterr().err.startswith("orc: error: cannot read 'no/such.strl'")


def test_python_dash_m_orc_entry_point():
    got = subprocess.run([sys.executable, "-m", "orc", "esterel", ABRO, "--inputs",
                          "; A B; A; R; A; B; A B R; A B"], capture_output=True, text=True, timeout=120, check=False)
    assert got.returncode == 0, got.stderr
    assert got.stdout.splitlines() == ["0:", "1: O", "2:", "3:", "4:", "5: O", "6:", "7: O"]


def test_instants_from_stdin_one_per_line() -> None:
    """Issue 9, item 6: without --inputs the instants come from the standard input."""
    proc = subprocess.run([sys.executable, "-m", "orc", "esterel", ABRO], input="\nA B\nA\nR\n",
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0 and proc.stdout == "0:\n1: O\n2:\n3:\n", proc.stderr
    bad = subprocess.run([sys.executable, "-m", "orc", "esterel", ABRO], input="\nA X\n",
                         capture_output=True, text=True, timeout=120, check=False)
    assert bad.returncode == 1 and bad.stderr.startswith("<stdin>:2:3: error: unknown input 'X'"), bad.stderr
    module = Path(ABRO).read_text()
    piped = subprocess.run([sys.executable, "-m", "orc", "esterel", "-", "--inputs", "; A B"], input=module,
                           capture_output=True, text=True, timeout=120, check=False)
    assert piped.returncode == 0 and piped.stdout == "0:\n1: O\n", piped.stderr
