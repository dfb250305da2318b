// orc runtime: the lambda(t) schedule of eq. (33).
// On every change of the singular-region indicator (or of lambda_max while inside), lambda
// moves to its new target (lambda_max inside, 0 outside) over T_lambda along a quintic that
// starts from the current value, rate and acceleration and ends at rest: with a start at rest
// this is eq. (33) with xi(s) = 10 s^3 - 15 s^4 + 6 s^5; in every case lambda stays C2.
#pragma once
#include <array>

#include "poly.hpp"
#include "types.hpp"

namespace orc {

class LambdaSchedule {
 public:
  /// lambda (1), dlambda (1/s), ddlambda (1/s^2) at t_us, after applying the indicator.
  Jet update(bool inside, double lambda_max, double T_lambda, Micros t_us) noexcept {
    const double target = inside ? lambda_max : 0.0;
    if (target != target_) {
      const Jet now = eval(t_us);
      c_ = quintic_to_rest(now.x, now.xd, now.xdd, target, T_lambda);
      T_ = T_lambda;
      t_k_ = t_us;
      target_ = target;
      blending_ = true;
    }
    return eval(t_us);
  }

  Jet eval(Micros t_us) const noexcept {
    if (!blending_) return Jet{target_, 0.0, 0.0};
    const double tau = seconds(t_us - t_k_);
    if (tau >= T_) return Jet{target_, 0.0, 0.0};
    return poly_eval(c_, tau);
  }

 private:
  std::array<double, 6> c_{};
  double T_ = 0.0;       // s
  double target_ = 0.0;  // 1
  Micros t_k_ = 0;       // us, start of the current blend
  bool blending_ = false;
};

}  // namespace orc
