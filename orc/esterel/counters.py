"""The automaton that verification searches when a program has counters (counted delays).

The control automaton keeps counters beside its states (orc/esterel/automaton.py); a search needs
their values. `expand` gives an ordinary `Automaton` without counters, one state per reachable
configuration (state, values of the tracked counters), so every search of orc/esterel/verify.py
and orc/esterel/procedure_verify.py runs on it unchanged:

* **exact** (every counter tracked): guards with the counters' zero tests replaced by their
  truth in each configuration. Used while the configurations stay within the automaton state
  limit (`Limits.states`, ORC_MAX_STATES). Its runs are `Automaton.react`'s: its
  counterexamples are real.
* **over-approximated**: past the limit, the largest counts are set free one by one until the
  rest fits (all of them: the control states alone). A free counter's zero test is an input
  (the counter may or may not reach 0 at any instant it is decremented), so every real run is
  a run of the view and a safety check (safe stop, observer properties, T2 recovery, T3 safe
  stop, one driver) that holds on it holds on the program. A counterexample it finds is
  replayed by `Automaton.react` on the real inputs and reported only when the real run visits
  the same control states with the same outputs (`is_real`), else the check is "not proved".
  The checks that are not safety properties (no deadlock, termination) are made on the view,
  assuming each free counter can reach 0; the report says so.
"""
from __future__ import annotations

from dataclasses import dataclass

from .automaton import Automaton, Config, Limits, State, Transition
from .bdd import FALSE, TRUE


@dataclass(frozen=True, slots=True)
class View:
    automaton: Automaton  # what the checks search
    note: str  # how the counters were treated ("" without counters)

    @property
    def over_approximated(self) -> bool:
        return self.automaton.abstraction_of is not None


def for_verification(a: Automaton, limit: int | None = None) -> View:
    """The configuration automaton of `a` with as many counters exact as fit in `limit`
    configurations: all of them if possible, else the largest counts are set free one by one
    (their zero tests become inputs); `a` itself when it has no counters."""
    if not a.counters:
        return View(a, "")
    limit = Limits.current().states if limit is None else limit
    by_count = sorted(range(len(a.counters)), key=lambda i: (-a.counters[i].init, i))
    for n_free in range(len(a.counters) + 1):
        free = frozenset(by_count[:n_free])
        view = expand(a, limit if n_free < len(a.counters) else None, free)
        if view is not None:
            return View(view, _note(a, free, len(view.states), limit))
    raise AssertionError("unreachable: with every counter free the exploration is not limited")


def _note(a: Automaton, free: frozenset[int], configurations: int, limit: int) -> str:
    def names(ids: list[int]) -> str:
        return ", ".join(f"{a.counters[i].name} ({a.counters[i].label} @{a.counters[i].span.line}:"
                         f"{a.counters[i].span.col})" for i in ids)
    exact = [i for i in range(len(a.counters)) if i not in free]
    if not free:
        return f"counters {names(exact)}: explored exactly, {configurations} configurations"
    kept = f"; {names(exact)} exact" if exact else ""
    return (f"counters {names(sorted(free))}: over-approximated (exploring them exactly passes "
            f"{limit} configurations, ORC_MAX_STATES): each zero test free{kept}, {configurations} "
            "configurations; safety results hold, a counterexample is shown only when the real "
            "program replays it")


def _restrict(a: Automaton, f: int, values: tuple[int, ...], free: frozenset[int]) -> int:
    """`f` with each tracked counter's zero test replaced by its truth for `values`."""
    for i, (c, v) in enumerate(zip(a.counters, values)):
        if i not in free:
            f = a.mgr.compose(f, c.var, TRUE if v == 1 else FALSE)
    return f


def _successor(a: Automaton, config: Config, t: Transition, free: frozenset[int]) -> Config:
    new = list(config.counters)
    for act in t.actions:
        new[act.counter] = new[act.counter] - 1 if act.set_to is None else act.set_to
    live = a.states[t.target].counters
    return Config(t.target, tuple(v if i in live and i not in free else 0 for i, v in enumerate(new)))


def _name(a: Automaton, config: Config, free: frozenset[int]) -> str:
    st = a.states[config.state]
    values = ",".join(f"{a.counters[i].name}={config.counters[i]}" for i in st.counters if i not in free)
    return st.name + (f"{{{values}}}" if values else "")


def expand(a: Automaton, limit: int | None, free: frozenset[int] = frozenset()) -> Automaton | None:
    """The configuration automaton of `a` (None past `limit` configurations); the counters in
    `free` are not tracked: their zero tests stay in the guards as inputs (over-approximation)."""
    index = {a.start: 0}
    order = [a.start]
    moves: list[list[tuple[int, int, dict[str, int]]]] = []
    for config in order:  # breadth first: `order` grows while it is walked
        merged = _moves(a, config, free)
        for nxt in merged:
            if nxt not in index:
                if limit is not None and len(order) >= limit:
                    return None
                index[nxt] = len(order)
                order.append(nxt)
        moves.append([(g, index[n], outs) for n, (g, outs) in merged.items()])
    states = []
    for i, config in enumerate(order):
        st = a.states[config.state]
        trans = tuple(Transition(g, t, tuple((o, outs[o]) for o in a.outputs if o in outs))
                      for g, t, outs in moves[i])
        states.append(State(i, _name(a, config, free), st.final, st.pauses, trans))
    inputs = a.inputs + tuple(a.counters[i].var for i in sorted(free))
    return Automaton(a.name, inputs, a.outputs, tuple(states), a.states_before_minimisation, a.mgr,
                     (), a if free else None, tuple(c.state for c in order))


def _moves(a: Automaton, config: Config, free: frozenset[int]) -> dict[Config, tuple[int, dict[str, int]]]:
    """The successors of `config`: next configuration -> (guard, output -> condition)."""
    m = a.mgr
    merged: dict[Config, tuple[int, dict[str, int]]] = {}
    for t in a.states[config.state].transitions:
        g = _restrict(a, t.guard, config.counters, free)
        if g == FALSE:
            continue
        nxt = _successor(a, config, t, free)
        guard, outs = merged.get(nxt, (FALSE, {}))
        for o, c in t.outputs:
            c = _restrict(a, c, config.counters, free)
            if c != FALSE:
                outs[o] = m.or_(outs.get(o, FALSE), c)
        merged[nxt] = (m.or_(guard, g), outs)
    return merged


def real_inputs(path: list[set[str]]) -> list[set[str]]:
    """A path of an over-approximation without its choices of free zero tests (the task's and an
    observer's searched with it: every zero test's name starts with `#`, no signal's does)."""
    return [{n for n in p if not n.startswith("#")} for p in path]


def is_real(a: Automaton, path: list[set[str]]) -> bool:
    """Whether the real program, given the path's inputs, goes through the same control states
    with the same outputs as the over-approximation `a` does on the path (always true for an
    exact view)."""
    if a.abstraction_of is None:
        return True
    seen = [(a.control[c.state], o) for c, o in a.run_configs(path)]
    real = [(c.state, o) for c, o in a.abstraction_of.run_configs(real_inputs(path))]
    return seen == real

