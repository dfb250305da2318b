"""The paper's figure set for any run, chosen from the columns its trace declares (trace.json):
the singularity measure with the treatment's weight on a second axis and the declared band,
joint velocities and torques, reference against actual pose, a point in the x-y plane, the
tracking errors; two runs are overlaid (solid: the first, dashed: the second).

Each builder returns a matplotlib Figure (no pyplot state) or None when the runs lack its
columns. Every line carries `gid` "RUN_INDEX:COLUMN" so that tests read the data back.
"""
from __future__ import annotations

from collections.abc import Callable

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from . import mpl  # noqa: F401  (no mathtext: orc/plot/mpl.py)
from .runs import Run

DPI = 100
STYLES = ("-", "--", ":")
COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def _figure(runs: list[Run], what: str, size: tuple[float, float]) -> Figure:
    fig = Figure(figsize=size, dpi=DPI, layout="constrained")
    title = f"{runs[0].title()}: {what}"
    if len(runs) > 1:
        title += "\n" + "  vs  ".join(f"{STYLES[i]} {r.label}" for i, r in enumerate(runs))
    elif runs[0].bands:
        title += "\n" + ", ".join(str(b["label"]) for b in runs[0].bands)
    fig.suptitle(title, fontsize=10)
    return fig


def _line(ax: Axes, runs: list[Run], i: int, column: str, colour: str, label: str = "") -> None:
    run = runs[i]
    text = label or (column if len(runs) == 1 else f"{column} ({run.label})")
    ax.plot(run.trace["t"], run.trace[column], STYLES[i % len(STYLES)], color=colour,
            label=text, gid=f"{i}:{column}", linewidth=1.2)


def _common(runs: list[Run], columns: list[str]) -> list[str]:
    return [c for c in columns if all(c in r.trace for r in runs)]


def _time_axis(ax: Axes, run: Run) -> None:
    ax.set_xlabel(run.label_of("t"))
    ax.grid(True, alpha=0.3)


def singularity(runs: list[Run]) -> Figure | None:
    """The measure(s) (banded ones if any band is declared), their bands, and on a second axis
    the columns declared `beside` the measure group (the treatment's weight lambda)."""
    run = runs[0]
    banded = [b["column"] for b in run.bands]
    measures = _common(runs, banded or run.with_group("measure"))
    if not measures:
        return None
    fig = _figure(runs, "singularity measure and treatment", (8, 4))
    ax = fig.add_subplot()
    for i, other in enumerate(runs):  # each run's band (an empty one, e.g. det_s = 0, is not drawn)
        for band in other.bands:
            if float(band["high"]) > float(band["low"]):
                ax.axhspan(float(band["low"]), float(band["high"]), color="0.85", alpha=1.0 if i == 0 else 0.5,
                           hatch="" if i == 0 else "//", label=str(band["label"]))
    for k, col in enumerate(measures):
        for i in range(len(runs)):
            _line(ax, runs, i, col, COLOURS[k % len(COLOURS)])
    ax.set_ylabel(", ".join(run.label_of(c) for c in measures))
    _time_axis(ax, run)
    _second_axis(ax, runs, len(measures))
    return fig


def _second_axis(ax: Axes, runs: list[Run], first_colour: int) -> None:
    run = runs[0]
    beside = _common(runs, [n for n, c in run.columns.items() if c.get("beside") == "measure"])
    handles, labels = ax.get_legend_handles_labels()
    if beside:
        ax2 = ax.twinx()
        for k, col in enumerate(beside):
            for i in range(len(runs)):
                _line(ax2, runs, i, col, COLOURS[(first_colour + k) % len(COLOURS)])
        ax2.set_ylabel(", ".join(run.label_of(c) for c in beside))
        more = ax2.get_legend_handles_labels()
        handles, labels = handles + more[0], labels + more[1]
    ax.legend(handles, labels, fontsize=8, loc="best")


def joints(runs: list[Run], axes: list[str]) -> Figure | None:
    """Torques (top row) and joint velocities (bottom row) of the chosen joints."""
    chosen = [j for j in axes if _common(runs, [f"qd{j}", f"tau{j}"]) == [f"qd{j}", f"tau{j}"]]
    if not chosen:
        return None
    fig = _figure(runs, "torques and joint velocities of axes " + ", ".join(chosen),
                  (max(3.2 * len(chosen), 6.4), 5.6))
    grid = fig.subplots(2, len(chosen), sharex=True, squeeze=False)
    for c, j in enumerate(chosen):
        for row, col in enumerate((f"tau{j}", f"qd{j}")):
            ax = grid[row, c]
            for i in range(len(runs)):
                _line(ax, runs, i, col, COLOURS[i % len(COLOURS)], label=runs[i].label)
            ax.set_ylabel(runs[0].label_of(col))
            ax.grid(True, alpha=0.3)
        grid[1, c].set_xlabel(runs[0].label_of("t"))
    if len(runs) > 1:
        grid[0, 0].legend(fontsize=8)
    return fig


def pose(runs: list[Run]) -> Figure | None:
    """Every column with a declared reference (its `reference`, or a column `reference_of` it),
    against that reference (dashed black, first run)."""
    run = runs[0]
    pairs = [(n, str(c["reference"])) for n, c in run.columns.items() if c.get("reference")]
    pairs += [(str(c["reference_of"]), n) for n, c in run.columns.items() if c.get("reference_of")]
    pairs = [(a, r) for a, r in pairs if _common(runs, [a, r]) == [a, r]]
    if not pairs:
        return None
    vector = str(run.columns[pairs[0][0]].get("vector", "")) or "positions"
    fig = _figure(runs, f"{vector}: reference and actual", (3.6 * len(pairs), 3.8))
    grid = fig.subplots(1, len(pairs), squeeze=False)[0]
    for ax, (col, ref) in zip(grid, pairs):
        ax.plot(run.trace["t"], run.trace[ref], "k--", linewidth=1.0, label=f"{ref} (reference)",
                gid=f"0:{ref}")
        for i in range(len(runs)):
            _line(ax, runs, i, col, COLOURS[i % len(COLOURS)])
        ax.set_ylabel(run.label_of(col))
        _time_axis(ax, run)
        ax.legend(fontsize=7)
    return fig


def _vectors(run: Run, group: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for name in run.with_group(group):
        vector = str(run.columns[name].get("vector", ""))
        if vector:
            out.setdefault(vector, []).append(name)
    return {v: cols for v, cols in out.items() if len(cols) >= 2}


def points(runs: list[Run]) -> Figure | None:
    """Each point of interest (a vector of group `point`): its first two components, y against x."""
    vectors = {v: c for v, c in _vectors(runs[0], "point").items() if _common(runs, c[:2]) == c[:2]}
    if not vectors:
        return None
    fig = _figure(runs, "x-y of " + ", ".join(vectors), (4.8 * len(vectors), 4.4))
    grid = fig.subplots(1, len(vectors), squeeze=False)[0]
    for ax, (vector, cols) in zip(grid, vectors.items()):
        x, y = cols[0], cols[1]
        for i, run in enumerate(runs):
            ax.plot(run.trace[x], run.trace[y], STYLES[i % len(STYLES)], color=COLOURS[i % len(COLOURS)],
                    label=f"{vector} ({run.label})", gid=f"{i}:{x}:{y}", linewidth=1.2)
        ax.set_xlabel(runs[0].label_of(x))
        ax.set_ylabel(runs[0].label_of(y))
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def errors(runs: list[Run]) -> Figure | None:
    """The columns of group `error`, one panel each."""
    cols = _common(runs, runs[0].with_group("error"))
    if not cols:
        return None
    fig = _figure(runs, "tracking errors", (3.8 * len(cols), 3.6))
    grid = fig.subplots(1, len(cols), squeeze=False)[0]
    for ax, col in zip(grid, cols):
        for i in range(len(runs)):
            _line(ax, runs, i, col, COLOURS[i % len(COLOURS)], label=runs[i].label)
        ax.set_ylabel(runs[0].label_of(col))
        _time_axis(ax, runs[0])
        if len(runs) > 1:
            ax.legend(fontsize=8)
    return fig


def figure_set(runs: list[Run], axes: list[str]) -> list[tuple[str, Figure]]:
    """(file stem, figure) of every figure the runs' columns allow, in the paper's order."""
    builders: list[tuple[str, Callable[[], Figure | None]]] = [
        ("singularity", lambda: singularity(runs)), ("joints", lambda: joints(runs, axes)),
        ("pose", lambda: pose(runs)), ("points", lambda: points(runs)), ("errors", lambda: errors(runs))]
    out = []
    for stem, build in builders:
        fig = build()
        if fig is not None:
            out.append((stem, fig))
    return out
