// orc runtime: the y(t) filter of eq. (13) with the alpha(t) of section 4.2.2.
// Readings (TF_SE3.y_filter): tick (default) one discrete step per TF release: y moves toward q
// by at most v_max (rad); plant: period/plant_step such steps per release (v_max per plant
// step); continuous: dy/dt = alpha (q - y), alpha in 1/s, Euler over the period; off: y = q.
#pragma once
#include <cmath>

#include "types.hpp"

namespace orc {

enum class YMode { Tick, Plant, Continuous, Off };

template <int N>
class YFilter {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  /// One release at period dt (s) with `substeps` plant steps per period. Returns y; dy (rad/s).
  const Vec& step(const Vec& q, double v_max, YMode mode, int substeps, double dt) noexcept {
    if (!init_) {
      y_ = q;  // y(0) = q(0)
      dy_.setZero();
      init_ = true;
      return y_;
    }
    const Vec prev = y_;
    switch (mode) {
      case YMode::Tick: limit(q, v_max); break;
      case YMode::Plant:
        for (int i = 0; i < substeps; ++i) limit(q, v_max);
        break;
      case YMode::Continuous: {
        const double n = (q - y_).norm();
        const double alpha = n > v_max ? v_max / n : 1.0;  // 1/s
        y_ += dt * alpha * (q - y_);
        break;
      }
      case YMode::Off: y_ = q; break;
    }
    dy_ = (y_ - prev) / dt;
    return y_;
  }

  const Vec& y() const noexcept { return y_; }
  const Vec& dy() const noexcept { return dy_; }

 private:
  void limit(const Vec& q, double v_max) noexcept {
    const Vec d = q - y_;
    const double n = d.norm();
    if (n > v_max) {
      y_ += (v_max / n) * d;  // alpha = v_max / ||q - y||
    } else {
      y_ = q;  // alpha = 1
    }
  }

  Vec y_ = Vec::Zero();
  Vec dy_ = Vec::Zero();
  bool init_ = false;
};

}  // namespace orc
