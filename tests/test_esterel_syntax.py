"""Esterel v5 concrete syntax: grammar, AST conversion, printer round trip, syntax errors."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from orc.diagnostics import CompileError, render_all
from orc.esterel.printer import print_module
from orc.source import SourceFile
from orc.syntax import esterel_ast as ast
from orc.syntax.esterel_parser import parse_module_file, parse_statement

HERE = Path(__file__).parent / "esterel"


def shape(node: object) -> object:
    """The AST without spans (what two parses of equivalent text must agree on)."""
    if dataclasses.is_dataclass(node):
        return (type(node).__name__,) + tuple(shape(getattr(node, f.name))
                                              for f in dataclasses.fields(node)
                                              if f.name not in ("span", "count_span", "count_whole", "doc"))
    if isinstance(node, tuple):
        return tuple(shape(n) for n in node)
    return node


def parse(text: str, path: str = "t.strl") -> list[ast.Module]:
    return parse_module_file(SourceFile(path, text))


def test_abro_parses_to_loop_each_of_a_sequence():
    (m,) = parse((HERE / "abro.strl").read_text())
    assert (m.name, m.input_names, m.output_names) == ("ABRO", ("A", "B", "R"), ("O",))
    assert isinstance(m.body, ast.LoopEach)
    body = m.body.body
    assert isinstance(body, ast.Seq) and isinstance(body.items[0], ast.Par)
    assert [type(b) for b in body.items[0].branches] == [ast.Await, ast.Await]
    assert body.items[1] == ast.Emit("O", body.items[1].span)


def test_long_closings_block_comments_and_dot_terminator():
    mods = parse((HERE / "long_closings.strl").read_text())
    assert [m.name for m in mods] == ["Closings", "Second"]
    assert isinstance(mods[1].body, ast.Suspend)
    sig = mods[0].body
    assert isinstance(sig, ast.Signal) and isinstance(sig.body, ast.Trap)
    assert [h.trap for h in sig.body.handlers] == ["T"]


def test_short_and_long_closings_give_the_same_ast():
    short = "module M: input A; output O; loop present A then emit O end; pause end end module"
    long_ = ("module M: input A; output O; loop present A then emit O end present; pause end loop "
             "end module")
    assert shape(parse(short)[0]) == shape(parse(long_)[0])


def test_sequence_binds_tighter_than_parallel():
    s = parse_statement(SourceFile("s", "emit A; pause || emit B"))
    assert isinstance(s, ast.Par) and isinstance(s.branches[0], ast.Seq)


def test_bare_end_after_abort_closes_the_enclosing_statement():
    # `end` here is the loop's: abort has no mandatory end
    s = parse_statement(SourceFile("s", "loop abort halt when A end"))
    assert isinstance(s, ast.Loop) and isinstance(s.body, ast.Abort)


def test_delays_immediate_count_and_expressions():
    s = parse_statement(SourceFile("s", "await immediate [A and not B]; await 3 C"))
    assert isinstance(s, ast.Seq)
    d1, d2 = s.items[0].delay, s.items[1].delay
    assert d1.immediate and isinstance(d1.test, ast.SigAnd) and isinstance(d1.test.args[1], ast.SigNot)
    assert (d2.immediate, d2.count, d2.test.name) == (False, 3, "C")


@pytest.mark.parametrize("name", sorted(p.name for p in HERE.glob("*.strl")))
def test_printer_output_parses_back_to_the_same_ast(name):
    for m in parse((HERE / name).read_text()):
        again = parse(print_module(m))
        assert [shape(x) for x in again] == [shape(m)]


def test_syntax_error_is_a_diagnostic_with_position():
    src = SourceFile("bad.strl", "module M:\noutput O;\nemit ;\nend module\n")
    with pytest.raises(CompileError) as err:
        parse_module_file(src)
    out = render_all(err.value.diagnostics, {"bad.strl": src})
    assert out.startswith("bad.strl:3:6: error: syntax error: unexpected ';'")
    assert "    3 | emit ;" in out


def test_full_grammar_accepts_the_esterel_entry_rules():
    # the lead's parser concatenates common + orc + esterel: the rules must not clash
    parser = pytest.importorskip("orc.syntax.parser")
    from orc.syntax.esterel_parser import _Converter

    src = SourceFile("abro.strl", (HERE / "abro.strl").read_text())
    tree = parser.parse(src, start="es_module_file")
    (m,) = [_Converter(src).module(t) for t in tree.children]
    assert shape(m) == shape(parse(src.text)[0])
