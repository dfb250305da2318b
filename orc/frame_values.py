"""Frames as values: `translate(x, y, z)`, `rotx/roty/rotz(angle)`, the product `A * B` of two
frames, and `start` (the tool frame at the plant's initial configuration, FK(q0)), so that via
frames can be written relative to the start pose (docs/language.md, "Values").

Every result is an ordinary folded value (3 rows [r1, r2, r3, p], p in m), checked and printed
(`orc dump --stage ir`) like a frame written by hand.
"""
from __future__ import annotations

from collections.abc import Sequence

from . import ir, portable
from .diagnostics import DiagnosticSink
from .front.memo import memoized
from .source import Span
from .units import UNITS
from .values import Q, Word, _frame_matrix, as_scalar, describe

FRAME_FUNCTIONS = ("translate", "rotx", "roty", "rotz")
START = "start"  # the name of the start pose in a task's values (orc/check_task.py)


def frame_q(T: Sequence[Sequence[float]], span: Span) -> Q:
    """A 3x4 (or 4x4) matrix as a folded frame value (rotation bare, position in m)."""
    length = UNITS["m"].dim
    rows = [Q([Q(float(T[i][j]), None, span) for j in range(3)] + [Q(float(T[i][3]), length, span)], None, span)
            for i in range(3)]
    return Q(rows, None, span)


def is_frame(q: Q) -> bool:
    return (isinstance(q.data, list) and len(q.data) == 3
            and all(isinstance(r.data, list) and len(r.data) == 4 for r in q.data))


def _identity() -> list[list[float]]:
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def frame_product(a: tuple[tuple[float, ...], ...], b: tuple[tuple[float, ...], ...]) -> list[list[float]]:
    """[A | 0 0 0 1] [B | 0 0 0 1] of two 3x4 frames, the first three rows. A kernel of the
    checker (orc/front/memo.py), in orc.portable's arithmetic (the product reaches the output)."""
    return portable.matmul(portable.homogeneous(a), portable.homogeneous(b))[:3]


def product(a: Q, b: Q, span: Span, sink: DiagnosticSink) -> Q | None:
    """A * B of two frames: B expressed in A (the pose of B's frame in A's reference)."""
    A, B = _frame_matrix(a, sink, "the left operand of '*'"), _frame_matrix(b, sink, "the right operand of '*'")
    return None if A is None or B is None else frame_q(memoized(frame_product, A, B), span)


def call(func: str, args: list[Q], span: Span, sink: DiagnosticSink) -> Q | None:
    """`translate(x, y, z)` (lengths, bare: m) or `rotx(a)` / `roty(a)` / `rotz(a)` (angles)."""
    want = 3 if func == "translate" else 1
    if len(args) != want:
        sink.error(span, f"'{func}' takes {want} argument{'s' if want > 1 else ''}")
        return None
    if any(isinstance(a.data, Word) for a in args):
        word = next(a for a in args if isinstance(a.data, Word))
        sink.error(word.span, f"unknown name '{word.data.name}'")  # type: ignore[union-attr]
        return None
    T = _identity()
    if func == "translate":
        p = [as_scalar(a, "m", sink, f"argument of '{func}'") for a in args]
        if any(x is None for x in p):
            return None
        for i in range(3):
            T[i][3] = float(p[i])  # type: ignore[arg-type]
        return frame_q(T, span)
    angle = as_scalar(args[0], "rad", sink, f"argument of '{func}'")
    if angle is None:
        return None
    R = portable.rot_axis(func[-1], angle)  # exactly rounded cos and sin
    for i in range(3):
        T[i][:3] = R[i]
    return frame_q(T, span)


def forward_frames(robot: ir.Robot, q: tuple[float, ...]) -> list[list[list[float]]]:
    """FK at q (orc.model.folded.forward_frames): frames 1..N then the tool frame, each 4x4. A
    kernel of the checker (orc/front/memo.py), in orc.portable's arithmetic (FK(q0) reaches the
    output as `start` and as a run-time block)."""
    from .model.folded import forward_frames as fk

    return fk(robot, [float(x) for x in q])


def not_a_frame(q: Q, sink: DiagnosticSink) -> None:
    sink.error(q.span, f"'*' of a frame needs a frame on both sides, found {describe(q)}")
