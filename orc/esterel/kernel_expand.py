"""Source AST -> kernel: name resolution, derived-statement expansion, static checks.

Derived statements expand as in Berry's primer (see `docs/esterel.md`):
  halt = loop pause; sustain S = loop emit S; pause
  await S = trap W in loop pause; present S then exit W end end      (delayed)
  await immediate S = trap W in loop present S then exit W end; pause end
  abort p when S = trap T in [suspend p when S; exit T] || [await S; exit T]   (strong)
  weak abort p when S = trap T in [p; exit T] || [await S; exit T]
  abort p when immediate S = present S else abort p when S
  await N S (N > 1) = count c := N; trap W in loop pause; present S then dec c;
                          present zero(c) then exit W end end end end      (a counter, not N pauses)
  loop p each S = loop abort [p; halt] when S;  every S do p = await S; loop p each S
Names are resolved here (signals to module or local declarations, traps to a depth), and the
static checks run here: unknown names, emitting an input, instantaneous loops.

Synthetic traps (those of await, abort, handlers) are pushed on the same trap stack as the
user's, so that a user `exit T` inside an `abort` body gets the right depth.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..diagnostics import CompileError, DiagnosticSink
from ..source import Span
from ..syntax import esterel_ast as ast
from .kernel import (
    CounterInfo,
    KAnd,
    KCount,
    KDec,
    KEmit,
    KExit,
    KLoop,
    KNot,
    KNothing,
    KOr,
    KPause,
    KProgram,
    KSig,
    KStmt,
    KTest,
    KZero,
    PauseInfo,
    Ref,
    par,
    present,
    seq,
    signal,
    suspend,
    trap,
)

MAX_COUNT = 2**63 - 1  # a delay count is a counter: it must fit the generated C++'s `long long`


@dataclass(eq=False)  # compared by identity: the entries of generated traps look alike
class _TrapEntry:
    names: dict[str, Ref | None]  # user names -> flag signal (multi-trap handlers) or None


@dataclass
class _State:
    """Mutable expansion state: counters, the trap stack, signal scopes."""

    pauses: list[PauseInfo] = field(default_factory=list)
    counters: list[CounterInfo] = field(default_factory=list)
    loops: int = 0
    decls: int = 0
    traps: list[_TrapEntry] = field(default_factory=list)
    scopes: list[dict[str, Ref]] = field(default_factory=list)


def expand_module(module: ast.Module) -> KProgram:
    """Kernel program of a module; raises CompileError with every diagnostic found."""
    sink = DiagnosticSink()
    ex = _Expander(sink)
    scope: dict[str, Ref] = {}
    for d in module.inputs + module.outputs:
        if d.name in scope:
            sink.error(d.span, f"signal '{d.name}' is declared twice")
        scope[d.name] = ("i" if d in module.inputs else "o", d.name)
    ex.st.scopes.append(scope)
    body = ex.stmt(module.body)
    sink.raise_if_errors()
    return KProgram(module.name, module.input_names, module.output_names, body,
                    tuple(ex.st.pauses), module.span, tuple(ex.st.counters))


class _Expander:
    def __init__(self, sink: DiagnosticSink):
        self.sink = sink
        self.st = _State()
        self._rules: dict[type, Callable[[Any], KStmt]] = {
            ast.Nothing: lambda s: KNothing(s.span),
            ast.Pause: lambda s: self.pause(s.span, "pause"),
            ast.Emit: lambda s: self.emit(s.signal, s.span),
            ast.Present: self._present,
            ast.Suspend: self._suspend,
            ast.Trap: self._trap,
            ast.Exit: self._exit,
            ast.Loop: lambda s: self.loop(s.span, self.stmt(s.body)),
            ast.Seq: lambda s: seq(s.span, [self.stmt(i) for i in s.items]),
            ast.Par: lambda s: par(s.span, [self.stmt(b) for b in s.branches]),
            ast.Signal: self._signal,
            ast.Halt: lambda s: self.halt(s.span, "halt"),
            ast.Sustain: self._sustain,
            ast.Await: self._await,
            ast.Abort: self._abort,
            ast.LoopEach: lambda s: self.loop(s.span, self.abort_body(s.body, s.delay, s.span)),
            ast.Every: self._every,
        }

    def stmt(self, s: ast.Stmt) -> KStmt:
        return self._rules[type(s)](s)

    # ------------------------------------------------------------------ kernel leaves
    def pause(self, span: Span, label: str) -> KPause:
        pid = len(self.st.pauses)
        self.st.pauses.append(PauseInfo(label, span))
        return KPause(span, pid, 1 << pid)

    def lookup(self, name: str, span: Span) -> Ref | None:
        for scope in reversed(self.st.scopes):
            if name in scope:
                return scope[name]
        self.sink.error(span, f"unknown signal '{name}'")
        return None

    def emit(self, name: str, span: Span) -> KStmt:
        ref = self.lookup(name, span)
        if ref is None:
            return KNothing(span)
        if ref[0] == "i":
            self.sink.error(span, f"cannot emit input signal '{name}'")
        return KEmit(span, ref, name)

    def test(self, e: ast.SigExpr) -> KTest:
        if isinstance(e, ast.SigRef):
            ref = self.lookup(e.name, e.span)
            return KSig(ref if ref is not None else ("i", e.name), e.name)
        if isinstance(e, ast.SigNot):
            return KNot(self.test(e.arg))
        args = tuple(self.test(a) for a in e.args)
        return KAnd(args) if isinstance(e, ast.SigAnd) else KOr(args)

    def loop(self, span: Span, body: KStmt) -> KStmt:
        if 0 in body.codes:
            self.sink.error(span, "instantaneous loop: the body can terminate in the instant it starts")
        self.st.loops += 1
        return KLoop(span, body, self.st.loops, body.mask, body.codes - {0})

    def halt(self, span: Span, label: str) -> KStmt:
        return self.loop(span, self.pause(span, label))

    def exit_depth(self, entry: _TrapEntry) -> int:
        return len(self.st.traps) - 1 - next(i for i, e in enumerate(self.st.traps) if e is entry)

    def push_trap(self, names: dict[str, Ref | None] | None = None) -> _TrapEntry:
        entry = _TrapEntry(names or {})
        self.st.traps.append(entry)
        return entry

    # ------------------------------------------------------------------ kernel statements
    def _present(self, s: ast.Present) -> KStmt:
        test = self.test(s.test)
        then = self.stmt(s.then) if s.then is not None else KNothing(s.span)
        orelse = self.stmt(s.orelse) if s.orelse is not None else KNothing(s.span)
        return present(s.span, test, then, orelse)

    def _suspend(self, s: ast.Suspend) -> KStmt:
        if s.delay.count != 1:
            self.sink.error(s.delay.span, "'suspend' takes a signal expression, not a count")
        test = self.test(s.delay.test)
        if not s.delay.immediate:
            return suspend(s.span, self.stmt(s.body), test)
        # immediate: the body does not start while S is present: await immediate [not S] first
        wait = self.await_(ast.Delay(ast.SigNot(s.delay.test, s.delay.span), True, 1, s.delay.span),
                           s.span, "suspend")
        return seq(s.span, [wait, suspend(s.span, self.stmt(s.body), test)])

    def _exit(self, s: ast.Exit) -> KStmt:
        for entry in reversed(self.st.traps):
            if s.trap in entry.names:
                k = KExit(s.span, self.exit_depth(entry))
                flag = entry.names[s.trap]
                return k if flag is None else seq(s.span, [KEmit(s.span, flag, "%" + s.trap), k])
        self.sink.error(s.span, f"unknown trap '{s.trap}'")
        return KNothing(s.span)

    def _signal(self, s: ast.Signal) -> KStmt:
        refs: dict[str, Ref] = {}
        for name in s.names:
            if name in refs:
                self.sink.error(s.span, f"signal '{name}' is declared twice")
            self.st.decls += 1
            refs[name] = ("l", self.st.decls)
        self.st.scopes.append(refs)
        body = self.stmt(s.body)
        self.st.scopes.pop()
        for name in reversed(s.names):
            body = signal(s.span, _decl(refs[name]), name, body)
        return body

    def _trap(self, s: ast.Trap) -> KStmt:
        handled: dict[str, ast.Handler] = {}
        for h in s.handlers:
            if h.trap not in s.names:
                self.sink.error(h.span, f"'handle {h.trap}' names no trap of this declaration")
            elif h.trap in handled:
                self.sink.error(h.span, f"trap '{h.trap}' is handled twice")
            else:
                handled[h.trap] = h
        if len(set(s.names)) != len(s.names):
            self.sink.error(s.span, "a trap name is declared twice")
        if not handled:
            entry = self.push_trap({n: None for n in s.names})
            body = self.stmt(s.body)
            self.st.traps.remove(entry)
            return trap(s.span, body)
        if len(s.names) == 1:
            return self._trap_handled(s, handled[s.names[0]])
        return self._trap_concurrent(s, handled)

    def _trap_handled(self, s: ast.Trap, h: ast.Handler) -> KStmt:
        """trap Skip in [trap T in [p; exit Skip] end; q] end: q runs only after `exit T`."""
        skip = self.push_trap()
        inner = self.push_trap({s.names[0]: None})
        body = self.stmt(s.body)
        body = seq(s.span, [body, KExit(s.span, self.exit_depth(skip))])
        self.st.traps.remove(inner)
        handler = self.stmt(h.body)
        self.st.traps.remove(skip)
        return trap(s.span, seq(s.span, [trap(s.span, body), handler]))

    def _trap_concurrent(self, s: ast.Trap, handled: dict[str, ast.Handler]) -> KStmt:
        """Concurrent traps: each `exit A` emits a flag; every flagged handler runs, in parallel."""
        flags: dict[str, Ref | None] = {n: None for n in s.names}
        for name in handled:
            self.st.decls += 1
            flags[name] = ("l", self.st.decls)
        entry = self.push_trap(flags)
        body = trap(s.span, self.stmt(s.body))
        self.st.traps.remove(entry)
        handlers = [present(h.span, KSig(flags[n], "%" + n), self.stmt(h.body), KNothing(h.span))  # type: ignore[arg-type]
                    for n, h in handled.items()]
        out = seq(s.span, [body, par(s.span, handlers)])
        for name in reversed(list(handled)):
            out = signal(s.span, _decl(flags[name]), "%" + name, out)
        return out

    # ------------------------------------------------------------------ derived statements
    def _sustain(self, s: ast.Sustain) -> KStmt:
        return self.loop(s.span, seq(s.span, [self.emit(s.signal, s.span), self.pause(s.span, f"sustain {s.signal}")]))

    def _await(self, s: ast.Await) -> KStmt:
        wait = self.await_(s.delay, s.span, "await")
        return wait if s.body is None else seq(s.span, [wait, self.stmt(s.body)])

    def await_(self, d: ast.Delay, span: Span, what: str) -> KStmt:
        if d.immediate and d.count != 1:
            self.sink.error(d.span, "'immediate' cannot be combined with a count")
        if not d.count_whole:
            self.sink.error(d.count_at, "a delay count must be a whole number")
        elif d.count < 1:
            self.sink.error(d.count_at, "a delay count must be at least 1")
        if d.count > MAX_COUNT:
            self.sink.error(d.count_at, f"a delay count must fit in a 64-bit counter (at most {MAX_COUNT})")
            return KNothing(span)
        if d.count <= 1 or d.immediate:
            return self._await_once(d, span, f"{what} {_expr_text(d.test)}")
        return self._await_counted(d, span, f"{what} {d.count} {_expr_text(d.test)}")

    def _await_counted(self, d: ast.Delay, span: Span, label: str) -> KStmt:
        """count c := N; trap W in loop pause; present S then dec c; present zero(c) then exit W."""
        entry = self.push_trap()
        pause = self.pause(span, label)
        cid = len(self.st.counters)
        name = f"c{cid + 1}"
        self.st.counters.append(CounterInfo(name, d.count, pause.pid, label, d.count_at))
        reached = present(span, KZero(cid, name), KExit(span, 0), KNothing(span))
        hit = present(span, self.test(d.test), seq(span, [KDec(span, cid), reached]), KNothing(span))
        self.st.traps.remove(entry)
        return seq(span, [KCount(span, cid, d.count), trap(span, self.loop(span, seq(span, [pause, hit])))])

    def _await_once(self, d: ast.Delay, span: Span, label: str) -> KStmt:
        entry = self.push_trap()
        hit = present(span, self.test(d.test), KExit(span, 0), KNothing(span))
        pause = self.pause(span, label)
        body = seq(span, [hit, pause] if d.immediate else [pause, hit])
        self.st.traps.remove(entry)
        return trap(span, self.loop(span, body))

    def _every(self, s: ast.Every) -> KStmt:
        first = self.await_(s.delay, s.span, "every")
        later = ast.Delay(s.delay.test, False, s.delay.count, s.delay.span, s.delay.count_span)
        return seq(s.span, [first, self.loop(s.span, self.abort_body(s.body, later, s.span))])

    def abort_body(self, body: ast.Stmt, d: ast.Delay, span: Span) -> KStmt:
        """`abort [p; halt] when d`: the body of `loop p each d` and of `every`."""
        return self._abort(ast.Abort(ast.Seq((body, ast.Halt(span)), span), d, False, None, span))

    def _abort(self, s: ast.Abort) -> KStmt:
        d = s.delay
        if d.immediate and not s.weak:  # present S [then q] else abort p when S
            delayed = ast.Abort(s.body, ast.Delay(d.test, False, d.count, d.span, d.count_span), False, s.handler, s.span)
            then = self.stmt(s.handler) if s.handler is not None else KNothing(s.span)
            return present(s.span, self.test(d.test), then, self._abort(delayed))
        done = self.push_trap()
        abrt = self.push_trap() if s.handler is not None else done
        flag: Ref | None = None
        if not s.weak and d.count > 1:  # suspend only at the count-th occurrence
            self.st.decls += 1
            flag = ("l", self.st.decls)
        body = self.stmt(s.body)
        if not s.weak:
            body = suspend(s.span, body, KSig(flag, "%abort") if flag else self.test(d.test))
        branch = seq(s.span, [body, KExit(s.span, self.exit_depth(done))])
        watch = [self.await_(d, s.span, "weak abort" if s.weak else "abort")]
        if flag is not None:
            watch.append(KEmit(s.span, flag, "%abort"))
        watch.append(KExit(s.span, self.exit_depth(abrt)))
        out = par(s.span, [branch, seq(s.span, watch)])
        if s.handler is not None:
            self.st.traps.remove(abrt)
            out = seq(s.span, [trap(s.span, out), self.stmt(s.handler)])
        self.st.traps.remove(done)
        out = trap(s.span, out)
        return signal(s.span, _decl(flag), "%abort", out) if flag else out


def _decl(ref: Ref | None) -> int:
    """The declaration number of a local signal reference."""
    assert ref is not None and ref[0] == "l" and isinstance(ref[1], int)
    return ref[1]


def _expr_text(e: ast.SigExpr) -> str:
    if isinstance(e, ast.SigRef):
        return e.name
    if isinstance(e, ast.SigNot):
        return "not " + _expr_text(e.arg)
    op = " and " if isinstance(e, ast.SigAnd) else " or "
    return "[" + op.join(_expr_text(a) for a in e.args) + "]"


__all__ = ["CompileError", "expand_module"]
