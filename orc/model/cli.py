"""`orc model ROBOTFILE --q ... [--qd ...] [--robot NAME] [--json]`: inspect a robot's models.

Evaluates the robot's IR in numpy (orc.model.numeric): nothing is compiled or run. The numpy
model and the generated C++ are both tested against Pinocchio (tests/test_model_pinocchio.py),
so what this prints is what the generated header computes, to rounding.
Exit codes: 0 ok, 1 user error (bad robot file, unknown robot, wrong number of values).
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys

import numpy as np

from ..diagnostics import Severity
from ..ir import Robot
from ..pipeline import check_file, print_diagnostics
from . import numeric


def cmd_model(args: argparse.Namespace) -> int:
    program, sources, diagnostics = check_file(args.file)
    print_diagnostics(diagnostics, sources)
    if any(d.severity is Severity.ERROR for d in diagnostics):
        return 1
    robot = _select(program.robots, args.robot, args.file)
    if robot is None:
        return 1
    try:
        q = _values(args.q, robot, "--q")
        qd = _values(args.qd, robot, "--qd") if args.qd else np.zeros(robot.dof)
    except ValueError as err:
        print(f"orc: error: {err}", file=sys.stderr)
        return 1
    _warn_ranges(robot, q)
    ev = numeric.evaluate(robot, q, qd)
    sys.stdout.write(_json(ev) if args.json else _text(robot, q, qd, ev))
    return 0


def _warn_ranges(robot: Robot, q: np.ndarray) -> None:
    """A warning (stderr) for each joint outside its range: the pose is evaluated anyway."""
    for i, (j, x) in enumerate(zip(robot.joints, q), start=1):
        if not j.q_min <= x <= j.q_max:
            print(f"orc: warning: q{i} = {x:.6g} is outside the range of joint {j.name} "
                  f"[{j.q_min:.6g}, {j.q_max:.6g}]", file=sys.stderr)


def _measures(J: np.ndarray) -> tuple[float, float]:
    """(sigma_min, manipulability sqrt(det(J J^T))) of the Jacobian."""
    sv = np.linalg.svd(J, compute_uv=False)
    return float(sv.min()), float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))


def _select(robots: tuple[Robot, ...], name: str | None, path: str) -> Robot | None:
    if name is not None:
        found = [r for r in robots if r.name == name]
        if not found:
            have = ", ".join(r.name for r in robots) or "none"
            print(f"orc: error: no robot '{name}' in '{path}' (declared: {have})", file=sys.stderr)
            return None
        return found[0]
    if len(robots) != 1:
        have = ", ".join(r.name for r in robots) or "none"
        print(f"orc: error: '{path}' declares {len(robots)} robots ({have}); choose one with "
              "--robot", file=sys.stderr)
        return None
    return robots[0]


_NUMBER = re.compile(r"([+-]?)(\d+\.?\d*(?:e[+-]?\d+)?|\.\d+(?:e[+-]?\d+)?)?(\*?pi)?(?:/(\d+\.?\d*))?(deg|rad)?")


def _value(x: str) -> float:
    """One joint value: a number, `pi`, `-pi/2`, `0.5pi`, `90deg`, `1.2rad` (SI: rad or m)."""
    m = _NUMBER.fullmatch(x)
    if m is None or not (m.group(2) or m.group(3)):
        raise ValueError(x)
    sign, num, pi, div, unit = m.groups()
    v = (float(num) if num else 1.0) * (math.pi if pi else 1.0) / (float(div) if div else 1.0)
    if unit == "deg":
        v = math.radians(v)
    return -v if sign == "-" else v


def _values(text: str, robot: Robot, flag: str) -> np.ndarray:
    try:
        vals = [_value(x) for x in text.replace(" ", "").split(",") if x != ""]
    except ValueError:
        raise ValueError(f"{flag}: expected comma-separated numbers (or pi, -pi/2, 90deg), "
                         f"got '{text}'") from None
    if len(vals) != robot.dof:
        raise ValueError(f"{flag}: robot {robot.name} has {robot.dof} joints, got {len(vals)} "
                         "values")
    return np.array(vals)


def _json(ev: numeric.Evaluation) -> str:
    doc = {
        "frames": [T.tolist() for T in ev.frames],
        "J": ev.J.tolist(),
        "detJ": ev.detJ,
        "sigma_min": _measures(ev.J)[0],
        "manipulability": _measures(ev.J)[1],
        "M": ev.M.tolist(),
        "N": ev.N.tolist(),
    }
    return json.dumps(doc) + "\n"


def _fmt_rows(A: np.ndarray, indent: str = "  ") -> list[str]:
    return [indent + " ".join(f"{x:12.6f}" for x in row) for row in np.atleast_2d(A)]


def _text(robot: Robot, q: np.ndarray, qd: np.ndarray, ev: numeric.Evaluation) -> str:
    out = [f"robot {robot.name} ({robot.dof} joints), evaluated in numpy from the IR",
           "q  = " + " ".join(f"{x:.6g}" for x in q), "qd = " + " ".join(f"{x:.6g}" for x in qd)]
    names = [f"frame {i} ({j.name})" for i, j in enumerate(robot.joints, start=1)] + ["tool"]
    for name, T in zip(names, ev.frames):
        out.append(f"T_0 {name}  [R | p], m:")
        out += _fmt_rows(T[:3, :])
    out.append("J (tool origin, world frame; rows vx vy vz wx wy wz):")
    out += _fmt_rows(ev.J)
    sigma_min, manip = _measures(ev.J)
    out.append("det J = " + ("n/a (J not square)" if ev.detJ is None else f"{ev.detJ:.9g}")
               + f"   sigma_min = {sigma_min:.9g}   manipulability sqrt(det(J J^T)) = {manip:.9g}")
    out.append("M(q):")
    out += _fmt_rows(ev.M)
    out.append("N(q, qd) = Coriolis + centrifugal + gravity + friction:")
    out += _fmt_rows(ev.N)
    return "\n".join(out) + "\n"
