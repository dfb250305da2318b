"""Saving the figure set of one or two runs (matplotlib's Agg renderer, no display needed)."""
from __future__ import annotations

import io
from pathlib import Path

from matplotlib.figure import Figure  # noqa: E402

from . import mpl  # noqa: F401  (Agg, a fixed SVG salt, no mathtext: orc/plot/mpl.py)
from .figures import DPI, figure_set  # noqa: E402
from .runs import Run, default_axes, label_runs, load_run  # noqa: E402
from .save import write_atomic  # noqa: E402

FORMATS = ("png", "svg")


def _save(fig: Figure, path: Path) -> Path:
    """Rendered in memory, then written whole: an existing figure is replaced only by a complete one."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=DPI, format=path.suffix[1:], metadata=_metadata(path.suffix))
    return write_atomic(path, buf.getvalue())


def _metadata(suffix: str) -> dict[str, str | None]:
    """No date or version in the files: the same run gives the same bytes."""
    return {"Software": None} if suffix == ".png" else {"Date": None, "Creator": None}


def write_figures(runs: list[Run], out: Path, axes: list[str] | None = None,
                  formats: tuple[str, ...] = ("png",)) -> list[Path]:
    """Every figure the runs allow, as out/<stem>.<format>; returns the paths written."""
    label_runs(runs)
    chosen = axes if axes else default_axes(runs)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, fig in figure_set(runs, chosen):
        paths += [_save(fig, out / f"{stem}.{fmt}") for fmt in formats]
    return paths


def write_run_plots(folder: Path, out: Path | None = None) -> list[Path]:
    """`orc run --plots`: the PNG figure set of one run, beside its trace."""
    return write_figures([load_run(folder)], out or folder)
