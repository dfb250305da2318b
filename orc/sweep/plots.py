"""The study's figures (matplotlib PNG): one heatmap per metric over two axes, the Pareto front.

A heatmap cell holds the least value of the metric over the other axes (every metric a study
reports is one to keep low: peaks, errors, the detection instant); random draws are drawn as
points coloured by the metric. The Pareto front: the points no other point beats on both the
smoothness metric (default the largest |qdot|) and the tracking metric.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt  # noqa: E402

from ..plot import mpl  # noqa: F401  (Agg, no mathtext: orc/plot/mpl.py)

_MARGINS = {"left": 0.17, "right": 0.98, "bottom": 0.2, "top": 0.92}  # of the 6 x 4.5 in figure


def _finite(v: Any) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def _cells(rows: list[dict[str, Any]], x: str, y: str, metric: str) -> tuple[list[float], list[float], list[list[float]]]:
    xs, ys = sorted({r[x] for r in rows}), sorted({r[y] for r in rows})
    grid = [[math.nan] * len(xs) for _ in ys]
    for r in rows:
        if _finite(r.get(metric)):
            i, j = ys.index(r[y]), xs.index(r[x])
            grid[i][j] = r[metric] if math.isnan(grid[i][j]) else min(grid[i][j], r[metric])
    return xs, ys, grid


def heatmap(rows: list[dict[str, Any]], x: str, y: str, metric: str, path: Path, regular: bool) -> Path:
    fig, ax = plt.subplots(figsize=(6, 4.5))
    im: Any
    if regular:
        xs, ys, grid = _cells(rows, x, y, metric)
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [f"{v:.4g}" for v in xs], rotation=45, fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{v:.4g}" for v in ys], fontsize=7)
    else:
        pts = [r for r in rows if _finite(r.get(metric))]
        im = ax.scatter([r[x] for r in pts], [r[y] for r in pts], c=[r[metric] for r in pts], cmap="viridis", s=14)
    fig.colorbar(im, ax=ax, label=metric)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(f"{metric} (least over the other axes)" if regular else metric)
    fig.subplots_adjust(**_MARGINS)  # fixed: tight_layout draws every figure twice (0.15 s each)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def pareto_front(rows: list[dict[str, Any]], a: str, b: str) -> list[dict[str, Any]]:
    """The rows not dominated on (a, b), both to be kept low; sorted by a."""
    pts = sorted((r for r in rows if _finite(r.get(a)) and _finite(r.get(b))), key=lambda r: (r[a], r[b]))
    front, best_b = [], math.inf
    for r in pts:
        if r[b] < best_b:
            front.append(r)
            best_b = r[b]
    return front


def pareto(rows: list[dict[str, Any]], a: str, b: str, path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6, 4.5))
    pts = [r for r in rows if _finite(r.get(a)) and _finite(r.get(b))]
    ax.scatter([r[a] for r in pts], [r[b] for r in pts], s=10, color="0.6", label="points")
    front = pareto_front(rows, a, b)
    ax.plot([r[a] for r in front], [r[b] for r in front], "o-", color="C3", ms=4, label="Pareto front")
    ax.set_xlabel(a)
    ax.set_ylabel(b)
    ax.legend()
    ax.set_title(f"Pareto front: {a} against {b}")
    fig.subplots_adjust(**_MARGINS)  # fixed: tight_layout draws every figure twice (0.15 s each)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
