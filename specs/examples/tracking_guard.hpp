// Body of the user observer GUARD of tracking_guard.rt (docs/simulation.md, "User modules").
// orc includes this file inside the struct it generates, after the members:
//   orc::Vec6 in_e;          the task error e of TF (input port `in e: vec6`)
//   double p_threshold;      the parameter `threshold` (tunable)
//   bool ev_track_err;       set it to raise `track_err` at this instant (orc clears it first)
// Raised once, on entering the region ||e|| > threshold.
bool above_ = false;

int compute(orc::Micros /*t_us*/) noexcept {
  const bool now = in_e.norm() > p_threshold;
  if (now && !above_) ev_track_err = true;
  above_ = now;
  return orc::kOk;
}
