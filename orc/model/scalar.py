"""Straight-line scalar code with constants folded at generation time (SYMORO style).

A `Sym` is either a number known now (`const`) or a C++ expression (`code`: a temporary, an input
such as `q(2)`, or a field such as `d.R[1](0, 2)`). `Block.lin` builds sums of products: factors
known now are multiplied into the coefficient, zero terms vanish, a lone `1 * x` is `x` itself, and
only what is left becomes one `const double tN = ...;` line, made once per block for every sum
of the same terms (whatever their order and sign). `Block.render` keeps only the lines
some output needs (dead-code elimination), so the emitted code does no work a symbolic model
would not do and compiles warning-free under -Wall -Wextra (no unused temporaries).
"""
from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

SNAP = 1e-12  # |x| below this after folding a pi multiple (cos(pi/2) = 6e-17) is exactly 0


@dataclass(frozen=True, slots=True)
class Sym:
    """`const` when known now, else `coef * code` (so negation and scaling never cost a line)."""

    const: float | None = None
    code: str = ""
    coef: float = 1.0

    @property
    def known(self) -> bool:
        return self.const is not None


ZERO = Sym(0.0)
Vec3 = list[Sym]
Mat3 = list[list[Sym]]
Term = tuple  # (coefficient: float, *factors: Sym)


def num(x: float) -> str:
    """Shortest round-trip C++ literal of a double (deterministic across runs)."""
    if math.isinf(x):
        return "std::numeric_limits<double>::infinity()" if x > 0 else \
            "-std::numeric_limits<double>::infinity()"
    text = repr(float(x))
    return text if any(ch in text for ch in ".en") else text + ".0"


def snap(x: float) -> float:
    """Exact 0, +-1 for the sines and cosines of pi multiples, so that they fold away."""
    for exact in (0.0, 1.0, -1.0):
        if abs(x - exact) < SNAP:
            return exact
    return x


def const(x: float) -> Sym:
    return Sym(float(x))


_IDENT = re.compile(r"\b[t][0-9]+\b")


class Block:
    """The body of one generated function (or one `case`): temporaries and output statements."""

    def __init__(self) -> None:
        self._lines: list[tuple[str | None, str]] = []  # (temporary name or None for output, text)
        self._count = 0
        self._known: dict[tuple, str] = {}  # a sum's canonical form -> the temporary holding it

    # ---------------------------------------------------------------- building
    def atom(self, code: str) -> Sym:
        return Sym(None, code)

    def temp(self, expr: str) -> Sym:
        name = f"t{self._count}"
        self._count += 1
        self._lines.append((name, f"const double {name} = {expr};"))
        return Sym(None, name)

    def lin(self, terms: Iterable[Term], offset: float = 0.0) -> Sym:
        """sum(coef * f1 * f2 ...) + offset, folded."""
        acc = offset
        merged: dict[tuple[str, ...], float] = {}
        for coef, *factors in terms:
            names = []
            for f in factors:
                if f.known:
                    coef *= f.const
                else:
                    coef *= f.coef
                    names.append(f.code)
            if coef == 0.0:
                continue
            if not names:
                acc += coef
                continue
            key = tuple(sorted(names))
            merged[key] = merged.get(key, 0.0) + coef
        parts = [(c, k) for k, c in merged.items() if c != 0.0]
        if not parts:
            return const(acc)
        if len(parts) == 1 and acc == 0.0 and len(parts[0][1]) == 1:
            return Sym(None, parts[0][1][0], parts[0][0])
        return self._shared(parts, acc)

    def _shared(self, parts: list[tuple[float, tuple[str, ...]]], acc: float) -> Sym:
        """One temporary per sum, whatever the order of its terms and its sign: the composite
        inertias and M's columns meet the same sums from several sides (-x is x's temporary
        with coefficient -1, so it costs no line)."""
        canon = sorted((k, c) for c, k in parts)
        sign = -1.0 if canon[0][1] < 0.0 else 1.0
        key = (tuple((k, sign * c) for k, c in canon), sign * acc)
        if key not in self._known:
            self._known[key] = self.temp(_sum_text([(sign * c, k) for c, k in parts], sign * acc)).code
        return Sym(None, self._known[key], sign)

    def call(self, fn: str, x: Sym, fold=None) -> Sym:
        if x.known and fold is not None:
            return const(fold(x.const))
        return self.temp(f"{fn}({text(x)})")

    def sincos(self, xs: list[Sym]) -> list[tuple[Sym, Sym]]:
        """(cos, sin) of every x from one call of the header's `sincos_` (libm's, once per state):
        one line `const auto tN = sincos_<K>({...});`, read as `tN.c[i]`."""
        name = f"t{self._count}"
        self._count += 1
        args = ", ".join(text(x) for x in xs)
        self._lines.append((name, f"const auto {name} = sincos_<{len(xs)}>({{{args}}});"))
        return [(Sym(None, f"{name}.c[{i}]"), Sym(None, f"{name}.s[{i}]")) for i in range(len(xs))]

    def recip(self, x: Sym) -> Sym:
        if x.const is not None:
            return const(1.0 / x.const)
        return self.temp(f"1.0 / ({text(x)})")

    def output(self, target: str, value: Sym) -> None:
        self._lines.append((None, f"{target} = {text(value)};"))

    # ---------------------------------------------------------------- emitting
    def render(self) -> list[str]:
        """Lines some output depends on, in order."""
        live: set[str] = set()
        keep = [False] * len(self._lines)
        for i in range(len(self._lines) - 1, -1, -1):
            name, text = self._lines[i]
            if name is None or name in live:
                keep[i] = True
                rhs = text.split("=", 1)[1]
                live.update(_IDENT.findall(rhs))
        return [text for (_, text), k in zip(self._lines, keep) if k]


def text(x: Sym) -> str:
    """C++ expression of a symbol."""
    if x.const is not None:
        return num(x.const)
    return x.code if x.coef == 1.0 else _sum_text([(x.coef, (x.code,))], 0.0)


def _sum_text(parts: list[tuple[float, tuple[str, ...]]], acc: float) -> str:
    out = []
    for coef, names in parts:
        mag = abs(coef)
        body = " * ".join(names) if mag == 1.0 else " * ".join((num(mag),) + names)
        sign = "-" if coef < 0 else "+"
        out.append((sign, body))
    if acc != 0.0:
        out.append(("-" if acc < 0 else "+", num(abs(acc))))
    first_sign, first = out[0]
    text = ("-" if first_sign == "-" else "") + first
    for sign, body in out[1:]:
        text += f" {sign} {body}"
    return text


def op_count(lines: Sequence[str]) -> tuple[int, int]:
    """(multiplications incl. divisions, additions incl. subtractions) in emitted lines."""
    mul = add = 0
    for line in lines:
        rhs = line.split("=", 1)[1]
        mul += rhs.count(" * ") + rhs.count(" / ")
        add += rhs.count(" + ") + rhs.count(" - ")
    return mul, add


# --------------------------------------------------------------------------- 3-vectors
def vec(xs: Iterable[float]) -> Vec3:
    return [const(x) for x in xs]


def add(b: Block, *vs: Vec3) -> Vec3:
    return [b.lin((1.0, v[k]) for v in vs) for k in range(3)]


def scale(b: Block, s: float, v: Vec3) -> Vec3:
    return [b.lin([(s, x)]) for x in v]


def cross(b: Block, u: Vec3, v: Vec3) -> Vec3:
    return [b.lin([(1.0, u[1], v[2]), (-1.0, u[2], v[1])]),
            b.lin([(1.0, u[2], v[0]), (-1.0, u[0], v[2])]),
            b.lin([(1.0, u[0], v[1]), (-1.0, u[1], v[0])])]


def dot(b: Block, u: Vec3, v: Vec3) -> Sym:
    return b.lin((1.0, u[k], v[k]) for k in range(3))


def mv(b: Block, R: Mat3, v: Vec3) -> Vec3:
    return [b.lin((1.0, R[i][k], v[k]) for k in range(3)) for i in range(3)]


def mtv(b: Block, R: Mat3, v: Vec3) -> Vec3:
    return [b.lin((1.0, R[k][i], v[k]) for k in range(3)) for i in range(3)]


def mm(b: Block, A: Mat3, B: Mat3) -> Mat3:
    return [[b.lin((1.0, A[i][k], B[k][j]) for k in range(3)) for j in range(3)]
            for i in range(3)]


def sym_mat(entries: Any) -> Mat3:
    """3x3 of constants from nested sequences or a numpy array."""
    return [[const(entries[i][j]) for j in range(3)] for i in range(3)]
