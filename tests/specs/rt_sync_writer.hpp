// Body of W in tests/specs/rt_sync.rt: busy-waits p_busy seconds of wall time (in the real-time
// target: after its release), then publishes its job's number.
// orc declares: Robot::Vec in_q (rad); double out_k; double p_busy (s).
double job_ = 0.0;

int compute(orc::Micros /*t_us*/) noexcept {
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(p_busy * 1e6));
  while (std::chrono::steady_clock::now() < until) {
  }
  job_ += 1.0 + 0.0 * in_q(0);
  out_k = job_;
  return orc::kOk;
}
