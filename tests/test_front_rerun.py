"""A rerun with a changed run-time value (issue 16 item 2): the spec is checked again by the whole
checker, its numeric kernels and syntax trees read from the memo (orc/memo.py,
orc/syntax/tree_memo.py), and the generated code of a task of the same structure reused
(orc/result_cache/structure.py). Every shortcut is compared with the full path it replaces.
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import os
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from front_projects import shoulder_project

from orc import memo, memo_store, pipeline
from orc.cli import arguments as cli
from orc.cli.compile import compile_args
from orc.diagnostics import DiagnosticSink, render
from orc.pipeline import check_file
from orc.result_cache import run_plan as front_plan
from orc.source import SourceFile
from orc.syntax import tree_memo
from orc.syntax.loader import load
from orc.syntax.tree_memo import syntax_tree

ROOT = Path(__file__).resolve().parent.parent
SPEC = "specs/shoulder_2.rt"


@pytest.fixture()
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    return shoulder_project(tmp_path, monkeypatch)


class Counter:
    """Counts the calls of `module.name` and passes them on."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, module: Any, name: str) -> None:
        self.calls = 0
        real = getattr(module, name)

        def counted(*args: Any, **kwargs: Any) -> Any:
            self.calls += 1
            return real(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)


def _run_args(sets: list[str]) -> argparse.Namespace:
    return cli.build_parser("run").parse_args(["run", SPEC, "--quiet"] + [a for s in sets for a in ("--set", s)])


def _full_files(sets: list[str], monkeypatch: pytest.MonkeyPatch) -> dict[str, str]:
    """The generated files of the full path: the compiler, no cache (context.json aside, as the
    plan keeps them)."""
    with monkeypatch.context() as m:
        m.setenv("ORC_FRONT_CACHE", "0")
        compiled = compile_args(_run_args(sets))
    assert not isinstance(compiled, int)
    return {k: v for k, v in compiled.files.items() if k != "context.json"}


def _random_sets(rng: random.Random) -> list[str]:
    """Run-time values of shoulder 2: det_s, lambda_max, T_lambda and the via frames' positions."""
    x = rng.uniform(-0.14, -0.12)
    via = (f"[[[0.0, 0.0, 1.0, {x!r}], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]], "
           "[[0.0, 0.0, 1.0, 0.13], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]], "
           "[[0.0, -1.0, 0.0, 0.13], [0.0, 0.0, 1.0, 0.399], [-1.0, 0.0, 0.0, 0.449]]]")
    sets = [f"SING.det_s={rng.uniform(0.005, 0.04)!r}", f"TF.lambda_max={rng.uniform(0.0005, 0.05)!r}",
            f"TF.T_lambda={rng.randint(100, 900)} ms"]
    if rng.random() < 0.5:
        sets.append(f"TG.via={via}")
    if rng.random() < 0.5:  # the run's time limit changes with them
        sets.append(f"TG.durations=[{rng.uniform(1.2, 1.8)!r} s, {rng.uniform(1.2, 1.8)!r} s]")
    return sets


def test_new_run_time_values_reuse_the_code_and_equal_the_full_path(project: Path,
                                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    """For random run-time values: the plan's files (code, params.txt, trace.json) equal the
    compiler's, and the templates ran only for the first value (the structure is known after)."""
    compiled = Counter(monkeypatch, pipeline, "compile_checked")
    rng = random.Random(16)
    for i in range(6):
        sets = _random_sets(rng)
        before = compiled.calls
        plan = front_plan.run_plan(_run_args(sets), compile_args)
        assert not isinstance(plan, int)
        assert compiled.calls - before == (i == 0), (i, sets)  # the first value compiled, the others reused
        assert plan.files == _full_files(sets, monkeypatch), sets
        assert plan.rebuild_reason(True) == " (--set of run-time parameters only: no rebuild)"


def test_no_template_reads_the_time_limit(project: Path) -> None:
    """The structure's key leaves the context's t_max_us out (orc/result_cache/structure.py): the code
    generated with another one is the same."""
    import dataclasses

    from orc.result_cache.structure import VALUE_FILES

    c = pipeline.compile_file(SPEC)
    other = dataclasses.replace(c.context, t_max_us=c.context.t_max_us * 3 + 12345)
    files = pipeline.generate_files(c.task, other, c.esterel, c.automaton)
    assert {k: v for k, v in files.items() if k not in VALUE_FILES} == {
        k: v for k, v in c.files.items() if k not in VALUE_FILES}


STRUCTURAL = "JD.model=full"  # a word choosing the code


def test_a_structural_change_is_compiled_and_says_so(project: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    compiled = Counter(monkeypatch, pipeline, "compile_checked")
    first = front_plan.run_plan(_run_args(["SING.det_s=0.02"]), compile_args)
    changed = front_plan.run_plan(_run_args(["SING.det_s=0.021", STRUCTURAL]), compile_args)
    assert not isinstance(first, int) and not isinstance(changed, int)
    assert compiled.calls == 2
    assert any(changed.files.get(k) != v for k, v in first.files.items() if k not in ("params.txt", "trace.json"))
    assert changed.files == _full_files(["SING.det_s=0.021", STRUCTURAL], monkeypatch)
    assert "JD.model: structural, rebuilt" in changed.rebuild_reason(False)


def test_a_rerun_writes_what_the_full_path_writes(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """`orc run` of a new value, its code reused: the same trace, parameters and summary as the
    same run with the cache off."""
    def outputs(out: Path) -> dict[str, Any]:
        summary = json.loads((out / "summary.json").read_text())
        summary.pop("sim_wall_s")
        return {name: (out / name).read_bytes() for name in ("trace.csv", "params.txt", "trace.json")} | summary

    base = ["run", SPEC, "--quiet", "--set", "SING.det_s=0.0213"]
    assert cli.main(["run", SPEC, "--quiet", "--set", "SING.det_s=0.0212", "-o", str(tmp_path / "a")]) == 0
    compiled = Counter(monkeypatch, pipeline, "compile_checked")
    assert cli.main(base + ["-o", str(tmp_path / "b")]) == 0 and compiled.calls == 0
    monkeypatch.setenv("ORC_FRONT_CACHE", "0")
    assert cli.main(base + ["-o", str(tmp_path / "c")]) == 0 and compiled.calls == 1
    capsys.readouterr()
    assert outputs(tmp_path / "b") == outputs(tmp_path / "c")


def test_a_rerun_imports_no_numpy_nor_the_templates(project: Path) -> None:
    """The modules a rerun with a new det_s loads: the checker and lark, no numpy (its kernels
    are memoized), no jinja2 nor automaton (the code and the behaviour check are kept)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("ORC_FRONT_CACHE", None)
    argv = [sys.executable, "-c", "import sys; from orc import cli; cli.main(sys.argv[1:]); "
            "print(' '.join(sorted(sys.modules)))", "run", SPEC, "-o", str(project / "out"), "--quiet", "--set"]
    first = subprocess.run(argv + ["SING.det_s=0.0231"], cwd=project, env=env, capture_output=True, text=True,
                           timeout=600)
    assert first.returncode == 0, first.stderr
    second = subprocess.run(argv + ["SING.det_s=0.0232"], cwd=project, env=env, capture_output=True, text=True,
                            timeout=600)
    assert second.returncode == 0, second.stderr
    loaded = set(second.stdout.split())
    assert {"orc.check.program", "lark", "orc.codegen.context"} <= loaded  # checked, its context built
    for heavy in ("numpy", "jinja2", "orc.esterel.automaton", "orc.model.header"):
        assert heavy not in loaded, heavy
    assert b"SING.det_s 1 0.0232" in (project / "out" / "params.txt").read_bytes()


# ---------------------------------------------------------------- the memo
@pytest.fixture()
def kept(tmp_path: Path) -> memo.MemoStore:
    return memo.MemoStore(tmp_path / "memo", "test-context")


def _rendered(path: str, memory: memo.MemoStore | None) -> str:
    with memo.active(memory):
        _, sources, diagnostics = check_file(path)
    return "\n".join(render(d, sources) for d in diagnostics)


GOLDEN_CASES = ("robot_inertia.robot", "robot_singular_mass.robot", "values_frame_not_rotation.rt",
                "precondition_start_far.rt")


@pytest.mark.parametrize("case", GOLDEN_CASES)
def test_a_memo_hit_gives_the_diagnostics_of_the_computation(case: str, kept: memo.MemoStore,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """The checks whose numbers come from a kernel (inertia, mass matrix, frames, FK of q0):
    computed, kept, read back (no kernel runs) and without the memo, the same diagnostics."""
    path = str(ROOT / "tests" / "diagnostics" / case)
    computed = _rendered(path, kept)
    assert computed and kept.seen  # it has diagnostics, and kernels were memoized
    puts = Counter(monkeypatch, memo.MemoStore, "put")
    again = memo.MemoStore(kept.folder, kept.context)  # a new process: from the files only
    assert _rendered(path, again) == computed and puts.calls == 0
    assert _rendered(path, None) == computed


def test_memoized_equals_the_kernel_and_refuses_inexact_inputs(kept: memo.MemoStore) -> None:
    import decimal

    import numpy as np

    from orc.check.robot import inertia_problem
    from orc.check.values import frame_product

    b = ((0.0, -1.0, 0.0, 0.1), (1.0, 0.0, 0.0, 0.2), (0.0, 0.0, 1.0, 0.3))
    square = np.vstack([np.array(b), [0.0, 0.0, 0.0, 1.0]])
    with memo.active(kept):
        first = memo.memoized(frame_product, b, b)
    with memo.active(memo.MemoStore(kept.folder, kept.context)):
        assert memo.memoized(frame_product, b, b) == first == (square @ square)[:3].tolist()
    with memo.active(kept):
        assert memo.memoized(inertia_problem, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 3.0))) == (
            "inertia tensor is not physical: its principal moments break the triangle inequality")
    for inexact in (np.float64(1.0), decimal.Decimal("1"), type("S", (str,), {})("x"), {1: 2}.keys()):
        with pytest.raises(TypeError):
            memo.canonical(inexact)
    texts = [json.dumps(memo.canonical(x)) for x in ((1, 1.0, True), [1, 1.0, True], 1, 1.0, True, -0.0, 0.0)]
    assert len(set(texts)) == len(texts)


def test_a_damaged_memo_entry_is_computed_again(kept: memo.MemoStore) -> None:
    from orc.check.values import nearest_rotation

    rows = [(0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)]
    with memo.active(kept):
        right = memo.memoized(nearest_rotation, rows)
    (entry,) = kept.folder.glob("*.json")
    entry.write_text(entry.read_text().replace("-1.0", "-2.0"))  # its checksum no longer holds
    with memo.active(memo.MemoStore(kept.folder, kept.context)):
        assert memo.memoized(nearest_rotation, rows) == right == nearest_rotation(rows)


def test_a_kept_syntax_tree_equals_the_parse(kept: memo.MemoStore, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every spec, example and test spec (behaviours, procedures, errors): the files' trees read
    back from the memo equal a fresh parse, and so do the load's diagnostics."""
    specs = sorted(p for top in ("specs", "examples", "tests") for p in (ROOT / top).glob("**/*.rt"))
    assert len(specs) >= 100
    parses = Counter(monkeypatch, tree_memo, "parsed")
    for spec in specs:
        fresh_sink, again_sink = DiagnosticSink(), DiagnosticSink()
        fresh = load(str(spec), fresh_sink)
        with memo.active(kept):
            load(str(spec), DiagnosticSink())
        before = parses.calls
        with memo.active(memo.MemoStore(kept.folder, kept.context)):
            again = load(str(spec), again_sink)
        assert again.files == fresh.files and again_sink.items == fresh_sink.items, spec
        syntax_errors = any("syntax" in d.message or "expected" in d.message for d in fresh_sink.items)
        assert parses.calls == before or syntax_errors, spec  # every tree read back, none parsed
    src = SourceFile("x.rt", "robot R {\n")  # a syntax error: raised every time, never kept
    for _ in range(2):
        with memo.active(kept), pytest.raises(Exception) as err:
            syntax_tree(src)
        assert type(err.value).__name__ == "CompileError"


def test_the_cached_runs_of_the_goldens_print_them(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The diagnostics goldens of the kernels' checks, run twice through the command line (the
    second reads every kernel and tree from the memo): both print the golden."""
    spec = importlib.util.spec_from_file_location("golden_diagnostics", ROOT / "scripts" / "golden_diagnostics.py")
    golden = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(golden)  # type: ignore[union-attr]
    monkeypatch.delenv("ORC_FRONT_CACHE", raising=False)
    monkeypatch.setattr(memo_store, "folder", lambda: tmp_path / "front")
    for case in (c for c in golden.cases() if c.name in GOLDEN_CASES):
        expected = golden.golden_path(case).read_text(encoding="utf-8")
        assert golden.run_case(case)[0] == expected
        puts = Counter(monkeypatch, memo.MemoStore, "put")
        assert golden.run_case(case)[0] == expected and puts.calls == 0, case.name


def test_the_automaton_limits_of_the_environment_are_not_forgotten(project: Path, monkeypatch: pytest.MonkeyPatch,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """The behaviour check is memoized when it builds; a smaller ORC_MAX_STATES (an input of
    that check) is checked again, and refused."""
    assert cli.main(["check", SPEC]) == 0
    monkeypatch.setenv("ORC_MAX_STATES", "2")
    assert cli.main(["check", SPEC, "--set", "SING.det_s=0.02"]) == 1
    assert "more than 2 states" in capsys.readouterr().err
