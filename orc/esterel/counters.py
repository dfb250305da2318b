"""The automaton that verification searches when a program has counters (counted delays).

The control automaton keeps counters beside its states (orc/esterel/automaton.py); a search needs
their values. Two views, both ordinary `Automaton`s without counters, so every search of
orc/esterel/verify.py and orc/procedure/verify.py runs on them unchanged:

* **exact** (`expand`): one state per reachable configuration (state, counter values), guards
  with the counters' zero tests replaced by their truth in that configuration. Used while the
  configurations stay within the automaton state limit (`Limits.states`, ORC_MAX_STATES).
  Its runs are the Python `Automaton.react` runs, so its counterexamples are real.
* **over-approximated** (`abstract`): the control states only, each counter's zero test a
  free input (the counter may or may not reach 0 at any instant it is decremented). Every real
  run is a run of it, so a safety check (safe stop, observer properties, T2 recovery, one
  driver) that holds on it holds on the program. A counterexample it finds is replayed by
  `Automaton.react` on the real inputs: reported as such only when the real run visits the same
  states with the same outputs (`is_real`), else the check is "not proved". The checks that are
  not safety properties (no deadlock, termination) are then checked on the control states,
  assuming each counter can reach 0; the report says so.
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
    """The exact configuration automaton if it has at most `limit` states, else the
    over-approximation; `a` itself when it has no counters."""
    if not a.counters:
        return View(a, "")
    limit = Limits.current().states if limit is None else limit
    names = ", ".join(f"{c.name} ({c.label} @{c.span.line}:{c.span.col})" for c in a.counters)
    exact = expand(a, limit)
    if exact is not None:
        return View(exact, f"counters {names}: explored exactly, {len(exact.states)} configurations")
    return View(abstract(a), f"counters {names}: more than {limit} configurations (ORC_MAX_STATES), "
                "over-approximated: each zero test is free; safety results hold, a counterexample is "
                "shown only when replayed as a real run")


def _restrict(a: Automaton, f: int, values: tuple[int, ...]) -> int:
    """`f` with each counter's zero test replaced by its truth for `values`."""
    for c, v in zip(a.counters, values):
        f = a.mgr.compose(f, c.var, TRUE if v == 1 else FALSE)
    return f


def _successor(a: Automaton, config: Config, t: Transition) -> Config:
    new = list(config.counters)
    for act in t.actions:
        new[act.counter] = new[act.counter] - 1 if act.set_to is None else act.set_to
    live = a.states[t.target].counters
    return Config(t.target, tuple(v if i in live else 0 for i, v in enumerate(new)))


def _name(a: Automaton, config: Config) -> str:
    st = a.states[config.state]
    values = ",".join(f"{a.counters[i].name}={config.counters[i]}" for i in st.counters)
    return st.name + (f"{{{values}}}" if values else "")


def expand(a: Automaton, limit: int) -> Automaton | None:
    """The configuration automaton of `a` (None past `limit` configurations)."""
    m = a.mgr
    index = {a.start: 0}
    order = [a.start]
    moves: list[list[tuple[int, int, dict[str, int]]]] = []
    for config in order:  # breadth first: `order` grows while it is walked
        merged: dict[Config, tuple[int, dict[str, int]]] = {}
        for t in a.states[config.state].transitions:
            g = _restrict(a, t.guard, config.counters)
            if g == FALSE:
                continue
            nxt = _successor(a, config, t)
            guard, outs = merged.get(nxt, (FALSE, {}))
            for o, c in t.outputs:
                c = _restrict(a, c, config.counters)
                if c != FALSE:
                    outs[o] = m.or_(outs.get(o, FALSE), c)
            merged[nxt] = (m.or_(guard, g), outs)
            if nxt not in index:
                if len(order) >= limit:
                    return None
                index[nxt] = len(order)
                order.append(nxt)
        moves.append([(g, index[n], outs) for n, (g, outs) in merged.items()])
    states = []
    for i, config in enumerate(order):
        st = a.states[config.state]
        trans = tuple(Transition(g, t, tuple((o, outs[o]) for o in a.outputs if o in outs))
                      for g, t, outs in moves[i])
        states.append(State(i, _name(a, config), st.final, st.pauses, trans))
    return Automaton(a.name, a.inputs, a.outputs, tuple(states), a.states_before_minimisation, a.mgr)


def abstract(a: Automaton) -> Automaton:
    """`a` with its counters forgotten: each zero test an input, no action on transitions."""
    states = tuple(State(s.index, s.name, s.final, s.pauses,
                         tuple(Transition(t.guard, t.target, t.outputs) for t in s.transitions))
                   for s in a.states)
    return Automaton(a.name, a.inputs + tuple(c.var for c in a.counters), a.outputs, states,
                     a.states_before_minimisation, a.mgr, (), a)


def real_inputs(path: list[set[str]]) -> list[set[str]]:
    """A path of an over-approximation without its choices of the zero tests (of `a` and of
    any automaton searched with it, e.g. an observer's: every zero test's name starts with `#`)."""
    return [{n for n in p if not n.startswith("#")} for p in path]


def is_real(a: Automaton, path: list[set[str]]) -> bool:
    """Whether the real program, given the path's inputs, goes through the same states with the
    same outputs as the over-approximation `a` does on the path (always true for an exact view)."""
    if a.abstraction_of is None:
        return True
    seen = [(c.state, o) for c, o in a.run_configs(path)]
    real = [(c.state, o) for c, o in a.abstraction_of.run_configs(real_inputs(path))]
    return seen == real

