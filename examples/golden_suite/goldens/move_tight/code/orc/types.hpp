// orc runtime: fixed-size value types shared by every module task. Header-only, no allocation.
// Units: SI everywhere (m, rad, s, N*m); logical time is integer microseconds (std::int64_t).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace orc {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Micros = std::int64_t;  // logical time, us

/// A frame [R | p]: rotation (columns n, s, a) and origin (m), both in the expression frame.
struct Frame {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

/// A twist or its derivative: linear part v (m/s or m/s^2), angular part w (rad/s or rad/s^2).
struct Twist {
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
};

/// Status returned by every compute(): 0 ok, > 0 a numerical warning the scheduler counts.
enum Status : int { kOk = 0, kNotPositive = 1, kNonFinite = 2 };

constexpr double seconds(Micros t_us) noexcept { return static_cast<double>(t_us) / 1e6; }

}  // namespace orc
