"""Explicit Mealy automaton of a module: exploration, bisimulation minimisation, text and DOT.

A state is the set of pauses selected at the end of an instant (plus `boot`, before the first
instant, and `final`, after termination). From each state one symbolic reaction
(orc.esterel.reaction) gives, as BDDs over the inputs, the condition of each output and of each
next pause; the input space is then split only by the *next state*, so a state has one
transition per successor, guarded by a boolean function of the inputs (printed as a sum of
conjunctions of present/absent inputs), and each output carries its condition inside that
guard (printed bare when it is emitted on the whole transition). Nothing enumerates input
valuations, which keeps a Robot-task with 32 independent exceptions small (docs/esterel.md).
`Automaton.cubes()` expands this into the classic form: one transition per conjunction.

Counted delays (`await 3 S`) are counters beside the control state, as in Esterel v5: a
transition may set a counter (`c1 := 3`) or decrement it (`c1 -= 1`), and a guard may test
whether the decrement of this instant brings a counter to 0 (printed `c1=1`, the value it holds
before the instant; its negation `c1>1`). The number of states does not depend on the counts.
A configuration (`Config`) is a state and the value of every counter; `Automaton.react` runs one
instant on it. Verification explores configurations (orc/esterel/counters.py).
"""
from __future__ import annotations

import dataclasses
import time
from collections import deque
from dataclasses import dataclass, field
from typing import NamedTuple

from ..diagnostics import CompileError, Diagnostic, Severity
from ..source import Span
from ..syntax import esterel_ast as ast
from .bdd import FALSE, TRUE, Manager
from .kernel import KProgram
from .kernel_expand import expand_module
from .reaction import BOOT, Reaction, counter_var, react

FINAL = 0  # the pause mask of a terminated program


@dataclass(frozen=True, slots=True, order=True)
class CounterAction:
    counter: int  # index in Automaton.counters
    set_to: int | None  # the value set on entry, None: decremented


@dataclass(frozen=True, slots=True)
class Counter:
    name: str  # "c1"
    init: int  # the count
    var: str  # the BDD variable of its zero test
    label: str  # the delay ("await 3 S")
    span: Span  # the delay's source


class Config(NamedTuple):
    """A state and the value of every counter (0 for a counter the state does not use)."""

    state: int
    counters: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Transition:
    guard: int  # BDD over the inputs (and the counters' zero tests)
    target: int  # state index
    outputs: tuple[tuple[str, int], ...]  # (output, condition within the guard), never false
    actions: tuple[CounterAction, ...] = ()  # on counters the target uses, by counter


@dataclass(frozen=True, slots=True)
class State:
    index: int
    name: str  # "boot", "final" or "sN"
    final: bool
    pauses: tuple[str, ...]  # what the program waits on (a representative's pauses)
    transitions: tuple[Transition, ...]
    counters: tuple[int, ...] = ()  # the counters whose value matters here (live)


@dataclass(frozen=True, slots=True)
class _Raw:
    key: int  # BOOT or a pause mask
    edges: tuple[tuple[int, int, tuple[CounterAction, ...]], ...]  # (guard, target key, actions)
    outputs: tuple[int, ...]  # condition per output, in declaration order


@dataclass(frozen=True, slots=True)
class Automaton:
    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    states: tuple[State, ...]  # states[0] is boot
    states_before_minimisation: int
    mgr: Manager = field(repr=False, compare=False)
    counters: tuple[Counter, ...] = ()
    abstraction_of: Automaton | None = field(default=None, repr=False, compare=False)
    # set on an over-approximation (orc/esterel/counters.py): the automaton whose runs are real
    control: tuple[int, ...] = ()  # of a configuration automaton: each state's state in the source

    @property
    def transition_count(self) -> int:
        return sum(len(s.transitions) for s in self.states)

    @property
    def start(self) -> Config:
        return Config(0, tuple(0 for _ in self.counters))

    def react(self, config: Config, present: frozenset[str] | set[str]) -> tuple[Config, tuple[str, ...]]:
        """One instant from `config` with the inputs in `present`: (next config, outputs sorted)."""
        st = self.states[config.state]
        values = config.counters
        env = set(present) | {c.var for c, v in zip(self.counters, values) if v == 1}
        for t in st.transitions:
            if self.mgr.eval(t.guard, env):
                outs = sorted(o for o, c in t.outputs if self.mgr.eval(c, env))
                new = list(values)
                for act in t.actions:
                    new[act.counter] = new[act.counter] - 1 if act.set_to is None else act.set_to
                live = self.states[t.target].counters
                return Config(t.target, tuple(v if i in live else 0 for i, v in enumerate(new))), tuple(outs)
        return config, ()  # final: nothing happens any more

    def step(self, state: int, present: frozenset[str] | set[str]) -> tuple[int, tuple[str, ...]]:
        """One instant of an automaton without counters: (next state, outputs sorted)."""
        if self.counters:
            raise ValueError(f"automaton {self.name} has counters: step its configurations with react()")
        config, outs = self.react(Config(state, ()), present)
        return config.state, outs

    def run(self, instants: list[set[str]]) -> list[tuple[str, ...]]:
        return [outs for _, outs in self.run_configs(instants)]

    def run_configs(self, instants: list[set[str]]) -> list[tuple[Config, tuple[str, ...]]]:
        """Each instant's configuration after it and its outputs, from boot."""
        config, out = self.start, []
        for present in instants:
            config, emitted = self.react(config, present)
            out.append((config, emitted))
        return out

    # ------------------------------------------------------------------ printing
    def formula(self, f: int, care: int = TRUE, style: str = "text") -> str:
        """`f` where `care` holds, as a sum of products ("text": `A & !B | C`, "c": C++)."""
        cover = self.mgr.isop(self.mgr.and_(f, care), self.mgr.or_(f, self.mgr.neg(care)))
        conj, disj, true, false = (" && ", " || ", "true", "false") if style == "c" \
            else (" & ", " | ", "true", "false")
        if not cover:
            return false
        cubes = []
        counters = self._counter_names()
        for cube in cover:
            lits = [_literal(self.mgr.names[v], pos, style, counters) for v, pos in sorted(cube)]
            text = conj.join(lits) if lits else true
            cubes.append(f"({text})" if style == "c" and len(cover) > 1 and len(lits) > 1 else text)
        return disj.join(cubes)

    def _counter_names(self) -> dict[str, str]:
        """BDD variable -> counter name (an over-approximation keeps the names of its source)."""
        counters = self.abstraction_of.counters if self.abstraction_of is not None else self.counters
        return {c.var: c.name for c in counters}

    def label(self, t: Transition) -> str:
        outs = [o if self.mgr.implies(t.guard, c) else f"{o}?({self.formula(c, t.guard)})"
                for o, c in t.outputs]
        return self.formula(t.guard) + (" / " + " ".join(outs) if outs else "") + self.actions_text(t)

    def actions_text(self, t: Transition) -> str:
        """` [c1 := 3, c2 -= 1]`, or nothing."""
        acts = [f"{self.counters[a.counter].name} " + ("-= 1" if a.set_to is None else f":= {a.set_to}")
                for a in t.actions]
        return f" [{', '.join(acts)}]" if acts else ""

    def to_text(self) -> str:
        lines = [f"automaton {self.name}", "inputs " + " ".join(self.inputs),
                 "outputs " + " ".join(self.outputs),
                 f"states {len(self.states)} ({self.states_before_minimisation} before minimisation)",
                 f"transitions {self.transition_count}"]
        lines += [f"counter {c.name} := {c.init} at {c.label} @{c.span.line}:{c.span.col}" for c in self.counters]
        lines.append("")
        for s in self.states:
            lines.append(f"{s.name}:" + (" " + ", ".join(s.pauses) if s.pauses else ""))
            for t in s.transitions:
                lines.append(f"  {self.label(t)} -> {self.states[t.target].name}")
        return "\n".join(lines) + "\n"

    def to_dot(self) -> str:
        lines = [f'digraph "{self.name}" {{', "  rankdir=LR;", '  node [shape=circle, fontname="monospace"];',
                 '  edge [fontname="monospace", fontsize=10];', '  start [shape=point];', "  start -> s0;"]
        for s in self.states:
            shape = ", shape=doublecircle" if s.final else ""
            tip = ("\\n".join(s.pauses)).replace('"', "'")
            lines.append(f'  s{s.index} [label="{s.name}"{shape}, tooltip="{tip}"];')
        for s in self.states:
            for t in s.transitions:
                text = self.label(t).replace('"', "'")
                lines.append(f'  s{s.index} -> s{t.target} [label="{text}"];')
        return "\n".join(lines + ["}"]) + "\n"

    def cubes(self) -> list[tuple[int, dict[str, bool], tuple[str, ...], int]]:
        """Classic Mealy form: (state, conjunction of input literals, outputs, target)."""
        m = self.mgr
        out: list[tuple[int, dict[str, bool], tuple[str, ...], int]] = []
        for s in self.states:
            for t in s.transitions:
                regions: list[tuple[int, tuple[str, ...]]] = [(t.guard, ())]
                for o, c in t.outputs:
                    regions = [r for g, outs in regions for r in
                               ((m.and_(g, c), outs + (o,)), (m.diff(g, c), outs)) if r[0] != FALSE]
                for g, outs in regions:
                    for cube in m.isop(g, g):
                        lits = {m.names[v]: pos for v, pos in cube}
                        out.append((s.index, lits, tuple(sorted(outs)), t.target))
        return out


def _literal(name: str, positive: bool, style: str, counters: dict[str, str]) -> str:
    """An input (`A`, `!A`; C++ `in_A_`) or a counter's zero test (`c1=1`, `c1>1`; C++ on `cnt_c1_`)."""
    if name in counters:
        c = counters[name]
        if style == "c":
            return f"cnt_{c}_ {'==' if positive else '!='} 1"
        return f"{c}=1" if positive else f"{c}>1"
    var = f"in_{name}_" if style == "c" else name
    return var if positive else "!" + var


# --------------------------------------------------------------------------- construction
def build(module: ast.Module, mgr: Manager | None = None) -> Automaton:
    """The minimised automaton of a module; CompileError when it is rejected."""
    prog = expand_module(module)
    mgr = mgr or Manager()
    for name in prog.inputs:  # BDD order = declaration order: canonical printing
        mgr.var(name)
    tag = 0  # a task and its observer share the manager: their counters must not
    while prog.counters and counter_var(prog, 0) in mgr.names:
        tag += 1
        prog = dataclasses.replace(prog, tag=f"'{tag}")
    for cid in range(len(prog.counters)):  # then the counters' zero tests
        mgr.var(counter_var(prog, cid))
    raw = explore(prog, mgr)
    return minimise(prog, raw, mgr)


def explore(prog: KProgram, mgr: Manager) -> dict[int, _Raw]:
    """Every reachable state, breadth first from boot; CompileError beyond the limits."""
    raw: dict[int, _Raw] = {}
    queue = deque([BOOT])
    seen = {BOOT}
    limits, edges_seen, start = Limits.current(), 0, time.monotonic()
    while queue:
        limits.check(prog, len(seen), edges_seen, time.monotonic() - start,
                     queue[0] if queue[0] not in (BOOT, FINAL) else 0)
        key = queue.popleft()
        if key == FINAL:
            raw[key] = _Raw(key, (), tuple(FALSE for _ in prog.outputs))
            continue
        where = "the first instant" if key == BOOT else f"the instant leaving {_describe(prog, key)}"
        r = react(mgr, prog, key, where)
        leaves = _split(mgr, r.selected, limits.transitions - edges_seen)
        edges = None if leaves is None else _split_actions(mgr, prog, r, leaves, limits.transitions - edges_seen)
        if edges is None:  # one state alone has too many successors
            mask = sum(1 << pid for pid in r.selected)  # the pauses that may be selected next
            limits.check(prog, len(seen), limits.transitions + 1, 0.0, mask)
            raise AssertionError("unreachable")
        edges_seen += len(edges)
        raw[key] = _Raw(key, tuple(edges), tuple(r.outputs[o] for o in prog.outputs))
        for _, target, _ in edges:
            if target not in seen:
                seen.add(target)
                queue.append(target)
    return raw


@dataclass(frozen=True)
class Limits:
    """What one automaton may cost (environment: ORC_MAX_STATES, ORC_MAX_TRANSITIONS,
    ORC_MAX_AUTOMATON_SECONDS). Beyond any of them the construction stops with a diagnostic."""

    states: int = 20_000
    transitions: int = 100_000
    seconds: float = 60.0

    @staticmethod
    def current() -> Limits:
        from ..envvars import env_float, env_int

        return Limits(env_int("ORC_MAX_STATES", 20_000, 1, "states"),
                      env_int("ORC_MAX_TRANSITIONS", 100_000, 1, "transitions"),
                      env_float("ORC_MAX_AUTOMATON_SECONDS", 60.0, 0.0, "seconds"))

    def check(self, prog: KProgram, states: int, transitions: int, seconds: float, mask: int) -> None:
        """Raise past a limit; `mask`: the pauses of the state at hand (named in notes)."""
        over = (f"more than {self.states} states" if states > self.states
                else f"more than {self.transitions} transitions" if transitions > self.transitions
                else f"more than {self.seconds:g} s of construction" if seconds > self.seconds else None)
        if over is None:
            return
        waiting = [p for i, p in enumerate(prog.pauses) if mask >> i & 1]
        by_span: dict[Span, list[str]] = {}
        for p in waiting:
            by_span.setdefault(p.span, []).append(p.label)
        notes = tuple(Diagnostic(Severity.NOTE, span, "waiting here: " + ", ".join(labels[:8])
                                 + (f", ... ({len(labels)} in all)" if len(labels) > 8 else ""))
                      for span, labels in list(by_span.items())[:6])
        raise CompileError([Diagnostic(
            Severity.ERROR, prog.span,
            f"the automaton of '{prog.name}' grows past the limit ({over}; {states} states and "
            f"{transitions} transitions so far); its states multiply where parallel branches wait "
            f"independently (k awaits in parallel: 2^k states, 3^k transitions)"
            + (f", here {len(waiting)} pauses at once" if waiting else "")
            + ": wait in sequence, combine the signals into one event, or split the task", notes)])


def _split(mgr: Manager, selected: dict[int, int], cap: int) -> list[tuple[int, int]] | None:
    """Partition the input space by the set of next selected pauses (None past `cap` parts)."""
    leaves = [(TRUE, 0)]
    for pid, f in sorted(selected.items()):
        nxt = []
        for g, mask in leaves:
            for h, mk in ((mgr.and_(g, f), mask | 1 << pid), (mgr.diff(g, f), mask)):
                if h != FALSE:
                    nxt.append((h, mk))
        if len(nxt) > cap:
            return None
        leaves = nxt
    return leaves


def _split_actions(mgr: Manager, prog: KProgram, r: Reaction, leaves: list[tuple[int, int]],
                   cap: int) -> list[tuple[int, int, tuple[CounterAction, ...]]] | None:
    """Split each (guard, next mask) by what happens to the counters the next state uses:
    set (wins over a decrement of the same instant: the delay restarted), decremented, kept."""
    out: list[tuple[int, int, tuple[CounterAction, ...]]] = [(g, mask, ()) for g, mask in leaves]
    for cid, (set_c, dec_c) in sorted(r.counted.items()):
        info = prog.counters[cid]
        nxt: list[tuple[int, int, tuple[CounterAction, ...]]] = []
        for g, mask, acts in out:
            if not mask >> info.pid & 1:  # dead next: its value no longer matters
                nxt.append((g, mask, acts))
                continue
            dec = mgr.diff(dec_c, set_c)
            for h, act in ((mgr.and_(g, set_c), CounterAction(cid, info.init)),
                           (mgr.and_(g, dec), CounterAction(cid, None)),
                           (mgr.diff(g, mgr.or_(set_c, dec)), None)):
                if h != FALSE:
                    nxt.append((h, mask, acts + (act,) if act else acts))
        if len(nxt) > cap:
            return None
        out = nxt
    return out


def _describe(prog: KProgram, key: int) -> str:
    return "the state " + ", ".join(_pause_labels(prog, key))


def _pause_labels(prog: KProgram, key: int) -> tuple[str, ...]:
    if key in (BOOT, FINAL):
        return ()
    return tuple(f"{p.label} @{p.span.line}:{p.span.col}"
                 for i, p in enumerate(prog.pauses) if key >> i & 1)


def _classes(mgr: Manager, raw: dict[int, _Raw]) -> dict[int, int]:
    """Coarsest bisimulation: same outputs, and same guard towards each class of successors."""
    cls: dict[int, int] = {}
    ids: dict[object, int] = {}
    for key, r in raw.items():
        cls[key] = ids.setdefault((key == FINAL, r.outputs), len(ids))
    while True:
        ids = {}
        nxt: dict[int, int] = {}
        for key, r in raw.items():
            towards: dict[tuple[int, tuple[CounterAction, ...]], int] = {}
            for g, t, acts in r.edges:
                towards[cls[t], acts] = mgr.or_(towards.get((cls[t], acts), FALSE), g)
            sig = (cls[key], frozenset(towards.items()))
            nxt[key] = ids.setdefault(sig, len(ids))
        if len(ids) == len(set(cls.values())):
            return nxt
        cls = nxt


def minimise(prog: KProgram, raw: dict[int, _Raw], mgr: Manager) -> Automaton:
    cls = _classes(mgr, raw)
    rep: dict[int, int] = {}
    for key in raw:  # representative: first explored (breadth-first) member
        rep.setdefault(cls[key], key)
    edges: dict[int, list[tuple[int, int, tuple[CounterAction, ...]]]] = {}
    for c, key in rep.items():
        towards: dict[tuple[int, tuple[CounterAction, ...]], int] = {}
        for g, t, acts in raw[key].edges:
            # a counter the target's representative does not use is irrelevant there (the
            # class is bisimilar to a state where it is dead): no action on it
            acts = tuple(x for x in acts if x.counter in _live(prog, rep[cls[t]]))
            towards[cls[t], acts] = mgr.or_(towards.get((cls[t], acts), FALSE), g)
        edges[c] = [(g, t, acts) for (t, acts), g in towards.items()]
    return _number(prog, raw, rep, edges, cls[BOOT], mgr)


def _live(prog: KProgram, key: int) -> tuple[int, ...]:
    """The counters whose delay's pause the state `key` selects."""
    if key in (BOOT, FINAL):
        return ()
    return tuple(i for i, info in enumerate(prog.counters) if key >> info.pid & 1)


def _number(prog: KProgram, raw: dict[int, _Raw], rep: dict[int, int],
            edges: dict[int, list[tuple[int, int, tuple[CounterAction, ...]]]], boot: int,
            mgr: Manager) -> Automaton:
    """Canonical numbering: breadth first from boot, transitions ordered by their guard text."""
    counters = tuple(Counter(c.name, c.init, counter_var(prog, i), c.label, c.span)
                     for i, c in enumerate(prog.counters))
    printer = Automaton(prog.name, prog.inputs, prog.outputs, (), len(raw), mgr, counters)
    for outgoing in edges.values():
        outgoing.sort(key=lambda e: printer.formula(e[0]))
    order = [boot]
    index = {boot: 0}
    for c in order:
        for _, t, _ in edges[c]:
            if t not in index:
                index[t] = len(order)
                order.append(t)
    states = []
    for c in order:
        key = rep[c]
        r = raw[key]
        trans = tuple(
            Transition(g, index[t], tuple((o, mgr.and_(f, g)) for o, f in zip(prog.outputs, r.outputs)
                                          if mgr.and_(f, g) != FALSE), acts)
            for g, t, acts in edges[c])
        name = "boot" if index[c] == 0 else ("final" if key == FINAL else f"s{index[c]}")
        states.append(State(index[c], name, key == FINAL, _pause_labels(prog, key), trans, _live(prog, key)))
    return Automaton(prog.name, prog.inputs, prog.outputs, tuple(states), len(raw), mgr, counters)
