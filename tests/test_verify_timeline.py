"""`orc verify --timeline DIR`: a counterexample drawn as a timeline (orc/plot/counterexample.py).

The procedure of tests/specs/procedures/unhandled.rt runs task Move, whose T2 exception `lim`
has no `on T2(Move, lim)` handler: the shortest counterexample is one instant with the input
Move_lim, in which the T2 is reported unhandled. The picture must hold exactly the cells of the
printed counterexample, and that instant's must include those two signals."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from matplotlib.patches import Rectangle

from orc.esterel.procedure_verify import verify_procedure
from orc.esterel.verify import Check
from orc.pipeline import load_program
from orc.plot.counterexample import draw_counterexample

ROOT = Path(__file__).resolve().parents[1]
SPEC = "tests/specs/procedures/unhandled.rt"


def _failed_check() -> Check:
    program, _ = load_program(str(ROOT / SPEC), (), str(ROOT))
    report = verify_procedure(program.procedures[0])
    return next(c for c in report.checks if not c.ok)


def test_the_cli_draws_each_failed_check(tmp_path: Path) -> None:
    r = subprocess.run([sys.executable, "-m", "orc", "verify", SPEC, "--timeline", str(tmp_path / "cx")],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 1, r.stderr  # the verification fails; the picture is extra
    png = tmp_path / "cx" / "Forgets_T2_recovery.png"
    assert f"orc: wrote {png}" in r.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000


def test_the_cells_are_the_printed_counterexample(tmp_path: Path) -> None:
    check = _failed_check()
    assert check.name == "T2 recovery"
    printed = {}
    for line in check.counterexample:  # "n: inputs -> outputs", as `orc verify` prints it
        n, rest = line.split(": ", 1)
        ins, outs = rest.split(" -> ")
        printed[int(n)] = (set(ins.split()) - {"-"}, set(outs.split()) - {"-"})
    assert "Move_lim" in printed[0][0] and "Unhandled_Move_lim" in printed[0][1]
    fig = draw_counterexample(check, "Forgets", tmp_path / "cx.png")
    cells = {p.get_gid() for p in fig.axes[0].patches if isinstance(p, Rectangle) and p.get_gid()}
    want = {f"input:{s}@{n}" for n, (ins, _) in printed.items() for s in ins} | \
           {f"output:{s}@{n}" for n, (_, outs) in printed.items() for s in outs}
    assert cells == want
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels[0] == "in  Move_lim" and "out  Unhandled_Move_lim" in labels


def test_a_passing_verification_draws_nothing(tmp_path: Path) -> None:
    r = subprocess.run([sys.executable, "-m", "orc", "verify", "specs/procedures/joint_limit.rt",
                        "--timeline", str(tmp_path / "cx")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert not (tmp_path / "cx").exists() or not any((tmp_path / "cx").iterdir())
