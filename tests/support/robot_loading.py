"""Robot files -> `orc.ir.Robot` values for the model tools (CLI, golden script, tests, bench).

The robot files go through the real front end (`orc.pipeline.load_program`: parser + checker),
so the model tools see exactly the IR the rest of orc sees.
"""
from __future__ import annotations

from orc.ir import Robot
from orc.pipeline import load_program


def load_robots(path: str) -> tuple[Robot, ...]:
    """Every robot declared in `path` (raises orc.diagnostics.CompileError on user errors)."""
    program, _sources = load_program(path)
    return tuple(program.robots)


def load_robot(path: str, name: str | None = None) -> Robot:
    """The robot `name` of `path`, or its only robot; ValueError when that is ambiguous."""
    robots = load_robots(path)
    if name is None:
        if len(robots) != 1:
            names = ", ".join(r.name for r in robots) or "none"
            raise ValueError(f"{path}: declares {len(robots)} robots ({names}); choose one with --robot")
        return robots[0]
    for r in robots:
        if r.name == name:
            return r
    raise ValueError(f"{path}: no robot named {name!r} (have {', '.join(r.name for r in robots)})")
