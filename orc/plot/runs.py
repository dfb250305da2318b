"""A run directory read for the figures: trace.csv, trace.json (units, groups, hints, bands,
parameters) and summary.json; every figure is chosen from what these declare.

The summary names its trace (`trace_sha256`, `trace_bytes`: orc/sim/commit.py) and trace.json
its columns: a folder whose files come from different runs (a trace copied over, a rename
that failed half-way) is refused, not drawn with another run's title, events and units.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..files import ReadError, read_text_file
from ..sim.trace import read_trace


class RunDirError(Exception):
    """The folder holds no readable run (a user error: `orc: error: ...`)."""


@dataclass
class Run:
    folder: Path
    trace: dict[str, np.ndarray]
    columns: dict[str, dict[str, Any]]  # name -> trace.json entry (unit, group, vector, ...)
    described: dict[str, Any]  # the whole trace.json ({} when the run has none)
    summary: dict[str, Any]
    label: str = ""
    joints: list[str] = field(default_factory=list)  # "1".."N" as the trace's q1..qN

    def unit(self, column: str) -> str:
        unit = str(self.columns.get(column, {}).get("unit", ""))
        return "" if unit == "1" else unit

    def label_of(self, column: str) -> str:
        """`qd1 (rad/s)`: a column with its unit, for an axis label."""
        unit = self.unit(column)
        return f"{column} ({unit})" if unit else column

    def with_group(self, group: str) -> list[str]:
        return [n for n, c in self.columns.items() if c.get("group") == group and n in self.trace]

    @property
    def params(self) -> dict[str, str]:
        return dict(self.described.get("params", {}))

    @property
    def bands(self) -> list[dict[str, Any]]:
        return [b for b in self.described.get("bands", []) if b.get("column") in self.trace]

    def title(self) -> str:
        return _figure_text(f"{self.summary.get('task', '') or self.folder.name} ({self.summary.get('spec', '?')})")


def _figure_text(text: str) -> str:
    from .mpl import figure_text  # a spec path or a folder name: any text a file name holds

    return figure_text(text)


JSON_LIMIT = 64 * 1024 * 1024  # bytes of a run's summary.json or trace.json


def _json(path: Path) -> dict[str, Any]:
    """A run's JSON file, {} when it is missing or unreadable (a named pipe is refused, not
    waited on: orc/files.py read_text_file)."""
    try:
        data = json.loads(read_text_file(str(path), JSON_LIMIT))
    except (ReadError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def load_run(folder: Path) -> Run:
    """Raises RunDirError when `folder` has no trace.csv that can be read."""
    csv_path = folder / "trace.csv"
    if not csv_path.is_file():
        raise RunDirError(f"'{folder}' holds no run (no trace.csv; `orc run SPEC -o {folder}` writes one)")
    try:
        trace = read_trace(csv_path)
    except (OSError, ValueError, IndexError, UnicodeDecodeError) as err:
        raise RunDirError(f"cannot read '{csv_path}': {err}") from err
    if "t" not in trace or len(trace["t"]) == 0:
        raise RunDirError(f"the trace '{csv_path}' has no rows")
    described = _json(folder / "trace.json")
    columns = {str(c["name"]): c for c in described.get("columns", []) if isinstance(c, dict) and "name" in c}
    for name in trace:  # a trace without trace.json still has its columns, without units
        columns.setdefault(name, {"name": name, "unit": ""})
    summary = _json(folder / "summary.json")
    problem = _mismatch(csv_path, summary, described, list(trace))
    if problem:
        raise RunDirError(problem)
    joints = [n[1:] for n in trace if n.startswith("q") and n[1:].isascii() and n[1:].isdigit()]
    return Run(folder, trace, columns, described, summary, label=_figure_text(folder.name), joints=joints)


def _mismatch(csv_path: Path, summary: dict[str, Any], described: dict[str, Any], header: list[str]) -> str | None:
    """Why summary.json or trace.json does not describe this trace.csv, or None. A summary
    without a checksum (written before orc had one) is taken as it is."""
    from ..sim.commit import sha256_file

    named, size = summary.get("trace_sha256"), summary.get("trace_bytes")
    where = csv_path.parent
    if named is not None:
        actual_size = csv_path.stat().st_size
        if not isinstance(named, str) or (isinstance(size, int) and size != actual_size) \
                or sha256_file(csv_path) != named:
            return (f"'{where / 'summary.json'}' describes another trace than '{csv_path}' (its trace_sha256 "
                    f"differs): the files come from different runs; run again with -o {where}")
    names = [c.get("name") for c in described.get("columns", []) if isinstance(c, dict)]
    if names and names != header:
        return (f"'{where / 'trace.json'}' describes other columns than '{csv_path}' holds: the files come "
                f"from different runs; run again with -o {where}")
    return None


def label_runs(runs: list[Run]) -> None:
    """Two runs are told apart by the parameters that differ (`SING.det_s = 0`), else by folder."""
    if len(runs) < 2:
        return
    first, second = runs[0].params, runs[1].params
    differ = sorted(k for k in set(first) | set(second) if first.get(k) != second.get(k))
    for run in runs:
        if differ:
            run.label = ", ".join(f"{k} = {run.params.get(k, '-')}" for k in differ[:3])


def default_axes(runs: list[Run]) -> list[str]:
    """singular_axes of the first run that enters its declared region (an untreated run with
    det_s = 0 declares an empty one), else every joint."""
    everyone = singular_axes(runs[0])
    return next((a for a in (singular_axes(r) for r in runs) if len(a) < len(everyone)), everyone)


def singular_axes(run: Run, most: int = 3) -> list[str]:
    """The joints the singularity concerns: while a banded column is inside its band (the
    region a class declares, e.g. |det J| < det_s), the `most` joints of largest peak |qd|,
    in joint order; every joint when the run declares no band or never enters it."""
    inside = np.zeros(len(run.trace["t"]), dtype=bool)
    for band in run.bands:
        values = run.trace[band["column"]]
        inside |= (values >= float(band["low"])) & (values <= float(band["high"]))
    velocities = [f"qd{j}" for j in run.joints if f"qd{j}" in run.trace]
    if not inside.any() or len(velocities) <= most:
        return [v[2:] for v in velocities]
    peaks = {v: float(np.max(np.abs(run.trace[v][inside]))) for v in velocities}
    chosen = sorted(velocities, key=lambda v: -peaks[v])[:most]
    return [v[2:] for v in velocities if v in chosen]
