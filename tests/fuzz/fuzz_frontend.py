"""Coverage-guided fuzz target (atheris, libFuzzer) over the front end: the .rt parser and
checker (which builds the task's automaton), and the Esterel parser, kernel and automaton
builder with a short input sequence (issue 10, item 7).

    python tests/fuzz/fuzz_frontend.py [libFuzzer options] CORPUS_DIR SEED_DIR...

A crash is any exception other than a diagnostic (orc.diagnostics.CompileError), or an
output that is not well formed. `run_one(data)` is the check itself, also used by
tests/test_fuzz.py to replay tests/fuzz/regressions/ without atheris.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from fuzz_common import fuzz_main  # tests/fuzz/fuzz_common.py, beside this script

ROOT = Path(__file__).resolve().parents[2]
# small automata: the limits themselves are tested elsewhere; here they keep each input fast
# (set in the fuzzing process only: an import for the replay must not change the test run's)
SMALL_LIMITS = {"ORC_MAX_STATES": "300", "ORC_MAX_TRANSITIONS": "3000", "ORC_MAX_AUTOMATON_SECONDS": "2"}
_WORK = Path(tempfile.mkdtemp(prefix="orc-fuzz-"))
shutil.copytree(ROOT / "specs", _WORK / "specs")
_SPEC = _WORK / "specs" / "fuzz.rt"


def _imports() -> None:
    global CompileError, SourceFile, check_file, render_all, parse_module_file, build, parse_instants
    from orc.cli.esterel import parse_instants
    from orc.diagnostics import CompileError, render_all
    from orc.esterel.automaton import build
    from orc.pipeline import check_file
    from orc.source import SourceFile
    from orc.syntax.esterel_parser import parse_module_file


def _check_rt(text: str) -> None:
    _SPEC.write_text(text, encoding="utf-8")
    _program, sources, diagnostics = check_file(str(_SPEC), (), str(_WORK))
    out = render_all(diagnostics, sources)
    assert "\x1b" not in out and "\0" not in out


def _check_strl(text: str) -> None:
    src = SourceFile("fuzz.strl", text)
    try:
        modules = parse_module_file(src)
    except CompileError as err:
        render_all(err.diagnostics, {src.path: src})
        return
    for m in modules[:2]:
        try:
            a = build(m)
        except CompileError as err:
            render_all(err.diagnostics, {src.path: src})
            continue
        instants, errors = parse_instants("; " + " ".join(a.inputs[:2]) + ";", a.inputs)
        if not errors:
            a.run(instants)
        a.to_text()


def run_one(data: bytes) -> None:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return  # the loader refuses it (tests/test_frontend_cli.py)
    if "\0" in text:
        return
    _check_rt(text)
    if "module" in text:
        _check_strl(text)


def main() -> None:
    fuzz_main(run_one, _imports, environ=SMALL_LIMITS)


if __name__ == "__main__":
    main()
else:
    _imports()
