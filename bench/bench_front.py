"""`make bench`: the front end and the build against the implementation before issue 16.

Rows, each measured side by side in this one run (alternating, best of REPEAT, so both sides see
the same load; CPU = user + system time of the process and its children, the fair measure on a
shared machine; wall as seen):

  orc check          `orc check specs/shoulder_2.rt`: now (grammar tables and compiled templates
                     cached, commands imported on use) vs BASELINE
  cached orc run     `orc run specs/shoulder_2.rt --quiet`, binary already built, simulation
                     included: now vs BASELINE
  build              a new task (shoulder 2 with a fresh comment in task.cpp) built with the
                     cached precompiled part vs as one translation unit (ORC_PRECOMPILED=0), same
                     code, same flags (-O2 -Wall -Wextra -Werror); plus the one-off cost of the
                     precompiled part itself

BASELINE is the tree of commit ORC_BENCH_BASELINE (default: the commit before issue 16's front
end work), extracted with `git archive` into a temporary folder; without git the baseline is
this tree with ORC_FRONT_CACHE=0. Python writes its bytecode (.pyc) as a user's install does.
The closed loop against a Pinocchio-backed build: bench_sim.py.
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


def side_by_side(label: str, cmd: list[str], now: tuple[Path, dict[str, str]],
                 then: tuple[Path, dict[str, str]]) -> None:
    best = {"now": (1e9, 1e9), "then": (1e9, 1e9)}
    for tree, extra in (now, then):
        env = {**os.environ, "PYTHONPATH": str(tree), **extra}
        timed(cmd, env, tree)  # warm-up: caches filled, a binary built
    for _ in range(REPEAT):
        for side, (tree, extra) in (("now", now), ("then", then)):
            env = {**os.environ, "PYTHONPATH": str(tree), **extra}
            cpu, wall = timed(cmd, env, tree)
            best[side] = (min(best[side][0], cpu), min(best[side][1], wall))
    (cn, wn), (ct, wt) = best["now"], best["then"]
    print(f"{label:16s} {cn:8.3f} {ct:8.3f} {ct / cn:7.2f}x {wn:8.3f} {wt:8.3f} {wt / wn:7.2f}x", flush=True)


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
        then = baseline_tree(Path(tmp))
        now = (ROOT, {})
        out = Path(tmp) / "run"
        print(f"{'':16s} {'CPU s':>8s} {'':8s} {'':8s} {'wall s':>8s}")
        print(f"{'':16s} {'now':>8s} {'before':>8s} {'ratio':>8s} {'now':>8s} {'before':>8s} {'ratio':>8s}")
        side_by_side("orc check", [py, "-m", "orc", "check", SPEC], now, then)
        side_by_side("cached orc run", [py, "-m", "orc", "run", SPEC, "-o", str(out), "--quiet"], now, then)
        build_row()
    print("targets: orc check and a cached orc run well under 0.3 s before the simulation starts; "
          "a new task's build under 5 s at -O2 on one core")
    return 0


if __name__ == "__main__":
    sys.exit(main())
