"""Running a chunk of points through the simulator's `--batch` (threads in one process).

A chunk is a list of (index, parameter block, keep the trace); the simulator checks the whole
table before it runs any of it, runs the points on `jobs` threads and writes one summary per
point (templates/task/task.cpp.j2 `run_batch`). Works in a scratch folder of orc's in the
system's temporary folder (marked with its pid, orc/files.py): what a study killed with SIGKILL
leaves there is removed by the next study, and nothing else. Traces asked for are moved to
`traces/<index>/trace.csv` of the study's folder (only over a file orc wrote there).
"""
from __future__ import annotations

import functools
import json
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from .. import files
from ..sim import proc as proc_mod

Chunk = list[tuple[int, str, bool]]


SUMMARY_LIMIT = 16 * 1024 * 1024  # bytes of one point's summary.json (a few kB)

class ChunkError(Exception):
    """The simulator refused the table or failed (message: its stderr)."""


def table(chunk: Chunk) -> str:
    return "".join(f"run {i} {int(keep)}\n{block}" for i, block, keep in chunk)


@functools.cache
def _temporary_folder() -> Path:
    """The system's temporary folder, once per process cleared of the scratch folders of orc
    processes that are gone (a study killed with SIGKILL)."""
    folder = Path(tempfile.gettempdir())
    files.clean_stale(folder)
    return folder


def run_chunk(binary: str, chunk: Chunk, jobs: int = 1, t_max: float | None = None,
              traces: str | None = None, extra: tuple[str, ...] = ()) -> dict[int, dict[str, Any]]:
    """index -> summary of every point of the chunk; `extra`: more simulator arguments (the
    injected faults, applied to every run of the table)."""
    with files.scratch(_temporary_folder()) as work:
        tmp = str(work)
        path = work / "table.txt"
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
            out[i] = _summary(Path(tmp) / f"{i}.summary.json", i)
            if keep and traces is not None:
                # no link followed out of the study's folder; `traces/` itself made there too
                dest = files.inside(Path(traces).parent, f"{Path(traces).name}/{i}/trace.csv")
                files.place(work / f"{i}.trace.csv", dest.parent, "trace.csv")
        return out


def _summary(path: Path, index: int) -> dict[str, Any]:
    """Point `index`'s summary as the simulator wrote it; a missing or damaged one (a simulator
    killed mid-write, a full disk) is the chunk's error, not a traceback after the study."""
    try:
        data = json.loads(files.read_nofollow(path, SUMMARY_LIMIT) or b"")
    except ValueError:
        data = None
    if not isinstance(data, dict):
        raise ChunkError(f"the simulator wrote no readable summary for point {index}")
    return data
