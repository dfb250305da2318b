"""`orc check` against the size of the task (issue 30, finding 17): time per size, and the ratios.

Generates tasks of N extra modules (the SE(3) tracking task of specs/common/se3_tracking.rt
with N joint-limit observers, each connected to PR.q and emitting an event handled as T3), of N
via points (TG.via through N frames, TG.durations of N - 1 segments), and an orc.toml with N
errors, then times `orc check` / `orc test --list` (ORC_FRONT_CACHE=0: the checker itself, not
the front-end cache) at each N, best of REPEAT in CPU seconds (user + system of the child).
Linear work shows t(2N)/t(N) near 2; quadratic near 4.

    .venv/bin/python bench/bench_check_scaling.py [--sizes 500,1000,2000,4000] [--repeat 1]
        [--kinds modules,via,toml]

tests/test_bounds_scaling.py uses `module_spec`, `via_spec` and `toml_errors` for its counting
checks (no timing in tests).
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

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
    return "".join(f'[[run]]\nname = "r{i}"\nspec = "task.rt"\nbogus{i} = 1\n' for i in range(n))


def write_project(folder: Path, spec: str, toml: str | None = None) -> Path:
    (folder / "robots").mkdir(parents=True, exist_ok=True)
    shutil.copy(ROBOT, folder / "robots" / ROBOT.name)
    (folder / "task.rt").write_text(spec)
    if toml is not None:
        (folder / "orc.toml").write_text(toml)
    return folder / "task.rt"


def cpu_of(cmd: list[str], cwd: Path) -> tuple[float, subprocess.CompletedProcess]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    env = {**os.environ, "ORC_FRONT_CACHE": "0"}
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), r


ORC = [sys.executable, "-m", "orc"]
KINDS = {
    "modules": (lambda n: (module_spec(n), None), ORC + ["check", "task.rt"]),
    "plain": (lambda n: (plain_spec(n), None), ORC + ["check", "task.rt"]),
    "via": (lambda n: (via_spec(n), None), ORC + ["check", "task.rt"]),
    "toml": (lambda n: (module_spec(0), toml_errors(n)), ORC + ["test", "--list"]),
}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="500,1000,2000,4000")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--kinds", default=",".join(KINDS))
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    for kind in args.kinds.split(","):
        make, cmd = KINDS[kind]
        print(f"{kind}: N, CPU s, ratio to the previous N, exit, last stderr line")
        prev = None
        for n in sizes:
            with tempfile.TemporaryDirectory() as tmp:
                spec, toml = make(n)
                write_project(Path(tmp), spec, toml)
                best, r = min((cpu_of(cmd, Path(tmp)) for _ in range(args.repeat)), key=lambda x: x[0])
            ratio = f"{best / prev:.2f}" if prev else "-"
            last = (r.stderr.strip().splitlines() or [""])[-1][:100]
            print(f"  {n:6d} {best:8.2f} {ratio:>6} {r.returncode:3d}  {last}", flush=True)
            prev = best
    return 0


if __name__ == "__main__":
    sys.exit(main())
