"""Reading trace.csv: numeric columns as float arrays, `state` and `events` as strings."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

TEXT_COLUMNS = ("state", "events")


def read_trace(path: Path | str) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out: dict[str, np.ndarray] = {}
    for i, name in enumerate(header):
        col = [r[i] for r in body]
        out[name] = np.array(col, dtype=object if name in TEXT_COLUMNS else float)
    return out
