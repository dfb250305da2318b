"""The axes of a study: `M.P=a:b:n` (n values from a to b), `M.P=v1,v2,...`, and random draws.

An axis names a scalar run-time parameter (orc/codegen/runtime_params.py `is_runtime`); its
values are in the spec's language (`200ms`, `0.01`), read by the checker, and carried in SI.
"""
from __future__ import annotations

import itertools
import math
import random
import re
from dataclasses import dataclass

_TARGET = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\.([A-Za-z_][A-Za-z0-9_]*)$")

MAX_POINTS = 100_000  # points of one study: each a summary in memory and a run


class GridError(Exception):
    """A malformed `--grid` (the message names it)."""


@dataclass(frozen=True)
class AxisText:
    """`--grid` as written: the target and either a range (a, b, n) or a list of values."""

    text: str
    module: str
    param: str
    values: tuple[str, ...]  # a list, or (a, b) of a range
    count: int  # n of a range, 0 for a list

    @property
    def key(self) -> str:
        return f"{self.module}.{self.param}"


@dataclass(frozen=True)
class Axis:
    key: str
    values: tuple[float, ...]  # SI
    low: float
    high: float  # the range random draws take
    continuous: bool  # a range (random draws uniform in it), else a list (draws among its values)


def parse_axis(text: str) -> AxisText:
    target, eq, rest = text.partition("=")
    m = _TARGET.match(target.strip())
    if not eq or m is None:
        raise GridError(f"--grid '{text}': expected MODULE.PARAM=A:B:N or MODULE.PARAM=V1,V2,...")
    parts = [p.strip() for p in rest.split(":")]
    if len(parts) == 3:
        if not re.fullmatch(r"[0-9]+", parts[2]) or not 1 <= int(parts[2]) <= MAX_POINTS:
            raise GridError(f"--grid '{text}': the count N of A:B:N must be a whole number from 1 to {MAX_POINTS}")
        if not parts[0] or not parts[1]:
            raise GridError(f"--grid '{text}': A:B:N needs both ends")
        return AxisText(text, m.group(1), m.group(2), (parts[0], parts[1]), int(parts[2]))
    if len(parts) != 1:
        raise GridError(f"--grid '{text}': a range is A:B:N (three fields)")
    values = tuple(v.strip() for v in rest.split(","))
    if not all(values):
        raise GridError(f"--grid '{text}': an empty value in the list")
    return AxisText(text, m.group(1), m.group(2), values, 0)


def axis_values(a: AxisText, si: list[float]) -> Axis:
    """The axis from the checked SI values of its texts (range ends, or the list)."""
    if a.count:
        lo, hi = si
        n = a.count
        vals = tuple(lo + (hi - lo) * i / (n - 1) for i in range(n)) if n > 1 else (lo,)
        if n > 1:
            vals = vals[:-1] + (hi,)  # the stated end exactly
        return Axis(a.key, vals, min(lo, hi), max(lo, hi), True)
    return Axis(a.key, tuple(si), min(si), max(si), False)


def too_many_points(axes: list[Axis], random_count: int) -> str | None:
    """Why a study is refused for its size (every point is held in memory and run), or None."""
    n = random_count or math.prod(len(a.values) for a in axes)
    if n <= MAX_POINTS:
        return None
    what = f"--random {random_count}" if random_count else " x ".join(str(len(a.values)) for a in axes) + " grid values"
    return f"a study of {n} points ({what}) is more than the {MAX_POINTS} orc runs at once; split it or use fewer values"


def grid_points(axes: list[Axis]) -> list[dict[str, float]]:
    """Every combination, the last axis varying fastest."""
    return [dict(zip((a.key for a in axes), combo)) for combo in itertools.product(*(a.values for a in axes))]


def random_points(axes: list[Axis], n: int, seed: int) -> list[dict[str, float]]:
    """n draws, each axis uniform over its range (a list axis: one of its values)."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        out.append({a.key: rng.uniform(a.low, a.high) if a.continuous else rng.choice(a.values)
                    for a in axes})
    return out
