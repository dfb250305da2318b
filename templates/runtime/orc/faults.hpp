// orc runtime: numerical-fault guards and fault injection (docs/simulation.md,
// "Numerical faults"). The generator decides which guard watches what (orc/codegen/fault_guards.py);
// here: the checks, their per-run state and the injections given on the simulator's command
// line (`--inject KIND:...` up to kMaxInjections times, numbers only, written by orc from
// validated `orc run --inject`s).
// Fixed-size, no allocation. Units: us, N*m (N), rad/s (m/s), the ports' SI units.
#pragma once
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "types.hpp"

namespace orc {

inline bool finite(double x) noexcept { return std::isfinite(x); }
template <class D>
inline bool finite(const Eigen::MatrixBase<D>& x) noexcept { return x.allFinite(); }
inline bool finite(const Frame& f) noexcept { return f.R.allFinite() && f.p.allFinite(); }
inline bool finite(const Twist& v) noexcept { return v.v.allFinite() && v.w.allFinite(); }

inline void fill(double& x, double v) noexcept { x = v; }
template <class D>
inline void fill(Eigen::MatrixBase<D>& x, double v) noexcept { x.setConstant(v); }
inline void fill(Frame& f, double v) noexcept {
  f.R.setConstant(v);
  f.p.setConstant(v);
}
inline void fill(Twist& t, double v) noexcept {
  t.v.setConstant(v);
  t.w.setConstant(v);
}

template <class D>
inline double max_abs(const Eigen::MatrixBase<D>& x) noexcept { return x.cwiseAbs().maxCoeff(); }
inline double max_abs(double x) noexcept { return std::fabs(x); }
inline double max_abs(const Twist& t) noexcept { return std::fmax(max_abs(t.v), max_abs(t.w)); }
inline double max_abs(const Frame& f) noexcept { return std::fmax(max_abs(f.R), max_abs(f.p)); }

/// One injected fault: which port (or joint), when (us, [from, to); to < 0: one release), what.
struct Injection {
  enum Kind { None, Nan, TorquePulse, SensorDropout } kind = None;
  int target = -1;  // port index (kPortNames) or joint index from 0
  Micros from_us = 0, to_us = -1;
  double amount = 0.0;  // torque_pulse: N*m (N)
  bool done = false;    // a one-release injection that happened

  /// `nan:PORT:FROM:TO`, `torque_pulse:JOINT:AMOUNT:FROM:TO`, `sensor_dropout:PORT:FROM:TO`
  /// (integers in us, TO = -1: one release; AMOUNT in SI).
  bool parse(const char* text) noexcept {
    long long a = 0, b = 0, c = 0;
    double x = 0.0;
    int used = 0;
    if (std::sscanf(text, "nan:%lld:%lld:%lld%n", &a, &b, &c, &used) == 3 && text[used] == '\0') kind = Nan;
    else if (std::sscanf(text, "sensor_dropout:%lld:%lld:%lld%n", &a, &b, &c, &used) == 3 && text[used] == '\0')
      kind = SensorDropout;
    else if (std::sscanf(text, "torque_pulse:%lld:%lf:%lld:%lld%n", &a, &x, &b, &c, &used) == 4 &&
             text[used] == '\0' && std::isfinite(x))
      kind = TorquePulse;
    else return false;
    target = static_cast<int>(a);
    from_us = b;
    to_us = c;
    amount = x;
    return a >= 0 && a <= 1000000 && b >= 0 && (c < 0 ? c == -1 : c > b);
  }
  bool due(Kind k, int index, Micros t) noexcept {
    if (kind != k || index != target || t < from_us || done) return false;
    if (to_us < 0) return done = true;  // one release, the first at or after from_us
    return t < to_us;
  }
};

/// The most injections of one run (orc/sim/inject.py MAX_INJECTIONS: more are refused there).
constexpr int kMaxInjections = 8;

/// The injections of one run (`--inject` given up to kMaxInjections times): fixed-size, each
/// acting on its own (a one-release NaN keeps its own `done`).
struct Injections {
  std::array<Injection, kMaxInjections> items{};
  int count = 0;

  Injections() = default;
  // One injection, or none (the real-time target's kNoInjection): implicit on purpose.
  Injections(const Injection& one) noexcept : count(one.kind == Injection::None ? 0 : 1) { items[0] = one; }

  /// One more `--inject` value; false when it is malformed or the table is full.
  bool add(const char* text) noexcept { return count < kMaxInjections && items[count].parse(text) && ++count; }
  /// Whether an injection of kind k on `index` acts at t (every one due is marked, none skipped).
  bool due(Injection::Kind k, int index, Micros t) noexcept {
    bool any = false;
    for (int i = 0; i < count; ++i) any |= items[i].due(k, index, t);
    return any;
  }
  /// The torque added to joint j at t (N*m, N): the sum of the pulses due.
  double pulse(int j, Micros t) noexcept {
    double sum = 0.0;
    for (int i = 0; i < count; ++i)
      if (items[i].due(Injection::TorquePulse, j, t)) sum += items[i].amount;
    return sum;
  }
  bool any(Injection::Kind k) const noexcept {
    for (int i = 0; i < count; ++i)
      if (items[i].kind == k) return true;
    return false;
  }
};

/// The guards of one run. NQ joints, NP numeric output ports (kPortNames), NT tracking limits.
template <int NQ, int NP, int NT>
class FaultGuards {
 public:
  using Vec = Eigen::Matrix<double, NQ, 1>;

  FaultGuards(const Injections& inj, Micros saturation_us, Micros command_period_us,
              const std::array<double, NQ>& speed_limit, bool speed_armed) noexcept
      : inj_(inj), saturation_us_(saturation_us), period_us_(command_period_us),
        speed_(speed_limit), speed_armed_(speed_armed) {}

  /// After a module's release: its numeric outputs (ports first, first+1, ...), an injected NaN
  /// written first. True when one is not finite (the first such port is remembered).
  template <class... Ports>
  bool nonfinite(Micros t, int first, Ports&... ports) noexcept {
    int i = first;
    bool bad = false;
    ((bad |= check(t, i++, ports)), ...);
    return bad;
  }
  /// After the plant's sample: an injected sensor dropout reads zero on its port.
  template <class... Ports>
  void sensors(Micros t, int first, Ports&... ports) noexcept {
    int i = first;
    ((inj_.due(Injection::SensorDropout, i++, t) ? fill(ports, 0.0) : void()), ...);
  }
  /// The command the plant receives: the held one plus the injected torque pulses.
  const Vec& command(const Vec& cmd, Micros t) noexcept {
    cmd_ = cmd;
    if (pulses_)
      for (int j = 0; j < NQ; ++j) cmd_(j) += inj_.pulse(j, t);
    return cmd_;
  }
  /// At each command instant: per joint, is the applied torque cut by the saturation?
  void saturation(const Vec& cmd, const Vec& applied, bool counting) noexcept {
    for (int i = 0; i < NQ; ++i) {
      const bool cut = counting && applied(i) != cmd(i);
      count_[i] += cut;
      run_us_[i] = cut ? run_us_[i] + period_us_ : 0;
      if (saturation_us_ > 0 && run_us_[i] >= saturation_us_ && !sat_raised_[i]) sat_pending_ = sat_raised_[i] = true;
      if (!cut) sat_raised_[i] = false;
    }
  }
  /// A joint saturated for the declared duration (once per stretch), at the next instant.
  bool saturated_long() noexcept {
    const bool r = sat_pending_;
    sat_pending_ = false;
    return r;
  }
  /// Entering the region where a joint is faster than its bound.
  bool overspeed(const Vec& qd) noexcept {
    bool over = false;
    for (int i = 0; i < NQ; ++i) over |= std::fabs(qd(i)) > speed_[i];  // NaN: the plant's diverged()
    const bool entering = speed_armed_ && over && !over_;
    over_ = over;
    return entering;
  }
  /// Entering the region where limit k's port has a component beyond its bound.
  template <class Port>
  bool tracking(int k, const Port& e, double bound) noexcept {
    const bool over = max_abs(e) > bound;  // NaN: orc_nan's guard, not this one
    const bool entering = over && !track_over_[k];
    track_over_[k] = over;
    return entering;
  }
  /// summary.json: saturated command instants per joint, the first non-finite port.
  template <class Json>
  void write(Json& j, const char* const* port_names) const noexcept { write(j, port_names, nan_port_); }
  /// The same, the first non-finite port given (-1: none): in the real-time target each thread
  /// has its own guards, and the port is that of the NaN event the automaton took first.
  template <class Json>
  void write(Json& j, const char* const* port_names, int nan_port) const noexcept {
    std::array<double, NQ> c{};
    for (int i = 0; i < NQ; ++i) c[i] = static_cast<double>(count_[i]);
    j.nums("saturation_count", c.data(), NQ);
    if (nan_port >= 0) j.raw("nan_port", port_names[nan_port]);
    else j.num("nan_port", std::numeric_limits<double>::quiet_NaN());  // null
  }
  int nan_port() const noexcept { return nan_port_; }  // the first non-finite port seen, -1: none

 private:
  template <class Port>
  bool check(Micros t, int index, Port& p) noexcept {
    if (inj_.due(Injection::Nan, index, t)) fill(p, std::numeric_limits<double>::quiet_NaN());
    const bool bad = !finite(p);
    if (bad && nan_port_ < 0) nan_port_ = index;
    return bad;
  }
  Injections inj_;
  bool pulses_ = inj_.any(Injection::TorquePulse);
  Micros saturation_us_, period_us_;
  std::array<double, NQ> speed_;
  bool speed_armed_;
  Vec cmd_ = Vec::Zero();
  std::array<long, NQ> count_{};
  std::array<Micros, NQ> run_us_{};
  std::array<bool, NQ> sat_raised_{};
  std::array<bool, (NT > 0 ? NT : 1)> track_over_{};
  bool sat_pending_ = false, over_ = false;
  int nan_port_ = -1;
  [[maybe_unused]] static constexpr int kPorts = NP;
};

}  // namespace orc
