"""Golden traces of classic pure Esterel programs, each derived by hand from the semantics.

Notation: `inputs` lists the instants separated by `;` (the first is the boot instant); `want`
lists, per instant, the outputs the semantics gives (space separated, "" for none).
The comment of each case says why each output appears — that derivation, not orc's output, is
where the expected values come from (esterel-notes.md and Berry's primer):
  * `pause` returns 1 when it starts, 0 when resumed; `p; q` starts q in the instant p ends;
  * `||` ends when every branch has ended; an `exit` is seen by `trap` at the end of the
    instant (weak preemption: the other branches finish their instant, emissions included);
  * a delayed `await S` / `abort .. when S` / `suspend .. when S` does not look at S in the
    instant it starts; `immediate` does;
  * strong abort: the body does not run in the instant S aborts it; weak abort: it does.
"""
from __future__ import annotations

import pytest

from orc.diagnostics import CompileError, render_all
from orc.esterel.automaton import build
from orc.source import SourceFile
from orc.syntax.esterel_parser import parse_module_file


def automaton(text: str, path: str = "t.strl"):
    return build(parse_module_file(SourceFile(path, text))[0])


def trace(text: str, inputs: str) -> list[str]:
    a = automaton(text)
    return [" ".join(o) for o in a.run([set(i.split()) for i in inputs.split(";")])]


def module(inputs: str, outputs: str, body: str) -> str:
    decl = (f"input {inputs};\n" if inputs else "") + (f"output {outputs};\n" if outputs else "")
    return f"module M:\n{decl}{body}\nend module\n"


ABRO = """module ABRO:
input A, B, R;
output O;
% the primer's example, section 3.1
loop
  [ await A || await B ];
  emit O
each R
end module
"""

# (name, inputs decl, outputs decl, body, instants, expected outputs per instant)
CASES = [
    # 0: emit and terminate at once; afterwards the program is dead: nothing more.
    ("emit", "", "O", "emit O", ";", ["O", ""]),
    # nothing terminates instantly and emits nothing: P follows in the same instant.
    ("nothing", "", "P", "nothing; emit P", "", ["P"]),
    # each pause ends the instant; the resumed pause lets the next emit run in the next one.
    ("pause", "", "A, B, C", "emit A; pause; emit B; pause; emit C", ";;;", ["A", "B", "C", ""]),
    # halt never terminates, so the parallel never ends and P is never emitted.
    ("halt", "", "O, P", "[halt || emit O]; emit P", ";;", ["O", "", ""]),
    # sustain emits at every instant, the first included.
    ("sustain", "", "O", "sustain O", ";;", ["O", "O", "O"]),
    # the test is made every instant: X when A is present, Y when absent.
    ("present", "A", "X, Y", "loop present A then emit X else emit Y end present; pause end loop",
     "A;;A", ["X", "Y", "X"]),
    # [A and not B] holds only at instant 0; [A or B] at 0, 1, 2; nothing at 3.
    ("present expression", "A, B", "X, Y",
     "loop present [A and not B] then emit X end; present [A or B] then emit Y end; pause end",
     "A; A B; B;", ["X Y", "Y", "Y", ""]),
    # present without then: the else branch alone.
    ("present else only", "A", "Y", "loop present A else emit Y end; pause end", "A;", ["", "Y"]),
    # delayed await: A at boot is not seen; A at 1 ends it and O follows; then dead.
    ("await", "A", "O", "await A; emit O", "A; A; A", ["", "O", ""]),
    # immediate await sees A at boot.
    ("await immediate", "A", "O", "await immediate A; emit O", "A; A", ["O", ""]),
    # await 2 A: boot not counted; first A at 1, second at 3, where O is emitted.
    ("await count", "A", "O", "await 2 A; emit O", "A; A; ; A; A", ["", "", "", "O", ""]),
    # await .. do: the body runs in the instant the await ends.
    ("await do", "A", "O", "await A do emit O end await", "; A", ["", "O"]),
    # strong delayed abort: A at boot ignored (O), O at 1, at 2 A kills the body before it
    # runs (no O) and P follows in the same instant.
    ("abort", "A", "O, P", "abort sustain O when A; emit P", "A; ; A;", ["O", "O", "P", ""]),
    # strong immediate abort: A at boot: the body never starts, P at once.
    ("abort immediate", "A", "O, P", "abort sustain O when immediate A; emit P", "A;", ["P", ""]),
    # same without A at boot: O at 0, at 1 A aborts before the body runs.
    ("abort immediate later", "A", "O, P", "abort sustain O when immediate A; emit P", "; A",
     ["O", "P"]),
    # weak abort: at 1 the body runs its last instant (O) and P follows.
    ("weak abort", "A", "O, P", "weak abort sustain O when A; emit P", "; A;", ["O", "O P", ""]),
    # weak immediate: aborted at boot, but the body still runs that instant.
    ("weak abort immediate", "A", "O, P", "weak abort sustain O when immediate A; emit P", "A;",
     ["O P", ""]),
    # abort .. do: the handler runs only when aborted; here the body ends first (X), no H.
    ("abort do, normal end", "A", "X, H, E",
     "abort pause; pause; emit X when A do emit H end abort; emit E", ";;", ["", "", "X E"]),
    # ... and here A at 1 aborts it: H then E in that instant.
    ("abort do, aborted", "A", "X, H, E",
     "abort pause; pause; emit X when A do emit H end abort; emit E", "; A", ["", "H E"]),
    # strong abort with a count: only the second A (instant 3) aborts; P then.
    ("abort count", "A", "O, P", "abort sustain O when 2 A; emit P", "A; A; ; A", ["O", "O", "O", "P"]),
    # suspend: not tested at boot (O); A freezes the body for the instant (no O).
    ("suspend", "A", "O", "suspend sustain O when A", "A; A; ; A", ["O", "", "O", ""]),
    # immediate suspend: A at boot and at 1 keep the body from starting; it starts at 2.
    ("suspend immediate", "A", "O", "suspend sustain O when immediate A", "A; A; ; A", ["", "", "O", ""]),
    # suspend keeps the pause where it was: X, then (frozen at 1) Y only at 2.
    ("suspend keeps position", "A", "X, Y", "suspend emit X; pause; emit Y; halt when A", "; A; ;",
     ["X", "", "Y", ""]),
    # weak preemption: at 1 the sustain still emits O and X is emitted before the exit; E after.
    ("trap weak preemption", "", "O, X, E", "trap T in [sustain O || pause; emit X; exit T] end; emit E",
     ";;", ["O", "O X E", ""]),
    # two exits in the same instant: the outer trap U wins; A (after the inner trap) is skipped.
    ("nested traps", "", "A, B", "trap U in trap T in [exit T || exit U] end; emit A end; emit B",
     "", ["B"]),
    # nested traps with handlers, simultaneous exits at 1: only U's handler runs, then B.
    ("nested handlers", "", "HT, HU, A, B",
     ("trap U in trap T in [pause; exit T || pause; exit U] handle T do emit HT end trap; emit A "
     "handle U do emit HU end trap; emit B"), ";", ["", "HU B"]),
    # the inner exit alone: its handler, then A, then B (U is left normally).
    ("inner handler", "", "HT, HU, A, B",
     ("trap U in trap T in [pause; exit T] handle T do emit HT end trap; emit A "
     "handle U do emit HU end trap; emit B"), ";", ["", "HT A B"]),
    # concurrent traps of one declaration: both exits at 1 run both handlers, then Z.
    ("concurrent traps", "A, B", "X, Y, Z",
     ("trap T1, T2 in [await A; exit T1 || await B; exit T2] handle T1 do emit X handle T2 do emit Y "
     "end trap; emit Z"), "; A B", ["", "X Y Z"]),
    # ... A alone: only X; the await B branch is killed by the exit.
    ("concurrent traps, one exit", "A, B", "X, Y, Z",
     ("trap T1, T2 in [await A; exit T1 || await B; exit T2] handle T1 do emit X handle T2 do emit Y "
     "end trap; emit Z"), "; A; B", ["", "X Z", ""]),
    # a user exit from inside an abort body crosses the abort's own trap: at 1 the trap T
    # ends, so X (inside T, after the abort) is skipped and Y follows.
    ("exit through abort", "A", "X, Y", "trap T in abort pause; exit T when A; emit X end trap; emit Y",
     ";", ["", "Y"]),
    # parallel terminates when its last branch does: A at 0, B at 1, C and D at 2.
    ("parallel termination", "", "A, B, C, D",
     "[emit A || pause; emit B || pause; pause; emit C]; emit D", ";;;", ["A", "B", "C D", ""]),
    # loop restarts its body in the instant it ends: O every other instant.
    ("loop", "", "O", "loop emit O; pause; pause end", ";;;;", ["O", "", "O", "", "O"]),
    # a local signal emitted and tested in the same instant: O (2 constructive iterations).
    ("local signal", "", "O", "signal S in [present S then emit O end || emit S] end", "", ["O"]),
    # a chain through outputs in parallel: X is emitted, so Y; order of branches is irrelevant.
    ("causal chain", "", "X, Y", "[present X then emit Y end || emit X]", "", ["X Y"]),
    # an output can be tested after its emission: P.
    ("test an output", "", "O, P", "emit O; present O then emit P end", "", ["O P"]),
    # local signal in a loop: the `emit S` ending an iteration concerns the old incarnation;
    # the restarted body tests a fresh S, absent: O never appears.
    ("schizophrenic signal", "", "O",
     "loop signal S in present S then emit O end; pause; emit S end end", ";;;", ["", "", "", ""]),
    # same, reversed: each new incarnation is absent (O every instant), the old one present
    # where emitted (P from instant 1 on).
    ("reincarnation", "", "O, P",
     "loop signal S in present S else emit O end; pause; emit S; present S then emit P end end end",
     ";;", ["O", "O P", "O P"]),
    # every (delayed): boot A ignored, then each A starts the body: O at 1 and 3.
    ("every", "A", "O", "every A do emit O end", "A; A; ; A", ["", "O", "", "O"]),
    # every immediate also sees A at boot.
    ("every immediate", "A", "O", "every immediate A do emit O end", "A; A; ; A", ["O", "O", "", "O"]),
    # every restarts a running body (strongly): at 4 Y is not emitted, X again.
    ("every restarts", "A", "X, Y", "every A do emit X; pause; emit Y end", "; A; ; A; A",
     ["", "X", "Y", "X", "X"]),
    # loop .. each: the body is restarted at each A (not before: P at 1 and 3, O at 0 and 2).
    ("loop each", "A", "O, P", "loop emit O; pause; emit P each A", "; ; A;", ["O", "P", "O", "P"]),
]


@pytest.mark.parametrize("name, ins, outs, body, instants, want", CASES, ids=[c[0] for c in CASES])
def test_trace_matches_hand_derivation(name, ins, outs, body, instants, want):
    assert trace(module(ins, outs, body), instants) == [" ".join(sorted(w.split())) for w in want]


def test_there_are_at_least_25_hand_traced_programs():
    assert len({c[3] for c in CASES}) >= 25


def test_abro_gives_o_at_1_5_7_only():
    got = trace(ABRO, "; A B; A; R; A; B; A B R; A B")
    assert got == ["", "O", "", "", "", "O", "", "O"]


def test_abro_has_5_states_before_minimisation():
    # boot, both awaits, only B awaited, only A awaited, halted (esterel-notes.md)
    a = automaton(ABRO)
    assert a.states_before_minimisation == 5
    assert len(a.states) == 5  # nothing is bisimilar: each state reacts differently to A, B, R


def test_abro_classic_transitions_are_conjunctions_of_inputs():
    # from "both awaited" (s1): A B without R emits O (the only way to get O from there)
    a = automaton(ABRO)
    emitting = [(lits, tgt) for s, lits, outs, tgt in a.cubes() if s == 1 and outs == ("O",)]
    assert emitting == [({"A": True, "B": True, "R": False}, 4)]


def test_minimisation_merges_bisimilar_states():
    # halt: boot and "halted" both emit nothing and lead to "halted" whatever the inputs
    a = automaton(module("", "", "halt"))
    assert a.states_before_minimisation == 2 and len(a.states) == 1  # boot ~ halted


# --------------------------------------------------------------------------- rejections
def rejected(text: str) -> str:
    src = SourceFile("bad.strl", text)
    with pytest.raises(CompileError) as err:
        build(parse_module_file(src)[0])
    return render_all(err.value.diagnostics, {"bad.strl": src})


def test_instantaneous_loop_is_rejected_at_the_loop():
    out = rejected("module Bad:\noutput O;\nloop\n  emit O\nend loop\nend module\n")
    assert out.startswith("bad.strl:3:1: error: instantaneous loop")
    assert "    3 | loop" in out


def test_loop_that_may_terminate_instantly_is_rejected():
    # when A is absent the body ends in the instant it started
    out = rejected("module Bad:\ninput A;\nloop present A then pause end end\nend module\n")
    assert out.startswith("bad.strl:3:1: error: instantaneous loop")


@pytest.mark.parametrize("body", ["present O else emit O end", "present O then emit O end",
                                  # logically correct (O present) but not constructive: Berry rejects it
                                  "present O then emit O else emit O end"])
def test_non_constructive_programs_are_rejected_at_the_test(body):
    out = rejected(f"module Bad:\noutput O;\n  {body}\nend module\n")
    first = out.splitlines()[0]
    assert first == ("bad.strl:3:3: error: non-constructive program: the status of 'O' cannot be "
                     "decided before it is tested")


def test_non_constructive_only_under_some_input_is_rejected():
    # constructive when A is absent; with A the test of L depends on its own emission
    out = rejected("module Bad:\ninput A;\noutput O;\nsignal L in\n"
                   "  present A then present L else emit L end end\nend signal\nend module\n")
    assert out.startswith("bad.strl:5:18: error: non-constructive program: the status of 'L'")
    assert "with A" in out


def test_name_errors_are_all_reported():
    out = rejected("module Bad:\ninput A;\noutput O;\nemit A; emit Q; exit T; present Z then emit O end\n"
                   "end module\n")
    assert "bad.strl:4:1: error: cannot emit input signal 'A'" in out
    assert "bad.strl:4:9: error: unknown signal 'Q'" in out
    assert "bad.strl:4:17: error: unknown trap 'T'" in out
    assert "bad.strl:4:33: error: unknown signal 'Z'" in out
