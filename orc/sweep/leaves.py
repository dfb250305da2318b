"""The numbers of a parameter's value: a scalar, or nested tuples (a vector, a matrix's rows, a
list of frames), each number a *leaf* addressed by its index path (`PR.q0[2]`: (2,);
`TG.via[1][0][3]`: (1, 0, 3), 0-based as in the checker's messages).

A value goes back to the checker as the language's literal (`[0.0, -1.57, ...]`, SI numbers
written in their shortest round-trip form), so a point is checked exactly like `orc run --set`.
"""
from __future__ import annotations

from typing import Any

Value = Any  # float, or a tuple of Values


def is_number(v: Value) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def shape(v: Value) -> Any:
    """None for a number, else the nested shape (a size is structural: compared with the build's)."""
    return tuple(shape(x) for x in v) if isinstance(v, tuple) else None


def paths(v: Value, prefix: tuple[int, ...] = ()) -> list[tuple[int, ...]]:
    """The index path of every leaf, in row order."""
    if isinstance(v, tuple):
        return [p for i, x in enumerate(v) for p in paths(x, prefix + (i,))]
    return [prefix]


def leaf(v: Value, index: tuple[int, ...]) -> Value:
    for i in index:
        v = v[i]
    return v


def with_leaf(v: Value, index: tuple[int, ...], x: Value) -> Value:
    if not index:
        return x
    i = index[0]
    return v[:i] + (with_leaf(v[i], index[1:], x),) + v[i + 1:]


def flat(v: Value) -> list[float]:
    return [float(leaf(v, p)) for p in paths(v)]


def index_text(index: tuple[int, ...]) -> str:
    return "".join(f"[{i}]" for i in index)


class Raw(str):
    """Text put into a literal as written (a swept component's value in the option's text)."""


def literal(v: Value) -> str:
    """The value in the language's syntax (SI numbers; Raw text as it is)."""
    if isinstance(v, Raw):
        return str(v)
    if isinstance(v, tuple):
        return "[" + ", ".join(literal(x) for x in v) + "]"
    x = float(v)
    return repr(x) if x != 0.0 else "0.0"


def interpolate(a: Value, b: Value, t: float) -> Value:
    """a + t (b - a), leaf by leaf (the segment between two values of one shape)."""
    if isinstance(a, tuple):
        return tuple(interpolate(x, y, t) for x, y in zip(a, b))
    if t == 1.0:
        return float(b)  # the stated end exactly
    return float(a) + (float(b) - float(a)) * t
