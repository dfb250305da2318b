"""INTERIM: RobotTask values built by hand for the seven experiments of section 5, used until
`orc.pipeline.load_program` and specs/*.rt exist. Same structure as specs/common/se3_tracking.rt
(module instances TG KIN DIF TF JD JL TD CO PR PREC SING LIM). Delete when the front end lands.
"""
from __future__ import annotations

from orc import ir
from orc.library import CLASSES
from orc.model.loading import load_robot
from orc.source import Span

S = Span("specs/handbuilt.rt", 1, 1, 1, 2)
SHAPES = {"scalar": (), "bool": (), "event": (), "vec3": (3,), "vec6": (6,), "twist": (6,),
          "mat6": (6, 6), "frame": (3, 4), "jointvec": (6,)}


def F(rows: list[list[float]]) -> ir.Frame:
    return tuple(tuple(float(x) for x in r) for r in rows)  # type: ignore[return-value]


INIT_S = F([[0, 0, 1, -0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]])
INIT_W = F([[0, 0, -1, -0.39], [0, 1, 0, 0], [1, 0, 0, 0.40]])
W_INT = F([[1, 0, 0, -0.26], [0, 1, 0, 0], [0, 0, 1, 0.53]])
Q_S = (0.0, -1.57, 1.57, 0.0, -1.57, 0.0)
Q_W = (0.0, -1.57, 1.57, 0.0, 1.57, 0.0)

EXPERIMENTS: dict[str, dict] = {
    "shoulder_1": dict(via=(INIT_S, F([[0, 0, 1, 0.39], [0, 1, 0, 0], [-1, 0, 0, 0.40]])),
                       durations=(3.0,), q0=Q_S, det_s=0.001, lambda_max=0.001, T_lambda=0.1),
    "shoulder_2": dict(via=(INIT_S, F([[0, 0, 1, 0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]]),
                            F([[0, -1, 0, 0.13], [0, 0, 1, 0.399], [-1, 0, 0, 0.449]])),
                       durations=(1.5, 1.5), q0=Q_S, det_s=0.025, lambda_max=0.001, T_lambda=0.6),
    "shoulder_3": dict(via=(INIT_S, F([[-0.02, 0, 0.99, 0.13], [0, 1, 0, 0], [-0.99, 0, -0.02, 0.37]]),
                            F([[0.12, 0, 0.99, 0.13], [0, 1, 0, 0], [-0.99, 0, 0.12, 0.55]]),
                            F([[0, -1, 0, 0.0], [0, 0, 1, 0.39], [-1, 0, 0, 0.45]])),
                       durations=(1.5, 1.5, 1.5), q0=Q_S, det_s=0.025, lambda_max=0.05, T_lambda=0.6),
    "wrist_1": dict(via=(INIT_W, W_INT, F([[0, 0, 1, -0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]])),
                    durations=(1.5, 1.5), q0=Q_W, det_s=0.001, lambda_max=0.001, T_lambda=0.1),
    "wrist_2": dict(via=(INIT_W, W_INT, F([[0, -1, 0, -0.26], [0, 0, 1, 0.13], [-1, 0, 0, 0.40]])),
                    durations=(1.29, 1.71), q0=Q_W, det_s=0.018, lambda_max=0.009, T_lambda=0.7),
    "wrist_3": dict(via=(INIT_W, W_INT,
                         F([[0.973, 0, -0.227, -0.373], [0, 1, 0, 0], [0.227, 0, 0.973, 0.457]]),
                         F([[0.227, -0.973, 0, -0.344], [0, 0, 1, 0.13], [-0.973, -0.227, 0, 0.33]])),
                    durations=(1.5, 0.75, 1.5), q0=Q_W, det_s=0.019, lambda_max=0.05, T_lambda=0.7),
    "elbow": dict(via=(F([[-0.95, 0.29, -0.06, -0.62], [0.29, 0.95, 0.02, 0.19], [0.07, 0, -0.99, -0.007]]),
                       F([[-1, 0, 0, -0.66], [0, 1, 0, 0], [0, 0, -1, -0.13]]),
                       F([[-0.99, -0.09, 0, -0.65], [0.09, 0.99, 0, -0.065], [0, 0, -1, -0.13]]),
                       F([[-0.92, -0.39, 0, -0.60], [-0.39, 0.92, 0, -0.257], [0, 0, -1, -0.13]])),
                  durations=(1.5, 0.75, 1.5), q0=(-0.3, -1.2, -0.3, 0.0, 1.5708, 0.0),
                  det_s=0.015, lambda_max=0.01, T_lambda=0.6),
}

CONNECTIONS = [
    ("PR", "q", "KIN", "q"), ("PR", "q", "DIF", "q"), ("KIN", "x", "TF", "x"), ("TG", "Rd", "TF", "Rd"),
    ("DIF", "J", "TF", "J"), ("PR", "q", "TF", "q"), ("DIF", "J", "JD", "J"), ("TF", "lambda", "JD", "lambda"),
    ("KIN", "x", "JD", "x"), ("TG", "Rd", "JD", "Rd"), ("JD", "dedq", "JL", "dedq"),
    ("DIF", "J", "TD", "J"), ("KIN", "x", "TD", "x"), ("TG", "Rd", "TD", "Rd"), ("TG", "dRd", "TD", "dRd"),
    ("PR", "q", "TD", "q"), ("TF", "lambda", "TD", "lambda"), ("TF", "dlambda", "TD", "dlambda"),
    ("TF", "y", "TD", "y"), ("TF", "dy", "TD", "dy"),
    ("TF", "e", "CO", "e"), ("JD", "dedq", "CO", "dedq"), ("JL", "L", "CO", "L"), ("TD", "dedt", "CO", "dedt"),
    ("PR", "q", "CO", "q"), ("PR", "qd", "CO", "qd"), ("CO", "Gamma", "PR", "Gamma"),
    ("TF", "e", "PREC", "e"), ("DIF", "J", "SING", "J"), ("PR", "q", "LIM", "q"),
]

MODULES = [("TG", "TG_SE3", 15000), ("KIN", "KIN", 10000), ("DIF", "DIF", 10000), ("TF", "TF_SE3", 10000),
           ("JD", "JD_SE3", 10000), ("JL", "JL_SE3", 10000), ("TD", "TD_SE3", 10000), ("CO", "CO_SE3", 10000),
           ("PR", "AID_PR", 1000), ("PREC", "OBS_PREC", 10000), ("SING", "OBS_SING", 10000),
           ("LIM", "OBS_BUT", 10000)]
EMITS = {"PREC": ("start",), "SING": ("sing_in", "sing_out"), "LIM": ("joint_lim",)}


def _module(name: str, cls: str, period: int, values: dict, robot: ir.Robot) -> ir.Module:
    spec = CLASSES[cls]
    connected = {(d, p) for _, _, d, p in CONNECTIONS} | {(s, p) for s, p, _, _ in CONNECTIONS}
    ports = tuple(ir.Port(p.name, p.direction, ir.PortType(p.kind, SHAPES[p.kind]), S)
                  for p in spec.ports if p.required or (name, p.name) in connected or p.kind == "event")
    params = []
    for a in spec.params:
        v = values.get(a.name, a.default)
        if v == "zeros":
            v = tuple(0.0 for _ in range(robot.dof))
        assert v is not None, (name, a.name)
        if a.kind == "int":
            v = float(v)
        params.append(ir.Param(a.name, a.kind, v, a.unit, a.tunable, S))
    return ir.Module(name, cls, spec.role, ports, tuple(params), EMITS.get(name, ()), None,
                     ir.Timing(period, 0, "cpu0", 0, S), S)


def task(exp: str, **overrides: object) -> ir.RobotTask:
    """The experiment's RobotTask; overrides as {"SING.det_s": 0.0}."""
    robot = load_robot("specs/robots/aid_v5.robot")
    e = EXPERIMENTS[exp]
    values: dict[str, dict] = {
        "TG": {"via": e["via"], "durations": e["durations"]},
        "TF": {"lambda_max": e["lambda_max"], "T_lambda": e["T_lambda"]},
        "SING": {"det_s": e["det_s"]}, "PR": {"q0": e["q0"]},
    }
    for k, v in overrides.items():
        m, p = k.split(".")
        values.setdefault(m, {})[p] = v
    mods = tuple(_module(n, c, per, values.get(n, {}), robot) for n, c, per in MODULES)
    conns = tuple(ir.Connection(a, b, c, d, "async/sync" if c == "PR" else "async/async", S)
                  for a, b, c, d in CONNECTIONS)
    events = tuple(sorted((ir.Event("TG.done", "TG_done", ("TG",), S), ir.Event("joint_lim", "joint_lim", ("LIM",), S),
                           ir.Event("sing_in", "sing_in", ("SING",), S), ir.Event("sing_out", "sing_out", ("SING",), S),
                           ir.Event("start", "start", ("PREC",), S)), key=lambda x: x.name))
    exc = (ir.ExceptionHandler("sing_in", "T1", (ir.ParamAction("TF", "singular", True, S),), None, S),
           ir.ExceptionHandler("sing_out", "T1", (ir.ParamAction("TF", "singular", False, S),), None, S),
           ir.ExceptionHandler("joint_lim", "T3", (), None, S))
    return ir.RobotTask(exp, robot, mods, conns, events, ("start",), exc, ("TG.done",), ("cpu0",), 1000,
                        None, "parallel", S, f"specs/{exp}.rt")
