"""`orc check` against the size of the task (issue 30, finding 17): the growth of its time.

Generates tasks of N extra modules of a library class fed by the plant (`plain`), of N
observers each emitting an event handled as a T3 (`events`: the task's automaton grows with
them), of N via frames (`via`: TG.via through N frames, TG.durations of N - 1 segments), and
an orc.toml of N runs with an error each (`toml`: validated, located and rendered). For each
size it checks the text in this process (ORC_FRONT_CACHE=0: the checker itself, not the
front-end cache; orc/check/size.py's bounds lifted, to see the growth past them) and prints,
for each doubling N -> 2N, the ratio t(2N) / t(N) of CPU times measured side by side (the two
sizes alternated, the best of REPEAT each). Linear work gives about 2, quadratic about 4; the
absolute times depend on the machine and are not the result.

    .venv/bin/python bench/bench_check_scaling.py [--sizes 500,1000,2000] [--repeat 3]
        [--kinds plain,events,via,toml]

tests/test_check_scaling.py uses `plain_spec`, `module_spec`, `via_spec` and `toml_errors` for
its counting checks (no timing in tests).
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "specs" / "common" / "se3_tracking.rt"
ROBOT = ROOT / "specs" / "robots" / "aid_v5.robot"
FRAMES = ("[[0.0, 0.0, 1.0, -0.13], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]]",
          "[[0.0, 0.0, 1.0, 0.13], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]]")
PARAMS = """  PR.q0 = [0.0, -1.57, 1.57, 0.0, -1.57, 0.0] rad;
  SING.det_s = 0.025;
  TF.lambda_max = 0.001;
  TF.T_lambda = 600 ms;
"""


def _task(extra_modules: str, extra_lines: str, via: str, durations: str) -> str:
    """The template as a task of its own, with the extra text inside it; default durations of 1
    us so that thousands of modules stay schedulable on one processor."""
    text = TEMPLATE.read_text().replace('use "../robots/aid_v5.robot";', 'use "robots/aid_v5.robot";')
    text = text.replace("template robot_task SE3Tracking", "robot_task Big")
    text = text.replace("default: period 10 ms, duration 100 us", "default: period 10 ms, duration 1 us")
    head, tail = text.rsplit("  // ---- logical behaviour", 1)
    body = f"  TG.via = [{via}];\n  TG.durations = [{durations}];\n{PARAMS}"
    return f"{head}{extra_modules}{body}  // ---- logical behaviour{tail.rstrip()[:-1]}{extra_lines}}}\n"


def module_spec(n: int) -> str:
    """The task with n more observers, n more connections and n more events (each T3)."""
    mods = "".join(f"  observer L{i} : OBS_BUT {{ in q: jointvec; margin = 0.001 rad; emits lim{i}; }}\n"
                   f"  PR.q -> L{i}.q : async/async;\n" for i in range(n))
    handled = "".join(f"  exception lim{i} : T3;\n" for i in range(n))
    return _task(mods, handled, ", ".join(FRAMES), "1.5 s")


def plain_spec(n: int) -> str:
    """The task with n more modules of a library class (KIN, no events), each fed by PR.q."""
    mods = "".join(f"  module K{i} : KIN {{ in q: jointvec; out x: frame; out o4: vec3; }}\n"
                   f"  PR.q -> K{i}.q : async/async;\n" for i in range(n))
    return _task(mods, "", ", ".join(FRAMES), "1.5 s")


def via_spec(n: int) -> str:
    """The task whose trajectory goes back and forth through n via frames."""
    via = ", ".join(FRAMES[i % 2] for i in range(n))
    return _task("", "", via, ", ".join(["1 s"] * (n - 1)))


def toml_errors(n: int) -> str:
    """An orc.toml of n runs, each with an error (an unknown key)."""
    return "".join(f'[run.r{i}]\nspec = "task.rt"\nbogus{i} = 1\n' for i in range(n))


def write_project(folder: Path, spec: str, toml: str | None = None) -> Path:
    (folder / "robots").mkdir(parents=True, exist_ok=True)
    shutil.copy(ROBOT, folder / "robots" / ROBOT.name)
    (folder / "task.rt").write_text(spec)
    if toml is not None:
        (folder / "orc.toml").write_text(toml)
    return folder / "task.rt"


def check_time(folder: Path) -> float:
    """CPU seconds of `orc check task.rt` in `folder` (load, check, the automaton), diagnostics rendered."""
    from orc.diagnostics import render_all
    from orc.pipeline import check_file

    here = os.getcwd()
    os.chdir(folder)
    try:
        start = time.process_time()
        _program, sources, diagnostics = check_file("task.rt")
        render_all(diagnostics, sources)
        return time.process_time() - start
    finally:
        os.chdir(here)


def toml_time(folder: Path) -> float:
    """CPU seconds of reading orc.toml in `folder` and rendering its errors (`orc test` before any run)."""
    from orc.diagnostics import render_all
    from orc.project.config import ProjectError, load_project

    start = time.process_time()
    try:
        load_project(folder / "orc.toml")
    except ProjectError as err:
        render_all(err.diagnostics, err.sources)
    return time.process_time() - start


Make = Callable[[int], tuple[str, str | None]]
KINDS: dict[str, tuple[Make, Callable[[Path], float]]] = {
    "plain": (lambda n: (plain_spec(n), None), check_time),
    "events": (lambda n: (module_spec(n), None), check_time),
    "via": (lambda n: (via_spec(n), None), check_time),
    "toml": (lambda n: (module_spec(0), toml_errors(n)), toml_time),
}


def lift_bounds() -> None:
    """orc/check/size.py's bounds out of the way: the benchmark measures the growth past them."""
    from orc.check import size as check_size

    check_size.MAX_MODULES = check_size.MAX_EVENTS = check_size.MAX_LIST_ITEMS = 10**9
    sys.setrecursionlimit(100_000)  # the automaton's BDDs recurse once per signal


def ratio(kind: str, n: int, repeat: int, root: Path) -> float:
    """t(2n) / t(n) for `kind`, the two sizes measured alternately, the best of `repeat` each."""
    make, measure = KINDS[kind]
    folders = []
    for size in (n, 2 * n):
        spec, toml = make(size)
        folders.append(write_project(root / f"{kind}-{size}", spec, toml))
    best = [float("inf"), float("inf")]
    for _ in range(repeat):
        for i, task in enumerate(folders):
            best[i] = min(best[i], measure(task.parent))
    return best[1] / best[0]


def main() -> int:
    os.environ["ORC_FRONT_CACHE"] = "0"  # the checker, not its cache (read at each check); here, not
    # on import: tests/test_check_scaling.py imports this file, and the tests after it need the cache
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", help="N of each doubling, for every kind (default: 500,1000,2000; "
                                    "events: 64,128, up to the bound of 256)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--kinds", default=",".join(KINDS))
    args = ap.parse_args()
    lift_bounds()
    print("t(2N) / t(N), CPU time side by side (about 2: linear, 4: quadratic)")
    with tempfile.TemporaryDirectory() as tmp:
        for kind in args.kinds.split(","):
            check_time(write_project(Path(tmp) / "warm", plain_spec(1)).parent)  # imports, grammar
            sizes = args.sizes or ("64,128" if kind == "events" else "500,1000,2000")
            cells = [f"{n}->{2 * n}: {ratio(kind, n, args.repeat, Path(tmp)):.2f}" for n in map(int, sizes.split(","))]
            print(f"  {kind:<7} " + "   ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
