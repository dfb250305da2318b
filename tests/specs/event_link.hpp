// Body of TICK (tests/specs/event_link.rt): raises `pulse` at its jobs k = stride - 1,
// 2 stride - 1, ... (every job for stride 1).
// orc declares: bool out_pulse (cleared before each job); double p_stride.
long job_ = 0;

int compute(orc::Micros /*t_us*/) noexcept {
  out_pulse = job_ % static_cast<long>(p_stride) == static_cast<long>(p_stride) - 1;
  ++job_;
  return orc::kOk;
}
