// Unit tests of the header-only runtime kernels (templates/runtime/orc), one translation unit
// built with -Wall -Wextra -Werror by tests/test_sim_runtime.py, which also writes the
// generated TG modules it includes (tg_<experiment>.hpp). Prints "ok <n> checks" or the
// failures, exit status 1 on any failure.
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "orc/types.hpp"
#include "orc/se3.hpp"
#include "orc/poly.hpp"
#include "orc/chol.hpp"
#include "orc/trajectory.hpp"
#include "orc/lambda.hpp"
#include "orc/filters.hpp"
#include "orc/control.hpp"

namespace sh1 {
#include "tg_shoulder_1.hpp"
}
namespace sh2 {
#include "tg_shoulder_2.hpp"
}
namespace sh3 {
#include "tg_shoulder_3.hpp"
}
namespace wr2 {
#include "tg_wrist_2.hpp"
}

namespace {

constexpr double kPi = 3.141592653589793;
int g_checks = 0, g_failed = 0;

void check(bool ok, const char* what, double a = 0.0, double b = 0.0) {
  ++g_checks;
  if (!ok) {
    ++g_failed;
    std::printf("FAIL %s (%.17g vs %.17g)\n", what, a, b);
  }
}

void near(double a, double b, double tol, const char* what) {
  check(std::fabs(a - b) <= tol, what, a, b);
}

// ---------------------------------------------------------------- Cholesky
void test_cholesky() {
  Eigen::Matrix3d A, L, Lhand;
  A << 4, 12, -16, 12, 37, -43, -16, -43, 98;  // the textbook example
  Lhand << 2, 0, 0, 6, 1, 0, -8, 5, 3;
  check(orc::cholesky<3>(A, L) == orc::kOk, "cholesky 3x3 status");
  near((L - Lhand).cwiseAbs().maxCoeff(), 0.0, 1e-14, "cholesky 3x3 = hand factor");
  Eigen::Vector3d x(1.0, 2.0, 3.0), b = A * x;
  orc::cholesky_solve<3>(L, b);
  near((b - x).cwiseAbs().maxCoeff(), 0.0, 1e-12, "cholesky 3x3 solve");

  orc::Mat6 B, S, L6;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) B(i, j) = std::sin(1.0 + 7.0 * i + 3.0 * j);  // deterministic
  S = B.transpose() * B + 1e-3 * orc::Mat6::Identity();
  check(orc::cholesky<6>(S, L6) == orc::kOk, "cholesky 6x6 status");
  const Eigen::LLT<orc::Mat6> llt(S);
  const orc::Mat6 Le = llt.matrixL();
  near((L6 - Le).cwiseAbs().maxCoeff(), 0.0, 1e-12, "cholesky 6x6 = Eigen LLT");
  orc::Vec6 r, x6;
  for (int i = 0; i < 6; ++i) r(i) = std::cos(2.0 * i);
  x6 = r;
  orc::cholesky_solve<6>(L6, x6);
  near((x6 - llt.solve(r)).cwiseAbs().maxCoeff(), 0.0, 1e-9, "cholesky 6x6 solve = Eigen");
  near((S * x6 - r).cwiseAbs().maxCoeff(), 0.0, 1e-10, "cholesky 6x6 residual");
  orc::Mat6 N = orc::Mat6::Identity();
  N(3, 3) = -1.0;
  check(orc::cholesky<6>(N, L6) == orc::kNotPositive, "cholesky reports a non-positive pivot");
  check(L6.allFinite(), "cholesky stays finite on a non-positive pivot");
}

// ---------------------------------------------------------------- polynomials
void test_quintic() {
  // from rest: eq. (33)'s xi(s) = 10 s^3 - 15 s^4 + 6 s^5
  const double T = 0.6;
  const auto c = orc::quintic_to_rest(0.0, 0.0, 0.0, 1.0, T);
  for (double s = 0.0; s <= 1.0; s += 0.125) {
    const double xi = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
    near(orc::poly_eval(c, s * T).x, xi, 1e-14, "quintic from rest = xi");
  }
  // general start: value, rate and acceleration at both ends, derivatives by differences
  const auto g = orc::quintic_to_rest(0.3, -2.0, 15.0, 1.0, T);
  const orc::Jet a = orc::poly_eval(g, 0.0), z = orc::poly_eval(g, T);
  near(a.x, 0.3, 1e-15, "quintic x(0)");
  near(a.xd, -2.0, 1e-15, "quintic xd(0)");
  near(a.xdd, 15.0, 1e-13, "quintic xdd(0)");
  near(z.x, 1.0, 1e-12, "quintic x(T)");
  near(z.xd, 0.0, 1e-10, "quintic xd(T)");
  near(z.xdd, 0.0, 1e-8, "quintic xdd(T)");
  const double h = 1e-5;
  for (double t = 0.05; t < T; t += 0.1) {
    const orc::Jet p = orc::poly_eval(g, t + h), m = orc::poly_eval(g, t - h), o = orc::poly_eval(g, t);
    near((p.x - m.x) / (2 * h), o.xd, 1e-7, "poly_eval xd = central difference");
    near((p.x - 2 * o.x + m.x) / (h * h), o.xdd, 1e-3, "poly_eval xdd = second difference");
  }
}

// The scalar path parameter of a generated TG (4-4, 4-3-4 or quintic): s = k + r_k(t - t0_k)
// must be C2 at the via points: value, first and second derivative, checked by one-sided
// differences of the polynomial values from both sides (the derivatives are never used).
template <class Tr>
void check_path(const Tr& tr, int nseg, const char* name) {
  const double h = 1e-6;
  char what[128];
  for (int k = 0; k < nseg; ++k) {
    const auto& s = tr.seg[k];
    std::snprintf(what, sizeof what, "%s: r_%d(0) = 0 and r_%d(T) = 1", name, k, k);
    near(orc::poly_eval(s.r, 0.0).x, 0.0, 1e-12, what);
    near(orc::poly_eval(s.r, s.T).x, 1.0, 1e-12, what);
  }
  auto val = [&](int k, double tau) { return k + orc::poly_eval(tr.seg[k].r, tau).x; };
  for (int k = 0; k + 1 < nseg; ++k) {
    const double T = tr.seg[k].T;
    near(tr.seg[k].t0 + T, tr.seg[k + 1].t0, 1e-12, "segments are contiguous");
    const double l0 = val(k, T), l1 = val(k, T - h), l2 = val(k, T - 2 * h);
    const double r0 = val(k + 1, 0.0), r1 = val(k + 1, h), r2 = val(k + 1, 2 * h);
    std::snprintf(what, sizeof what, "%s: s continuous at via %d", name, k + 1);
    near(l0, r0, 1e-12, what);
    std::snprintf(what, sizeof what, "%s: s' continuous at via %d (differences)", name, k + 1);
    near((l0 - l1) / h, (r1 - r0) / h, 1e-4, what);
    std::snprintf(what, sizeof what, "%s: s'' continuous at via %d (differences)", name, k + 1);
    near((l0 - 2 * l1 + l2) / (h * h), (r2 - 2 * r1 + r0) / (h * h), 2e-2, what);
  }
  // rest at both ends
  const double T = tr.seg[nseg - 1].T, e = 1e-4;
  std::snprintf(what, sizeof what, "%s: at rest at the start", name);
  near((val(0, e) - val(0, 0.0)) / e, 0.0, 1e-3, what);
  std::snprintf(what, sizeof what, "%s: at rest at the end", name);
  near((val(nseg - 1, T) - val(nseg - 1, T - e)) / e, 0.0, 1e-3, what);
  // eval: position continuous through the vias, outputs consistent with the values
  for (int k = 0; k < nseg; ++k) {
    orc::Frame Fa, Fb, Fc;
    orc::Twist va, vb, vc, aa, ab, ac;
    bool done = false;
    const double t = tr.seg[k].t0 + 0.37 * tr.seg[k].T, dt = 1e-6;
    tr.eval(t + dt, Fa, va, aa, done);
    tr.eval(t - dt, Fb, vb, ab, done);
    tr.eval(t, Fc, vc, ac, done);
    std::snprintf(what, sizeof what, "%s: v = dp/dt on segment %d", name, k);
    near(((Fa.p - Fb.p) / (2 * dt) - vc.v).cwiseAbs().maxCoeff(), 0.0, 1e-6, what);
    std::snprintf(what, sizeof what, "%s: a = dv/dt on segment %d", name, k);
    near(((va.v - vb.v) / (2 * dt) - ac.v).cwiseAbs().maxCoeff(), 0.0, 1e-5, what);
    const orc::Mat3 Wd = (Fa.R - Fb.R) / (2 * dt) * Fc.R.transpose();  // [w]x
    const orc::Vec3 w(Wd(2, 1), Wd(0, 2), Wd(1, 0));
    std::snprintf(what, sizeof what, "%s: w = vee(dR/dt R^T) on segment %d", name, k);
    near((w - vc.w).cwiseAbs().maxCoeff(), 0.0, 1e-6, what);
    if (k + 1 < nseg) {
      tr.eval(tr.seg[k + 1].t0 - 1e-9, Fa, va, aa, done);
      tr.eval(tr.seg[k + 1].t0, Fb, vb, ab, done);
      std::snprintf(what, sizeof what, "%s: frame continuous at via %d", name, k + 1);
      near((Fa.p - Fb.p).norm() + (Fa.R - Fb.R).norm(), 0.0, 1e-8, what);
    }
  }
}

/// The trajectory a generated TG holds once its run-time block (from params.txt) is loaded.
template <class TG, class Block>
auto loaded(const Block& block) {
  TG tg;
  tg.p_trajectory = block;
  tg.params_loaded();
  return tg.c_traj;
}

void test_paths() {
  check_path(loaded<sh1::MT_TG>(sh1::kBlock), 1, "quintic (shoulder_1)");
  check_path(loaded<sh2::MT_TG>(sh2::kBlock), 2, "4-4 (shoulder_2)");
  check_path(loaded<sh3::MT_TG>(sh3::kBlock), 3, "4-3-4 (shoulder_3)");
  check_path(loaded<wr2::MT_TG>(wr2::kBlock), 2, "4-4, unequal durations (wrist_2)");
}

// ---------------------------------------------------------------- lambda schedule
void test_lambda() {
  const double lmax = 0.05, T = 0.6;  // 1, s
  const orc::Micros us = 1000, t_in = 100000;
  for (orc::Micros t_out : {400000, 250000, 640000}) {  // restarts in mid-ramp (and after it)
    orc::LambdaSchedule ls;
    double lo = 1e9, hi = -1e9;
    orc::Jet before{}, at{};
    for (orc::Micros t = 0; t <= 1600000; t += us) {
      const bool inside = t >= t_in && t < t_out;
      if (t == t_out) before = ls.eval(t);  // the ramp in force just before the switch
      const orc::Jet j = ls.update(inside, lmax, T, t);
      if (t == t_out) at = j;
      lo = std::fmin(lo, j.x);
      hi = std::fmax(hi, j.x);
    }
    near(at.x, before.x, 1e-15, "lambda continuous at a mid-ramp restart");
    near(at.xd, before.xd, 1e-12, "lambda' continuous at a mid-ramp restart");
    near(at.xdd, before.xdd, 1e-9, "lambda'' continuous at a mid-ramp restart");
    check(lo >= -1e-15 && hi <= lmax * (1 + 1e-12), "lambda within [0, lambda_max]", lo, hi);
    // the same by differences of the values around the restart (one-sided, both sides)
    orc::LambdaSchedule a;
    const orc::Micros h = 100;  // us
    double v[5];
    int n = 0;
    for (orc::Micros t = 0; t <= t_out + 2 * h; t += h) {
      const orc::Jet j = a.update(t >= t_in && t < t_out, lmax, T, t);
      if (t >= t_out - 2 * h) v[n++] = j.x;
    }
    const double hs = orc::seconds(h);
    near((v[2] - v[1]) / hs, (v[1] - v[0]) / hs, 1e-3 * lmax / T * 10, "lambda' by differences");
    near((v[4] - 2 * v[3] + v[2]) / (hs * hs), (v[2] - 2 * v[1] + v[0]) / (hs * hs), 0.05 * lmax / (T * T) * 10,
         "lambda'' by differences");
  }
  orc::LambdaSchedule r;  // from rest: eq. (33) with xi
  r.update(true, lmax, T, 0);
  near(r.eval(300000).x, lmax * 0.5, 1e-15, "lambda(T/2) = lambda_max / 2 from rest");
  near(r.eval(600000).x, lmax, 1e-15, "lambda(T) = lambda_max");
}

// ---------------------------------------------------------------- SO(3)
void test_so3() {
  const orc::Vec3 u = orc::Vec3(1.0, 2.0, 3.0).normalized();
  const double theta = 0.7;
  // axis-angle by hand: R = c I + (1 - c) u u^T + s [u]x
  const double c = std::cos(theta), s = std::sin(theta);
  orc::Mat3 Ux;
  Ux << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  const orc::Mat3 Re = c * orc::Mat3::Identity() + (1 - c) * u * u.transpose() + s * Ux;
  near((orc::rot_axis(u, theta) - Re).cwiseAbs().maxCoeff(), 0.0, 1e-15, "rot_axis = hand axis-angle");
  const orc::Mat3 Rd = orc::rot_axis(orc::Vec3(0.0, 0.6, 0.8), -1.1);
  const orc::Mat3 R = Re * Rd;  // R ahead of Rd by theta about u (world axes)
  const orc::Vec3 e = orc::orientation_error(R, Rd);
  near((e - s * u).cwiseAbs().maxCoeff(), 0.0, 1e-15, "eq. (29) = sin(theta) u of R Rd^T");
  // the feedback reading of eq. (29): 1/2 (n_d x n + s_d x s + a_d x a)
  orc::Vec3 cols = orc::Vec3::Zero();
  for (int i = 0; i < 3; ++i) cols += 0.5 * Rd.col(i).cross(R.col(i));
  near((e - cols).cwiseAbs().maxCoeff(), 0.0, 1e-15, "eq. (29) = 1/2 sum d_i x r_i");
  // negative feedback: turning R by -k e dt about the world axes reduces the error angle
  const orc::Mat3 R2 = orc::rot_axis(e.normalized(), -0.01) * R;
  check(orc::rotation_angle(R2 * Rd.transpose()) < theta, "-e turns R towards Rd");
  near(orc::rotation_angle(Re), theta, 1e-15, "rotation_angle");
  near(orc::rotation_angle(orc::rot_axis(u, kPi - 1e-9)), kPi - 1e-9, 1e-12, "rotation_angle near pi");
  near(orc::rotation_angle(orc::rot_axis(u, 1e-9)), 1e-9, 1e-20, "rotation_angle near 0");
  // eq. (30) rotational part: d/dt e(R, Rd(t)) with Rd(t) = Rot(w t) Rd, R fixed
  const orc::Vec3 wd(0.3, -0.5, 0.9);
  const double h = 1e-6;
  const orc::Mat3 Rp = orc::rot_axis(wd.normalized(), wd.norm() * h) * Rd;
  const orc::Mat3 Rm = orc::rot_axis(wd.normalized(), -wd.norm() * h) * Rd;
  const orc::Vec3 fd = (orc::orientation_error(R, Rp) - orc::orientation_error(R, Rm)) / (2 * h);
  near((fd - orc::orientation_error_dt(R, Rd, wd)).cwiseAbs().maxCoeff(), 0.0, 1e-8, "eq. (30) d/dt sin(theta)u");
  // eq. (28): d/dt sin(theta)u = W(R_e) w for R(t) = Rot(w t) R
  const orc::Vec3 w(-0.2, 0.4, 0.1);
  const orc::Mat3 Ap = orc::rot_axis(w.normalized(), w.norm() * h) * R;
  const orc::Mat3 Am = orc::rot_axis(w.normalized(), -w.norm() * h) * R;
  const orc::Vec3 fw = (orc::orientation_error(Ap, Rd) - orc::orientation_error(Am, Rd)) / (2 * h);
  near((fw - orc::w_of(Re) * w).cwiseAbs().maxCoeff(), 0.0, 1e-8, "eq. (28) W(r) w");
  // sigma_min against Eigen's SVD
  orc::Mat6 J;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) J(i, j) = std::cos(0.3 + 5.0 * i - 2.0 * j);
  const Eigen::JacobiSVD<orc::Mat6> svd(J);
  near(orc::sigma_min<6>(J), svd.singularValues()(5), 1e-10, "sigma_min = SVD");
}

// ---------------------------------------------------------------- y filter
void test_y_filter() {
  using V = Eigen::Matrix<double, 6, 1>;
  const double v_max = 0.0015;
  for (orc::YMode mode : {orc::YMode::Tick, orc::YMode::Plant}) {
    const int sub = 10, per = mode == orc::YMode::Plant ? sub : 1;
    orc::YFilter<6> f;
    V q;
    for (int i = 0; i < 6; ++i) q(i) = 0.1 * i;
    V y = f.step(q, v_max, mode, sub, 0.01);
    near((y - q).norm(), 0.0, 0.0, "y(0) = q(0)");
    double worst = 0.0;
    for (int k = 1; k <= 400; ++k) {
      V qk = q;
      qk(0) += 0.5 * std::sin(0.05 * k);  // fast joint motion: y lags
      const V prev = f.y();
      y = f.step(qk, v_max, mode, sub, 0.01);
      worst = std::fmax(worst, (y - prev).norm() / (per * v_max));
      near((f.dy() - (y - prev) / 0.01).norm(), 0.0, 1e-12, "dy = (y_k - y_k-1) / period");
      // y moves along q - y_prev (the paper's alpha in [0, 1])
      const V d = qk - prev;
      near((y - prev).normalized().dot(d.normalized()), 1.0, 1e-9, "y moves towards q");
    }
    check(worst <= 1.0 + 1e-12, "eq. (15): |y_k - y_k-1| <= v_max per filter step", worst, 1.0);
    check(worst > 0.99, "the bound is reached (y lags)", worst, 1.0);
    V qn = f.y();
    qn(2) += 0.5 * v_max;  // within the bound: alpha = 1
    near((f.step(qn, v_max, mode, sub, 0.01) - qn).norm(), 0.0, 1e-15, "y = q within the bound");
  }
}

// ---------------------------------------------------------------- task-space kernels
void test_control_kernels() {
  orc::Mat6 J;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) J(i, j) = std::sin(0.5 + 2.0 * i + 1.3 * j) + (i == j ? 2.0 : 0.0);
  const double lam = 0.01;
  orc::Mat6 H, L, Hf;
  orc::task_jacobian_simplified<6>(J, lam, H);
  near((H - (J.transpose() * J + lam * orc::Mat6::Identity())).cwiseAbs().maxCoeff(), 0.0, 1e-14, "eq. (31)");
  orc::Frame x, xd;
  x.R = orc::rot_axis(orc::Vec3(0, 0, 1), 0.3);
  orc::task_jacobian_full<6>(J, x, xd, lam, Hf);
  near((Hf - Hf.transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-14, "full JD is symmetric");
  check(orc::cholesky<6>(Hf, L) == orc::kOk, "full JD is positive definite for theta < pi/2");
}

}  // namespace

int main() {
  test_cholesky();
  test_quintic();
  test_paths();
  test_lambda();
  test_so3();
  test_y_filter();
  test_control_kernels();
  if (g_failed) {
    std::printf("%d of %d checks failed\n", g_failed, g_checks);
    return 1;
  }
  std::printf("ok %d checks\n", g_checks);
  return 0;
}
