// Body of SPIN in tests/specs/rt_faults.rt (tests/test_realtime_faults.py): a module whose job
// released at logical instant p_spin_at (s) busy-waits p_spin_s seconds of wall time, so that
// in the real-time target it completes after its next release (a deadline miss). Any other
// release returns at once; in logical time the wait delays only the wall clock. Its output is
// p_spin_s, so that the trace shows the task's T1 action setting it to 0.
// orc declares before this body: Robot::Vec in_q (rad); double out_busy (s); double p_spin_at,
// p_spin_s (s).
int compute(orc::Micros t_us) noexcept {
  out_busy = p_spin_s + 0.0 * in_q(0);
  if (t_us != static_cast<orc::Micros>(p_spin_at * 1e6 + 0.5)) return orc::kOk;
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(p_spin_s * 1e6));
  while (std::chrono::steady_clock::now() < until) {
  }
  return orc::kOk;
}
