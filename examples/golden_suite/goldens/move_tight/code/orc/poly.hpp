// orc runtime: polynomials of time for trajectories and the lambda schedule. No allocation.
#pragma once
#include <array>
#include <cstddef>

namespace orc {

/// Value and first two derivatives of a scalar function of time.
struct Jet {
  double x = 0.0;    // value
  double xd = 0.0;   // first derivative (1/s)
  double xdd = 0.0;  // second derivative (1/s^2)
};

/// p(tau) = sum c[k] tau^k for k < N, with its derivatives (Horner).
template <std::size_t N>
inline Jet poly_eval(const std::array<double, N>& c, double tau) noexcept {
  Jet j;
  for (std::size_t k = N; k-- > 0;) {
    j.xdd = j.xdd * tau + 2.0 * j.xd;
    j.xd = j.xd * tau + j.x;
    j.x = j.x * tau + c[k];
  }
  return j;
}

/// Quintic from (x0, v0, a0) to (x1, 0, 0) over duration T (s): C2, the lambda blend of eq. (33)
/// with xi(s) = 10 s^3 - 15 s^4 + 6 s^5 when v0 = a0 = 0.
inline std::array<double, 6> quintic_to_rest(double x0, double v0, double a0, double x1,
                                             double T) noexcept {
  const double h = x1 - x0, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  return {x0,
          v0,
          0.5 * a0,
          (20.0 * h - 12.0 * v0 * T - 3.0 * a0 * T2) / (2.0 * T3),
          (-30.0 * h + 16.0 * v0 * T + 3.0 * a0 * T2) / (2.0 * T4),
          (12.0 * h - 6.0 * v0 * T - a0 * T2) / (2.0 * T5)};
}

}  // namespace orc
