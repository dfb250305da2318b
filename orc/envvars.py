"""Numbers orc reads from its environment variables (ORC_MAX_STATES, ORC_MAX_TRACE_BYTES,
ORC_LOCK_TIMEOUT, ...): ASCII digits only (orc/ascii_numbers.py), at least a minimum, else
one error line naming the variable (`abc` was a ValueError traceback, `５` read as 5). Light: no
import of the compiler."""
from __future__ import annotations

import os

from .ascii_numbers import parse_float, parse_int

__all__ = ["EnvironmentValueError", "env_float", "env_int"]


class EnvironmentValueError(Exception):
    """A variable of orc's environment that does not hold the number it must: a user error,
    `orc: error: ...` exit 1 (orc.cli)."""


def env_int(name: str, default: int, minimum: int, unit: str) -> int:
    """The whole number of `unit` in the variable `name` (at least `minimum`), `default` when unset."""
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    value = parse_int(text)
    if value is None or value < minimum:
        raise EnvironmentValueError(f"{name}={text[:40]!r} is not a whole number of {unit} ({minimum} or more, "
                                    "ASCII digits)")
    return value


def env_float(name: str, default: float, minimum: float, unit: str) -> float:
    """The finite number of `unit` in the variable `name` (at least `minimum`), `default` when unset."""
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    value = parse_float(text)
    if value is None or value < minimum:
        raise EnvironmentValueError(f"{name}={text[:40]!r} is not a number of {unit} ({minimum:g} or more, "
                                    "ASCII digits)")
    return value
