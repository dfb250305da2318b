// Test driver of templates/runtime/orc/rt.hpp (tests/test_rt_runtime.py): a chain of periodic
// "module" threads released by clock_nanosleep on absolute instants, each reading the latest
// value of the one before it through a triple buffer and sending events through its own SPSC
// queue to an "automaton" thread, and a "plant" thread at 1 ms reading the last module.
// Every value is a block whose words all hold the same sequence number, so a torn read shows.
// usage: rt_driver SECONDS EVENT_EVERY PERIOD_US... ; prints one line per fact.
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "orc/rt.hpp"

namespace {

constexpr int kMaxModules = 8;
constexpr int kQueue = 4096;  // 4 s of events at 1 kHz: an automaton thread starved that long

struct Block {
  std::array<long, 32> word{};  // all equal to the writer's job number
};

struct Event {
  int module = 0;
  long job = 0;
};

struct Module {
  int index = 0;
  orc::Micros period_us = 0;
  orc::rt::PeriodicStats stats;
  orc::rt::TripleBuffer<Block>* in = nullptr;  // the previous module's value (null: none)
  orc::rt::TripleBuffer<Block> out;
  orc::rt::SpscQueue<Event, kQueue> events;
  long pushed = 0, lost = 0, torn = 0, backwards = 0, last_seen = -1;
  pthread_t th{};
  bool fifo = false;
};

std::array<Module, kMaxModules> g_mod;
int g_n = 0;
long g_every = 1;
orc::Micros g_t0 = 0, g_end = 0;
std::atomic<bool> g_stop{false};
std::atomic<int> g_running{0};

/// One read of a triple buffer: torn when the words differ, backwards when older than before.
void check_read(orc::rt::TripleBuffer<Block>& tb, long& last, long& torn, long& backwards) noexcept {
  Block b;
  tb.read(b);
  for (long w : b.word) torn += w != b.word[0];
  backwards += b.word[0] < last;
  last = b.word[0];
}

void* module_body(void* arg) {
  Module& m = *static_cast<Module*>(arg);
  orc::rt::run_periodic(g_t0, m.period_us, 0, g_end, g_stop, m.stats, [&](long k, orc::Micros) noexcept {
    if (m.in != nullptr) check_read(*m.in, m.last_seen, m.torn, m.backwards);
    Block b;
    b.word.fill(k);
    m.out.write(b);
    if (k % g_every == 0) {
      if (m.events.push(Event{m.index, k})) ++m.pushed;
      else ++m.lost;
    }
  });
  g_running.fetch_sub(1, std::memory_order_acq_rel);
  return nullptr;
}

struct Automaton {
  std::array<long, kMaxModules> received{}, last{}, disorder{};
  pthread_t th{};
  bool fifo = false;
} g_atr;

void drain() noexcept {
  for (int i = 0; i < g_n; ++i) {
    Event e;
    while (g_mod[i].events.pop(e)) {
      ++g_atr.received[i];
      g_atr.disorder[i] += e.job < g_atr.last[i] || e.module != i;
      g_atr.last[i] = e.job + 1;
    }
  }
}

void* automaton_body(void*) {
  // Polls every 200 us until every module thread has ended, then drains what is left.
  while (g_running.load(std::memory_order_acquire) > 0) {
    drain();
    orc::rt::sleep_until(orc::rt::now_us() + 200);
  }
  drain();
  return nullptr;
}

struct Plant {
  orc::rt::PeriodicStats stats;
  long last = -1, torn = 0, backwards = 0;
  pthread_t th{};
  bool fifo = false;
} g_plant;

void* plant_body(void*) {
  orc::rt::run_periodic(g_t0, 1000, 0, g_end, g_stop, g_plant.stats, [&](long, orc::Micros) noexcept {
    check_read(g_mod[g_n - 1].out, g_plant.last, g_plant.torn, g_plant.backwards);
  });
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return 2;
  const double seconds = std::atof(argv[1]);
  g_every = std::atol(argv[2]);
  g_n = argc - 3 > kMaxModules ? kMaxModules : argc - 3;
  const auto horizon = static_cast<orc::Micros>(seconds * 1e6);
  for (int i = 0; i < g_n; ++i) {
    Module& m = g_mod[i];
    m.index = i;
    m.period_us = std::atol(argv[3 + i]);
    m.in = i > 0 ? &g_mod[i - 1].out : nullptr;
    m.out.reset(Block{});
    m.stats.jitter.reserve(horizon / m.period_us + 2);  // before any thread starts
  }
  g_plant.stats.jitter.reserve(horizon / 1000 + 2);
  g_t0 = orc::rt::now_us() + 20000;  // every thread exists before the first release
  g_end = g_t0 + horizon;
  g_running.store(g_n);
  bool all_fifo = true;
  for (int i = 0; i < g_n; ++i) {
    if (orc::rt::start_thread(g_mod[i].th, module_body, &g_mod[i], orc::rt::fifo_priority(i, g_n), g_mod[i].fifo)) return 3;
    all_fifo &= g_mod[i].fifo;
  }
  if (orc::rt::start_thread(g_plant.th, plant_body, nullptr, orc::rt::fifo_priority(-1, g_n), g_plant.fifo)) return 3;
  if (orc::rt::start_thread(g_atr.th, automaton_body, nullptr, orc::rt::fifo_priority(g_n, g_n), g_atr.fifo)) return 3;
  for (int i = 0; i < g_n; ++i) pthread_join(g_mod[i].th, nullptr);
  pthread_join(g_plant.th, nullptr);
  pthread_join(g_atr.th, nullptr);
  std::printf("fifo %d\n", all_fifo && g_plant.fifo && g_atr.fifo ? 1 : 0);
  for (int i = 0; i < g_n; ++i) {
    Module& m = g_mod[i];
    auto& j = m.stats.jitter;
    std::printf("module %d releases %ld misses %ld skipped %ld count %ld pushed %ld lost %ld received %ld disorder %ld torn %ld backwards %ld "
                "p50 %lld p99 %lld max %lld\n",
                i, m.stats.releases, m.stats.misses, m.stats.skipped, j.count(), m.pushed, m.lost, g_atr.received[i], g_atr.disorder[i], m.torn,
                m.backwards, static_cast<long long>(j.quantile(0.5)), static_cast<long long>(j.quantile(0.99)),
                static_cast<long long>(j.quantile(1.0)));
  }
  std::printf("plant releases %ld torn %ld backwards %ld max %lld\n", g_plant.stats.releases, g_plant.torn,
              g_plant.backwards, static_cast<long long>(g_plant.stats.jitter.quantile(1.0)));
  std::printf("done\n");
  return 0;
}
