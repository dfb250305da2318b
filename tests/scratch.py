"""Scratch folders of the test run, one set per pytest-xdist worker.

`make test` runs the tests in parallel worker processes (pytest-xdist); two workers must never
write the same file. Tests that keep outputs inspectable after the run (runs of the experiments,
copies of the specs) write them under build/tests-<worker>/ (`main` when not under xdist);
everything else uses pytest's tmp_path.
"""
from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def scratch(*parts: str) -> Path:
    """build/tests-<worker>/<parts...> (not created)."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    return ROOT.joinpath("build", f"tests-{worker}", *parts)
