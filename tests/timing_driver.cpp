// A driver of the timed scheduler (templates/runtime/orc/timed.hpp) without a robot: the task
// set comes from the command line, so that tests/test_timing_sched.py builds it once and runs
// it on many task sets (hand-computed timelines, textbook sets, random ones against the
// response-time analysis). Usage:
//   timing_driver TIMELINE.csv HORIZON_US TICK_US [NAME PERIOD OFFSET LO HI PROC RANK]...
// Prints one line "miss NAME T_US" per deadline miss, then "done".
#include <array>
#include <cstdio>
#include <cstdlib>

#include "orc/timed.hpp"

namespace {
constexpr int kMax = 12;  // modules; unused slots are instantaneous jobs released once
constexpr int kProcs = 4;
std::array<orc::TimedModule, kMax> g_mods{};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || (argc - 4) % 7 != 0 || (argc - 4) / 7 > kMax) {
    std::fprintf(stderr, "usage: %s TIMELINE HORIZON_US TICK_US [NAME PERIOD OFFSET LO HI PROC RANK]...\n", argv[0]);
    return 2;
  }
  const int n = (argc - 4) / 7;
  const orc::Micros horizon = std::atoll(argv[2]), tick = std::atoll(argv[3]);
  for (int i = 0; i < kMax; ++i) {
    if (i < n) {
      char** a = argv + 4 + 7 * i;
      g_mods[i] = {a[0], std::atoll(a[1]), std::atoll(a[2]), std::atoll(a[3]), std::atoll(a[4]),
                   std::atoi(a[5]), std::atoi(a[6])};
    } else {
      g_mods[i] = {"unused", horizon + tick, 0, 0, 0, 0, kMax + i};
    }
  }
  static orc::TimedScheduler<kMax, kProcs, 0> sched(g_mods, {});
  if (!sched.open_timeline(argv[1])) return 3;
  int reactions = 0;
  auto start = [&](int, orc::Micros) noexcept {};
  auto finish = [&](int, orc::Micros) noexcept {};
  auto miss = [&](int i, orc::Micros t) noexcept -> bool {
    std::printf("miss %s %lld\n", g_mods[i].name, static_cast<long long>(t));
    return false;
  };
  auto react = [&](orc::Micros) noexcept { ++reactions; };
  auto hooks = orc::timed_hooks(start, finish, miss, react);
  for (orc::Micros t = 0; t <= horizon; t += tick) {
    sched.advance(t, hooks);
    sched.tick(t, hooks);
  }
  std::printf("done %d\n", reactions);
  return sched.close_timeline() ? 0 : 3;
}
