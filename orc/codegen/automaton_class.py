"""The ATR automaton of a task as a C++ class, with the outputs the scheduler must apply.

The automaton comes from orc.esterel (atr.generate_atr -> automaton.build -> cpp.emit_automaton);
this module decides what the scheduler does with each of its outputs.
"""
from __future__ import annotations

from typing import Any

from .. import cpp_names, ir
from ..esterel import atr as e_atr


def outputs(task: ir.RobotTask) -> list[dict[str, Any]]:
    """Every automaton output the scheduler reacts to, in the order it applies them."""
    out: list[dict[str, Any]] = [{"name": "Activate", "stmts": ["active = true;", "t_act = t;"]}]
    for h in task.exceptions:
        ident = _ident(task, h.event)
        text = cpp_names.event_text(h.event)
        if h.kind == "T1":
            stmts = [f"S.{cpp_names.module_var(a.module)}.{cpp_names.param_member(a.param)} = "
                     f"{_value(a.value)};" for a in h.actions]
            out.append({"name": f"T1_{ident}", "stmts": stmts})
        elif h.kind == "T2":
            out.append({"name": f"T2_{ident}", "stmts": [f'end_reason = "T2:{text}";', "ended = true;",
                                                          *_fired(task, (h.event,))]})
        else:
            # several T3 in one instant (a NaN reaching a pivot): the first handler listed names the end
            first = [f'  {x}' for x in (f'end_reason = "T3:{text}";', *_fired(task, (h.event,)))]
            out.append({"name": f"T3_{ident}", "stmts": ["if (!braking) {", *first, "}", "braking = true;"]})
    out.append({"name": "SafeStop", "stmts": ["braking = true;"]})
    out.append({"name": "GoodEnd", "stmts": ['end_reason = "good_end";', "ended = true;",
                                             *_fired(task, task.postconditions)]})
    out.append({"name": "KillRT", "stmts": [
        'if (!braking) {', '  if (end_reason == kTimeLimit) end_reason = "killed";  // a pointer: no string compare',
        '  ended = true;', '}']})
    return out


def _fired(task: ir.RobotTask, events: tuple[str, ...]) -> list[str]:
    """Statements recording the instant an ending event fired and the modules that emit it."""
    by: list[str] = []
    for e in events:
        ev = task.event(e)
        by += [m for m in (ev.emitted_by if ev is not None else ()) if m not in by]
    return ["t_event = t;", f'end_by = "{" ".join(cpp_names.event_text(m) for m in by)}";']


def _ident(task: ir.RobotTask, event: str) -> str:
    ev = task.event(event)
    return cpp_names.ident(ev.ident if ev is not None else event, "event identifier")


def _value(v: object) -> str:
    if isinstance(v, bool):
        return cpp_names.boolean(v)
    if isinstance(v, (int, float)):
        return cpp_names.dbl(float(v))
    raise cpp_names.CodegenError(f"a T1 action sets a parameter to '{v}', which the simulator "
                             "cannot assign at run time")


def automaton_files(task: ir.RobotTask, banner: str, module: Any = None, aut: Any = None) -> dict[str, str]:
    """atr.hpp (C++ class), atr.strl (Esterel) and atr.txt (states) from orc.esterel; `module`
    and `aut`: the task's ATR and automaton when the caller has built them already."""
    # imported only when the files are written (orc/result_cache/structure.py): the automaton, jinja2
    from ..esterel import automaton as e_aut
    from ..esterel import cpp as e_cpp
    from ..esterel import printer as e_pr

    module = module if module is not None else e_atr.generate_atr(task)
    aut = aut if aut is not None else e_aut.build(module)
    return {"atr.hpp": e_cpp.emit_automaton(aut, cpp_names.task_class(task.name), banner.removeprefix("// ")),
            "atr.strl": e_pr.print_module(module), "atr.txt": aut.to_text()}
