// A driver of the timed scheduler (templates/runtime/orc/timed.hpp) without a robot: the task
// set comes from the command line, so that tests/test_timing_sched.py builds it once and runs
// it on many task sets (hand-computed timelines, textbook sets, random ones against the
// response-time analysis). Usage:
//   timing_driver TIMELINE.csv HORIZON_US TICK_US [NAME PERIOD OFFSET LO HI PROC RANK]...
//                 [link WRITER READER KIND]...   (module indices, KIND as orc::LinkKind)
// Prints one line "miss NAME T_US" per deadline miss, then "done".
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "orc/timed.hpp"

namespace {
constexpr int kMax = 12;  // modules; unused slots are instantaneous jobs released once
constexpr int kProcs = 4;
constexpr int kLinks = 4;
std::array<orc::TimedModule, kMax> g_mods{};
}  // namespace

int main(int argc, char** argv) {
  int n = 0, links = 0;
  std::array<orc::TimedLink, kLinks> link{};
  for (auto& l : link) l = {kMax - 2, kMax - 1, orc::kFirst};  // between two unused slots: inert
  int i = 4;
  for (; i + 6 < argc && std::strcmp(argv[i], "link") != 0 && n < kMax - 2; i += 7, ++n) {
    char** a = argv + i;
    g_mods[n] = {a[0], std::atoll(a[1]), std::atoll(a[2]), std::atoll(a[3]), std::atoll(a[4]),
                 std::atoi(a[5]), std::atoi(a[6])};
  }
  for (; i + 3 < argc && std::strcmp(argv[i], "link") == 0 && links < kLinks; i += 4, ++links)
    link[links] = {std::atoi(argv[i + 1]), std::atoi(argv[i + 2]), std::atoi(argv[i + 3])};
  if (argc < 4 || i != argc) {
    std::fprintf(stderr, "usage: %s TIMELINE HORIZON_US TICK_US [NAME PERIOD OFFSET LO HI PROC RANK]... "
                         "[link W R KIND]...\n", argv[0]);
    return 2;
  }
  const orc::Micros horizon = std::atoll(argv[2]), tick = std::atoll(argv[3]);
  for (int k = n; k < kMax; ++k) g_mods[k] = {"unused", horizon + tick, 0, 0, 0, 0, kMax + k};
  static orc::TimedScheduler<kMax, kProcs, kLinks> sched(g_mods, link);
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
