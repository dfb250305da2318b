"""Canonical text dumps of the AST and IR: sorted, stable, no addresses, used as test expectations."""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from .source import Span


def _scalar(x: Any) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return repr(0.0 if x == 0 else x)  # no "-0.0": folding may produce either sign
    if isinstance(x, str):
        return repr(x)
    if isinstance(x, Span):
        return f"@{x.line}:{x.col}-{x.end_line}:{x.end_col}"
    return repr(x)


def _is_flat(x: Any) -> bool:
    return isinstance(x, tuple) and all(isinstance(i, (int, float, bool)) for i in x)


def dump(obj: Any, spans: bool = True) -> str:
    lines: list[str] = []
    _dump(obj, 0, lines, spans, "")
    return "\n".join(lines) + "\n"


def _dump(obj: Any, depth: int, out: list[str], spans: bool, label: str) -> None:
    pad = "  " * depth
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type) and not isinstance(obj, Span):
        out.append(f"{pad}{label}{type(obj).__name__}")
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            if isinstance(value, Span) and not spans:
                continue
            _dump(value, depth + 1, out, spans, f"{f.name}: ")
    elif isinstance(obj, (tuple, list)) and not _is_flat(obj):
        if not obj:
            out.append(f"{pad}{label}[]")
            return
        out.append(f"{pad}{label}[")
        for item in obj:
            _dump(item, depth + 1, out, spans, "- ")
        out.append(f"{pad}]")
    elif isinstance(obj, dict):
        out.append(f"{pad}{label}{{")
        for key in sorted(obj):
            _dump(obj[key], depth + 1, out, spans, f"{key}: ")
        out.append(f"{pad}}}")
    elif _is_flat(obj):
        out.append(f"{pad}{label}[" + ", ".join(_scalar(x) for x in obj) + "]")
    else:
        out.append(f"{pad}{label}{_scalar(obj)}")
