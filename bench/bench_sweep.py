"""`make bench`: studies at interactive speed (issue 16), ratios side by side in one run.

1. A rerun with a changed run-time parameter (`orc run --set SING.det_s=...`, the build cache
   warm: the binary is reused, the value goes through the parameter file) against the rebuild
   path (the same command on an empty cache: generate, C++ build, run: what every changed value
   cost before parameters were read at run time). Target: the rerun under 0.3 s wall.
2. A 1000-point sweep of shoulder 2 (10 x 10 x 10 over det_s, lambda_max, T_lambda; 3 s
   simulated each), `orc sweep -j 2`, build cached, checking and writing included, against the
   same runs as separate processes (`orc.sim.simulate.simulate` per point, measured on SAMPLE points
   and scaled). Target: under 30 s wall.
3. Sweep runs per second of the simulator's batch on 1 and 2 threads and on `--cluster local:2`
   (chunks on 2 Dask worker processes), against the separate processes.
4. The same 1000-point sweep with its build: a cache holding the runtime's and the robot's
   precompiled objects (left by 1.'s rebuild path) but not the task, so the task's translation
   unit is built. Target: under 30 s wall.
5. A vector study: 1000 random perturbations of the initial configuration (`--perturb
   'PR.q0=normal(0.002 rad)'`, each point a distinct q0, so each is checked by the checker), `-j 2`,
   and the checking of its points alone.
Wall times on this machine, whatever else runs on it: compare the ratios, not the seconds.
"""
from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SPEC = "specs/shoulder_2.rt"
GRID = ["--grid", "SING.det_s=0.005:0.03:10", "--grid", "TF.lambda_max=0.0005:0.02:10",
        "--grid", "TF.T_lambda=100ms:1s:10"]
SAMPLE = 40
PERTURB = "PR.q0=normal(0.002 rad)"


def _orc(args: list[str], cache: str | None = None) -> float:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    if cache is not None:
        env["ORC_CACHE_DIR"] = cache
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "orc", *args], cwd=ROOT, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"orc {' '.join(args)} failed:\n{r.stderr}")
    return time.perf_counter() - t0


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def rerun_vs_rebuild(out: Path) -> Path:
    """Returns the cache the rebuild path filled (the precompiled parts and this task)."""
    _orc(["run", SPEC, "--quiet", "-o", str(out / "warm")])  # the binary in the cache
    rerun = min(_orc(["run", SPEC, "--quiet", "--set", f"SING.det_s=0.0{k + 1}", "-o", str(out / "r")])
                for k in range(3))
    empty = out / "cache"
    empty.mkdir()
    rebuild = _orc(["run", SPEC, "--quiet", "--set", "SING.det_s=0.02", "-o", str(out / "b")], str(empty))
    print(f"  rerun with a changed run-time parameter   {rerun:8.2f} s wall")
    print(f"  rebuild path (empty cache: build + run)   {rebuild:8.2f} s wall   ratio {rebuild / rerun:6.1f}x")
    return empty


def sweep_with_build(out: Path, cache: Path) -> None:
    for entry in cache.iterdir():  # the task's binary goes; the precompiled runtime and robot stay
        if (entry / "task").is_file():
            shutil.rmtree(entry)
    wall = _orc(["sweep", SPEC, *GRID, "-j", "2", "-o", str(out / "with_build")], str(cache))
    print(f"  orc sweep, 1000 points, -j 2, build included  {wall:8.2f} s wall   "
          f"(target under 30 s: {'met' if wall < 30 else 'MISSED'})")


def vector_study(out: Path) -> None:
    from orc.pipeline import compile_file
    from orc.sweep.points import Study
    from orc.sweep.study import Options, prepare

    compiled = compile_file(SPEC)
    t0 = time.perf_counter()
    plan = prepare(Study(SPEC, compiled, [], str(ROOT)), Options([], 1000, 1, perturb=[PERTURB]))
    checked = time.perf_counter() - t0
    assert not isinstance(plan, list), plan
    wall = _orc(["sweep", SPEC, "--random", "1000", "--seed", "1", "--perturb", PERTURB, "-j", "2",
                 "-o", str(out / "vector")])
    print(f"  checking 1000 perturbed q0 points (prepare)   {checked:8.2f} s")
    print(f"  orc sweep --perturb PR.q0, 1000 points, -j 2  {wall:8.2f} s wall, {1000 / wall:7.1f} runs/s")


def separate_runs_per_s(out: Path) -> float:
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate
    from orc.sweep.grid import grid_points, parse_axis
    from orc.sweep.local import run_chunk
    from orc.sweep.points import Study

    os.chdir(ROOT)
    compiled = compile_file(SPEC)
    binary, _ = build(compiled.files)
    study = Study(SPEC, compiled, [], str(ROOT))
    axes = [a for a in (study.axis(parse_axis(GRID[i + 1]))[0] for i in range(0, len(GRID), 2)) if a]
    t0 = time.perf_counter()
    every = [study.block(p) for p in grid_points(axes)]
    checked = time.perf_counter() - t0
    t0 = time.perf_counter()
    for i, b in enumerate(every[:SAMPLE]):
        simulate(binary, out / "sep" / str(i), quiet=True, params=b)
    separate = SAMPLE / (time.perf_counter() - t0)
    print(f"  checking the 1000 points and writing their blocks   {checked:6.2f} s")
    for jobs in (1, 2):  # the simulator's --batch alone, one chunk of 1000 runs
        t0, cpu0 = time.perf_counter(), _children_cpu()
        run_chunk(str(binary), [(i, b, False) for i, b in enumerate(every)], jobs)
        wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
        # the CPU time tells contention between the threads apart from a machine busy elsewhere
        print(f"  simulator --batch, 1000 runs, {jobs} thread(s)         {wall:6.2f} s wall, {1000 / wall:7.1f} runs/s"
              f"   ratio {1000 / wall / separate:5.1f}x   ({cpu:5.2f} s CPU)")
    return separate


def sweeps(out: Path, separate: float) -> None:
    rows = []
    for label, extra in (("1 thread", ["-j", "1"]), ("2 threads", ["-j", "2"]), ("--cluster local:2", ["--cluster", "local:2"])):
        wall = _orc(["sweep", SPEC, *GRID, "-o", str(out / label.replace(" ", "_")), *extra])
        rows.append((label, wall))
    print(f"  separate processes                         {separate:8.1f} runs/s   (1000 runs: {1000 / separate:6.1f} s)")
    for label, wall in rows:
        print(f"  orc sweep, 1000 points, {label:<18} {wall:8.2f} s wall, {1000 / wall:7.1f} runs/s   "
              f"ratio {1000 / wall / separate:5.1f}x")


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="orc-bench-sweep-") as tmp:
        out = Path(tmp)
        print("bench_sweep: shoulder 2")
        cache = rerun_vs_rebuild(out)
        sweeps(out, separate_runs_per_s(out))
        sweep_with_build(out, cache)
        vector_study(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
