"""INTERIM stand-in for `orc.model.codegen`: a generic (loop-based) C++ model header with the
interface the robot-models helper promised (`orc::robots::<NAME>`: nq, Vec, Mat, Jac, Data,
forward_kinematics, jacobian, jacobian_frame, det6, mass_matrix, nonlinear_effects,
forward_dynamics; N includes viscous + Coulomb friction as in orc.model.numeric).
Used only while `orc.model.codegen` does not exist; delete it when the real one lands.
"""
from __future__ import annotations

import numpy as np

from ..ir import Robot
from ..model.numeric import frame_matrix


def _arr(xs: list[float]) -> str:
    return "{" + ", ".join(repr(float(x)) for x in xs) + "}"


def header(robot: Robot, banner: str) -> str:
    n = robot.dof
    js = robot.joints
    base, tool = frame_matrix(robot.base), frame_matrix(robot.tool)
    consts = {
        "alpha": [j.alpha for j in js], "dd": [j.d for j in js], "th0": [j.theta for j in js],
        "r0": [j.r for j in js], "mass": [j.mass for j in js],
        "visc": [j.viscous for j in js], "coul": [j.coulomb for j in js],
        "rotor": [j.rotor_inertia for j in js], "q_min": [j.q_min for j in js],
        "q_max": [j.q_max for j in js], "tau_max": [j.tau_max for j in js],
        "com": [c for j in js for c in j.com],
        "inertia": [x for j in js for row in j.inertia for x in row],
        "base": list(base[:3, :].ravel()), "tool": list(tool[:3, :].ravel()),
        "gravity": list(robot.gravity),
    }
    decl = "\n".join(f"  static constexpr std::array<double, {len(v)}> {k} = {_arr(v)};"
                     for k, v in consts.items())
    sigma = _arr([float(j.sigma) for j in js])
    return _TEMPLATE.replace("@BANNER@", banner).replace("@NAME@", robot.name).replace(
        "@NQ@", str(n)).replace("@CONSTS@", decl).replace("@SIGMA@", sigma)


_TEMPLATE = r"""@BANNER@
// INTERIM stand-in robot model (orc/codegen/standin_model.py), generic loops.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cmath>

namespace orc::robots {

struct @NAME@ {
  static constexpr int nq = @NQ@;
  using Vec = Eigen::Matrix<double, nq, 1>;
  using Mat = Eigen::Matrix<double, nq, nq>;
  using Jac = Eigen::Matrix<double, 6, nq>;
@CONSTS@
  static constexpr std::array<double, nq> sigma = @SIGMA@;

  struct Data {
    std::array<Eigen::Matrix3d, nq + 1> R;  // frame i (index i-1) and the tool (index nq), world
    std::array<Eigen::Vector3d, nq + 1> p;  // m
    std::array<Eigen::Matrix3d, nq> Rl;     // R_{i-1,i}
    std::array<Eigen::Vector3d, nq> pl;     // p_{i-1,i} in frame i-1 (m)
  };

  static void local(const Vec& q, Data& d) noexcept {
    for (int i = 0; i < nq; ++i) {
      const double th = th0[i] + (sigma[i] == 0.0 ? q(i) : 0.0);
      const double r = r0[i] + (sigma[i] == 0.0 ? 0.0 : q(i));
      const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
      const double ct = std::cos(th), st = std::sin(th);
      d.Rl[i] << ct, -st, 0.0, ca * st, ca * ct, -sa, sa * st, sa * ct, ca;
      d.pl[i] << dd[i], -r * sa, r * ca;
    }
  }

  static void forward_kinematics(const Vec& q, Data& d) noexcept {
    local(q, d);
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    R << base[0], base[1], base[2], base[4], base[5], base[6], base[8], base[9], base[10];
    p << base[3], base[7], base[11];
    for (int i = 0; i < nq; ++i) {
      p = p + R * d.pl[i];
      R = R * d.Rl[i];
      d.R[i] = R;
      d.p[i] = p;
    }
    Eigen::Matrix3d Rt;
    Eigen::Vector3d pt;
    Rt << tool[0], tool[1], tool[2], tool[4], tool[5], tool[6], tool[8], tool[9], tool[10];
    pt << tool[3], tool[7], tool[11];
    d.p[nq] = p + R * pt;
    d.R[nq] = R * Rt;
  }

  static void jacobian_frame(const Data& d, int frame, Jac& J) noexcept {
    J.setZero();
    const Eigen::Vector3d& pe = d.p[frame == 0 ? nq : frame - 1];
    const int last = frame == 0 ? nq : frame;
    for (int i = 0; i < last; ++i) {
      const Eigen::Vector3d z = d.R[i].col(2);
      if (sigma[i] == 0.0) {
        J.col(i).head<3>() = z.cross(pe - d.p[i]);
        J.col(i).tail<3>() = z;
      } else {
        J.col(i).head<3>() = z;
      }
    }
  }
  static void jacobian(const Data& d, Jac& J) noexcept { jacobian_frame(d, 0, J); }

  template <class M6>
  static double det6(const M6& A) noexcept { return A.determinant(); }

  // Newton-Euler with the local frames of d (already filled); grav: include gravity.
  static void rnea(const Vec& qd, const Vec& qdd, const Data& d, bool grav, Vec& tau) noexcept {
    std::array<Eigen::Vector3d, nq> w, wd, vd, F, Nn;
    Eigen::Matrix3d R0;
    R0 << base[0], base[1], base[2], base[4], base[5], base[6], base[8], base[9], base[10];
    Eigen::Vector3d wp = Eigen::Vector3d::Zero(), wdp = Eigen::Vector3d::Zero();
    Eigen::Vector3d vdp = Eigen::Vector3d::Zero();
    if (grav) vdp = -(R0.transpose() * Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
    const Eigen::Vector3d z(0.0, 0.0, 1.0);
    for (int i = 0; i < nq; ++i) {
      const Eigen::Matrix3d Rt = d.Rl[i].transpose();
      const bool rev = sigma[i] == 0.0;
      w[i] = Rt * wp + (rev ? qd(i) : 0.0) * z;
      wd[i] = Rt * wdp;
      if (rev) wd[i] += (Rt * wp).cross(qd(i) * z) + qdd(i) * z;
      vd[i] = Rt * (vdp + wdp.cross(d.pl[i]) + wp.cross(wp.cross(d.pl[i])));
      if (!rev) vd[i] += 2.0 * w[i].cross(qd(i) * z) + qdd(i) * z;
      const Eigen::Vector3d c(com[3 * i], com[3 * i + 1], com[3 * i + 2]);
      Eigen::Matrix3d I;
      I << inertia[9 * i], inertia[9 * i + 1], inertia[9 * i + 2], inertia[9 * i + 3],
          inertia[9 * i + 4], inertia[9 * i + 5], inertia[9 * i + 6], inertia[9 * i + 7],
          inertia[9 * i + 8];
      const Eigen::Vector3d vc = vd[i] + wd[i].cross(c) + w[i].cross(w[i].cross(c));
      F[i] = mass[i] * vc;
      Nn[i] = I * wd[i] + w[i].cross(I * w[i]) + c.cross(F[i]);
      wp = w[i];
      wdp = wd[i];
      vdp = vd[i];
    }
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    for (int i = nq - 1; i >= 0; --i) {
      Eigen::Vector3d fc = F[i], nc = Nn[i];
      if (i + 1 < nq) {
        fc += d.Rl[i + 1] * f;
        nc += d.Rl[i + 1] * n + d.pl[i + 1].cross(d.Rl[i + 1] * f);
      }
      f = fc;
      n = nc;
      tau(i) = (sigma[i] == 0.0 ? n.z() : f.z()) + rotor[i] * qdd(i);
    }
  }

  static void mass_matrix(const Vec& q, Data& d, Mat& M) noexcept {
    local(q, d);
    Vec col;
    for (int j = 0; j < nq; ++j) {
      rnea(Vec::Zero(), Vec::Unit(j), d, false, col);
      M.col(j) = col;
    }
  }

  static void nonlinear_effects(const Vec& q, const Vec& qd, Data& d, Vec& n) noexcept {
    local(q, d);
    rnea(qd, Vec::Zero(), d, true, n);
    for (int i = 0; i < nq; ++i)
      n(i) += visc[i] * qd(i) + coul[i] * (qd(i) > 0.0 ? 1.0 : (qd(i) < 0.0 ? -1.0 : 0.0));
  }

  static void forward_dynamics(const Vec& q, const Vec& qd, const Vec& tau, Data& d,
                               Vec& qdd) noexcept {
    Mat M;
    Vec n;
    mass_matrix(q, d, M);
    nonlinear_effects(q, qd, d, n);
    qdd = M.llt().solve(tau - n);
  }
};

}  // namespace orc::robots
"""
