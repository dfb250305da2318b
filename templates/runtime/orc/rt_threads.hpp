// orc runtime: the real-time target's threads as a table (docs/timing.md "Real-time target"):
// what each module thread carries (its release counts, its queues to and from the automaton,
// its event counts, where it ran), their start-up before logical instant 0, and their part of
// summary.json after the run. Parameterised by the tables the generated task.cpp emits
// (kModuleNames, kModuleFifo, kModuleProcessor, kProcessorNames). Header-only, noexcept.
#pragma once
#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>

#include "rt.hpp"
#include "rt_log.hpp"
#include "run.hpp"

namespace orc::rt {

/// One thread's ends of the automaton's links (Q messages each way) and its counts. A module
/// thread's, or the plant's (its fault guards' events; it takes no commands).
template <int Q>
struct ModuleThread {
  PeriodicStats stats;
  SpscQueue<EventMsg, Q> events;  // to the automaton
  SpscQueue<int, Q> commands;     // from the automaton
  long emitted = 0, received = 0, lost = 0, warnings = 0, waited = 0;
  pthread_t th{};
  bool fifo = false;
  int cpu = -1;      // the CPU it is pinned to (its declared processor's), -1: not pinned
  long off_cpu = 0;  // jobs that ran on another CPU (sched_getcpu)
};

/// The module threads' constant tables, as task.cpp emits them (index: the job's).
struct ModuleTable {
  int jobs;
  const char* const* name;
  const int* fifo_priority;
  const int* processor;  // index into processor_name
  const char* const* processor_name;
};

/// Events a thread raised at logical instant t, to the automaton (counted lost on a full queue).
template <int Q>
void send_events(ModuleThread<Q>& m, Micros t, EventMask mask) noexcept {
  m.emitted += __builtin_popcountll(mask);
  if (!m.events.push(EventMsg{t, mask})) m.lost += __builtin_popcountll(mask);
}

/// Creates module thread i running body(i) for every job, SCHED_FIFO at its priority where
/// permitted; with `pin`, each pinned to its declared processor's CPU before instant 0 (every
/// job runs pinned). Not by default: on a machine shared with other work, a module overrunning
/// on a pinned CPU delays every module pinned with it, where floating threads move to a free
/// CPU. False (the error printed) when a thread cannot be created; `fifo`: all got SCHED_FIFO.
template <int Q, std::size_t J>
bool start_modules(std::array<ModuleThread<Q>, J>& mods, const ModuleTable& table, void* (*body)(void*), bool pin,
                   bool& fifo) noexcept {
  fifo = true;
  for (int i = 0; i < table.jobs; ++i) {
    ModuleThread<Q>& m = mods[static_cast<std::size_t>(i)];
    if (start_thread(m.th, body, reinterpret_cast<void*>(static_cast<std::intptr_t>(i)), table.fifo_priority[i], m.fifo) != 0) {
      std::fprintf(stderr, "orc: error: cannot create the thread of module %s\n", table.name[i]);
      return false;
    }
    fifo &= m.fifo;
    if (pin) m.cpu = pin_thread(m.th, table.processor[i]);
  }
  return true;
}

/// The automaton thread's loop: released every `tick` at `offset` after each instant until
/// `end_us` or `stop`, each release a drain(); then, the module threads possibly finishing a
/// job, a drain every tick until `modules_done`, and drains until one takes nothing (the
/// queues' last events). drain() returns whether it took anything.
template <class Drain>
void run_automaton(Micros t0_us, Micros tick_us, Micros offset_us, Micros end_us, const std::atomic<bool>& stop,
                   const std::atomic<bool>& modules_done, PeriodicStats& st, Drain&& drain) noexcept {
  run_periodic(t0_us, tick_us, offset_us, end_us, stop, st, [&](long, Micros) noexcept { drain(); });
  while (!modules_done.load(std::memory_order_acquire)) {
    drain();
    sleep_until(now_us() + tick_us);
  }
  while (drain()) {
  }
}

/// p50, p99 and max of a thread's release lateness (us), for summary.json.
inline void jitter_entry(JsonWriter& j, const char* name, PeriodicStats& st) noexcept {
  const double q[3] = {double(st.jitter.quantile(0.5)), double(st.jitter.quantile(0.99)), double(st.jitter.quantile(1.0))};
  j.nums(name, q, 3);
}

/// summary.json's per-thread part, after the threads have ended: policy, lateness, misses,
/// skipped and run releases (the plant's last), placement, waits, events emitted and
/// received, and the totals (lost: the queues' and the log's; out_of_order: instants the
/// automaton delivered after a later one; rows: the trace's).
template <int Q, std::size_t J>
void write_thread_facts(JsonWriter& j, std::array<ModuleThread<Q>, J>& mods, const ModuleTable& table,
                        const char* plant_name, ModuleThread<Q>& plant, bool fifo, long log_overflow,
                        long out_of_order, long rows) noexcept {
  const int n = table.jobs;
  j.str("scheduling", fifo ? "SCHED_FIFO" : "default (SCHED_FIFO not permitted)");
  j.begin("release_jitter_us");  // per thread: p50, p99, max of (wake-up - release instant)
  for (int i = 0; i < n; ++i) jitter_entry(j, table.name[i], mods[static_cast<std::size_t>(i)].stats);
  jitter_entry(j, plant_name, plant.stats);
  j.end();
  j.begin("deadline_misses");  // jobs completing after their next release
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].stats.misses);
  j.integer(plant_name, plant.stats.misses);
  j.end();
  j.begin("skipped_releases");
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].stats.skipped);
  j.integer(plant_name, plant.stats.skipped);
  j.end();
  j.begin("releases");
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].stats.releases);
  j.integer(plant_name, plant.stats.releases);
  j.end();
  j.begin("processors");  // per module: its declared processor, the CPU it was pinned to (-1: not pinned), jobs elsewhere
  for (int i = 0; i < n; ++i) {
    const ModuleThread<Q>& m = mods[static_cast<std::size_t>(i)];
    j.begin(table.name[i]);
    j.str("declared", table.processor_name[table.processor[i]]);
    j.integer("cpu", m.cpu);
    j.integer("off_cpu_jobs", m.off_cpu);
    j.end();
  }
  j.end();
  j.begin("waited_releases");  // jobs not run: an earlier producer had not published yet
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].waited);
  j.end();
  j.begin("events_emitted");  // by each module's observers, counted in its thread
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].emitted);
  j.integer(plant_name, plant.emitted);  // its fault guards
  j.end();
  j.begin("events_received");  // by the automaton thread
  for (int i = 0; i < n; ++i) j.integer(table.name[i], mods[static_cast<std::size_t>(i)].received);
  j.integer(plant_name, plant.received);
  j.end();
  long lost = log_overflow + plant.lost, warnings = 0;
  for (int i = 0; i < n; ++i) {
    lost += mods[static_cast<std::size_t>(i)].lost;
    warnings += mods[static_cast<std::size_t>(i)].warnings;
  }
  j.integer("events_lost", lost);
  j.integer("instants_out_of_order", out_of_order);
  j.integer("trace_rows", rows);
  j.integer("warnings", static_cast<int>(warnings));
}

}  // namespace orc::rt
