// Body of A, R and S in tests/specs/rt_sync.rt: the largest lag of the k it reads behind the
// number of W's job of the same release (t / 10 ms + 1).
// orc declares: double in_k, out_lag.
int compute(orc::Micros t_us) noexcept {
  const double lag = static_cast<double>(t_us / 10000 + 1) - in_k;
  if (lag > out_lag) out_lag = lag;
  return orc::kOk;
}
