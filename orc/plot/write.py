"""Saving the figure set of one or two runs (matplotlib's Agg renderer, no display needed)."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # before any canvas is made: no display, no GUI toolkit

from .figures import DPI, figure_set  # noqa: E402
from .runs import Run, label_runs, load_run, singular_axes  # noqa: E402

FORMATS = ("png", "svg")


def _save(fig: object, path: Path) -> Path:
    """Written to a temporary name and renamed: an existing figure is replaced only by a whole one."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=DPI, format=path.suffix[1:], metadata=_metadata(path.suffix))  # type: ignore[attr-defined]
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def _metadata(suffix: str) -> dict[str, str | None]:
    """No date or version in the files: the same run gives the same bytes."""
    return {"Software": None} if suffix == ".png" else {"Date": None, "Creator": None}


def write_figures(runs: list[Run], out: Path, axes: list[str] | None = None,
                  formats: tuple[str, ...] = ("png",)) -> list[Path]:
    """Every figure the runs allow, as out/<stem>.<format>; returns the paths written."""
    label_runs(runs)
    chosen = axes if axes else singular_axes(runs[0])
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, fig in figure_set(runs, chosen):
        paths += [_save(fig, out / f"{stem}.{fmt}") for fmt in formats]
    return paths


def write_run_plots(folder: Path, out: Path | None = None) -> list[Path]:
    """`orc run --plots`: the PNG figure set of one run, beside its trace."""
    return write_figures([load_run(folder)], out or folder)
