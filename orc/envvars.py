"""Numbers orc reads from its environment variables (ORC_MAX_STATES, ...): ASCII digits only,
within a range, else one error line naming the variable (was: a ValueError traceback for
`abc`, and `５` read as 5). Light: no import of the compiler."""
from __future__ import annotations

import os

from .sim.ascii_numbers import parse_float, parse_int

__all__ = ["EnvironmentValueError", "env_float", "env_int"]


class EnvironmentValueError(Exception):
    """A variable of orc's environment that does not hold the number it must: a user error."""


def env_int(name: str, default: int, minimum: int = 1) -> int:
    """The whole number in the variable `name` (at least `minimum`), or `default` when unset."""
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    value = parse_int(text)
    if value is None or value < minimum:
        raise EnvironmentValueError(f"{name}={text[:40]!r} is not a whole number of {minimum} or more "
                                    "in ASCII digits")
    return value


def env_float(name: str, default: float, minimum: float = 0.0) -> float:
    """The finite number in the variable `name` (more than `minimum`), or `default` when unset."""
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    value = parse_float(text)
    if value is None or value <= minimum:
        raise EnvironmentValueError(f"{name}={text[:40]!r} is not a number above {minimum:g} in ASCII "
                                    "digits (2.5, 1e3)")
    return value
