"""Shared by the codegen/sim tests and the golden scripts: the experiments, their generated
files and their runs, each computed once per process (builds are cached on disk anyway)."""
from __future__ import annotations

import functools
import json
import os
import subprocess
import sys
from pathlib import Path

try:
    from scratch import scratch
except ImportError:  # tests/ imported as a package (the golden scripts)
    from tests.scratch import scratch

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ("shoulder_1", "shoulder_2", "shoulder_3", "wrist_1", "wrist_2", "wrist_3", "elbow")
VARIANTS = {"": [], "_untreated": ["SING.det_s=0"]}  # golden dir suffix -> --set overrides
# The trace goldens of tests/traces/ take their decimation, window and tolerances from the
# repository's orc.toml (until = "1 s" for the untreated runs; 1e-7 + 1e-6 |golden|); these are
# the same values, for other tests comparing runs of their own.
UNTREATED_GOLDEN_T = 1.0
TRACE_RTOL, TRACE_ATOL = 1e-6, 1e-7


def golden_view(tree: dict[str, str]) -> dict[str, str]:
    """The part of `orc compile`'s output kept as golden under generated/<exp>/: the copies of
    the static runtime (templates/runtime/orc/) and of the robot header (golden already under
    generated/robots/) are left out when they are byte-identical to their source, so that
    fourteen variants do not store fourteen copies; a copy that differs stays in, and fails."""
    runtime = ROOT / "templates" / "runtime"
    robots = ROOT / "generated" / "robots"
    local = {p.name: p for p in (ROOT / "orc" / "classes").glob("*/*.hpp")}  # a class's own headers
    out = {}
    for name, text in tree.items():
        source = robots / name
        if name.startswith("orc/"):
            base = name.removeprefix("orc/")
            source = local[base] if base in local else runtime / name
        if "/" not in name.removeprefix("orc/") and source.is_file() and source.read_text() == text:
            continue
        out[name] = text
    return out


def spec(exp: str) -> str:
    return f"specs/{exp}.rt"


@functools.cache
def files(exp: str, suffix: str = "") -> dict[str, str]:
    from orc.pipeline import compile_file

    cwd = os.getcwd()
    os.chdir(ROOT)  # spec paths (banners) relative to the repository
    try:
        return compile_file(spec(exp), VARIANTS[suffix]).files
    finally:
        os.chdir(cwd)


@functools.cache
def run(exp: str, suffix: str = "", out_root: str = "") -> Path:
    """Builds (cached) and runs; returns the run directory (trace.csv, summary.json, aux.csv)."""
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    out = Path(out_root or scratch("test-runs")) / f"{exp}{suffix}"
    binary, _ = build(files(exp, suffix))
    simulate(binary, out, quiet=True, aux=True)
    return out


def summary(exp: str, suffix: str = "") -> dict:
    return json.loads((run(exp, suffix) / "summary.json").read_text())


@functools.cache
def run_variant(exp: str, sets: tuple[str, ...]) -> Path:
    """Builds (cached) and runs `exp` with extra `--set` overrides; returns the run directory
    (trace.csv, summary.json, aux.csv), each variant computed once per process."""
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        files = compile_file(spec(exp), sets).files
    finally:
        os.chdir(cwd)
    binary, _ = build(files)
    out = scratch("test-runs") / (exp + "_" + "_".join(s.replace("=", "-").replace(".", "_") for s in sets))
    simulate(binary, out, quiet=True, aux=True)
    return out


def run_with(exp: str, sets: list[str]) -> dict:
    """The summary of a run with extra `--set` overrides."""
    return json.loads((run_variant(exp, tuple(sets)) / "summary.json").read_text())


def orc_sweep(spec: str, args: list[str], cache: Path | None = None) -> subprocess.CompletedProcess[str]:
    """`orc sweep SPEC ARGS` in a process from the repository root (its own build cache if given)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    if cache is not None:
        env["ORC_CACHE_DIR"] = str(cache)
    return subprocess.run([sys.executable, "-m", "orc", "sweep", spec, *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=900)
