"""Numbers in option texts and environment variables: ASCII digits only, finite.

Python's `int`, `float` and a regular expression's `\\d` take any Unicode decimal digit
(`int("５")` is 5, `float("١.٥")` is 1.5), `_` between digits (`int("1_0")` is 10), spaces
around the number and, for `float`, `nan`, `inf` and `infinity`: an option text that reads as
another number than the one shown, or as no number at all. Every number orc reads from an
option's text or a variable goes through here (or through a pattern written with `[0-9]` and
re.ASCII); the argparse types raise argparse's own error (usage, exit 2). Light: orc/cli/arguments.py and
orc/cli/sweep_args.py import it before the compiler.
"""
from __future__ import annotations

import argparse
import math
import re

__all__ = ["DECIMAL", "WHOLE", "argparse_float", "argparse_int", "argparse_ranged", "parse_float", "parse_int"]

DECIMAL = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"  # 12, -0.5, .5, 1e-3
WHOLE = r"[+-]?[0-9]+"
_DECIMAL = re.compile(DECIMAL, re.ASCII)
_WHOLE = re.compile(WHOLE, re.ASCII)
_MAX_DIGITS = 4000  # Python's own limit on int(str): a longer text is refused here, not by a ValueError


def parse_int(text: str) -> int | None:
    """The whole number `text` writes in ASCII digits (an optional sign), else None."""
    if len(text) > _MAX_DIGITS or not _WHOLE.fullmatch(text):
        return None
    return int(text)


def parse_float(text: str) -> float | None:
    """The finite number `text` writes in ASCII (12, -0.5, .5, 1e-3), else None (also when it
    overflows a double: 1e400)."""
    if len(text) > _MAX_DIGITS or not _DECIMAL.fullmatch(text):
        return None
    value = float(text)
    return value if math.isfinite(value) else None


def argparse_int(text: str) -> int:
    """argparse `type=` of a whole number: ASCII digits only."""
    value = parse_int(text)
    if value is None:
        raise argparse.ArgumentTypeError(f"expected a whole number in ASCII digits, got {text[:40]!r}")
    return value


def argparse_float(text: str) -> float:
    """argparse `type=` of a finite number: ASCII digits only (no nan, inf)."""
    value = parse_float(text)
    if value is None:
        raise argparse.ArgumentTypeError(f"expected a finite number in ASCII digits (2.5, 1e-3), got {text[:40]!r}")
    return value


_SPECIAL = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}


def argparse_ranged(text: str) -> float:
    """argparse `type=` of a number its command checks against a range itself (`--t-max`):
    ASCII digits, or nan and inf written out, which that check refuses with its own message."""
    if text.strip().lower() in _SPECIAL:
        return float(text)
    return argparse_float(text)
