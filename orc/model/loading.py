"""Robot files -> `orc.ir.Robot` values for the model tools (CLI, golden script, tests, bench).

The real front end is `orc.pipeline.load_program`. Until it lands, a small interim reader of the
robot subset of the language (robot/joint blocks, `name = value unit;`, pi expressions, vectors
and matrices) stands in so that the robot files stay the single source of truth for parameters.
INTERIM: delete `_interim_load` once `orc.pipeline.load_program` exists everywhere.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

from ..ir import IDENTITY_FRAME, Joint, Robot
from ..source import Span

_UNIT_SCALE = {"mm": 1e-3, "deg": math.pi / 180.0}  # every other unit in robot files is SI


def load_robots(path: str) -> tuple[Robot, ...]:
    """Every robot declared in `path` (raises orc.diagnostics.CompileError on user errors)."""
    try:
        from ..pipeline import load_program  # type: ignore[attr-defined]
    except ImportError:
        return _interim_load(path)
    program, _sources = load_program(path)
    return tuple(program.robots)


def load_robot(path: str, name: str | None = None) -> Robot:
    robots = load_robots(path)
    if name is None:
        if len(robots) != 1:
            raise ValueError(f"{path}: declares {len(robots)} robots; choose one with --robot")
        return robots[0]
    for r in robots:
        if r.name == name:
            return r
    raise ValueError(f"{path}: no robot named {name!r} (have {', '.join(r.name for r in robots)})")


# --------------------------------------------------------------------------- interim reader
_TOKEN = re.compile(r"\s+|//[^\n]*|(?P<num>(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?)"
                    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>\^-?\d+|[{}\[\]();:=,*/+-])")


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ValueError(f"unexpected character {text[pos]!r} at offset {pos}")
        kind = m.lastgroup
        if kind is not None:
            out.append((kind, m.group(kind), text.count("\n", 0, pos) + 1))
        pos = m.end()
    return out


class _Reader:
    def __init__(self, path: str, text: str) -> None:
        self.path, self.toks, self.i = path, _tokens(text), 0

    def peek(self) -> str:
        return self.toks[self.i][1] if self.i < len(self.toks) else ""

    def take(self, expected: str | None = None) -> str:
        tok = self.peek()
        if expected is not None and tok != expected:
            raise ValueError(f"{self.path}:{self.line()}: expected {expected!r}, got {tok!r}")
        self.i += 1
        return tok

    def line(self) -> int:
        return self.toks[min(self.i, len(self.toks) - 1)][2]

    def value(self) -> object:
        if self.peek() == "[":
            self.take("[")
            items = [self.value()]
            while self.peek() == ",":
                self.take(",")
                items.append(self.value())
            self.take("]")
            return items
        return self.sum()

    def sum(self) -> float:
        x = self.product()
        while self.peek() in "+-" and self.peek():
            x = x + self.product() if self.take() == "+" else x - self.product()
        return x

    def product(self) -> float:
        x = self.unary()
        while self.peek() in ("*", "/") or self.peek() == "pi":
            op = "*" if self.peek() == "pi" else self.take()
            y = self.unary()
            x = x * y if op == "*" else x / y
        return x

    def unary(self) -> float:
        if self.peek() == "-":
            self.take()
            return -self.unary()
        if self.peek() == "(":
            self.take("(")
            x = self.sum()
            self.take(")")
            return x
        tok = self.take()
        if tok == "pi":
            return math.pi
        return float(tok)

    def unit_scale(self) -> float:
        scale = 1.0
        while self.peek() not in (";", ""):
            tok = self.take()
            scale *= _UNIT_SCALE.get(tok, 1.0)
        return scale

    def props(self) -> dict[str, object]:
        props: dict[str, object] = {}
        while self.peek() not in ("}", "joint"):
            key = self.take()
            self.take("=")
            val = self.value()
            props[key] = _scaled(val, self.unit_scale())
            self.take(";")
        return props


def _scaled(v: object, s: float) -> object:
    return [_scaled(x, s) for x in v] if isinstance(v, list) else float(v) * s  # type: ignore


def _interim_load(path: str) -> tuple[Robot, ...]:
    rd = _Reader(path, Path(path).read_text())
    robots = []
    while rd.peek():
        rd.take("robot")
        line, name = rd.line(), rd.take()
        rd.take("{")
        props, joints = rd.props(), []
        while rd.peek() == "joint":
            rd.take("joint")
            jline, jname = rd.line(), rd.take()
            rd.take(":")
            kind = rd.take()
            rd.take("{")
            joints.append(_joint(path, jname, kind, len(joints) + 1, rd.props(), jline))
            rd.take("}")
            props.update(rd.props())
        rd.take("}")
        robots.append(Robot(
            name=name, joints=tuple(joints), base=_frame(props.get("base")),
            tool=_frame(props.get("tool")),
            gravity=tuple(props.get("gravity", [0.0, 0.0, -9.81])),  # type: ignore[arg-type]
            span=Span(path, line, 1, line, 2), source_path=path))
    return tuple(robots)


def _frame(v: object) -> tuple:
    if v is None:
        return IDENTITY_FRAME
    return tuple(tuple(float(x) for x in row) for row in v)  # type: ignore[union-attr]


def _joint(path: str, name: str, kind: str, index: int, p: dict, line: int) -> Joint:
    rng = p.get("range", [-math.inf, math.inf])
    return Joint(
        name=name, index=index, sigma=0 if kind == "revolute" else 1,
        alpha=p.get("alpha", 0.0), d=p.get("d", 0.0), theta=p.get("theta", 0.0),
        r=p.get("r", 0.0), q_min=rng[0], q_max=rng[1], mass=p.get("mass", 0.0),
        com=tuple(p.get("com", [0.0, 0.0, 0.0])),
        inertia=tuple(tuple(row) for row in p.get("inertia", [[0.0] * 3] * 3)),
        viscous=p.get("viscous", 0.0), coulomb=p.get("coulomb", 0.0),
        rotor_inertia=p.get("rotor_inertia", 0.0), tau_max=p.get("tau_max", math.inf),
        span=Span(path, line, 1, line, 2))
