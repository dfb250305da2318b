"""A command-line value holding a line break (`--set`, `--grid`, `--perturb`, `--inject`):
its diagnostics point at the right line and column of the whole value, and the caret is under
the text it names on every line the span covers (before: `--inject` showed only the first
line, `--grid` gave `1:22` for the second line's column 5)."""
from __future__ import annotations

import random

from sim_runs import ROOT

from orc import compile_file
from orc.diagnostics import Diagnostic, DiagnosticSink, Severity, render
from orc.pipeline import parse_set
from orc.sim.inject import parse_injections
from orc.source import SourceFile, Span, blanked
from orc.sweep.grid import Option
from orc.sweep.perturb import parse_perturb, spreads


def _naive_position(text: str, offset: int) -> tuple[int, int]:
    """(line, col) of text[offset] by splitting the text before it: the independent count."""
    lines = text[:offset].split("\n")
    return len(lines), len(lines[-1]) + 1


def test_span_at_and_offset_against_a_split_of_the_text() -> None:
    rng = random.Random(7)
    for _ in range(300):
        text = "".join(rng.choice("ab \n\t") for _ in range(rng.randrange(1, 30)))
        src = SourceFile("t", text)
        start = rng.randrange(len(text))
        end = rng.randrange(start + 1, len(text) + 1)
        span = src.span_at(start, end)
        assert (span.line, span.col) == _naive_position(text, start)
        assert (span.end_line, span.end_col) == _naive_position(text, end)
        assert src.offset(span.line, span.col) == start and src.offset(span.end_line, span.end_col) == end
        cut = rng.randrange(len(text) + 1)
        assert len(blanked(text[:cut])) == cut and blanked(text[:cut]).count("\n") == text[:cut].count("\n")


def _carets(rendered: str, line: int) -> str:
    """What the carets under source line `line` of a rendered diagnostic stand under."""
    rows = rendered.splitlines()
    k = next(i for i, r in enumerate(rows) if r.startswith(f"{line:5d} | "))
    text, marks = rows[k][8:], rows[k + 1][8:]
    return "".join(c for c, m in zip(text, marks.ljust(len(text))) if m == "^")


def test_set_value_on_a_second_line() -> None:
    sink, sources = DiagnosticSink(), {}
    parse_set("SING.det_s\n=0.01 ]", 1, sink, sources)
    (d,) = sink.items
    assert str(d.span) == "--set[1]:2:7"
    assert _carets(render(d, sources), 2) == "]"


def test_grid_and_perturb_values_on_a_second_line() -> None:
    opt = Option("--grid", 1, "SING.det_s=0.01,\n0.02x")
    at = opt.text.index("x")
    text = str(opt.diagnostic(at, at + 1, "bad unit"))
    assert text.startswith("--grid[1]:2:5: error: bad unit") and _carets(text, 2) == "x"
    # --perturb's spread is parsed alone: its diagnostic is mapped back into the whole option
    _, (problem,) = spreads(parse_perturb("PR.q0=normal(\n0.05 radx)", 1), 0.0, ("rad",))
    assert problem.startswith("--perturb[1]:2:6: error: unknown unit 'radx'") and _carets(problem, 2) == "radx"


def test_inject_over_two_lines_shows_both() -> None:
    ctx = compile_file(str(ROOT / "specs" / "shoulder_2.rt")).context
    sink, sources = DiagnosticSink(), {}
    assert parse_injections(["nan:TF.e@1.2s\nfoo"], ctx, sink, sources) is None
    (d,) = sink.items
    shown = render(d, sources)
    assert str(d.span) == "--inject:1:10" and (d.span.end_line, d.span.end_col) == (2, 4)
    assert _carets(shown, 1) == "1.2s" and _carets(shown, 2) == "foo"


def test_a_long_span_shows_its_first_three_lines() -> None:
    src = SourceFile("f", "a = [1,\n  2,\n  3,\n  4];\n")
    shown = render(Diagnostic(Severity.ERROR, Span("f", 1, 5, 4, 5), "m"), {"f": src})
    assert [_carets(shown, n) for n in (1, 2, 3)] == ["[1,", "2,", "3,"] and "    4 | " not in shown
