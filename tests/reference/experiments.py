"""The seven experiments of section 5 of RR-2654, as printed, plus orc's fixes.

Frames are the printed 3x4 matrices. :func:`frames` orthonormalises them (nearest
rotation; the paper truncates its numbers to two digits) and, by default, replaces the
first frame by FK(q0) so that the run starts at rest exactly on the trajectory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import so3
from .robot import fk_dh


def _F(rows) -> np.ndarray:
    return np.array(rows, float)


SH_INIT = _F([[0, 0, 1, -0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]])
WR_INIT = _F([[0, 0, -1, -0.39], [0, 1, 0, 0], [1, 0, 0, 0.40]])
WR_INT = _F([[1, 0, 0, -0.26], [0, 1, 0, 0], [0, 0, 1, 0.53]])
Q0_SH = (0.0, -1.57, 1.57, 0.0, -1.57, 0.0)
Q0_WR = (0.0, -1.57, 1.57, 0.0, 1.57, 0.0)

# Elbow Rd_int^2 as printed: its first two columns are not orthogonal (entry (2,1)).
ELBOW_INT2_PRINTED = _F([[-0.99, -0.09, 0, -0.65], [0.09, 0.99, 0, -0.065],
                         [0, 0, -1, -0.13]])
ELBOW_INT1 = _F([[-1, 0, 0, -0.66], [0, 1, 0, 0], [0, 0, -1, -0.13]])


def elbow_int2(fix: str = "boundary") -> np.ndarray:
    """Fixed elbow ``Rd_int^2``.

    * ``"sign"``: entry (2,1) read as -0.09 (the only sign making the columns orthogonal),
      orthonormalised, position as printed (|O4| = 0.653 m, i.e. 7 mm inside the boundary,
      q3 = 0.29 rad there).
    * ``"boundary"`` (default): the paper truncates (not rounds) its numbers to two digits
      (FK(q0) of the elbow, truncated, gives its printed Rd_init); read so, Rd_int^2 is
      Rd_int^1 turned about z0 by phi with 0.66 sin(phi) = 0.065: rotation
      ``RotZ(phi) diag(-1, 1, -1)`` and O4 on the boundary |O4| = d3 + r4 = 0.66 --
      segment 2 is then a pure q1 motion with q3 = 0, as fig. 17c shows.
    """
    if fix == "sign":
        F = ELBOW_INT2_PRINTED.copy()
        F[1, 0] = -0.09
        return F
    if fix == "boundary":
        phi = math.asin(0.065 / 0.66)
        Rz = so3.rot(np.array([0.0, 0.0, 1.0]), phi)
        F = np.zeros((3, 4))
        F[:, :3] = Rz @ ELBOW_INT1[:, :3]
        F[:, 3] = Rz @ ELBOW_INT1[:, 3]
        return F
    raise ValueError(fix)


@dataclass
class Experiment:
    """One experiment of section 5 (printed data; None where the paper gives none)."""
    name: str
    frames: list
    durations: tuple
    q0: tuple
    det_s: float
    lambda_max: float
    T_lambda: float
    t_detect_paper: float | None
    note: str = ""
    paper_excessive: bool = False  # the paper calls the untreated run excessive
    extra: dict = field(default_factory=dict)


def experiments(wrist2_split: str = "proportional", elbow_fix: str = "boundary",
                elbow_params: tuple = (0.015, 0.001, 0.6)) -> dict[str, Experiment]:
    """The seven experiments. ``wrist2_split``: 'equal' (1.5 + 1.5 s) or 'proportional'
    (3 s split in proportion to the rotation angles 90 and 120 deg: 1.286 + 1.714 s).
    ``elbow_params``: (det_s, lambda_max, T_lambda) for the elbow (the paper gives none)."""
    SH_FIN1 = _F([[0, 0, 1, 0.39], [0, 1, 0, 0], [-1, 0, 0, 0.40]])
    SH_INT2 = _F([[0, 0, 1, 0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]])
    SH_FIN2 = _F([[0, -1, 0, 0.13], [0, 0, 1, 0.399], [-1, 0, 0, 0.449]])
    SH_INT31 = _F([[-0.02, 0, 0.99, 0.13], [0, 1, 0, 0], [-0.99, 0, -0.02, 0.37]])
    SH_INT32 = _F([[0.12, 0, 0.99, 0.13], [0, 1, 0, 0], [-0.99, 0, 0.12, 0.55]])
    SH_FIN3 = _F([[0, -1, 0, 0.0], [0, 0, 1, 0.39], [-1, 0, 0, 0.45]])
    WR_FIN1 = _F([[0, 0, 1, -0.13], [0, 1, 0, 0], [-1, 0, 0, 0.40]])
    WR_FIN2 = _F([[0, -1, 0, -0.26], [0, 0, 1, 0.13], [-1, 0, 0, 0.40]])
    WR_INT32 = _F([[0.973, 0, -0.227, -0.373], [0, 1, 0, 0], [0.227, 0, 0.973, 0.457]])
    WR_FIN3 = _F([[0.227, -0.973, 0, -0.344], [0, 0, 1, 0.13], [-0.973, -0.227, 0, 0.33]])
    EL_INIT = _F([[-0.95, 0.29, -0.06, -0.62], [0.29, 0.95, 0.02, 0.19],
                  [0.07, 0, -0.99, -0.007]])
    EL_FIN = _F([[-0.92, -0.39, 0, -0.60], [-0.39, 0.92, 0, -0.257], [0, 0, -1, -0.13]])
    if wrist2_split == "equal":
        w2 = (1.5, 1.5)
    elif wrist2_split == "proportional":
        a1 = so3.angle(so3.nearest_rotation(WR_INIT[:, :3]).T @ WR_INT[:, :3])
        a2 = so3.angle(WR_INT[:, :3].T @ so3.nearest_rotation(WR_FIN2[:, :3]))
        w2 = (3.0 * a1 / (a1 + a2), 3.0 * a2 / (a1 + a2))
    else:
        raise ValueError(wrist2_split)
    ds, lm, tl = elbow_params
    ex = [
        Experiment("shoulder_1", [SH_INIT, SH_FIN1], (3.0,), Q0_SH, 0.001, 0.001, 0.1, 1.4,
                   "transversal, single quintic"),
        Experiment("shoulder_2", [SH_INIT, SH_INT2, SH_FIN2], (1.5, 1.5), Q0_SH,
                   0.025, 0.001, 0.6, 0.6, "transversal, leaves into a new plane", True),
        Experiment("shoulder_3", [SH_INIT, SH_INT31, SH_INT32, SH_FIN3], (1.5, 1.5, 1.5),
                   Q0_SH, 0.025, 0.05, 0.6, 0.6, "staying on z1 for 1.5 s", True),
        Experiment("wrist_1", [WR_INIT, WR_INT, WR_FIN1], (1.5, 1.5), Q0_WR,
                   0.001, 0.001, 0.1, None, "transversal, same rotation axis"),
        Experiment("wrist_2", [WR_INIT, WR_INT, WR_FIN2], w2, Q0_WR, 0.018, 0.009, 0.7,
                   0.9, f"non-attainable angular velocity; split {wrist2_split}", True),
        Experiment("wrist_3", [WR_INIT, WR_INT, WR_INT32, WR_FIN3], (1.5, 0.75, 1.5), Q0_WR,
                   0.019, 0.05, 0.7, 1.05, "staying on q5 = 0 for 0.75 s", True),
        Experiment("elbow", [EL_INIT, ELBOW_INT1, elbow_int2(elbow_fix), EL_FIN],
                   (1.5, 0.75, 1.5), (-0.3, -1.2, -0.3, 0.0, 1.5708, 0.0), ds, lm, tl, None,
                   f"Rd_int^2 fix '{elbow_fix}'; det_s, lambda_max, T_lambda chosen by orc"),
    ]
    return {e.name: e for e in ex}


def frames(exp: Experiment, init_frame: str = "fk") -> list[np.ndarray]:
    """4x4 frames of ``exp``: rotations orthonormalised; the first frame is FK(q0)
    (``init_frame='fk'``, orc's default) or the printed one (``'printed'``)."""
    out = []
    for F in exp.frames:
        T = np.eye(4)
        T[:3, :3] = so3.nearest_rotation(F[:3, :3])
        T[:3, 3] = F[:3, 3]
        out.append(T)
    if init_frame == "fk":
        out[0] = fk_dh(np.array(exp.q0))
    return out
