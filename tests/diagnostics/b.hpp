// Body of a user module in the diagnostics fixtures: does nothing.
int compute(orc::Micros) noexcept { return orc::kOk; }
