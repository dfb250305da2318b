"""CO_JOINT_PD: joint PD plus gravity compensation, tau = Kp (qr - q) + Kd (dqr - qd) + g(q).

g(q) = N(q, 0) of the robot model (Coriolis and viscous friction vanish at qd = 0 and the
Coulomb term is sign(0) = 0): the torque that holds the robot still at q. Gains per joint, in
N*m/rad and N*m*s/rad (N/m and N*s/m on a prismatic joint).
"""
from __future__ import annotations

from ..base import ClassUnit, MemberSpec, ParamSpec, PortSpec, per_joint

UNIT = ClassUnit(
    "CO_JOINT_PD", "module",
    (PortSpec("q", "in", "jointvec", doc="the measured joint positions, rad (m on a prismatic joint)"),
     PortSpec("qd", "in", "jointvec", doc="the measured joint velocities, rad/s (m/s on a prismatic joint)"),
     PortSpec("qr", "in", "jointvec", doc="the reference joint positions, rad (m on a prismatic joint)"),
     PortSpec("dqr", "in", "jointvec", doc="the reference joint velocities, rad/s (m/s on a prismatic joint)"),
     PortSpec("Gamma", "out", "jointvec", doc="the joint torques, N*m (N on a prismatic joint)")),
    (ParamSpec("Kp", "vector", "N*m/rad", default=per_joint(100.0, 1000.0), size="dof", bound="nonnegative", runtime="member",
               doc="the proportional gain on qr - q of each joint, N*m/rad (N/m on a prismatic joint)"),
     ParamSpec("Kd", "vector", "N*m*s/rad", default=per_joint(20.0, 200.0), size="dof", bound="nonnegative", runtime="member",
               doc="the derivative gain on dqr - qd of each joint, N*m*s/rad (N*s/m on a prismatic "
                   "joint)")),
    "joint PD plus gravity compensation: Kp (qr - q) + Kd (dqr - qd) + g(q)",
    "CO_JOINT_PD.hpp.j2",
    members=(MemberSpec("Kp", doc="the run-time proportional gains per joint, N*m/rad (N/m on a prismatic joint)"),
             MemberSpec("Kd", doc="the run-time derivative gains per joint, N*m*s/rad (N*s/m on a prismatic joint)"),
             MemberSpec("data", doc="the robot model's workspace"),
             MemberSpec("g", doc="the gravity torque g(q) = N(q, 0), N*m (N on a prismatic joint)")))
