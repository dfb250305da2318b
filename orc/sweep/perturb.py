"""`--perturb TARGET=normal(S)` / `--perturb TARGET=uniform(H)`: with `--random N`, every draw
moves each number of TARGET (a parameter, or one number of it: `PR.q0[2]`) away from its value
in the spec (after the user's `--set`) by an independent N(0, S^2) or U(-H, H) deviate.

S and H are values in the spec's language and in the parameter's unit (bare: SI): one number
for every leaf (`normal(0.05 rad)`) or one per leaf (`uniform([0.1, 0.1, 0, 0, 0, 0] rad)`; a
matrix's or a list of frames' spreads as a list of the same numbers, nested or flat); a leaf
whose spread is 0 is not perturbed and gets no column. The draws come from the study's one
seeded stream (grid.random_points), after the `--grid` axes of the same point, so a study is
reproduced by its seed.
"""
from __future__ import annotations

import math
import random
import re
from dataclasses import dataclass
from typing import Any

from ..check.values import Q, fold
from ..diagnostics import CompileError, DiagnosticSink
from ..source import SourceFile, blanked
from ..syntax.parser import parse
from ..syntax.to_ast import value_to_ast
from ..units import parse_unit_string
from .grid import GridError, Option, Piece, Target, parse_target
from .leaves import Value, index_text, leaf, paths, with_leaf

DISTRIBUTIONS = ("normal", "uniform")
_CALL = re.compile(r"^\s*(normal|uniform)\s*\((.*)\)\s*$", re.S)


@dataclass(frozen=True)
class PerturbText:
    option: Option
    target: Target
    distribution: str
    spread: Piece


@dataclass(frozen=True)
class Perturbation:
    """A checked `--perturb`: the base value of its target and the spread of each leaf (SI)."""

    key: str
    param: str
    index: tuple[int, ...]
    distribution: str  # normal: S is the standard deviation; uniform: H the half-width
    base: Value  # the target's value in the spec (a number, or a whole value)
    spreads: tuple[tuple[tuple[int, ...], float], ...]  # (leaf path within base, spread), spread > 0

    @property
    def whole(self) -> bool:
        return isinstance(self.base, tuple)

    @property
    def columns(self) -> tuple[str, ...]:
        return tuple(self.key + index_text(p) for p, _ in self.spreads)

    def cells(self, v: Value) -> dict[str, Any]:
        return {self.key + index_text(p): float(leaf(v, p)) for p, _ in self.spreads}

    def draw(self, rng: random.Random) -> Value:
        v = self.base
        for p, s in self.spreads:
            d = rng.gauss(0.0, s) if self.distribution == "normal" else rng.uniform(-s, s)
            v = with_leaf(v, p, float(leaf(self.base, p)) + d)
        return v


def parse_perturb(text: str, number: int) -> PerturbText:
    opt = Option("--perturb", number, text)
    eq = text.find("=")
    m = _CALL.match(text[eq + 1:]) if eq >= 0 else None
    if eq < 0 or m is None:
        raise GridError(opt.diagnostic(max(eq + 1, 0), len(text),
                                       "expected MODULE.PARAM=normal(S) or MODULE.PARAM=uniform(H): name the "
                                       "distribution (S its standard deviation, H its half-width)"))
    target = parse_target(opt, eq)
    start = eq + 1 + m.start(2)
    body = m.group(2)
    lead = len(body) - len(body.lstrip())
    piece = Piece(body.strip(), start + lead, start + lead + len(body.strip()))
    if not piece.text:
        raise GridError(opt.diagnostic(piece.start, piece.end, f"{m.group(1)}() needs a spread"))
    return PerturbText(opt, target, m.group(1), piece)


def _fold(p: PerturbText) -> tuple[Q | None, list[str]]:
    """The spread's text folded (units to SI), its diagnostics mapped into the option."""
    opt, piece = p.option, p.spread
    src = SourceFile(opt.path, blanked(opt.text[:piece.start]) + piece.text)
    sink = DiagnosticSink()
    try:
        q = fold(value_to_ast(parse(src, start="set_value"), src), {}, sink)
    except CompileError as err:
        sink.extend(err.diagnostics)
        q = None
    problems: list[str] = [opt.diagnostic(src.offset(d.span.line, d.span.col), src.offset(d.span.end_line, d.span.end_col),
                                          d.message) for d in sink.items]
    return (q if not problems else None), problems


def _flat(q: Q) -> list[Q]:
    """The numbers of a list, nested or not, in row order (a spread per number of a matrix or frames)."""
    return [x for item in q.data for x in _flat(item)] if isinstance(q.data, list) else [q]


def _number(q: Q, units: tuple[str, ...]) -> float | None:
    if not isinstance(q.data, float) or isinstance(q.data, bool) or not math.isfinite(q.data):
        return None
    if q.dim is not None and all(q.dim != parse_unit_string(u).dim for u in units):
        return None
    return q.data


def spreads(p: PerturbText, base: Value, units: tuple[str, ...]) -> tuple[Perturbation | None, list[str]]:
    """The checked perturbation of `base` (the target's value), or the problems with S."""
    q, problems = _fold(p)
    if q is None:
        return None, problems
    leaves = paths(base)
    opt, piece = p.option, p.spread
    items = _flat(q) if isinstance(q.data, list) else [q] * len(leaves)
    if len(items) != len(leaves):
        return None, [opt.diagnostic(piece.start, piece.end, f"one spread for every number of "
                                     f"'{p.target.key}' ({len(leaves)}) or one for all, found {len(items)}")]
    values = [_number(x, units) for x in items]
    if any(v is None or v < 0 for v in values):
        return None, [opt.diagnostic(piece.start, piece.end, f"a spread is a number not below 0 in "
                                     f"'{units[0]}' (the unit of '{p.target.param_key}')")]
    kept = tuple((path, float(v)) for path, v in zip(leaves, values) if v)  # type: ignore[arg-type]
    if not kept:
        return None, [opt.diagnostic(piece.start, piece.end, "every spread is 0: nothing is perturbed")]
    return Perturbation(p.target.key, p.target.param_key, p.target.index, p.distribution, base, kept), []

