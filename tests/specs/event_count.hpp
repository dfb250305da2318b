// Body of COUNT (tests/specs/event_link.rt): counts the jobs that see its event input `go`.
// orc declares: bool in_go (the event connection's latch, taken at the job's start); double out_n.
int compute(orc::Micros /*t_us*/) noexcept {
  if (in_go) out_n += 1.0;
  return orc::kOk;
}
