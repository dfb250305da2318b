"""Independent numpy + Pinocchio reference implementation of the closed loop of RR-2654
(Kapellos & Espiau 1995): AID-V5 model from the DH table, TG_SE3 trajectory schemes,
TF/JD/JL/TD/CO kernels, lambda schedule, y filter and an RK4 plant on an integer clock.

Used by the tests (``tests/test_reference_*.py``) and by ``scripts/study_readings.py``;
it never imports ``orc``. Public entry points::

    from tests.reference import Robot, Trajectory, experiments, simulate, Options
    res = simulate(experiments()["shoulder_2"], Options())
    res.summary["t_detect"]
"""

from .closed_loop import Options, Result, simulate, untreated
from .experiments import Experiment, elbow_int2, experiments, frames
from .robot import DEFAULT_DYNAMICS, DH_LITERAL, DH_READING, Q_MAX, Q_MIN, Robot, fk_dh
from .trajectory import ScalarSpline, Trajectory, quintic, via_spline

__all__ = [
    "DEFAULT_DYNAMICS",
    "DH_LITERAL",
    "DH_READING",
    "Q_MAX",
    "Q_MIN",
    "Experiment",
    "Options",
    "Result",
    "Robot",
    "ScalarSpline",
    "Trajectory",
    "elbow_int2",
    "experiments",
    "fk_dh",
    "frames",
    "quintic",
    "simulate",
    "untreated",
    "via_spline",
]
