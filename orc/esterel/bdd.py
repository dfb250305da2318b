"""A small reduced ordered BDD package: the symbolic guards of the automaton.

Why BDDs: a reaction is computed once per state for *all* input valuations at once, with each
signal status a boolean function of the inputs. Guards and output conditions are then compared
by node identity (canonical form), which is what bisimulation minimisation and the verifier
need, and nothing ever enumerates the 2^n input valuations.

Nodes are integers: 0 is false, 1 is true, others index `(var, low, high)` triples, hash-consed.
Variables are named (signal names) and ordered by first use; one process-wide manager is shared
so that automata of different modules (a task and an observer) can be composed.
"""
from __future__ import annotations

from collections.abc import Iterator

FALSE = 0
TRUE = 1
_LEAF_LEVEL = 1 << 30


class Manager:
    def __init__(self) -> None:
        self._var: list[int] = [_LEAF_LEVEL, _LEAF_LEVEL]
        self._lo: list[int] = [0, 1]
        self._hi: list[int] = [0, 1]
        self._unique: dict[tuple[int, int, int], int] = {}
        self._ite: dict[tuple[int, int, int], int] = {}
        self._isop: dict[tuple[int, int], tuple[tuple[tuple[int, bool], ...], ...]] = {}
        self.names: list[str] = []
        self._level: dict[str, int] = {}

    # ------------------------------------------------------------------ construction
    def level(self, name: str) -> int:
        if name not in self._level:
            self._level[name] = len(self.names)
            self.names.append(name)
        return self._level[name]

    def var(self, name: str) -> int:
        return self._mk(self.level(name), FALSE, TRUE)

    def _mk(self, v: int, lo: int, hi: int) -> int:
        if lo == hi:
            return lo
        key = (v, lo, hi)
        node = self._unique.get(key)
        if node is None:
            node = len(self._var)
            self._var.append(v)
            self._lo.append(lo)
            self._hi.append(hi)
            self._unique[key] = node
        return node

    def top(self, f: int) -> int:
        return self._var[f]

    def cofactors(self, f: int, v: int) -> tuple[int, int]:
        if self._var[f] != v:
            return f, f
        return self._lo[f], self._hi[f]

    def ite(self, f: int, g: int, h: int) -> int:
        if f == TRUE:
            return g
        if f == FALSE:
            return h
        if g == h:
            return g
        if g == TRUE and h == FALSE:
            return f
        key = (f, g, h)
        r = self._ite.get(key)
        if r is not None:
            return r
        v = min(self._var[f], self._var[g], self._var[h])
        f0, f1 = self.cofactors(f, v)
        g0, g1 = self.cofactors(g, v)
        h0, h1 = self.cofactors(h, v)
        r = self._mk(v, self.ite(f0, g0, h0), self.ite(f1, g1, h1))
        self._ite[key] = r
        return r

    def neg(self, f: int) -> int:
        return self.ite(f, FALSE, TRUE)

    def and_(self, f: int, g: int) -> int:
        return self.ite(f, g, FALSE)

    def or_(self, f: int, g: int) -> int:
        return self.ite(f, TRUE, g)

    def diff(self, f: int, g: int) -> int:
        """f and not g."""
        return self.ite(g, FALSE, f)

    def implies(self, f: int, g: int) -> bool:
        return self.diff(f, g) == FALSE

    def conj(self, fs: Iterator[int] | list[int]) -> int:
        r = TRUE
        for f in fs:
            r = self.and_(r, f)
        return r

    def disj(self, fs: Iterator[int] | list[int]) -> int:
        r = FALSE
        for f in fs:
            r = self.or_(r, f)
        return r

    # ------------------------------------------------------------------ queries
    def eval(self, f: int, true_vars: frozenset[str] | set[str]) -> bool:
        while f > TRUE:
            f = self._hi[f] if self.names[self._var[f]] in true_vars else self._lo[f]
        return f == TRUE

    def support(self, f: int) -> set[str]:
        seen: set[int] = set()
        out: set[str] = set()
        stack = [f]
        while stack:
            n = stack.pop()
            if n <= TRUE or n in seen:
                continue
            seen.add(n)
            out.add(self.names[self._var[n]])
            stack += (self._lo[n], self._hi[n])
        return out

    def compose(self, f: int, name: str, g: int) -> int:
        """f with variable `name` replaced by function g."""
        if name not in self._level:
            return f
        v = self._level[name]
        memo: dict[int, int] = {}

        def go(n: int) -> int:
            if n <= TRUE or self._var[n] > v:
                return n
            if n in memo:
                return memo[n]
            if self._var[n] == v:
                r = self.ite(g, self._hi[n], self._lo[n])
            else:
                r = self.ite(self._mk(self._var[n], FALSE, TRUE), go(self._hi[n]), go(self._lo[n]))
            memo[n] = r
            return r
        return go(f)

    def pick(self, f: int) -> dict[str, bool] | None:
        """One satisfying partial assignment (low branches first: absent signals preferred)."""
        if f == FALSE:
            return None
        out: dict[str, bool] = {}
        while f > TRUE:
            name = self.names[self._var[f]]
            if self._lo[f] != FALSE:
                out[name], f = False, self._lo[f]
            else:
                out[name], f = True, self._hi[f]
        return out

    # ------------------------------------------------------------------ covers (for printing)
    def isop(self, lower: int, upper: int) -> tuple[tuple[tuple[int, bool], ...], ...]:
        """Minato-Morreale irredundant sum of products of some f with lower <= f <= upper.

        Cubes are tuples of (level, positive); used to print guards readably and to emit C++.
        """
        return self._isop_rec(lower, upper)[0]

    def _isop_rec(self, lo: int, up: int) -> tuple[tuple[tuple[tuple[int, bool], ...], ...], int]:
        if lo == FALSE:
            return (), FALSE
        if up == TRUE:
            return ((),), TRUE
        key = (lo, up)
        if key in self._isop:
            cover = self._isop[key]
            return cover, self._cover_bdd(cover)
        v = min(self._var[lo], self._var[up])
        l0, l1 = self.cofactors(lo, v)
        u0, u1 = self.cofactors(up, v)
        c0, f0 = self._isop_rec(self.diff(l0, u1), u0)
        c1, f1 = self._isop_rec(self.diff(l1, u0), u1)
        rest = self.or_(self.diff(l0, f0), self.diff(l1, f1))
        cs, fs = self._isop_rec(rest, self.and_(u0, u1))
        x = self._mk(v, FALSE, TRUE)
        f = self.or_(self.or_(self.and_(self.neg(x), f0), self.and_(x, f1)), fs)
        cover = tuple(c + ((v, False),) for c in c0) + tuple(c + ((v, True),) for c in c1) + cs
        self._isop[key] = cover
        return cover, f

    def _cover_bdd(self, cover: tuple[tuple[tuple[int, bool], ...], ...]) -> int:
        r = FALSE
        for cube in cover:
            c = TRUE
            for v, pos in cube:
                x = self._mk(v, FALSE, TRUE)
                c = self.and_(c, x if pos else self.neg(x))
            r = self.or_(r, c)
        return r

