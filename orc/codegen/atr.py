"""The ATR automaton of a task as a C++ class, with the outputs the scheduler must apply.

The automaton comes from orc.esterel (atr.generate_atr -> automaton.build -> cpp.emit_automaton)
when that package provides it. INTERIM: until it does, `_fallback_class` writes a small
hand-made automaton with the same interface and ORCCAD's behaviour (wait for every
precondition, emit Activate; T1 -> T1_<e>; T2 -> T2_<e> KillRT; T3 -> T3_<e> SafeStop KillRT;
a postcondition -> GoodEnd).
"""
from __future__ import annotations

from typing import Any

from .. import ir
from . import names


def outputs(task: ir.RobotTask) -> list[dict[str, Any]]:
    """Every automaton output the scheduler reacts to, in the order it applies them."""
    out: list[dict[str, Any]] = [{"name": "Activate", "stmts": ["active = true;", "t_act = t;"]}]
    for h in task.exceptions:
        ident = _ident(task, h.event)
        text = names.event_text(h.event)
        if h.kind == "T1":
            stmts = [f"S.{names.module_var(a.module)}.{names.param_member(a.param)} = "
                     f"{_value(a.value)};" for a in h.actions]
            out.append({"name": f"T1_{ident}", "stmts": stmts})
        elif h.kind == "T2":
            out.append({"name": f"T2_{ident}",
                        "stmts": [f'end_reason = "T2:{text}";', "ended = true;"]})
        else:
            out.append({"name": f"T3_{ident}",
                        "stmts": [f'end_reason = "T3:{text}";', "braking = true;"]})
    out.append({"name": "SafeStop", "stmts": ["braking = true;"]})
    out.append({"name": "GoodEnd", "stmts": ['end_reason = "good_end";', "ended = true;"]})
    out.append({"name": "KillRT", "stmts": [
        'if (!braking) {', '  if (std::strcmp(end_reason, "time_limit") == 0) end_reason = "killed";',
        '  ended = true;', '}']})
    return out


def _ident(task: ir.RobotTask, event: str) -> str:
    ev = task.event(event)
    return names.ident(ev.ident if ev is not None else event, "event identifier")


def _value(v: object) -> str:
    if isinstance(v, bool):
        return names.boolean(v)
    if isinstance(v, (int, float)):
        return names.dbl(float(v))
    raise names.CodegenError(f"a T1 action sets a parameter to '{v}', which the simulator "
                             "cannot assign at run time")


def automaton_files(task: ir.RobotTask, banner: str) -> dict[str, str]:
    """{'atr.hpp': C++ class, and when orc.esterel provides them 'atr.strl', 'atr.txt'}."""
    cls = names.task_class(task.name)
    try:
        from ..esterel import atr as e_atr, automaton as e_aut, cpp as e_cpp, printer as e_pr
    except ImportError:
        return {"atr.hpp": _fallback_class(task, cls, banner)}
    module = e_atr.generate_atr(task)
    aut = e_aut.build(module)
    return {"atr.hpp": e_cpp.emit_automaton(aut, cls, banner.removeprefix("// ")),
            "atr.strl": e_pr.print_module(module), "atr.txt": aut.to_text()}


def _fallback_class(task: ir.RobotTask, cls: str, banner: str) -> str:
    pre = [_ident(task, e) for e in task.preconditions]
    post = [_ident(task, e) for e in task.postconditions]
    exc = [(h.kind, _ident(task, h.event)) for h in task.exceptions]
    inputs = sorted({names.ident(e.ident, "event identifier") for e in task.events})
    outs = [o["name"] for o in outputs(task)]
    L = [banner, "// INTERIM automaton (orc/codegen/atr.py) until orc.esterel provides one.",
         "#pragma once", "", f"class {cls} {{", " public:",
         "  void reset() noexcept { *this = " + cls + "{}; }"]
    L += [f"  void input_{i}() noexcept {{ in_{i}_ = true; }}" for i in inputs]
    L += [f"  bool output_{o}() const noexcept {{ return out_{o}_; }}" for o in outs]
    L += ["  int state() const noexcept { return state_; }",
          "  const char* state_name() const noexcept {",
          '    static const char* const n[] = {"wait_pre", "running", "ended"};',
          "    return n[state_];", "  }",
          "  bool terminated() const noexcept { return state_ == 2; }",
          "  bool react() noexcept {"]
    L += [f"    out_{o}_ = false;" for o in outs]
    L += ["    if (state_ == 0) {"]
    L += [f"      seen_{p}_ = seen_{p}_ || in_{p}_;" for p in pre]
    cond = " && ".join(f"seen_{p}_" for p in pre) or "true"
    L += [f"      if ({cond}) {{ out_Activate_ = true; state_ = 1; }}", "    } else if (state_ == 1) {"]
    for kind, i in exc:
        if kind == "T1":
            L.append(f"      if (in_{i}_) out_T1_{i}_ = true;")
    for kind, i in exc:
        if kind in ("T2", "T3"):
            extra = " out_SafeStop_ = true;" if kind == "T3" else ""
            L.append(f"      if (in_{i}_ && state_ == 1) {{ out_{kind}_{i}_ = true;{extra} "
                     "out_KillRT_ = true; state_ = 2; }")
    for i in post:
        L.append(f"      if (in_{i}_ && state_ == 1) {{ out_GoodEnd_ = true; state_ = 2; }}")
    L += ["    }"]
    L += [f"    in_{i}_ = false;" for i in inputs]
    L += ["    return true;", "  }", "", " private:"]
    L += [f"  bool in_{i}_ = false;" for i in inputs]
    L += [f"  bool seen_{p}_ = false;" for p in pre]
    L += [f"  bool out_{o}_ = false;" for o in outs]
    L += ["  int state_ = 0;", "};", ""]
    return "\n".join(L)
