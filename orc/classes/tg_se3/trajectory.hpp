// orc runtime: the SE(3) reference trajectory of eq. (32), piecewise over via frames.
// Segment k runs on [t0, t0 + T] (s, from activation). Its position is a polynomial per
// coordinate (m) and its attitude A0 Rot(u, r(tau) theta), r the segment's local path parameter.
// With path = scalar (default), the position polynomials are p0 + r(tau) (p1 - p0): eq. (32)
// per segment. All coefficients are decided by orc (orc/classes/tg_se3/trajectory.py).
#pragma once
#include <array>

#include "poly.hpp"
#include "se3.hpp"

namespace orc {

struct SegmentSE3 {
  double t0;                                // s, segment start from activation
  double T;                                 // s, segment duration
  std::array<double, 6> r;                  // r(tau), tau = t - t0 (1, 1/s^k)
  std::array<std::array<double, 6>, 3> pc;  // position polynomials per coordinate (m)
  Mat3 A0;                                  // attitude at the segment start
  Vec3 u;                                   // rotation axis in the A0 frame (unit)
  double theta;                             // rotation angle over the segment (rad)
};

template <int NSEG>
struct TrajectorySE3 {
  std::array<SegmentSE3, NSEG> seg;
  double T_total;  // s

  static constexpr int kBlock = NSEG * 39 + 1;  // doubles of the run-time block (TG_SE3 _build)

  /// From the block orc derives from the via frames and durations (its order: per segment t0,
  /// T, r[6], pc[3][6], A0 row by row, u[3], theta; then T_total).
  void unpack(const double* b) noexcept {
    for (SegmentSE3& s : seg) {
      s.t0 = *b++;
      s.T = *b++;
      for (double& x : s.r) x = *b++;
      for (auto& row : s.pc)
        for (double& x : row) x = *b++;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) s.A0(i, j) = *b++;
      for (int i = 0; i < 3; ++i) s.u(i) = *b++;
      s.theta = *b++;
    }
    T_total = *b;
  }

  /// Rd, its first (dRd: v m/s, w rad/s) and second derivative (m/s^2, rad/s^2) at t (s).
  void eval(double t, Frame& Rd, Twist& dRd, Twist& ddRd, bool& done) const noexcept {
    done = t >= T_total;
    const double tc = t < 0.0 ? 0.0 : (t > T_total ? T_total : t);
    int k = 0;
    while (k + 1 < NSEG && tc >= seg[k + 1].t0) ++k;
    const SegmentSE3& s = seg[k];
    const double tau = tc - s.t0;
    for (int c = 0; c < 3; ++c) {
      const Jet pj = poly_eval(s.pc[c], tau);
      Rd.p(c) = pj.x;
      dRd.v(c) = pj.xd;
      ddRd.v(c) = pj.xdd;
    }
    const Jet rj = poly_eval(s.r, tau);
    Rd.R.noalias() = s.A0 * rot_axis(s.u, rj.x * s.theta);
    const Vec3 axis = s.A0 * s.u * s.theta;  // world axis times angle (rad)
    dRd.w = axis * rj.xd;
    ddRd.w = axis * rj.xdd;
    if (done) {  // at rest after the end
      dRd = Twist{};
      ddRd = Twist{};
    }
  }
};

}  // namespace orc
