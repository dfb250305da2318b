"""Automaton -> a C++17 header (templates/esterel/automaton.hpp.j2).

Every C++ name and expression is decided here; the template only lays them out. Guards and
output conditions are the same sums of products as in `automaton.txt`, over `in_X_` flags; the
last transition of a state is the `else` branch because a state's guards partition the inputs.
Counters (counted delays) are `long long` members (at least 64 bits, so every accepted count
fits): guards read them before the transition's actions change them; a counter the target
state does not use is reset to 0, so that C++ and Python configurations compare equal.
"""
from __future__ import annotations

from typing import Any

from .. import templating
from .automaton import Automaton, Transition


def context(a: Automaton, class_name: str, banner: str) -> dict[str, Any]:
    """The template context: plain data, every C++ expression already written."""
    final = [s.index for s in a.states if s.final]
    states = []
    for s in a.states:
        transitions = []
        for t in s.transitions:
            outs = [{"name": o, "cond": "true" if a.mgr.implies(t.guard, c) else a.formula(c, t.guard, "c")}
                    for o, c in t.outputs]
            transitions.append({"guard": a.formula(t.guard, style="c"), "target": t.target,
                                "target_name": a.states[t.target].name, "outputs": outs,
                                "actions": _actions(a, s.counters, t)})
        states.append({"index": s.index, "name": s.name, "pauses": "; ".join(s.pauses).replace("*/", "* /"),
                       "transitions": transitions})
    return {"banner": banner, "name": a.name, "class_name": class_name, "inputs": list(a.inputs),
            "outputs": list(a.outputs), "states": states,
            "counters": [{"name": c.name, "init": c.init, "label": c.label.replace("*/", "* /")} for c in a.counters], "transitions": a.transition_count,
            "raw_states": a.states_before_minimisation,
            "terminated": f"state_ == {final[0]}" if final else "false"}


def _actions(a: Automaton, live: tuple[int, ...], t: Transition) -> list[str]:
    """The C++ statements on counters of transition `t` from a state using counters `live`
    (the target uses every counter acted on: orc/esterel/automaton.py `minimise`)."""
    out = [f"cnt_{a.counters[x.counter].name}_ " + ("-= 1;" if x.set_to is None else f"= {x.set_to}LL;")
           for x in t.actions]
    dead = sorted(set(live) - set(a.states[t.target].counters))
    return out + [f"cnt_{a.counters[c].name}_ = 0;" for c in dead]


def emit_automaton(automaton: Automaton, class_name: str, banner: str) -> str:
    """A self-contained C++17 header holding class `class_name`."""
    return templating.environment().get_template("esterel/automaton.hpp.j2").render(context(automaton, class_name, banner))
