"""`orc run --inject KIND:...@WHEN`: a fault injected into the simulation (issue 10, item 5).

    nan:M.p@1.2s                      the output port M.p is NaN after M's first release at or
                                      after 1.2 s (`@A..B`: every release in [A, B))
    torque_pulse:3:50Nm@1.0s..1.1s    50 N*m added to joint 3's command (joints from 1; `N` for a
                                      prismatic joint) in [1.0 s, 1.1 s), before the saturation
    sensor_dropout:q@1.5s..1.6s       the plant's output port q reads zero in [1.5 s, 1.6 s)

Times take us, ms or s; amounts N*m (also `Nm`) or N. The text is checked here, as diagnostics
pointing into it (`--inject:1:5: error: ...`); the simulator receives only numbers
(`nan:PORT:FROM_US:TO_US`, ports numbered by orc/codegen/faults.py's port table), never text
from the spec or the command line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..codegen.model import TaskContext
from ..diagnostics import DiagnosticSink
from ..source import SourceFile, Span

SOURCE = "--inject"
KINDS = ("nan", "torque_pulse", "sensor_dropout")
_TIME_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0}
_FORCE_UNITS = {"Nm": 1.0, "N*m": 1.0, "N": 1.0}
_NUMBER = r"[+-]?[0-9]+(?:\.[0-9]*)?(?:[eE][+-]?[0-9]+)?"
_WHEN = re.compile(rf"^({_NUMBER})\s*(us|ms|s)(?:\.\.({_NUMBER})\s*(us|ms|s))?$", re.ASCII)
_AMOUNT = re.compile(rf"^({_NUMBER})\s*(N\*m|Nm|N)$", re.ASCII)


@dataclass(frozen=True)
class Injection:
    kind: str
    target: int  # port index (nan, sensor_dropout) or joint index from 0 (torque_pulse)
    from_us: int
    to_us: int  # -1: one release
    amount: float = 0.0  # N*m or N
    label: str = ""  # what is injected, for reports (`TF.e`, `joint 3`)

    def argument(self) -> str:
        """The simulator's `--inject` value: numbers only (templates/runtime/orc/faults.hpp)."""
        if self.kind == "torque_pulse":
            return f"torque_pulse:{self.target}:{self.amount!r}:{self.from_us}:{self.to_us}"
        return f"{self.kind}:{self.target}:{self.from_us}:{self.to_us}"


def _span(col: int, end: int) -> Span:
    return Span(SOURCE, 1, col + 1, 1, max(end, col + 1) + 1)


def parse_injection(text: str, ctx: TaskContext, sink: DiagnosticSink,
                    sources: dict[str, SourceFile]) -> Injection | None:
    """The injection `text` asks for in the task of `ctx`, or None after diagnostics."""
    sources[SOURCE] = SourceFile(SOURCE, text)
    what, at, when = text.partition("@")
    kind, _, rest = what.partition(":")
    if kind not in KINDS:
        sink.error(_span(0, len(kind)), f"unknown fault '{kind}', expected one of {', '.join(KINDS)} "
                                        "(KIND:TARGET@WHEN, e.g. nan:TF.e@1.2s)")
        return None
    if not at:
        sink.error(_span(0, len(text)), f"'{kind}' needs an instant: {kind}:...@1.2s or @1.0s..1.1s")
        return None
    times = _when(when, len(what) + 1, sink)
    head = len(kind) + 1
    if kind == "torque_pulse":
        target = _pulse(rest, head, ctx, sink)
    else:
        target = _port(rest, head, kind, ctx, sink)
    if times is None or target is None:
        return None
    if kind == "torque_pulse" and times[1] < 0:
        sink.error(_span(len(what) + 1, len(text)), "a torque pulse lasts an interval: @1.0s..1.1s")
        return None
    return Injection(kind, target[0], times[0], times[1], target[1], target[2])


def _when(text: str, col: int, sink: DiagnosticSink) -> tuple[int, int] | None:
    m = _WHEN.match(text)
    if not m:
        sink.error(_span(col, col + len(text)), f"'{text}' is not an instant or an interval "
                                               "(1.2s, 1.0s..1.1s; units us, ms, s)")
        return None
    start = float(m.group(1)) * _TIME_UNITS[m.group(2)]
    end = float(m.group(3)) * _TIME_UNITS[m.group(4)] if m.group(3) else None
    if not 0 <= start <= 1e9 or (end is not None and not start < end <= 1e9):
        sink.error(_span(col, col + len(text)), "the instants must satisfy 0 <= FROM < TO <= 1e9 s")
        return None
    return int(round(start * 1e6)), (int(round(end * 1e6)) if end is not None else -1)


def _port(text: str, col: int, kind: str, ctx: TaskContext, sink: DiagnosticSink
          ) -> tuple[int, float, str] | None:
    """nan: any guarded output port `M.p`; sensor_dropout: a plant output (`q` or `PR.q`)."""
    plant = ctx.plant.name
    name = f"{plant}.{text}" if kind == "sensor_dropout" and "." not in text else text
    table = [(m.name, pm.port) for m in ctx.modules for pm in m.outputs if pm.ctype != "bool"]
    index = {f"{m}.{p}": i for i, (m, p) in enumerate(table)}
    allowed = [n for n in index if kind == "nan" or n.startswith(plant + ".")]
    if name not in allowed:
        which = "a numeric output port" if kind == "nan" else f"an output port of the plant '{plant}'"
        sink.error(_span(col, col + len(text)), f"'{text}' is not {which}; one of: {', '.join(allowed)}")
        return None
    return index[name], 0.0, name


def _pulse(text: str, col: int, ctx: TaskContext, sink: DiagnosticSink) -> tuple[int, float, str] | None:
    joint, colon, amount = text.partition(":")
    n = int(ctx.robot["nq"])
    if not (joint.isascii() and joint.isdigit() and 1 <= int(joint) <= n):
        sink.error(_span(col, col + len(joint)), f"'{joint}' is not a joint: 1 to {n}")
        return None
    m = _AMOUNT.match(amount) if colon else None
    if m is None:
        at = col + len(joint) + 1
        sink.error(_span(at, at + len(amount)), f"'{amount}' is not a torque (50Nm, 50 N*m; N for a prismatic joint)")
        return None
    value = float(m.group(1)) * _FORCE_UNITS[m.group(2)]
    if not abs(value) <= 1e9:
        sink.error(_span(col, col + len(text)), "the torque is out of range")
        return None
    return int(joint) - 1, value, f"joint {joint}"
