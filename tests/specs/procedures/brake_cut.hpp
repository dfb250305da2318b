// Body of CUT in brake_while_waiting.rt: raises `cut` at its first job at or after p_at (s).
// orc declares: Robot::Vec in_q (rad); double p_at (s); bool ev_cut.
bool done_ = false;

int compute(orc::Micros t_us) noexcept {
  if (!done_ && static_cast<double>(t_us) + 0.0 * in_q(0) >= p_at * 1e6) {
    done_ = true;
    ev_cut = true;
  }
  return orc::kOk;
}
