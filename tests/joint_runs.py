"""Runs of the joint-space examples for tests/test_joint_*.py: one build and one run per
(spec, --set overrides), cached per process (builds are cached on disk as well)."""
from __future__ import annotations

import csv
import functools
import json
import os
from pathlib import Path

import numpy as np

try:
    from scratch import scratch
except ImportError:  # tests/ imported as a package (the golden scripts)
    from tests.scratch import scratch

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def run(spec: str, sets: tuple[str, ...] = (), task: str | None = None, root: str = "") -> Path:
    """Generates, builds and runs `spec` (relative to `root`, default the repository); returns
    the run directory (trace.csv, summary.json, trace.json, aux.csv)."""
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    base = Path(root) if root else ROOT
    cwd = os.getcwd()
    os.chdir(base)  # spec paths in banners and summaries relative to the project root
    try:
        files = compile_file(spec, list(sets), task).files
    finally:
        os.chdir(cwd)
    binary, _ = build(files)
    tag = Path(spec).stem + "".join("_" + s.replace("=", "-").replace(".", "_") for s in sets)
    out = scratch("test-runs", "joint") / "".join(c if c.isalnum() or c in "_-" else "_" for c in tag)
    simulate(binary, out, quiet=True, aux=True)
    return out


def table(path: Path) -> dict[str, np.ndarray]:
    """The numeric columns of a trace or probe CSV, by name."""
    with path.open() as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    out: dict[str, np.ndarray] = {}
    for i, name in enumerate(head):
        try:
            out[name] = np.array([float(r[i]) for r in body])
        except ValueError:
            out[name] = np.array([r[i] for r in body], dtype=object)
    return out


def summary(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())


def described(out: Path) -> dict:
    return json.loads((out / "trace.json").read_text())


def quintic(a: np.ndarray, b: np.ndarray, t: np.ndarray, T: float) -> tuple[np.ndarray, ...]:
    """Rest-to-rest quintic a -> b over T s at times t in [0, T]: q, qd, qdd (rows: times)."""
    tau = np.clip(t / T, 0.0, 1.0)[:, None]
    d = (b - a)[None, :]
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = 30 * tau**2 * (1 - tau) ** 2 / T
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau) / T**2
    return a + s * d, ds * d, dds * d
