"""`make bench`: the front end and the build, against the implementation before issue 16.

Rows, each measured side by side in this one run (alternating, best of REPEAT, so every side
sees the same load; CPU = user + system time of the process and its children, the fair measure
on a shared machine; wall as seen):

  orc check       `orc check specs/shoulder_2.rt`: now (the front-end cache answers, orc/result_cache/)
                  vs this tree with ORC_FRONT_CACHE=0 vs BASELINE
  cached orc run  `orc run specs/shoulder_2.rt --quiet`, binary built, simulation included
  new value       `orc run ... --set SING.det_s=<a value never run before>`: now (the whole
                  checker, its numeric kernels and the files' syntax trees read from the memo, the
                  code of the same structure reused, binary reused: run-time parameter) vs
                  ORC_FRONT_CACHE=0 vs BASELINE, where the value is compiled in: the rebuild path
  new q0          `orc run ... --set PR.q0=<a configuration never run before>`: a value whose checks
                  need numpy (FK of q0: a memo miss); now vs ORC_FRONT_CACHE=0
  simulator alone the built binary run by itself with the same files: what the rows above spend
                  after the front end ("before the simulation starts" = row - this)
  build           a new task (shoulder 2 with a fresh comment in task.cpp) built with the cached
                  precompiled part vs as one translation unit (ORC_PRECOMPILED=0), same code, same
                  flags (-O2 -Wall -Wextra -Werror); plus the one-off cost of the precompiled part

BASELINE is the tree of commit ORC_BENCH_BASELINE (default: the commit before issue 16's front
end and run-time parameter work), extracted with `git archive` into a temporary folder; without
git that column is this tree with ORC_FRONT_CACHE=0 again. Python writes its bytecode (.pyc) as
a user's install does. The closed loop against a Pinocchio-backed build: bench_sim.py.
"""
from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
import uuid
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from sim_runs import files  # noqa: E402

REPEAT = int(os.environ.get("ORC_BENCH_REPEAT", "3"))
BASELINE = os.environ.get("ORC_BENCH_BASELINE", "c402830")
SPEC = "specs/shoulder_2.rt"


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd: list[str], env: dict[str, str], cwd: Path) -> tuple[float, float]:
    """(CPU s, wall s) of one run of `cmd`, which must succeed."""
    c0, t0 = _children_cpu(), time.perf_counter()
    subprocess.run(cmd, cwd=cwd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return _children_cpu() - c0, time.perf_counter() - t0


def baseline_tree(tmp: Path) -> tuple[Path, dict[str, str]]:
    """The folder to run the baseline from and its extra environment."""
    tree = tmp / "baseline"
    tree.mkdir()
    try:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", BASELINE, "orc", "grammar", "templates",
                                  "specs"], capture_output=True, check=True, timeout=120).stdout
        subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True, timeout=120)
        return tree, {}
    except (OSError, subprocess.SubprocessError):
        print(f"(no git tree of {BASELINE}: the baseline is this tree with ORC_FRONT_CACHE=0)")
        return ROOT, {"ORC_FRONT_CACHE": "0"}


Side = tuple[Path, dict[str, str]]  # the tree to run from, its extra environment


NEW_DET_S = "SING.det_s=0.01{}"  # `fresh` values: a front-end miss each
NEW_Q0 = "PR.q0=[0.0, -1.57, 1.57, 0.0, -1.57, 0.000{}] rad"


def side_by_side(label: str, cmd: list[str], sides: list[Side], fresh: str = "") -> list[float]:
    """Print one row: CPU and wall of each side (best of REPEAT) and the ratios to the first;
    `fresh`: each run sets `--set fresh.format(n)`, a value never run before (a front-end miss).
    The best wall times, first side first."""
    best = [(1e9, 1e9) for _ in sides]
    tag = uuid.uuid4().int % 10**6  # values this benchmark never ran before, even in a kept cache
    values = iter(fresh.format(f"{tag:06d}{i:03d}") for i in range(1, 1000))

    def once(i: int) -> tuple[float, float]:
        tree, extra = sides[i]
        env = {**os.environ, "PYTHONPATH": str(tree), **extra}
        return timed(cmd + (["--set", next(values)] if fresh else []), env, tree)

    for i in range(len(sides)):
        once(i)  # warm-up: caches filled, a binary built
    for _ in range(REPEAT):
        for i in range(len(sides)):
            cpu, wall = once(i)
            best[i] = (min(best[i][0], cpu), min(best[i][1], wall))
    cpus = " ".join(f"{c:8.3f}" for c, _ in best) + " " + " ".join(f"{c / best[0][0]:7.2f}x" for c, _ in best[1:])
    walls = " ".join(f"{w:8.3f}" for _, w in best) + " " + " ".join(f"{w / best[0][1]:7.2f}x" for _, w in best[1:])
    print(f"{label:16s} {cpus}  | {walls}", flush=True)
    return [w for _, w in best]


def startup_row(py: str) -> None:
    """The interpreter's own start: with `site` (this venv's .pth files: the editable install's
    finder, cmeel's), without it (-S), and importing orc's command line (what every command pays)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for label, cmd in (("python", [py, "-c", "pass"]), ("python -S", [py, "-S", "-c", "pass"]),
                       ("import orc.cli", [py, "-c", "import orc.cli"])):
        best = (1e9, 1e9)
        for _ in range(REPEAT + 2):
            cpu, wall = timed(cmd, env, ROOT)
            best = (min(best[0], cpu), min(best[1], wall))
        print(f"{label:16s} {best[0]:8.3f}{'':36s}| {best[1]:8.3f}", flush=True)


def simulator_row(py: str, out: Path) -> None:
    """The built binary alone, with the files `orc run` gives it: the part of a run after orc."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    told = subprocess.run([py, "-m", "orc", "run", SPEC, "-o", str(out)], cwd=ROOT, env=env,
                          capture_output=True, text=True, check=True).stderr
    binary = next(w for line in told.splitlines() if line.startswith("orc: reusing") for w in line.split()[2:3])
    cmd = [binary, "--trace", str(out / "t.csv"), "--summary", str(out / "s.json"), "--params",
           str(out / "params.txt"), "--quiet"]
    best = (1e9, 1e9)
    for _ in range(REPEAT + 1):
        cpu, wall = timed(cmd, env, ROOT)
        best = (min(best[0], cpu), min(best[1], wall))
    print(f"{'simulator alone':16s} {best[0]:8.3f}{'':36s}| {best[1]:8.3f}", flush=True)


def build_row() -> None:
    from orc.sim import build as build_mod

    base = files("shoulder_2")

    def fresh() -> dict[str, str]:
        return {**base, "task.cpp": base["task.cpp"] + f"// bench {uuid.uuid4().hex}\n"}

    os.environ["ORC_CACHE_DIR"] += "-build"  # a cache without the precompiled part yet
    c0, t0 = _children_cpu(), time.perf_counter()
    build_mod.build(fresh())  # the precompiled part of this robot and toolchain, once
    print(f"{'precompiled part':16s} {_children_cpu() - c0:8.2f} {'':8s} {'':8s} "
          f"{time.perf_counter() - t0:8.2f}   (once per robot and toolchain, with its first task)")
    best = {"1": (1e9, 1e9), "0": (1e9, 1e9)}
    for _ in range(REPEAT):
        for mode in ("1", "0"):
            os.environ["ORC_PRECOMPILED"] = mode
            c0, t0 = _children_cpu(), time.perf_counter()
            build_mod.build(fresh())
            cpu, wall = _children_cpu() - c0, time.perf_counter() - t0
            best[mode] = (min(best[mode][0], cpu), min(best[mode][1], wall))
    os.environ.pop("ORC_PRECOMPILED")
    (cn, wn), (ct, wt) = best["1"], best["0"]
    print(f"{'build (task)':16s} {cn:8.2f} {ct:8.2f} {ct / cn:7.2f}x {wn:8.2f} {wt:8.2f} {wt / wn:7.2f}x")


def main() -> int:
    os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
    py = sys.executable
    with tempfile.TemporaryDirectory(prefix="orc-bench-front-") as tmp:
        os.environ["ORC_CACHE_DIR"] = str(Path(tmp) / "cache")  # nothing of another run reused
        sides = [(ROOT, {}), (ROOT, {"ORC_FRONT_CACHE": "0"}), baseline_tree(Path(tmp))]
        out = Path(tmp) / "run"
        print(f"{'':16s} {'CPU s':>8s}{'':44s}| {'wall s':>8s}")
        print(f"{'':16s} {'now':>8s} {'cache=0':>8s} {'before':>8s} {'ratio':>8s} {'ratio':>8s}  | "
              f"{'now':>8s} {'cache=0':>8s} {'before':>8s} {'ratio':>8s} {'ratio':>8s}")
        side_by_side("orc check", [py, "-m", "orc", "check", SPEC], sides)
        side_by_side("cached orc run", [py, "-m", "orc", "run", SPEC, "-o", str(out), "--quiet"], sides)
        side_by_side("new value", [py, "-m", "orc", "run", SPEC, "-o", str(out), "--quiet"], sides, NEW_DET_S)
        side_by_side("new q0", [py, "-m", "orc", "run", SPEC, "-o", str(out), "--quiet"], sides[:2], NEW_Q0)
        simulator_row(py, out)
        startup_row(py)
        build_row()
    print("targets: orc check and a cached orc run well under 0.3 s before the simulation starts; a rerun "
          "with a changed run-time parameter under 0.3 s wall; a new task's build under 5 s at -O2 on one core")
    return 0


if __name__ == "__main__":
    sys.exit(main())
