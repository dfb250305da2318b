"""The paper's figures from traces (matplotlib, Agg): det J with lambda, joint velocities and
torques of chosen axes, O6 reference against actual, O4 in the x-y plane."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .trace import read_trace  # noqa: E402

Runs = list[tuple[str, dict[str, np.ndarray]]]  # (label, trace)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_det_lambda(runs: Runs, path: Path, title: str) -> Path:
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for label, tr in runs:
        ax.plot(tr["t"], tr["detJ"], label=f"det J ({label})")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("det J")
    ax2 = ax.twinx()
    for label, tr in runs:
        ax2.plot(tr["t"], tr["lambda"], "--", label=f"lambda ({label})")
    ax2.set_ylabel("lambda")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def plot_axes(runs: Runs, path: Path, title: str, axes: tuple[int, ...] = (1, 4, 6)) -> Path:
    fig, grid = plt.subplots(2, len(axes), figsize=(4 * len(axes), 5.5), sharex=True, squeeze=False)
    for c, j in enumerate(axes):
        for label, tr in runs:
            grid[0, c].plot(tr["t"], tr[f"tau{j}"], label=label)
            grid[1, c].plot(tr["t"], tr[f"qd{j}"], label=label)
        grid[0, c].set_title(f"torque axis {j} (N m)")
        grid[1, c].set_title(f"joint velocity axis {j} (rad/s)")
        grid[1, c].set_xlabel("t (s)")
    grid[0, 0].legend(fontsize=8)
    fig.suptitle(title)
    return _save(fig, path)


def plot_o6(runs: Runs, path: Path, title: str) -> Path:
    fig, grid = plt.subplots(1, 3, figsize=(12, 3.6), sharex=True)
    for c, ax in enumerate("xyz"):
        tr0 = runs[0][1]
        grid[c].plot(tr0["t"], tr0[f"{ax}d6"], "k--", label="reference")
        for label, tr in runs:
            grid[c].plot(tr["t"], tr[f"{ax}6"], label=label)
        grid[c].set_title(f"{ax} of O6 (m)")
        grid[c].set_xlabel("t (s)")
    grid[0].legend(fontsize=8)
    fig.suptitle(title)
    return _save(fig, path)


def plot_o4(runs: Runs, path: Path, title: str) -> Path:
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for label, tr in runs:
        ax.plot(tr["t"], tr["x4"], label=f"x4 ({label})")
        ax.plot(tr["t"], tr["y4"], label=f"y4 ({label})")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return _save(fig, path)


def write_plots(trace: Path, out: Path, name: str) -> list[Path]:
    runs: Runs = [(name or "run", read_trace(trace))]
    return write_comparison(runs, out, name)


def _axes(tr: dict[str, np.ndarray], wanted: tuple[int, ...]) -> tuple[int, ...]:
    """The wanted axes the trace has, else its first three joints."""
    have = tuple(j for j in wanted if f"qd{j}" in tr)
    return have or tuple(j for j in (1, 2, 3) if f"qd{j}" in tr)


def write_comparison(runs: Runs, out: Path, name: str, axes: tuple[int, ...] = (1, 4, 6)) -> list[Path]:
    """The figures whose columns the traces have (a joint-space task has no O6 or det J)."""
    out.mkdir(parents=True, exist_ok=True)
    tr = runs[0][1]
    paths = [plot_axes(runs, out / "axes.png", f"{name}: torques and joint velocities", _axes(tr, axes))]
    if {"detJ", "lambda"} <= tr.keys():
        paths.insert(0, plot_det_lambda(runs, out / "det_lambda.png", f"{name}: det J and lambda"))
    if {"x6", "xd6"} <= tr.keys():
        paths.append(plot_o6(runs, out / "o6.png", f"{name}: O6 reference and actual"))
    if {"x4", "y4"} <= tr.keys():
        paths.append(plot_o4(runs, out / "o4.png", f"{name}: O4 x and y"))
    return paths
