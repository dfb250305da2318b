// orc runtime: the numeric kernels of the SE(3) classes, section 2.3: the task function, its
// Jacobian and time derivative, the control law.
// Task space is SE(3) (6 rows); the joint space has N = 6 joints (J square).
#pragma once
#include "chol.hpp"
#include "se3.hpp"

namespace orc {

/// Frame error: position x - x_d (m) and orientation sin(theta) u of R Rd^T (1).
inline Vec6 frame_error(const Frame& x, const Frame& xd) noexcept {
  Vec6 err;
  err.head<3>() = x.p - xd.p;
  err.tail<3>() = orientation_error(x.R, xd.R);
  return err;
}

/// Task function of eq. (27): e = J^T err + lambda (q - y).
template <int N>
inline void task_function(const Eigen::Matrix<double, 6, N>& J, const Vec6& err, double lambda,
                          const Eigen::Matrix<double, N, 1>& q,
                          const Eigen::Matrix<double, N, 1>& y,
                          Eigen::Matrix<double, N, 1>& e) noexcept {
  e.noalias() = J.transpose() * err;
  e += lambda * (q - y);
}

/// Task Jacobian model of eq. (31): J^T J + lambda I.
template <int N>
inline void task_jacobian_simplified(const Eigen::Matrix<double, 6, N>& J, double lambda,
                                     Eigen::Matrix<double, N, N>& H) noexcept {
  H.noalias() = J.transpose() * J;
  H.diagonal().array() += lambda;
}

/// Fuller model, eq. (25) with eq. (28): J^T diag(I, W_s) J + lambda I, W_s the symmetric part
/// of W(r_e) (second-order kinematic terms of eq. (25) neglected; symmetric so that the
/// Cholesky factorisation applies).
template <int N>
inline void task_jacobian_full(const Eigen::Matrix<double, 6, N>& J, const Frame& x,
                               const Frame& xd, double lambda,
                               Eigen::Matrix<double, N, N>& H) noexcept {
  const Mat3 W = w_of(x.R * xd.R.transpose());
  Eigen::Matrix<double, 6, N> WJ = J;
  WJ.template bottomRows<3>().noalias() = 0.5 * (W + W.transpose()) * J.template bottomRows<3>();
  H.noalias() = J.transpose() * WJ;
  H.diagonal().array() += lambda;
}

/// de/dt of eq. (30) without its last two terms (simplified): J^T (-v_d; d(sin theta u)/dt).
template <int N>
inline void task_dt_simplified(const Eigen::Matrix<double, 6, N>& J, const Frame& x,
                               const Frame& xd, const Twist& dxd,
                               Eigen::Matrix<double, N, 1>& dedt) noexcept {
  Vec6 r;
  r.head<3>() = -dxd.v;
  r.tail<3>() = orientation_error_dt(x.R, xd.R, dxd.w);
  dedt.noalias() = J.transpose() * r;
}

/// Full eq. (30): adds dlambda (q - y) - lambda dy.
template <int N>
inline void task_dt_full(const Eigen::Matrix<double, 6, N>& J, const Frame& x, const Frame& xd,
                         const Twist& dxd, const Eigen::Matrix<double, N, 1>& q, double lambda,
                         double dlambda, const Eigen::Matrix<double, N, 1>& y,
                         const Eigen::Matrix<double, N, 1>& dy,
                         Eigen::Matrix<double, N, 1>& dedt) noexcept {
  task_dt_simplified<N>(J, x, xd, dxd, dedt);
  dedt += dlambda * (q - y) - lambda * dy;
}

/// Control law of eq. (4), read with mu on the error (f = 0):
/// Gamma = -M H^-1 k G (D edot + mu e) + N, edot = H qd + de/dt, H = L L^T.
template <int N>
inline void control_law(const Eigen::Matrix<double, N, 1>& e,
                        const Eigen::Matrix<double, N, N>& H,
                        const Eigen::Matrix<double, N, N>& L,
                        const Eigen::Matrix<double, N, 1>& dedt,
                        const Eigen::Matrix<double, N, 1>& qd,
                        const Eigen::Matrix<double, N, N>& M,
                        const Eigen::Matrix<double, N, 1>& nle, double k, double mu,
                        const Eigen::Matrix<double, N, N>& G,
                        const Eigen::Matrix<double, N, N>& D,
                        Eigen::Matrix<double, N, 1>& Gamma) noexcept {
  Eigen::Matrix<double, N, 1> edot = dedt;
  edot.noalias() += H * qd;
  Eigen::Matrix<double, N, 1> w = mu * e;
  w.noalias() += D * edot;
  Eigen::Matrix<double, N, 1> z;
  z.noalias() = k * (G * w);
  cholesky_solve<N>(L, z);
  Gamma = nle;
  Gamma.noalias() -= M * z;
}

}  // namespace orc
