"""Coverage-guided fuzz target (atheris, libFuzzer) over what orc reads back of a project
(issue 30, "the fuzzing reaches every surface"): each input is

- an `orc.toml`, through the project settings loader (`load_project`, `load_use_settings`):
  its mistakes must be diagnostics (a ProjectError) that render, each on one line and
  followed by its source line;
- a golden read back: written as the `summary.json`, `trace.csv`, `events.csv`, `code.sha256`,
  `orc-version` and a generated file of a recorded run, then compared with the run's outcome
  (orc/project/runner.py `check`, what `orc test` does after its build): every difference is a
  message, never an exception.

    python tests/fuzz/fuzz_project.py [libFuzzer options] CORPUS_DIR SEED_DIR...

A crash is any other exception. `run_one(data)` is the check itself, also used by
tests/test_fuzz_project.py to replay tests/fuzz/seeds_project/crashes/ without atheris.
"""
from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from fuzz_common import fuzz_main  # tests/fuzz/fuzz_common.py, beside this script

_WORK = Path(tempfile.mkdtemp(prefix="orc-fuzz-project-"))
_TOML = _WORK / "fuzzed" / "orc.toml"  # the input as a project file
_GOLDEN = _WORK / "golden"  # a recorded project whose goldens the input replaces
GOLDEN_FILES = ("summary.json", "trace.csv", "events.csv", "code.sha256", "orc-version", "code/task.cpp")
TRACE = "t,q1,state,events\n0,0.5,s1,\n0.01,0.25,s1,go\n"
DESCRIBED = {"columns": [{"name": "t", "unit": "s"}, {"name": "q1", "unit": "rad"},
                         {"name": "state", "unit": ""}, {"name": "events", "unit": ""}]}


def _imports() -> None:
    global ProjectError, load_project, load_use_settings, render_all, runner
    from orc.diagnostics import render_all
    from orc.project import runner
    from orc.project.config import ProjectError, load_project, load_use_settings


def _setup() -> None:
    """A project folder for the fuzzed orc.toml (a spec, a robot library folder) and a project
    with one run's goldens recorded."""
    for d in (_TOML.parent, _GOLDEN):
        (d / "specs").mkdir(parents=True, exist_ok=True)
        (d / "robots").mkdir(exist_ok=True)
        (d / "specs" / "a.rt").write_text("")
    (_GOLDEN / "orc.toml").write_text('[run.a]\nspec = "specs/a.rt"\n')
    project = load_project(_GOLDEN / "orc.toml")
    runner.record(project, _outcome(project))


def _outcome(project: Any) -> Any:
    return runner.Outcome(project.runs[0], files={"task.cpp": "const double k = 0.1;\n", "params.txt": "CO.Kp 400\n"},
                          trace=TRACE, events="t,state,events\n0,s1,\n0.01,s1,go\n",
                          summary={"end_reason": "good_end", "t_end": 0.3, "max_qd": [1.25]}, described=DESCRIBED)


def _check_toml(data: bytes) -> None:
    _TOML.write_bytes(data)
    for load in (load_project, load_use_settings):
        try:
            load(_TOML)
        except ProjectError as err:
            out = render_all(err.diagnostics, err.sources)
            assert err.diagnostics and "\x1b" not in out and "\0" not in out
            for d in err.diagnostics:
                assert "\n" not in d.message and d.span.line >= 1, d


def _check_goldens(data: bytes) -> None:
    folder = _GOLDEN / "goldens" / "a"
    for name in GOLDEN_FILES:
        (folder / name).write_bytes(data)
    project = load_project(_GOLDEN / "orc.toml")
    for update in (False, True):
        for difference in runner.check(project, _outcome(project), update):
            assert isinstance(difference.message, str) and difference.message, difference


def run_one(data: bytes) -> None:
    _check_toml(data)
    _check_goldens(data)


def main() -> None:
    # nothing here reads a spec: no front-end cache to fill (set for the fuzzing process only, never
    # in a test process that imports this file to replay an input)
    fuzz_main(run_one, _imports, include=("orc.project", "orc.diagnostics", "orc.files"), after=_setup,
              environ={"ORC_FRONT_CACHE": "0"})


if __name__ == "__main__":
    main()
else:
    _imports()
    _setup()
