"""The same robot as an independent Pinocchio model (test and benchmark reference only).

Each modified-DH joint becomes a fixed placement followed by a Pinocchio revolute-Z or
prismatic-Z joint: RotZ(q) commutes with TransZ(r) (and TransZ(q) with RotZ(theta)), so
T_{i-1,i}(q) = [RotX(alpha) TransX(d) RotZ(theta0) TransZ(r0)] * JointZ(q) and Pinocchio's joint
frame i is orc's link frame i. The base transform is folded into joint 1's placement; the tool is
an operational frame on the last joint; rotor inertias are Pinocchio's `armature`.
Pinocchio has no joint friction in rnea/aba, so callers add `numeric.friction` themselves.
`pin` (PyPI) is a test dependency: import this module only from tests and benchmarks.
"""
from __future__ import annotations

import numpy as np

from orc.ir import Joint, Robot
from orc.model.numeric import dh_matrix, frame_matrix


def joint_placement(robot: Robot, j: Joint) -> np.ndarray:
    """4x4 placement of joint j in its parent joint frame (joint 1: in the world)."""
    A = dh_matrix(j.alpha, j.d, j.theta, j.r)
    return frame_matrix(robot.base) @ A if j.index == 1 else A


def pinocchio_model(robot: Robot):  # -> pin.Model
    import pinocchio as pin

    model = pin.Model()
    model.name = robot.name
    parent = 0
    for j in robot.joints:
        T = joint_placement(robot, j)
        jm = pin.JointModelRZ() if j.revolute else pin.JointModelPZ()
        parent = model.addJoint(parent, jm, pin.SE3(T[:3, :3].copy(), T[:3, 3].copy()), j.name)
        inertia = pin.Inertia(j.mass, np.asarray(j.com, dtype=float),
                              np.asarray(j.inertia, dtype=float))
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    tool = frame_matrix(robot.tool)
    model.addFrame(pin.Frame("tool", parent, 0, pin.SE3(tool[:3, :3].copy(), tool[:3, 3].copy()),
                             pin.FrameType.OP_FRAME))
    model.armature = np.array([j.rotor_inertia for j in robot.joints])
    model.gravity.linear = np.asarray(robot.gravity, dtype=float)
    return model


def cpp_model_builder(robot: Robot, fn_name: str = "build_model") -> str:
    """C++ source of `pinocchio::Model fn_name()` building the same model (for the benchmark)."""
    lines = [f"static pinocchio::Model {fn_name}() {{", "  pinocchio::Model m;",
             "  pinocchio::JointIndex parent = 0;", "  Eigen::Matrix3d R; Eigen::Vector3d p, c;"]
    for j in robot.joints:
        T = joint_placement(robot, j)
        jm = "JointModelRZ" if j.revolute else "JointModelPZ"
        lines += [f"  R << {_csv(T[:3, :3].ravel())}; p << {_csv(T[:3, 3])};",
                  (f"  parent = m.addJoint(parent, pinocchio::{jm}(), pinocchio::SE3(R, p), "
                   f"\"{j.name}\");"),
                  f"  R << {_csv(np.asarray(j.inertia).ravel())}; c << {_csv(j.com)};",
                  (f"  m.appendBodyToJoint(parent, pinocchio::Inertia({j.mass!r}, c, R), "
                   "pinocchio::SE3::Identity());")]
    tool = frame_matrix(robot.tool)
    arm = _csv([j.rotor_inertia for j in robot.joints])
    lines += [f"  R << {_csv(tool[:3, :3].ravel())}; p << {_csv(tool[:3, 3])};",
              ("  m.addFrame(pinocchio::Frame(\"tool\", parent, 0, pinocchio::SE3(R, p), "
               "pinocchio::OP_FRAME));"),
              f"  m.armature.resize({robot.dof}); m.armature << {arm};",
              f"  m.gravity.linear(Eigen::Vector3d({_csv(robot.gravity)}));",
              "  return m;", "}"]
    return "\n".join(lines) + "\n"


def _csv(xs) -> str:
    return ", ".join(repr(float(x)) for x in xs)
