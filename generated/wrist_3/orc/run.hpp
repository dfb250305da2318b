// orc runtime: run statistics, summary.json, the auxiliary test trace and the T3 brake.
#pragma once
#include <cmath>
#include <cstdio>

#include "csv.hpp"
#include "types.hpp"

namespace orc {

/// Peaks over the active part of the run (control instants after activation).
template <int N>
struct RunStats {
  Micros t_detect_us = -1;  // first entry into the singular region, -1 if none
  double max_qd[N] = {};    // rad/s
  double max_tau[N] = {};   // N*m
  double max_pos_err = 0.0, max_ori_err = 0.0;      // m, rad
  double final_pos_err = 0.0, final_ori_err = 0.0;  // m, rad (last control instant)
  long rows = 0;

  template <class V>
  void add(Micros, const V& qd, const V& tau, double pos_err, double ori_err) noexcept {
    for (int i = 0; i < N; ++i) {
      max_qd[i] = std::fmax(max_qd[i], std::fabs(qd(i)));
      max_tau[i] = std::fmax(max_tau[i], std::fabs(tau(i)));
    }
    max_pos_err = std::fmax(max_pos_err, pos_err);
    max_ori_err = std::fmax(max_ori_err, ori_err);
    final_pos_err = pos_err;
    final_ori_err = ori_err;
    ++rows;
  }
};

struct SummaryInfo {
  const char* spec;
  const char* task;
  const char* end_reason;
  double t_end;   // s
  double wall;    // s, simulation loop only
  int warnings;   // compute() statuses other than kOk
  long allocations = -1;  // heap allocations inside the loop (ORC_COUNT_ALLOC builds), else -1
};

inline void json_num(std::FILE* f, double v) {
  if (std::isfinite(v)) std::fprintf(f, "%.17g", v);
  else std::fputs("null", f);
}

template <int N>
inline void json_array(std::FILE* f, const double (&a)[N]) {
  std::fputc('[', f);
  for (int i = 0; i < N; ++i) {
    if (i) std::fputs(", ", f);
    json_num(f, a[i]);
  }
  std::fputc(']', f);
}

/// summary.json (keys documented in docs/simulation.md).
template <int N>
inline bool write_summary(const char* path, const SummaryInfo& s, const RunStats<N>& st) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f, "{\n  \"spec\": \"%s\",\n  \"task\": \"%s\",\n  \"end_reason\": \"%s\",\n", s.spec,
               s.task, s.end_reason);
  std::fputs("  \"t_end\": ", f);
  json_num(f, s.t_end);
  std::fputs(",\n  \"t_detect\": ", f);
  json_num(f, st.t_detect_us < 0 ? NAN : seconds(st.t_detect_us));
  std::fputs(",\n  \"max_qd\": ", f);
  json_array(f, st.max_qd);
  std::fputs(",\n  \"max_tau\": ", f);
  json_array(f, st.max_tau);
  const double v[4] = {st.max_pos_err, st.max_ori_err, st.final_pos_err, st.final_ori_err};
  const char* k[4] = {"max_pos_err", "max_ori_err", "final_pos_err", "final_ori_err"};
  for (int i = 0; i < 4; ++i) {
    std::fprintf(f, ",\n  \"%s\": ", k[i]);
    json_num(f, v[i]);
  }
  std::fprintf(f, ",\n  \"warnings\": %d", s.warnings);
  if (s.allocations >= 0) std::fprintf(f, ",\n  \"allocations_in_loop\": %ld", s.allocations);
  std::fputs(",\n  \"sim_wall_s\": ", f);
  json_num(f, s.wall);
  std::fputs("\n}\n", f);
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

/// Auxiliary trace for the tests (--aux), one row per control instant: y (rad), dlambda (1/s),
/// e (TF), dy (rad/s, TF), dedt (TD), dedq row-major (JD: dedq11 dedq12 ...), gamma (CO's
/// command before saturation, N*m).
template <int N>
inline void aux_header(CsvWriter& w) noexcept {
  char name[40];
  const char* vecs[5] = {"y", "e", "dy", "dedt", "gamma"};
  w.str("t");
  for (int v = 0; v < 5; ++v) {
    if (v == 1) w.str("dlambda");
    for (int i = 0; i < N; ++i) {
      std::snprintf(name, sizeof name, "%s%d", vecs[v], i + 1);
      w.str(name);
    }
    if (v == 3) {
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
          std::snprintf(name, sizeof name, "dedq%d%d", i + 1, j + 1);
          w.str(name);
        }
    }
  }
  w.end_row();
}

template <int N, class V, class M>
inline void aux_row(CsvWriter& w, double t, const V& y, double dlambda, const V& e, const V& dy,
                    const V& dedt, const M& dedq, const V& gamma) noexcept {
  w.num(t);
  for (int i = 0; i < N; ++i) w.num(y(i));
  w.num(dlambda);
  for (int i = 0; i < N; ++i) w.num(e(i));
  for (int i = 0; i < N; ++i) w.num(dy(i));
  for (int i = 0; i < N; ++i) w.num(dedt(i));
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) w.num(dedq(i, j));
  for (int i = 0; i < N; ++i) w.num(gamma(i));
  w.end_row();
}

/// T3 brake: joint accelerations opposing the velocity, bounded by decel (rad/s^2) and by what
/// stops the joint within two control periods h (s); tau = M qdd + N (N*m).
template <class Robot>
inline void brake_torque(const typename Robot::Vec& q, const typename Robot::Vec& qd,
                         double decel, double h, typename Robot::Data& d,
                         typename Robot::Vec& tau) noexcept {
  typename Robot::Vec qdd;
  for (int i = 0; i < Robot::nq; ++i) {
    const double a = -qd(i) / (2.0 * h);
    qdd(i) = a > decel ? decel : (a < -decel ? -decel : a);
  }
  typename Robot::Mat M;
  typename Robot::Vec n;
  Robot::mass_matrix(q, d, M);
  Robot::nonlinear_effects(q, qd, d, n);
  tau = n;
  tau.noalias() += M * qdd;
}

}  // namespace orc
