"""The module-class library: ports and parameters every class requires or accepts.

The checker reads this table generically (required ports present with the right types,
unknown ports and parameters rejected, dimensions checked), so adding a parameter to a class
means adding a row here, a template that uses it and a line in docs/language.md.

Dimensions are unit strings understood by orc.units ("1" dimensionless, "s", "m", "rad", ...).
A bare number in a spec is taken in the SI unit of the expected dimension.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class PortSpec:
    name: str
    direction: str  # "in" | "out"
    kind: str  # a PORT_SHAPES entry
    required: bool = True


@dataclass(frozen=True, slots=True)
class ParamSpec:
    name: str
    kind: str  # "scalar" | "bool" | "word" | "string" | "vector" | "matrix" | "frames" | "int"
    unit: str = "1"
    default: object = None  # None: required
    tunable: bool = False
    words: tuple[str, ...] = ()  # allowed values of a "word" parameter
    size: str = ""  # "dof": vector of the robot's joint count; "6": 6; "6x6"; "" any


@dataclass(frozen=True, slots=True)
class ClassSpec:
    name: str
    role: str  # "module" | "observer" | "plant"
    ports: tuple[PortSpec, ...]
    params: tuple[ParamSpec, ...]
    min_events: int = 0  # observers: how many events `emits` must name
    max_events: int = 0
    doc: str = ""

    def port(self, name: str) -> PortSpec | None:
        return next((p for p in self.ports if p.name == name), None)

    def param(self, name: str) -> ParamSpec | None:
        return next((p for p in self.params if p.name == name), None)


I6 = tuple(tuple(1.0 if i == j else 0.0 for j in range(6)) for i in range(6))

_P = PortSpec
_A = ParamSpec

CLASSES: dict[str, ClassSpec] = {
    c.name: c
    for c in (
        ClassSpec(
            "TG_SE3", "module",
            (_P("Rd", "out", "frame"), _P("dRd", "out", "twist"), _P("ddRd", "out", "twist", False),
             _P("done", "out", "event", False)),
            (_A("via", "frames"), _A("durations", "vector", "s"),
             _A("interpolation", "word", default="auto", words=("auto", "quintic", "spline44", "spline434")),
             _A("path", "word", default="scalar", words=("scalar", "coordinates"))),
            doc="reference trajectory in SE(3), eq. (32), through via frames"),
        ClassSpec(
            "KIN", "module",
            (_P("q", "in", "jointvec"), _P("x", "out", "frame"), _P("o4", "out", "vec3", False)),
            (_A("frame", "int", default=0),),
            doc="geometric model: pose of the frame of interest (0: the tool frame)"),
        ClassSpec(
            "DIF", "module",
            (_P("q", "in", "jointvec"), _P("J", "out", "mat6"), _P("detJ", "out", "scalar", False),
             _P("sigma_min", "out", "scalar", False)),
            (),
            doc="differential model: base-frame Jacobian of the tool frame"),
        ClassSpec(
            "TF_SE3", "module",
            (_P("x", "in", "frame"), _P("Rd", "in", "frame"), _P("J", "in", "mat6"),
             _P("q", "in", "jointvec"), _P("e", "out", "vec6"), _P("lambda", "out", "scalar", False),
             _P("dlambda", "out", "scalar", False), _P("y", "out", "jointvec", False),
             _P("dy", "out", "jointvec", False)),
            (_A("lambda_max", "scalar", default=0.0, tunable=True),
             _A("T_lambda", "scalar", "s", default=0.1, tunable=True),
             _A("v_max", "scalar", "rad", default=0.0015, tunable=True),
             _A("singular", "bool", default=False, tunable=True),
             _A("y_filter", "word", default="plant", words=("tick", "plant", "continuous", "off"))),
            doc="task function eq. (27) with lambda(t) eq. (33) and y(t) eq. (13)"),
        ClassSpec(
            "JD_SE3", "module",
            (_P("J", "in", "mat6"), _P("lambda", "in", "scalar"), _P("x", "in", "frame", False),
             _P("Rd", "in", "frame", False), _P("dedq", "out", "mat6")),
            (_A("model", "word", default="simplified", words=("simplified", "full")),),
            doc="task Jacobian: eq. (31), or eq. (25) with W(r) of eq. (28)"),
        ClassSpec(
            "JL_SE3", "module",
            (_P("dedq", "in", "mat6"), _P("L", "out", "mat6")),
            (),
            doc="inverse of the task Jacobian, as its Cholesky factor (never an explicit inverse)"),
        ClassSpec(
            "TD_SE3", "module",
            (_P("J", "in", "mat6"), _P("x", "in", "frame"), _P("Rd", "in", "frame"),
             _P("dRd", "in", "twist"), _P("q", "in", "jointvec", False),
             _P("lambda", "in", "scalar", False), _P("dlambda", "in", "scalar", False),
             _P("y", "in", "jointvec", False), _P("dy", "in", "jointvec", False),
             _P("dedt", "out", "vec6")),
            (_A("model", "word", default="simplified", words=("simplified", "full")),),
            doc="partial time derivative of the task function, eq. (30)"),
        ClassSpec(
            "CO_SE3", "module",
            (_P("e", "in", "vec6"), _P("dedq", "in", "mat6"), _P("L", "in", "mat6"),
             _P("dedt", "in", "vec6"), _P("q", "in", "jointvec"), _P("qd", "in", "jointvec"),
             _P("Gamma", "out", "jointvec")),
            (_A("k", "scalar", default=15.0, tunable=True), _A("mu", "scalar", default=17.0, tunable=True),
             _A("G", "matrix", default=I6, size="6x6"), _A("D", "matrix", default=I6, size="6x6"),
             _A("model", "word", default="exact", words=("exact", "perturbed")),
             _A("perturbation", "scalar", default=0.0)),
            doc="computed-torque control law, eq. (4)"),
        ClassSpec(
            "AID_PR", "plant",
            (_P("Gamma", "in", "jointvec"), _P("q", "out", "jointvec"), _P("qd", "out", "jointvec")),
            (_A("q0", "vector", "rad", size="dof"), _A("qd0", "vector", "rad/s", default="zeros", size="dof"),
             _A("integrator", "word", default="rk4", words=("rk4", "euler")),
             _A("step", "scalar", "s", default=0.001)),
            doc="the simulated robot: forward dynamics integrated between control instants"),
        ClassSpec(
            "OBS_PREC", "observer",
            (_P("e", "in", "vec6", False),),
            (_A("start_at", "scalar", "s", default=0.0), _A("eps", "scalar", default=0.01)),
            min_events=1, max_events=2,
            doc="pre-conditions: the user's start at `start_at`, then ||e(q0, 0)|| < eps"),
        ClassSpec(
            "OBS_SING", "observer",
            (_P("J", "in", "mat6"),),
            (_A("measure", "word", default="det", words=("det", "sigma_min")),
             _A("det_s", "scalar", default=0.0, tunable=True)),
            min_events=1, max_events=2,
            doc="singular region: |det J| < det_s (or sigma_min < det_s); enter, leave"),
        ClassSpec(
            "OBS_BUT", "observer",
            (_P("q", "in", "jointvec"),),
            (_A("margin", "scalar", "rad", default=0.001),),
            min_events=1, max_events=1,
            doc="joint limits: a joint within `margin` of its range"),
    )
}

# A user module (`module X : user "file.hpp"`) declares its own ports and parameters.
USER = "USER"
