"""Running a chunk of points through the simulator's `--batch` (threads in one process).

A chunk is a list of (index, parameter block, keep the trace); the simulator checks the whole
table before it runs any of it, runs the points on `jobs` threads and writes one summary per
point (templates/task/task.cpp.j2 `run_batch`). Works in a temporary folder; traces asked for
are moved to `traces/<index>/trace.csv` of the study's folder.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from ..sim import proc as proc_mod

Chunk = list[tuple[int, str, bool]]


class ChunkError(Exception):
    """The simulator refused the table or failed (message: its stderr)."""


def table(chunk: Chunk) -> str:
    return "".join(f"run {i} {int(keep)}\n{block}" for i, block, keep in chunk)


def run_chunk(binary: str, chunk: Chunk, jobs: int = 1, t_max: float | None = None,
              traces: str | None = None, extra: tuple[str, ...] = ()) -> dict[int, dict[str, Any]]:
    """index -> summary of every point of the chunk; `extra`: more simulator arguments (the
    injected faults, applied to every run of the table)."""
    with tempfile.TemporaryDirectory(prefix="orc-sweep-") as tmp:
        path = Path(tmp) / "table.txt"
        path.write_text(table(chunk))
        cmd = [binary, "--batch", str(path), "--out", tmp, "--jobs", str(max(1, jobs))]
        if t_max is not None:
            cmd += ["--t-max", repr(float(t_max))]
        cmd += list(extra)
        proc = proc_mod.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            raise ChunkError(f"the simulator exited with status {proc.returncode}: {proc.stderr.strip()}")
        out = {}
        for i, _, keep in chunk:
            out[i] = json.loads((Path(tmp) / f"{i}.summary.json").read_text())
            if keep and traces is not None:
                dest = Path(traces) / str(i)
                dest.mkdir(parents=True, exist_ok=True)
                shutil.move(str(Path(tmp) / f"{i}.trace.csv"), dest / "trace.csv")
        return out
