"""The axes of a study as written: `--grid TARGET=A:B:N`, `--grid TARGET=V1,V2,...`, and the
grid or random points over the checked axes (points.py checks them; perturb.py adds `--perturb`).

TARGET is `MODULE.PARAM` (a scalar, or a whole vector, matrix or list of frames: then each value
is a whole value, `[0, -1.57, 1.57, 0, -1.57, 0] rad`) or `MODULE.PARAM[i]...` (one number of
it, 0-based: `PR.q0[2]`, `TG.via[1][0][3]`). Values are in the spec's language (`200ms`, `85
deg`, lists with units), split on the commas and colons outside brackets. Every problem with an
option's text is a diagnostic with a span into it (`--grid[2]:1:12: error: ...`, the index
counting that option from 1, like `--set[k]`).
"""
from __future__ import annotations

import itertools
import math
import random
import re
from dataclasses import dataclass
from typing import Any

from ..diagnostics import Diagnostic, Severity, render
from ..source import SourceFile
from .leaves import Value, index_text, interpolate, leaf, paths

_TARGET = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\.([A-Za-z_][A-Za-z0-9_]*)((?:\s*\[\s*[0-9]+\s*\])*)\s*$")
_INDEX = re.compile(r"\[\s*([0-9]+)\s*\]")


class Located(str):
    """A rendered diagnostic about an option's text (printed as it is, not after `orc: error:`)."""

MAX_POINTS = 100_000  # points of one study: each a summary in memory and a run


class GridError(Exception):
    """A malformed option or a refused point: `problem` is a Located diagnostic or a message."""

    def __init__(self, problem: str) -> None:
        super().__init__(problem)
        self.problem = problem


@dataclass(frozen=True)
class Option:
    """One option as the user wrote it: `--grid` number k (from 1) and its text."""

    name: str
    number: int
    text: str

    @property
    def path(self) -> str:
        return f"{self.name}[{self.number}]"

    def diagnostic(self, start: int, end: int, message: str) -> Located:
        """An error under text[start:end] (0-based offsets), rendered with the option's line."""
        src = SourceFile(self.path, self.text)
        return Located(render(Diagnostic(Severity.ERROR, src.span_at(start, end), message), {self.path: src}))


@dataclass(frozen=True)
class Piece:
    """A value's text inside the option and where it lies (offsets into Option.text)."""

    text: str
    start: int
    end: int


@dataclass(frozen=True)
class Target:
    module: str
    param: str
    index: tuple[int, ...]  # () the whole parameter
    start: int
    end: int  # the target's offsets in the option text

    @property
    def param_key(self) -> str:
        return f"{self.module}.{self.param}"

    @property
    def key(self) -> str:
        return self.param_key + index_text(self.index)


@dataclass(frozen=True)
class AxisText:
    """`--grid` as written: the target and either a range (a, b, n) or a list of values."""

    option: Option
    target: Target
    values: tuple[Piece, ...]  # a list, or (a, b) of a range
    count: int  # n of a range, 0 for a list

    @property
    def text(self) -> str:
        return self.option.text

    @property
    def key(self) -> str:
        return self.target.key


@dataclass(frozen=True)
class Axis:
    """A checked axis: its values in SI (numbers for one number of a parameter, whole values
    otherwise) and the columns it gives sweep.csv."""

    key: str  # as the target reads: SING.det_s, PR.q0[2], PR.q0
    param: str  # MODULE.PARAM
    index: tuple[int, ...]
    values: tuple[Value, ...]
    low: float
    high: float  # the range random draws take (a number's axis)
    continuous: bool  # a range (random draws uniform in it), else a list (draws among its values)
    whole: bool = False  # each value a whole vector/matrix/frames value
    varying: tuple[tuple[int, ...], ...] = ()  # a whole axis: the leaves its values differ in

    @property
    def columns(self) -> tuple[str, ...]:
        if not self.whole:
            return (self.key,)
        own = tuple(self.key + index_text(p) for p in self.varying)
        return own if self.continuous else (self.key + "#",) + own

    def cells(self, v: Value) -> dict[str, Any]:
        """The point's value as its columns (SI numbers; `M.P#`: the position in the list)."""
        if not self.whole:
            return {self.key: v}
        out: dict[str, Any] = {} if self.continuous else {self.key + "#": self.values.index(v)}
        out.update({self.key + index_text(p): float(leaf(v, p)) for p in self.varying})
        return out

    def draw(self, rng: random.Random) -> Value:
        if not self.continuous:
            return rng.choice(self.values)
        if self.whole:
            return interpolate(self.values[0], self.values[-1], rng.uniform(0.0, 1.0))
        return rng.uniform(self.low, self.high)


def split_top(text: str, sep: str) -> list[tuple[int, int]]:
    """(start, end) of the fields of text separated by `sep` outside brackets and quotes."""
    out, depth, start, quoted = [], 0, 0, False
    for i, c in enumerate(text):
        if c == '"':
            quoted = not quoted
        elif not quoted and c in "[(":
            depth += 1
        elif not quoted and c in "])":
            depth -= 1
        elif not quoted and depth == 0 and c == sep:
            out.append((start, i))
            start = i + 1
    return out + [(start, len(text))]


def _piece(text: str, start: int, end: int) -> Piece:
    raw = text[start:end]
    lead = len(raw) - len(raw.lstrip())
    body = raw.strip()
    return Piece(body, start + lead, start + lead + len(body))


def parse_target(opt: Option, end: int) -> Target:
    text = opt.text[:end]
    m = _TARGET.match(text)
    if m is None:
        raise GridError(opt.diagnostic(0, end, "expected MODULE.PARAM or MODULE.PARAM[i] before '='"))
    index = tuple(int(x) for x in _INDEX.findall(m.group(3)))
    lead = len(text) - len(text.lstrip())
    return Target(m.group(1), m.group(2), index, lead, len(text.rstrip()))


def parse_axis(text: str, number: int = 1, option: str = "--grid") -> AxisText:
    opt = Option(option, number, text)
    eq = text.find("=")
    if eq < 0:
        raise GridError(opt.diagnostic(0, len(text), "expected MODULE.PARAM=A:B:N or MODULE.PARAM=V1,V2,..."))
    target = parse_target(opt, eq)
    fields = [_piece(text, eq + 1 + a, eq + 1 + b) for a, b in split_top(text[eq + 1:], ":")]
    if len(fields) == 3:
        a, b, n = fields
        if not re.fullmatch(r"[0-9]+", n.text) or not 1 <= int(n.text) <= MAX_POINTS:
            raise GridError(opt.diagnostic(n.start, n.end, f"the count N of A:B:N must be a whole number from 1 to {MAX_POINTS}"))
        for p in (a, b):
            if not p.text:
                raise GridError(opt.diagnostic(p.start, p.end, "A:B:N needs both ends"))
        return AxisText(opt, target, (a, b), int(n.text))
    if len(fields) != 1:
        raise GridError(opt.diagnostic(eq + 1, len(text), "a range is A:B:N (three fields)"))
    values = tuple(_piece(text, eq + 1 + a, eq + 1 + b) for a, b in split_top(text[eq + 1:], ","))
    for p in values:
        if not p.text:
            raise GridError(opt.diagnostic(p.start, p.end, "an empty value in the list"))
    return AxisText(opt, target, values, 0)


def axis_values(a: AxisText, si: list[Value], whole: bool = False, param: str = "") -> Axis:
    """The axis from the checked SI values of its texts (range ends, or the list)."""
    param = param or a.target.param_key
    index = a.target.index
    if whole:
        vals = tuple(si) if not a.count else tuple(
            interpolate(si[0], si[1], i / (a.count - 1) if a.count > 1 else 0.0) for i in range(a.count))
        varying = tuple(p for p in paths(vals[0]) if len({leaf(v, p) for v in vals}) > 1)
        return Axis(a.key, param, index, vals, 0.0, 1.0, bool(a.count), True, varying)
    if a.count:
        lo, hi = float(si[0]), float(si[1])
        n = a.count
        nums = tuple(lo + (hi - lo) * i / (n - 1) for i in range(n)) if n > 1 else (lo,)
        if n > 1:
            nums = nums[:-1] + (hi,)  # the stated end exactly
        return Axis(a.key, param, index, nums, min(lo, hi), max(lo, hi), True)
    nums = tuple(float(v) for v in si)
    return Axis(a.key, param, index, nums, min(nums), max(nums), False)


def too_many_points(axes: list[Axis], random_count: int) -> str | None:
    """Why a study is refused for its size (every point is held in memory and run), or None."""
    n = random_count or math.prod(len(a.values) for a in axes)
    if n <= MAX_POINTS:
        return None
    what = f"--random {random_count}" if random_count else " x ".join(str(len(a.values)) for a in axes) + " grid values"
    return f"a study of {n} points ({what}) is more than the {MAX_POINTS} orc runs at once; split it or use fewer values"


def grid_points(axes: list[Axis]) -> list[dict[str, Value]]:
    """Every combination, the last axis varying fastest."""
    return [dict(zip((a.key for a in axes), combo)) for combo in itertools.product(*(a.values for a in axes))]


def random_points(axes: list[Axis], n: int, seed: int, extra: list[Any] | None = None) -> list[dict[str, Value]]:
    """n draws: each axis uniform over its range (a list axis: one of its values), then each
    perturbation (perturb.py) around its base value, in the order given, from one seeded stream."""
    rng = random.Random(seed)
    dims = list(axes) + list(extra or [])
    return [{d.key: d.draw(rng) for d in dims} for _ in range(n)]
