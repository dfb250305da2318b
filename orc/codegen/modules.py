"""Per-class template context of a module task: ports, parameters and the class's own constants.

`module_context(task, module, plant_step_us)` returns a plain dict; `m.io[port]` is the C++
member of each port, `m.p[param]` the member of a tunable parameter or the literal of a fixed
one, `m.k` what the class template needs beyond that.
"""
from __future__ import annotations

import os
import re
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import ir
from ..library import CLASSES, USER
from . import names
from .names import CodegenError, dbl
from .perturb import factors, perturbed_robot
from .trajectory import segments

CTYPES = {"scalar": "double", "bool": "bool", "event": "bool", "vec3": "orc::Vec3",
          "vec6": "orc::Vec6", "twist": "orc::Twist", "mat6": "orc::Mat6", "frame": "orc::Frame",
          "jointvec": "Robot::Vec"}
ROBOT = "Robot"  # the alias task.cpp declares for the robot model type


def _param(m: ir.Module, name: str) -> ir.Param:
    p = m.param(name)
    if p is None:  # the checker fills defaults; a missing one is a bug upstream
        raise ValueError(f"module {m.name}: parameter {name} missing from the IR")
    return p


def _floats(m: ir.Module, name: str) -> list[float]:
    """A vector parameter (or the rows of a matrix, flattened) as floats."""
    v: Any = _param(m, name).value
    return [float(x) for row in v for x in (row if isinstance(row, tuple) else (row,))]


def _scalar(m: ir.Module, name: str) -> float:
    v: Any = _param(m, name).value
    return float(v)


def _literal(p: ir.Param) -> tuple[str, str]:
    """(C++ type, literal) of a scalar-like parameter."""
    if p.kind == "bool":
        return "bool", names.boolean(bool(p.value))
    if p.kind in ("scalar", "int"):
        return "double", dbl(float(p.value))  # type: ignore[arg-type]
    raise ValueError(f"parameter {p.name} of kind {p.kind} is not scalar")


def _common(task: ir.RobotTask, m: ir.Module) -> dict[str, Any]:
    if m.cls == USER:
        return _user_common(task, m)
    if m.cls not in CLASSES:
        raise CodegenError(f"module '{m.name}': class '{m.cls}' has no simulator template")
    spec = CLASSES[m.cls]
    ports = [(p.name, p.direction, p.kind) for p in spec.ports]
    io = {n: names.port_member(d, n) for n, d, _ in ports}
    inputs = [{"port": n, "member": io[n], "ctype": CTYPES[k], "unit": ""}
              for n, d, k in ports if d == "in"]
    outputs = [{"port": n, "member": io[n], "ctype": CTYPES[k], "unit": ""}
               for n, d, k in ports if d == "out"]
    p: dict[str, str] = {}
    tunables = []
    for prm in m.params:
        if prm.kind not in ("bool", "scalar", "int"):
            continue
        ctype, lit = _literal(prm)
        if prm.tunable:
            member = names.param_member(prm.name)
            tunables.append({"member": member, "ctype": ctype, "literal": lit,
                             "comment": f"{prm.name} ({prm.unit})"})
            p[prm.name] = member
        else:
            p[prm.name] = lit
    events = [{"index": i, "event": names.event_text(e), "ident": _event_ident(task, e)}
              for i, e in enumerate(m.emits)]
    return {"name": m.name, "cls": m.cls, "role": m.role, "doc": spec.doc,
            "cpp_class": names.module_class(m.name), "var": names.module_var(m.name),
            "file": names.module_file(m.name), "template": f"modules/{m.cls}.hpp.j2",
            "period_us": m.timing.period_us, "offset_us": 0, "priority": m.timing.priority,
            "robot": ROBOT, "io": io, "inputs": inputs, "outputs": outputs, "p": p,
            "consts": [], "tunables": tunables, "events": events, "ev_member": "ev", "k": {}}


# ------------------------------------------------------------------ user modules
# A user module's body (docs/simulation.md, "User modules") is pasted inside the struct orc
# generates: `#include "user/<file>"` in the struct's body, after the ports, parameters and event
# flags. Python reads the file as text (never runs it) and copies it into the output tree.
_BODY_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*\.(hpp|h|hh|hxx|inc)$")
_WORD_TEXT = re.compile(r"^[A-Za-z0-9_ ./+:-]*$")
USER_BODY_BYTES = 1 << 20  # 1 MiB


def user_body_path(m: ir.Module) -> str:
    """The body file as a path relative to the working directory (the spec's directory + FILE)."""
    return os.path.normpath(os.path.join(os.path.dirname(m.span.path), m.user_source or ""))


def user_body(m: ir.Module) -> tuple[str, str]:
    """(path in the generated tree, text) of a user module's body; CodegenError when unreadable."""
    src = m.user_source or ""
    base = os.path.basename(src)
    if not _BODY_NAME.match(base):
        raise CodegenError(f"module '{m.name}': body file '{src}' must be named like NAME.hpp "
                           "(letters, digits, '_', '.', '-'; suffix .hpp, .h, .hh, .hxx or .inc)")
    path = user_body_path(m)
    try:
        if os.path.getsize(path) > USER_BODY_BYTES:
            raise CodegenError(f"module '{m.name}': body file '{path}' is larger than 1 MiB")
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise CodegenError(f"module '{m.name}': cannot read its body '{path}': no such file") from None
    except IsADirectoryError:
        raise CodegenError(f"module '{m.name}': cannot read its body '{path}': is a directory") from None
    except UnicodeDecodeError:
        raise CodegenError(f"module '{m.name}': cannot read its body '{path}': not a UTF-8 text file") from None
    except OSError as err:
        raise CodegenError(f"module '{m.name}': cannot read its body '{path}': "
                           f"{err.strerror or type(err).__name__}") from None
    if "\0" in text:
        raise CodegenError(f"module '{m.name}': cannot read its body '{path}': not a text file")
    return "user/" + base, text if text.endswith("\n") else text + "\n"


def _user_param(m: ir.Module, prm: ir.Param) -> dict[str, Any]:
    member = names.param_member(prm.name)
    comment = f"{prm.name} ({prm.unit})"
    if prm.kind in ("bool", "scalar", "int"):
        ctype, lit = _literal(prm)
        return {"member": member, "ctype": ctype, "literal": lit, "comment": comment}
    if prm.kind == "vector":
        xs = [dbl(x) for x in _floats(m, prm.name)]
        ctype = f"Eigen::Matrix<double, {len(xs)}, 1>"
        return {"member": member, "ctype": ctype,
                "literal": f"({ctype}() << {', '.join(xs)}).finished()", "comment": comment}
    if prm.kind in ("word", "string"):  # read-only text: a T1 action cannot assign it
        text = str(prm.value)
        if not _WORD_TEXT.match(text):
            raise CodegenError(f"module '{m.name}': parameter '{prm.name}' = '{text}' cannot appear in "
                               "the generated code (letters, digits, space and _ . / + : - only)")
        return {"member": member, "ctype": "const char*", "literal": f'"{text}"', "comment": comment,
                "const": True}
    raise CodegenError(f"module '{m.name}': parameter '{prm.name}' of kind {prm.kind} is not "
                       "supported in a user module")


def _user_common(task: ir.RobotTask, m: ir.Module) -> dict[str, Any]:
    body, _ = user_body(m)
    io = {p.name: names.port_member(p.direction, p.name) for p in m.ports}
    inputs = [{"port": p.name, "member": io[p.name], "ctype": CTYPES[p.type.kind], "unit": ""}
              for p in m.ports if p.direction == "in"]
    outputs = [{"port": p.name, "member": io[p.name], "ctype": CTYPES[p.type.kind], "unit": ""}
               for p in m.ports if p.direction == "out"]
    tunables: list[dict[str, Any]] = []
    consts: list[dict[str, Any]] = []
    p: dict[str, str] = {}
    for prm in m.params:
        d = _user_param(m, prm)
        (consts if d.pop("const", False) else tunables).append(d)
        p[prm.name] = d["member"]
    own = {f"{m.name}.{q.name}" for q in m.ports if q.type.kind == "event" and q.direction == "out"}
    events = [{"index": i, "event": names.event_text(e), "ident": _event_ident(task, e),
               "member": "ev_" + names.ident(e, "event name")}
              for i, e in enumerate(x for x in m.emits if x not in own)]
    clears = [e["member"] for e in events] + [io[q.name] for q in m.ports
                                              if q.type.kind == "event" and q.direction == "out"]
    return {"name": m.name, "cls": m.cls, "role": m.role,
            "doc": f"user {m.role}, body {body}",
            "cpp_class": names.module_class(m.name), "var": names.module_var(m.name),
            "file": names.module_file(m.name), "template": "modules/USER.hpp.j2",
            "period_us": m.timing.period_us, "offset_us": 0, "priority": m.timing.priority,
            "robot": ROBOT, "io": io, "inputs": inputs, "outputs": outputs, "p": p,
            "consts": consts, "tunables": tunables, "events": events, "ev_member": "ev",
            "k": {"body": body, "clears": clears, "t_act": "t_act_us"}}


def _event_ident(task: ir.RobotTask, name: str) -> str:
    ev = task.event(name)
    return names.ident(ev.ident if ev is not None else name, "event identifier")


# ------------------------------------------------------------------ class-specific constants
def _tg(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    frames: Any = _param(m, "via").value
    via = [np.asarray(f, dtype=float) for f in frames]
    dur = _floats(m, "durations")
    if len(dur) != len(via) - 1:
        raise CodegenError(f"module '{m.name}': {len(via)} via frames need {len(via) - 1} "
                           f"durations, got {len(dur)}")
    if any(d <= 0 for d in dur):
        raise CodegenError(f"module '{m.name}': durations must be positive")
    segs = segments(via, dur, str(_param(m, "interpolation").value), str(_param(m, "path").value))
    out = [{"t0": dbl(s.t0), "T": dbl(s.T), "r": [dbl(x) for x in s.r],
            "pc": [[dbl(x) for x in row] for row in s.pc],
            "A0": [dbl(x) for row in s.A0 for x in row], "u": [dbl(x) for x in s.u],
            "theta": dbl(s.theta)} for s in segs]
    return {"nseg": len(segs), "segments": out, "T_total": dbl(sum(dur)), "traj_fn": "trajectory",
            "T_total_us": int(round(sum(dur) * 1e6))}


def _kin(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    frame = int(_scalar(m, "frame"))
    n = task.robot.dof
    if not 0 <= frame <= n:
        raise CodegenError(f"module '{m.name}': frame must be 0 (tool) or 1..{n}")
    return {"data": "data", "frame_index": n if frame == 0 else frame - 1, "o4_index": min(3, n - 1)}


def _dif(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    if task.robot.dof != 6:
        raise CodegenError(f"module '{m.name}': the SE(3) modules need a 6-joint robot")
    return {"data": "data", "jac": "jac"}


_YMODES = {"tick": "orc::YMode::Tick", "plant": "orc::YMode::Plant",
           "continuous": "orc::YMode::Continuous", "off": "orc::YMode::Off"}


def _tf(task: ir.RobotTask, m: ir.Module, step: int) -> dict[str, Any]:
    period = m.timing.period_us
    if period % step:
        raise CodegenError(f"module '{m.name}': period {period} us is not a multiple of the plant step")
    return {"sched": "schedule", "filter": "yfilter", "mode": _YMODES[str(_param(m, "y_filter").value)],
            "substeps": period // step, "dt": dbl(period * 1e-6)}


def _model(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    return {"model": str(_param(m, "model").value)}


def _none(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    return {}


def _co(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    G = [dbl(x) for x in _floats(m, "G")]
    D = [dbl(x) for x in _floats(m, "D")]
    k: dict[str, Any] = {"data": "data", "M": "M", "N": "N", "G": G, "D": D, "G_fn": "gain_G",
                         "D_fn": "gain_D", "model": ROBOT, "model_header": None, "factors": []}
    if str(_param(m, "model").value) == "perturbed":  # orc/codegen/perturb.py
        p = _scalar(m, "perturbation")
        pr = perturbed_robot(task.robot, p)
        k.update(model=f"orc::robots::{names.ident(pr.name, 'robot name')}",
                 model_header=pr.name.lower() + ".hpp",
                 factors=[dbl(c) for c in factors(task.robot.dof, p)], perturbation=dbl(p))
    return k


def _pr(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    h = _scalar(m, "step")
    step_us = int(round(h * 1e6))
    if step_us <= 0 or abs(step_us * 1e-6 - h) > 1e-12:
        raise CodegenError(f"plant '{m.name}': step must be a positive whole number of microseconds")
    return {"plant": "robot", "q0": [dbl(x) for x in _floats(m, "q0")],
            "qd0": [dbl(x) for x in _floats(m, "qd0")],
            "tau_max": [dbl(j.tau_max) for j in task.robot.joints], "step_us": step_us,
            "h": dbl(step_us * 1e-6), "rk4": names.boolean(_param(m, "integrator").value == "rk4")}


def _prec(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    t = _scalar(m, "start_at")
    return {"fired": "fired", "start_us": int(round(t * 1e6))}


def _sing(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    return {"inside": "inside", "measure": str(_param(m, "measure").value)}


def _but(task: ir.RobotTask, m: ir.Module, _step: int) -> dict[str, Any]:
    return {"inside": "inside", "q_min": [dbl(j.q_min) for j in task.robot.joints],
            "q_max": [dbl(j.q_max) for j in task.robot.joints]}


BUILDERS: dict[str, Callable[[ir.RobotTask, ir.Module, int], dict[str, Any]]] = {
    "TG_SE3": _tg, "KIN": _kin, "DIF": _dif, "TF_SE3": _tf, "JD_SE3": _model, "JL_SE3": _none,
    "TD_SE3": _model, "CO_SE3": _co, "AID_PR": _pr, "OBS_PREC": _prec, "OBS_SING": _sing,
    "OBS_BUT": _but,
}


def module_context(task: ir.RobotTask, m: ir.Module, plant_step_us: int) -> dict[str, Any]:
    ctx = _common(task, m)
    if m.cls != USER:
        ctx["k"] = BUILDERS[m.cls](task, m, plant_step_us)
    return ctx
