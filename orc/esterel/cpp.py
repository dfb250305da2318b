"""Automaton -> a C++17 header (templates/esterel/automaton.hpp.j2).

Every C++ name and expression is decided here; the template only lays them out. Guards and
output conditions are the same sums of products as in `automaton.txt`, over `in_X_` flags; the
last transition of a state is the `else` branch because a state's guards partition the inputs.
"""
from __future__ import annotations

from typing import Any

from .. import templating
from .automaton import Automaton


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
                                "target_name": a.states[t.target].name, "outputs": outs})
        states.append({"index": s.index, "name": s.name, "pauses": "; ".join(s.pauses).replace("*/", "* /"),
                       "transitions": transitions})
    return {"banner": banner, "name": a.name, "class_name": class_name, "inputs": list(a.inputs),
            "outputs": list(a.outputs), "states": states, "transitions": a.transition_count,
            "raw_states": a.states_before_minimisation,
            "terminated": f"state_ == {final[0]}" if final else "false"}


def emit_automaton(automaton: Automaton, class_name: str, banner: str) -> str:
    """A self-contained C++17 header holding class `class_name`."""
    return templating.environment().get_template("esterel/automaton.hpp.j2").render(context(automaton, class_name, banner))
