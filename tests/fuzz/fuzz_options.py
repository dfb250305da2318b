"""Coverage-guided fuzz target (atheris, libFuzzer) over the texts of the command-line options of
`orc run` and `orc sweep` (issue 30): `--grid`, `--perturb`, `--subject-to`, `--metric`,
`--axes`, `--pareto`, `--trace`, `--inject` and the numbers of `--random`, `--seed`, `--t-max`.

    python tests/fuzz/fuzz_options.py [libFuzzer options] CORPUS_DIR SEED_DIR...

An input is `OPTION\\nTEXT[\\nTEXT...]`: the option's name on the first line (any other first line
picks one by its length, so that a mutation of it still reaches every option), then one text per
line, each one `OPTION TEXT` on the command line. The texts go through the same functions as
the commands' (a `--grid` and a `--perturb` through the checker of specs/shoulder_2.rt, an
`--inject` through the task contexts of tests/specs/faults.rt, revolute joints, and of the SCARA
example, a prismatic joint). A crash is any exception other than the options' own diagnostics
(GridError, ValueError from a condition, argparse's ArgumentTypeError), or an accepted text that
breaks what orc promises of it: a number read from other than ASCII digits, a simulator argument
holding anything but numbers, a count or a study past its bound. `run_one(data)` is the check
itself, also used by tests/test_fuzz_options.py to replay the seeds without atheris.
"""
from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from fuzz_common import fuzz_main  # tests/fuzz/fuzz_common.py, beside this script

ROOT = Path(__file__).resolve().parents[2]
OPTIONS = ("--grid", "--perturb", "--subject-to", "--metric", "--axes", "--pareto", "--trace", "--inject",
           "--random", "--t-max")
MAX_CHECKED_VALUES = 4  # values of one --grid put through the checker (each a check of the task)
MAX_TEXTS = 9  # texts of one input (one more than the injections a run takes)
_SIM_ARGUMENT = re.compile(r"(nan|sensor_dropout|torque_pulse)(:[-+0-9.e]+)+", re.ASCII)
_ROWS = [{"index": 0, "SING.det_s": 0.01, "end_reason": "good_end", "t_event": None, "max_qd": 1.5},
         {"index": 1, "SING.det_s": 0.02, "end_reason": "refused", "end_by": "checker", "warnings": "why"}]


def _imports() -> None:
    global STUDY, PLAN, CONTEXTS, Located
    from orc.pipeline import compile_file
    from orc.sweep.grid import Located
    from orc.sweep.points import Study
    from orc.sweep.study import Plan

    spec = str(ROOT / "specs" / "shoulder_2.rt")
    STUDY = Study(spec, compile_file(spec), [], str(ROOT))
    PLAN = Plan(STUDY, [], [], [], ["max_qd", "max_pos_err"], [], {})
    CONTEXTS = [compile_file(str(ROOT / p)).context for p in ("tests/specs/faults.rt", "specs/examples/scara_joint_move.rt")]


def _check_located(problems: list[str]) -> None:
    """Every problem is a line of text; a diagnostic in an option's text has its own line and caret."""
    for p in problems:
        assert isinstance(p, str) and p, problems
        if isinstance(p, Located):
            assert re.match(r"--(grid|perturb)\[\d+\]:\d+:\d+: error: ", p), p


def _grid(option: str, texts: list[str]) -> None:
    """Several `--grid` (or `--perturb`) texts: parsed, their overlaps, then each checked."""
    from orc.sweep.grid import MAX_POINTS
    from orc.sweep.study import Options, _dims, _texts

    opt = Options(texts, random=0) if option == "--grid" else Options([], random=1, perturb=texts)
    parsed, problems = _texts(opt)
    _check_located(problems)
    for t in parsed:
        assert all(p.text for p in getattr(t, "values", ()))
        assert 0 <= getattr(t, "count", 0) <= MAX_POINTS
    if all(len(getattr(t, "values", ())) <= MAX_CHECKED_VALUES for t in parsed) and not problems:
        axes, _, more = _dims(STUDY, opt)
        _check_located(more)
        for a in axes:
            assert a.values and all(isinstance(c, str) for c in a.columns)


def _condition(texts: list[str]) -> None:
    from orc.sweep.results import TEXT_COLUMNS, parse_condition

    numeric = ["SING.det_s", "t_end", "t_event", "warnings", "max_qd"]
    for text in texts:
        try:
            c = parse_condition(text, numeric, list(TEXT_COLUMNS))
        except ValueError as err:
            assert str(err).startswith("--subject-to '"), err
            continue
        assert c.name in numeric + list(TEXT_COLUMNS)
        assert (c.number is None) == (c.name in TEXT_COLUMNS)
        assert c.number is None or c.value.isascii()  # `max_qd<５` is refused, not read as 5
        for r in _ROWS:
            assert isinstance(c.holds(r), bool)


def _columns(option: str, texts: list[str]) -> None:
    from orc.sweep.study import Options, _criteria

    for text in texts:
        fields = {"--metric": {"metric": text}, "--axes": {"axes": text}, "--pareto": {"pareto": text}}[option]
        conditions, problems = _criteria(Options([], **fields), PLAN)  # type: ignore[arg-type]
        assert not conditions and all(isinstance(p, str) for p in problems)
        if not problems and option != "--metric" and text:  # --axes "": the default axes
            x, y = text.split(",")
            assert x != y


def _numbers(option: str, texts: list[str]) -> None:
    from orc.ascii_numbers import argparse_int, argparse_ranged
    from orc.cli.sweep import _traces

    for text in texts:
        if option == "--trace":
            got = _traces(text)
            fields = [f.strip() for f in text.split(",") if f.strip()]
            assert isinstance(got, str) or all(re.fullmatch(r"[+-]?[0-9]+", f, re.ASCII) for f in fields), text
            continue
        try:
            value = (argparse_int if option == "--random" else argparse_ranged)(text)
        except argparse.ArgumentTypeError:
            continue
        assert text.strip().isascii(), (text, value)


def _inject(texts: list[str]) -> None:
    from orc.diagnostics import DiagnosticSink, render_all
    from orc.sim.inject import parse_injections, usage_errors

    sink = DiagnosticSink()
    sources: dict[str, Any] = {}
    if usage_errors(texts, sink, sources):
        render_all(sink.items, sources)
        return
    for ctx in CONTEXTS:
        sink = DiagnosticSink()
        sources = {}
        done = parse_injections(texts, ctx, sink, sources, (ctx.t_max_us, "the fuzzer's"))
        render_all(sink.items, sources)
        assert (done is None) == sink.has_errors
        for i in done or []:
            assert _SIM_ARGUMENT.fullmatch(i.argument()), i.argument()  # numbers only reach the simulator
            assert 0 <= i.from_us <= ctx.t_max_us and i.amount == i.amount


def run_one(data: bytes) -> None:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return  # argv arrives as text: the shell's bytes are decoded before argparse sees them
    if "\0" in text:
        return  # no argument can hold a NUL
    head, _, body = text.partition("\n")
    option = head if head in OPTIONS else OPTIONS[len(head) % len(OPTIONS)]
    texts = body.split("\n")[:MAX_TEXTS]
    if option in ("--grid", "--perturb"):
        _grid(option, texts)
    elif option == "--subject-to":
        _condition(texts)
    elif option in ("--metric", "--axes", "--pareto"):
        _columns(option, texts)
    elif option == "--inject":
        _inject(texts)
    else:
        _numbers(option, texts)


def main() -> None:
    fuzz_main(run_one, _imports)


if __name__ == "__main__":
    main()
else:
    _imports()
