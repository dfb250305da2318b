"""Every user error an `orc: error:` line or a diagnostic, never a traceback (issue 10, item
6): numbers only in ASCII digits, values a double cannot hold rejected with their span, JSON
without NaN, a diverged run's summary printed."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from sim_runs import ROOT

from orc.sim.simulate import summary_table

PY = sys.executable


def orc(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([PY, "-m", "orc", *args], cwd=ROOT, capture_output=True, text=True)


@pytest.mark.parametrize("value, message", [
    ("\u0661\u0665", "--set[1]:1:6: error: syntax error"),
    ("1e-400", "--set[1]:1:6: error: number '1e-400' is too small for a double (it would read as 0)"),
    ("1e400", "--set[1]:1:6: error: 'CO.k' is out of range"),
])
def test_set_numbers_are_ascii_and_representable(value: str, message: str) -> None:
    r = orc("dump", "--stage", "ir", "specs/wrist_2.rt", "--set", f"CO.k={value}")
    assert r.returncode == 1 and "Traceback" not in r.stderr and r.stderr.startswith(message), r.stderr


@pytest.mark.parametrize("q", ["nan,0,0,0,0,0", "1 2,0,0,0,0,0", "\u0661,0,0,0,0,0", "1e-400,0,0,0,0,0",
                               "inf,0,0,0,0,0"])
def test_model_reads_only_finite_ascii_numbers(q: str) -> None:
    r = orc("model", "specs/robots/aid_v5.robot", "--q", q, "--json")
    assert r.returncode == 1 and r.stderr.startswith("orc: error: --q: expected comma-separated numbers (finite, ASCII digits)")
    assert r.stdout == ""


def test_model_json_is_strict_json() -> None:
    r = orc("model", "specs/robots/aid_v5.robot", "--q", "0.1, 0, 0, 0, 0, 0", "--json")
    assert r.returncode == 0
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))


def test_a_diverged_summary_prints() -> None:
    s = {"spec": "x.rt", "task": "T", "end_reason": "diverged", "t_end": None, "max_qd": [None, 1.0],
         "max_tau": [2.0, None], "max_pos_err": None, "events": {"e": None}, "warnings": 0, "sim_wall_s": 0.1}
    text = summary_table(s)
    assert "diverged" in text and "nan" in text
