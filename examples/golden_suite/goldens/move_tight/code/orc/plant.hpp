// orc runtime: the simulated robot (AID_PR). Forward dynamics of the robot model (whose
// N(q, qd) includes the robot file's joint friction, docs/models.md) with the torque saturated
// at |tau| <= tau_max, integrated by RK4 (or explicit Euler) at a fixed step, torques held.
#pragma once
#include <array>

#include "types.hpp"

namespace orc {

template <class Robot>
class Plant {
 public:
  static constexpr int N = Robot::nq;
  using Vec = typename Robot::Vec;

  Vec q = Vec::Zero();   // rad
  Vec qd = Vec::Zero();  // rad/s

  void configure(const std::array<double, N>& tau_max) noexcept {
    for (int i = 0; i < N; ++i) tau_max_(i) = tau_max[i];
  }

  /// Saturated torque actually applied for a command (N*m).
  Vec saturate(const Vec& tau) const noexcept {
    return tau.cwiseMax(-tau_max_).cwiseMin(tau_max_);
  }

  /// One step of h seconds with the applied torque tau_applied (already saturated).
  void step(const Vec& tau_applied, double h, bool rk4) noexcept {
    if (!rk4) {
      Vec a;
      accel(q, qd, tau_applied, a);
      q += h * qd;
      qd += h * a;
      return;
    }
    // The stages' cos/sin from the step's start by angle addition (Robot::trig_shift), the
    // stage angles q + dq as before.
    Vec k1v, k1a, k2v, k2a, k3v, k3a, k4v, k4a, dq;
    const typename Robot::Trig t1 = Robot::trig(q);
    k1v = qd;
    Robot::forward_dynamics(q, t1, qd, tau_applied, data_, k1a);
    k2v = qd + 0.5 * h * k1a;
    dq = 0.5 * h * k1v;
    stage(t1, dq, k2v, tau_applied, k2a);
    k3v = qd + 0.5 * h * k2a;
    dq = 0.5 * h * k2v;
    stage(t1, dq, k3v, tau_applied, k3a);
    k4v = qd + h * k3a;
    dq = h * k3v;
    stage(t1, dq, k4v, tau_applied, k4a);
    q += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    qd += (h / 6.0) * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
  }

 private:
  void accel(const Vec& qq, const Vec& vv, const Vec& tau, Vec& a) noexcept {
    Robot::forward_dynamics(qq, vv, tau, data_, a);
  }

  void stage(const typename Robot::Trig& t1, const Vec& dq, const Vec& vv, const Vec& tau,
             Vec& a) noexcept {
    const Vec qq = q + dq;
    Robot::forward_dynamics(qq, Robot::trig_shift(t1, qq, dq), vv, tau, data_, a);
  }

  typename Robot::Data data_{};
  Vec tau_max_ = Vec::Zero();  // N*m
};

}  // namespace orc
