"""One instant of a kernel program, computed constructively for all input valuations at once.

Signal statuses are ternary (Berry's constructive semantics): a pair (must, can) of BDDs over
the inputs, must <= can; the signal is present where `must`, absent outside `can`, unknown (bottom)
in between. One pass over the program computes, for the current statuses, what the program must
and can emit and which completion codes it must and can return; passes repeat until the
statuses stop changing (must only grows, can only shrinks). A `present` reached for sure while
its signal is still unknown makes the program non-constructive: that is how both
`present O else emit O end` and `present O then emit O end` are rejected.

Local signals: each entry into `signal S in` creates an incarnation keyed by the declaration and
the loop restarts crossed since the instant began (`ctx`), so the incarnation a loop body leaves
and the fresh one it restarts in the same instant are different signals. A resumed scope uses
the key (decl, "d"): at most one resumed incarnation per declaration exists.

State: the set of selected pauses as a bit mask (`BOOT` starts the program instead).

Counters (counted delays) are data beside that state: the test "counter c reaches 0 with this
instant's decrement" is one more BDD variable (`counter_var`, true when c holds 1 at the start of
the instant), and the reaction returns, per counter, when it is set and when it is decremented.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..diagnostics import CompileError, Diagnostic, Severity
from .bdd import FALSE, TRUE, Manager
from .kernel import (
    KAnd,
    KCount,
    KDec,
    KEmit,
    KExit,
    KLoop,
    KNot,
    KNothing,
    KOr,
    KPar,
    KPause,
    KPresent,
    KProgram,
    KSeq,
    KSig,
    KSignal,
    KStmt,
    KSuspend,
    KTest,
    KTrap,
    KZero,
)

BOOT = -1
Pair = tuple[int, int]  # (must, can)
Codes = dict[int, Pair]
_UNKNOWN: Pair = (FALSE, TRUE)
_ABSENT: Pair = (FALSE, FALSE)


@dataclass(frozen=True, slots=True)
class Reaction:
    """All the instants leaving one state: conditions are BDDs over the inputs."""

    outputs: dict[str, int]  # output -> condition under which it is emitted
    terminated: int  # condition under which the program terminates
    selected: dict[int, int]  # pause id -> condition under which it is selected next
    counted: dict[int, tuple[int, int]]  # counter id -> (condition it is set, it is decremented)


def counter_var(prog: KProgram, cid: int) -> str:
    """The BDD variable of counter `cid`'s zero test (`#` keeps it apart from any signal)."""
    return f"#{prog.name}{prog.tag}.{prog.counters[cid].name}"


class _Pass:
    """One Must/Can pass over the program with the statuses of the previous pass."""

    def __init__(self, m: Manager, prog: KProgram, state: int, env: dict[tuple, Pair]):
        self.m = m
        self.prog = prog
        self.counted: dict[int, tuple[int, int]] = {}
        self.state = state
        self.env = env
        self.emitted: dict[tuple, Pair] = {}
        self.locals: set[tuple] = set()
        self.sel: dict[int, int] = {}
        self.bad: list[tuple[KPresent | KSuspend, int]] = []

    # ------------------------------------------------------------------ statuses
    def status(self, t: KSig, scope: dict[int, tuple]) -> Pair:
        kind, name = t.ref
        if kind == "i":
            v = self.m.var(str(name))
            return v, v
        key = t.ref if kind == "o" else scope[name]  # type: ignore[index]
        return self.env.get(key, _UNKNOWN)

    def test(self, t: KTest, scope: dict[int, tuple]) -> Pair:
        m = self.m
        if isinstance(t, KSig):
            return self.status(t, scope)
        if isinstance(t, KZero):
            v = m.var(counter_var(self.prog, t.cid))
            return v, v
        if isinstance(t, KNot):
            must, can = self.test(t.arg, scope)
            return m.neg(can), m.neg(must)
        pairs = [self.test(a, scope) for a in t.args]
        if isinstance(t, KAnd):
            return m.conj(p[0] for p in pairs), m.conj(p[1] for p in pairs)
        assert isinstance(t, KOr)
        return m.disj(p[0] for p in pairs), m.disj(p[1] for p in pairs)

    def decide(self, node: KPresent | KSuspend, go: Pair, scope: dict[int, tuple]) -> tuple[Pair, Pair]:
        """Split `go` by the node's test into (test true, test false); record unknown tests."""
        m = self.m
        must, can = self.test(node.test, scope)
        unknown = m.and_(go[0], m.diff(can, must))
        if unknown != FALSE:
            self.bad.append((node, unknown))
        yes = (m.and_(go[0], must), m.and_(go[1], can))
        no = (m.diff(go[0], can), m.diff(go[1], must))
        return yes, no

    # ------------------------------------------------------------------ statements
    def run(self, s: KStmt, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        if go[1] == FALSE:
            return {}
        if isinstance(s, (KNothing, KExit)):
            return {next(iter(s.codes)): go}
        if isinstance(s, KEmit):
            key = s.ref if s.ref[0] == "o" else scope[s.ref[1]]  # type: ignore[index]
            old = self.emitted.get(key, _ABSENT)
            self.emitted[key] = (self.m.or_(old[0], go[0]), self.m.or_(old[1], go[1]))
            return {0: go}
        if isinstance(s, (KCount, KDec)):  # set wins over a decrement of the same instant
            old_set, old_dec = self.counted.get(s.cid, (FALSE, FALSE))
            new = (self.m.or_(old_set, go[0]), old_dec) if isinstance(s, KCount) else \
                (old_set, self.m.or_(old_dec, go[0]))
            self.counted[s.cid] = new
            return {0: go}
        if isinstance(s, KPause):
            if depth:
                return {0: go}
            self.sel[s.pid] = self.m.or_(self.sel.get(s.pid, FALSE), go[0])
            return {1: go}
        return _RULES[type(s)](self, s, depth, go, scope, ctx)

    def merge(self, into: Codes, more: Codes) -> None:
        for k, (must, can) in more.items():
            old = into.get(k, _ABSENT)
            into[k] = (self.m.or_(old[0], must), self.m.or_(old[1], can))

    def present(self, s: KPresent, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        if depth:  # the branch taken when the present was reached is resumed, untested
            branch = s.then if s.then.mask & self.state else s.orelse
            return self.run(branch, True, go, scope, ctx)
        yes, no = self.decide(s, go, scope)
        out = self.run(s.then, False, yes, scope, ctx)
        self.merge(out, self.run(s.orelse, False, no, scope, ctx))
        return out

    def seq(self, s: KSeq, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        items = s.items
        out: Codes = {}
        if depth:
            i = next(j for j, it in enumerate(items) if it.mask & self.state)
            r = self.run(items[i], True, go, scope, ctx)
            go = r.pop(0, _ABSENT)
            self.merge(out, r)
            items = items[i + 1:]
        for it in items:
            if go[1] == FALSE:
                return out
            r = self.run(it, False, go, scope, ctx)
            go = r.pop(0, _ABSENT)
            self.merge(out, r)
        if go[1] != FALSE:
            out[0] = go
        return out

    def loop(self, s: KLoop, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        if not depth:
            return self.run(s.body, False, go, scope, ctx)
        out = self.run(s.body, True, go, scope, ctx)
        again = out.pop(0, _ABSENT)  # the body ended: restart it, a new incarnation of its locals
        self.merge(out, self.run(s.body, False, again, scope, ctx + (s.lid,)))
        return out

    def par(self, s: KPar, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        saved = {p: self.sel.pop(p) for p in s.pids if p in self.sel}
        results = [self.run(b, True, go, scope, ctx) if b.mask & self.state
                   else {0: go} for b in s.branches] if depth else \
                  [self.run(b, False, go, scope, ctx) for b in s.branches]
        out = self._max(results)
        alive = out.get(1, _ABSENT)[0]  # a branch exiting a trap kills its siblings' pauses
        for p in s.pids:
            new = self.m.or_(saved.get(p, FALSE), self.m.and_(self.sel.pop(p, FALSE), alive))
            if new != FALSE:
                self.sel[p] = new
        return out

    def _max(self, results: list[Codes]) -> Codes:
        """Ternary max of completion codes: the outermost exit wins."""
        m = self.m
        ks = sorted({k for r in results for k in r})
        out: Codes = {}
        le = [_ABSENT for _ in results]  # per branch: code <= k (must, can)
        for k in ks:
            le = [(m.or_(a[0], r.get(k, _ABSENT)[0]), m.or_(a[1], r.get(k, _ABSENT)[1]))
                  for a, r in zip(le, results)]
            must = m.and_(m.conj(a[0] for a in le), m.disj(r.get(k, _ABSENT)[0] for r in results))
            can = m.and_(m.conj(a[1] for a in le), m.disj(r.get(k, _ABSENT)[1] for r in results))
            if can != FALSE:
                out[k] = (must, can)
        return out

    def trap(self, s: KTrap, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        out: Codes = {}
        for k, pair in self.run(s.body, depth, go, scope, ctx).items():
            self.merge(out, {0 if k in (0, 2) else (1 if k == 1 else k - 1): pair})
        return out

    def suspend(self, s: KSuspend, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        if not depth:  # not tested in the instant the suspend starts
            return self.run(s.body, False, go, scope, ctx)
        frozen, resumed = self.decide(s, go, scope)
        for p in s.pids:
            if self.state >> p & 1:
                self.sel[p] = self.m.or_(self.sel.get(p, FALSE), frozen[0])
        out = self.run(s.body, True, resumed, scope, ctx)
        if frozen[1] != FALSE:
            self.merge(out, {1: frozen})
        return out

    def signal(self, s: KSignal, depth: bool, go: Pair, scope: dict[int, tuple], ctx: tuple) -> Codes:
        key = ("l", s.decl, "d" if depth else ctx)
        self.locals.add(key)
        return self.run(s.body, depth, go, {**scope, s.decl: key}, ctx)


_RULES: dict[type, Callable[..., Codes]] = {KPresent: _Pass.present, KSeq: _Pass.seq, KLoop: _Pass.loop, KPar: _Pass.par,
          KTrap: _Pass.trap, KSuspend: _Pass.suspend, KSignal: _Pass.signal}


def react(m: Manager, prog: KProgram, state: int, where: str = "an instant") -> Reaction:
    """The reaction of `prog` from `state` (BOOT or a pause mask) for every input valuation.

    Raises CompileError when the program is not constructive for some valuation.
    """
    env: dict[tuple, Pair] = {}
    depth = state != BOOT
    while True:
        p = _Pass(m, prog, state if depth else 0, env)
        codes = p.run(prog.body, depth, (TRUE, TRUE), {}, ())
        keys = {("o", o) for o in prog.outputs} | p.locals
        new: dict[tuple, Pair] = {}
        for key in keys:
            old = env.get(key, _UNKNOWN)
            got = p.emitted.get(key, _ABSENT)
            new[key] = (m.or_(old[0], got[0]), m.and_(old[1], got[1]))
        if all(new[k] == env.get(k, _UNKNOWN) for k in keys):
            break
        env = new
    if p.bad:
        raise CompileError([_not_constructive(m, p, where)])
    return Reaction({o: p.emitted.get(("o", o), _ABSENT)[0] for o in prog.outputs},
                    codes.get(0, _ABSENT)[0], {k: v for k, v in p.sel.items() if v != FALSE}, p.counted)


def _not_constructive(m: Manager, p: _Pass, where: str) -> Diagnostic:
    node, unknown = min(p.bad, key=lambda b: (b[0].span.line, b[0].span.col))
    names = sorted({t.name for t in _sigs(node.test)})
    shown = ", ".join(f"'{n}'" for n in names)
    witness = m.pick(unknown) or {}
    inputs = " ".join(sorted(n for n, v in witness.items() if v)) or "no input"
    notes = (Diagnostic(Severity.NOTE, node.span,
                        f"in {where} with {inputs}, no statement decides it before this test"),)
    return Diagnostic(Severity.ERROR, node.span,
                      f"non-constructive program: the status of {shown} cannot be decided "
                      "before it is tested", notes)


def _sigs(t: KTest) -> list[KSig]:
    if isinstance(t, KSig):
        return [t]
    if isinstance(t, KZero):
        return []
    if isinstance(t, KNot):
        return _sigs(t.arg)
    return [s for a in t.args for s in _sigs(a)]
