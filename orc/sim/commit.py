"""Committing a run's results: the trace and the summary that describes it, together.

The summary is written last and names its trace (`trace_sha256`, `trace_bytes`); the new
trace replaces the old one first, then the new summary the old one. Should the second rename
fail, the old summary is removed, so that a summary found beside a trace always describes it
(`trace_matches` checks that).
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
from pathlib import Path
from typing import Any


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def commit(out: Path, trace_tmp: Path, summary_tmp: Path, described: Path | str | None) -> dict[str, Any]:
    """Move the run's files into `out`; returns the summary (with the trace's checksum).
    `described`: the run's trace.json, as text or as a file to copy. The temporaries are in a
    scratch folder of orc's (orc/files.py, the one of `trace_tmp`); the names in `out` are orc's
    own (its manifest, orc/sim/simulate.py): a rename replaces a link there, never writes through it."""
    data = json.loads(summary_tmp.read_text())
    data["trace_sha256"], data["trace_bytes"] = sha256_file(trace_tmp), trace_tmp.stat().st_size
    summary_tmp.write_text(json.dumps(data, indent=1, allow_nan=False) + "\n")
    units = trace_tmp.parent / "trace.json"
    if isinstance(described, str):
        units.write_text(described)
        os.replace(units, out / "trace.json")
    elif described is not None and described.is_file():
        shutil.copyfile(described, units)
        os.replace(units, out / "trace.json")
    os.replace(trace_tmp, out / "trace.csv")
    try:
        os.replace(summary_tmp, out / "summary.json")
    except OSError:
        with contextlib.suppress(OSError):
            (out / "summary.json").unlink()  # it described the previous trace
        raise
    return data


def trace_matches(out: Path) -> bool:
    """Whether out/summary.json names the checksum of out/trace.csv."""
    try:
        data = json.loads((out / "summary.json").read_text())
        return data.get("trace_sha256") == sha256_file(out / "trace.csv")
    except (OSError, ValueError):
        return False
