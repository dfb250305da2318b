// orc runtime: unrolled Cholesky factorisation and solve of a small SPD matrix (6x6 here).
// The factor is written to the lower triangle of L; the strict upper triangle is zeroed.
#pragma once
#include <cmath>

#include "types.hpp"

namespace orc {

/// A = L L^T. Returns kOk, or kNotPositive when a pivot is <= floor (the pivot is then
/// clamped to floor so that the solve stays finite: the caller logs the status).
template <int N>
inline int cholesky(const Eigen::Matrix<double, N, N>& A, Eigen::Matrix<double, N, N>& L,
                    double floor = 1e-300) noexcept {
  int status = kOk;
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    double d = A(j, j);
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > floor)) {
      status = kNotPositive;
      d = floor;
    }
    const double ljj = std::sqrt(d), inv = 1.0 / ljj;
    L(j, j) = ljj;
#pragma GCC unroll 8
    for (int i = j + 1; i < N; ++i) {
      double s = A(i, j);
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv;
      L(j, i) = 0.0;
    }
  }
  return status;
}

/// Solves L L^T x = b in place (forward then backward substitution).
template <int N>
inline void cholesky_solve(const Eigen::Matrix<double, N, N>& L,
                           Eigen::Matrix<double, N, 1>& x) noexcept {
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i) {
    double s = x(i);
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= L(i, k) * x(k);
    x(i) = s / L(i, i);
  }
#pragma GCC unroll 8
  for (int i = N - 1; i >= 0; --i) {
    double s = x(i);
#pragma GCC unroll 8
    for (int k = i + 1; k < N; ++k) s -= L(k, i) * x(k);
    x(i) = s / L(i, i);
  }
}

}  // namespace orc
