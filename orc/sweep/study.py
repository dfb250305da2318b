"""A study from its options to its files: check every point, build once, run, write, draw.

The Python API of `orc sweep` (orc/sweep/cli.py prints and exits): `prepare` checks the axes and
every point before anything is built or run (errors: a list of messages); `execute` runs the
points (locally on threads, or on a Dask cluster) and streams their rows; `finish` writes
sweep.csv, sweep.json and the figures and returns the best row.
"""
from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .grid import Axis, GridError, grid_points, parse_axis, random_points, too_many_points
from .local import Chunk, run_chunk
from .points import Study
from .results import Condition, Stream, metric_keys, parse_condition, row, write_results


@dataclass
class Options:
    grids: list[str]
    random: int = 0
    seed: int = 0
    metric: str = "max_pos_err"
    subject_to: list[str] = field(default_factory=list)
    axes: str = ""  # "M.P,M.P": the heatmaps' axes (default: the first two)
    pareto: str = "max_qd,max_pos_err"  # smoothness, tracking
    jobs: int = 1
    cluster: str = ""
    traces: list[int] = field(default_factory=list)  # points whose full trace is kept
    t_max: float | None = None
    chunk: int = 0  # points per chunk (0: from the number of points and workers)
    inject: list[str] = field(default_factory=list)  # `--inject` texts, for sweep.json
    sim_args: tuple[str, ...] = ()  # their simulator arguments (orc/sim/bounds.py inject_arguments)


@dataclass
class Plan:
    study: Study
    axes: list[Axis]
    points: list[dict[str, float]]
    blocks: list[str]
    metrics: list[str]
    conditions: list[Condition]
    description: dict[str, Any]


def prepare(study: Study, opt: Options) -> Plan | list[str]:
    """Every point checked and its block written; or every problem found, nothing run."""
    errors: list[str] = []
    axes: list[Axis] = []
    for text in opt.grids:
        try:
            axis, why = study.axis(parse_axis(text))
        except GridError as err:
            errors.append(str(err))
            continue
        errors += [f"--grid '{text}': {w}" for w in why]
        if axis is not None:
            axes.append(axis)
    if not opt.grids:
        errors.append("a study needs at least one --grid MODULE.PARAM=...")
    if len({a.key for a in axes}) != len(axes):
        errors.append("--grid: a parameter is swept twice")
    description = json.loads(study.compiled.files["trace.json"])
    metrics = metric_keys(description)
    names = [a.key for a in axes] + ["end_reason", "t_end", "t_event", "end_by", "warnings"] + metrics
    conditions = []
    for text in opt.subject_to:
        try:
            conditions.append(parse_condition(text, names))
        except ValueError as err:
            errors.append(str(err))
    checks = [("--metric", [opt.metric]), ("--pareto", opt.pareto.split(","))]
    checks += [("--axes", opt.axes.split(","))] if opt.axes else []
    for what, keys in checks:
        bad = [k for k in keys if k not in names]
        if bad or (what != "--metric" and len(keys) != 2):
            errors.append(f"{what} '{','.join(keys)}': expected {'one' if what == '--metric' else 'two'} of "
                          f"{', '.join(names)}")
    size = too_many_points(axes, opt.random)
    if errors or size:
        return errors + ([size] if size else [])
    points = random_points(axes, opt.random, opt.seed) if opt.random else grid_points(axes)
    blocks = []
    for p in points:
        try:
            blocks.append(study.block(p))
        except GridError as err:
            errors.append(str(err))
    bad_traces = [i for i in opt.traces if not 0 <= i < len(points)]
    if bad_traces:
        errors.append(f"--trace: no point {bad_traces[0]} (points 0 to {len(points) - 1})")
    return errors or Plan(study, axes, points, blocks, metrics, conditions, description)


def chunks(plan: Plan, opt: Options, workers: int) -> list[Chunk]:
    n = len(plan.blocks)
    size = opt.chunk or max(1, min(64, -(-n // (4 * max(1, workers)))))
    keep = set(opt.traces)
    items = [(i, b, i in keep) for i, b in enumerate(plan.blocks)]
    return [items[k:k + size] for k in range(0, n, size)]


def _progress(total: int) -> Any:
    from ..progress import counter  # the terminal's progress line, nothing when piped

    return counter(total, "run")


def execute(plan: Plan, opt: Options, binary: Path, out: Path,
            on_chunk: Callable[[dict[int, dict[str, Any]]], None] | None = None) -> list[dict[str, Any]]:
    """Runs every point; rows streamed to out/sweep.partial.jsonl as they arrive, by index."""
    out.mkdir(parents=True, exist_ok=True)
    stream = Stream(out / "sweep.partial.jsonl")
    bar = _progress(len(plan.points))

    def take(results: dict[int, dict[str, Any]]) -> None:
        new = sum(stream.add(row(i, plan.points[i], s, plan.metrics)) for i, s in sorted(results.items()))
        bar.update(new)
        if on_chunk is not None:
            on_chunk(results)

    try:
        if opt.cluster:
            from .cluster import client_for, run_on_cluster

            with client_for(opt.cluster) as client:
                workers = max(1, len(client.scheduler_info().get("workers", {})))
                run_on_cluster(client, binary, chunks(plan, opt, workers), opt.t_max, take, opt.sim_args)
        else:
            traces = str(out / "traces")
            for c in chunks(plan, opt, opt.jobs):
                take(run_chunk(str(binary), c, opt.jobs, opt.t_max, traces, opt.sim_args))
    finally:
        bar.close()
        stream.close(keep=len(stream.rows) < len(plan.points))  # a partial study keeps its record
    return [stream.rows[i] for i in sorted(stream.rows)]


def finish(plan: Plan, opt: Options, rows: list[dict[str, Any]], out: Path) -> tuple[dict[str, Any] | None, list[Path]]:
    from . import plots
    from .results import best

    top = best(rows, opt.metric, plan.conditions)
    keys = [a.key for a in plan.axes]
    columns = ["index", *keys, "end_reason", "t_end", "t_event", "end_by", "warnings", *plan.metrics]
    meta = {"spec": plan.study.path, "task": plan.study.task.name, "sets": plan.study.sets,
            "axes": [{"key": a.key, "values": list(a.values)} for a in plan.axes],
            "random": opt.random, "seed": opt.seed, "metric": opt.metric, "subject_to": opt.subject_to,
            "inject": opt.inject, "best": top}
    write_results(out, rows, columns, meta)
    figures: list[Path] = []
    x, y = (opt.axes.split(",") if opt.axes else (keys + keys)[:2])
    if len(keys) >= 2 or opt.axes:
        for m in plan.metrics:
            figures.append(plots.heatmap(rows, x, y, m, out / f"heatmap_{terminal_safe(m)}.png", not opt.random))
    a, b = opt.pareto.split(",")
    figures.append(plots.pareto(rows, a, b, out / "pareto.png"))
    return top, figures


def terminal_safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in name)
