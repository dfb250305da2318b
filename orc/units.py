"""Units and dimensions. Every quantity is stored in SI; a bare number takes the expected SI unit.

A dimension is a tuple of exponents over (m, kg, s, rad). Radians are kept as their own base
dimension so that an angle given in metres is caught, while a bare number is always accepted.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .portable import ipow

BASES = ("m", "kg", "s", "rad")
Dim = tuple[int, int, int, int]
DIMLESS: Dim = (0, 0, 0, 0)


@dataclass(frozen=True, slots=True)
class Unit:
    scale: float  # SI value of one unit
    dim: Dim


# name -> (scale to SI, dimension)
UNITS: dict[str, Unit] = {
    "m": Unit(1.0, (1, 0, 0, 0)), "mm": Unit(1e-3, (1, 0, 0, 0)), "cm": Unit(1e-2, (1, 0, 0, 0)),
    "kg": Unit(1.0, (0, 1, 0, 0)), "g": Unit(1e-3, (0, 1, 0, 0)),
    "s": Unit(1.0, (0, 0, 1, 0)), "ms": Unit(1e-3, (0, 0, 1, 0)), "us": Unit(1e-6, (0, 0, 1, 0)),
    "rad": Unit(1.0, (0, 0, 0, 1)), "deg": Unit(math.pi / 180.0, (0, 0, 0, 1)),
    "N": Unit(1.0, (1, 1, -2, 0)), "Hz": Unit(1.0, (0, 0, -1, 0)),
}


def combine(a: Unit, b: Unit, op: str, power: int = 1) -> Unit:
    sign = 1 if op == "*" else -1
    dim = tuple(x + sign * power * y for x, y in zip(a.dim, b.dim))
    factor = ipow(b.scale, power)  # not `**`: the C library's pow may round differently per CPU
    return Unit(a.scale * factor if op == "*" else a.scale / factor, dim)  # type: ignore[arg-type]


def power(u: Unit, n: int) -> Unit:
    return Unit(ipow(u.scale, n), tuple(n * x for x in u.dim))  # type: ignore[arg-type]


def format_dim(dim: Dim) -> str:
    """Canonical text of a dimension: `m*kg/s^2`, `1` when dimensionless."""
    num = [b if e == 1 else f"{b}^{e}" for b, e in zip(BASES, dim) if e > 0]
    den = [b if e == -1 else f"{b}^{-e}" for b, e in zip(BASES, dim) if e < 0]
    text = "*".join(num) or "1"
    if den:
        text += "/" + "/".join(den)
    return text


def parse_unit_string(text: str) -> Unit:
    """Parse a unit string of the library tables ("N*m*s/rad", "m/s^2", "1"); a bug if malformed."""
    if text == "1":
        return Unit(1.0, DIMLESS)
    result = Unit(1.0, DIMLESS)
    op = "*"
    token = ""
    for ch in text + "*":
        if ch in "*/":
            name, _, exp = token.partition("^")
            unit = Unit(1.0, DIMLESS) if name == "1" else UNITS[name]  # "1/s"
            result = combine(result, unit, op, int(exp) if exp else 1)
            op, token = ch, ""
        else:
            token += ch
    return result
