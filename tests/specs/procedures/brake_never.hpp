// Body of NEVER in brake_while_waiting.rt: never raises `ready` (Wait's pre-condition).
// orc declares: Robot::Vec in_q (rad); bool ev_ready.
int compute(orc::Micros /*t_us*/) noexcept {
  ev_ready = !in_q.allFinite();  // false: the state stays finite
  return orc::kOk;
}
