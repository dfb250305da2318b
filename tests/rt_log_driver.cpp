// Drives the real-time target's runtime library (templates/runtime/orc/rt_log.hpp, rt_threads.hpp)
// from a script on stdin, one command a line, for tests/test_rt_log.py, which computes what each
// answer must be on its own:
//   log CAP                       a fresh EventLog of capacity CAP
//   add T NAME                    EventLog::add
//   sort                          EventLog::sort_by_instant, then "entry T NAME" lines, "overflow N"
//   msg THREAD T MASK             a message queued by thread THREAD (0 .. 3; 3: the plant)
//   drain                         InstantSorter<4>::drain over the 4 queues: "deliver THREAD MASK T",
//                                 "react T" lines, then "taken 0|1"; "out_of_order N" at the end
//   row T STATE                   a trace row at instant T (columns: T and 2 T)
//   trace PATH MAX_BYTES          write_trace of the rows and the sorted log; "rows N ok 0|1"
//   summary PATH                  write_thread_facts of two module threads and a plant with fixed
//                                 counts (send_events from each), then j.close()
//   automaton TICK OFFSET SPAN BACKLOG  run_automaton in a thread over SPAN us from 2 ms ahead; the
//                                 modules "end" after it; drain() takes one of BACKLOG messages
//                                 per call once they have ended: "automaton releases R skipped K
//                                 drains D left L"
#include <array>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "orc/rt_log.hpp"
#include "orc/rt_threads.hpp"

namespace {

constexpr int kThreads = 4;
constexpr int kColumns = 2;

struct FakeQueues {  // the SPSC queues' role: FIFO per thread
  std::array<std::vector<orc::rt::EventMsg>, kThreads> q;
  std::array<std::size_t, kThreads> head{};
  bool pop(int i, orc::rt::EventMsg& m) {
    auto& v = q[static_cast<std::size_t>(i)];
    std::size_t& h = head[static_cast<std::size_t>(i)];
    if (h == v.size()) return false;
    m = v[h++];
    return true;
  }
};

void summary(const char* path) {
  static std::array<orc::rt::ModuleThread<8>, 2> mods;
  static orc::rt::ModuleThread<8> plant;
  const char* const names[] = {"A", "B"};
  const int fifo[] = {12, 11};
  const int processor[] = {1, 0};
  const char* const processors[] = {"cpu0", "cpu1"};
  const orc::rt::ModuleTable table{2, names, fifo, processor, processors};
  for (int i = 0; i < 2; ++i) {
    auto& m = mods[static_cast<std::size_t>(i)];
    m.stats.jitter.reserve(4);
    for (int k = 1; k <= 3; ++k) m.stats.jitter.add(10 * k + i);  // 10 20 30 (A), 11 21 31 (B)
    m.stats.releases = 3 + i;
    m.stats.misses = i;
    m.stats.skipped = 2 * i;
    m.waited = 5 + i;
    m.warnings = 7 + i;
    m.cpu = i - 1;
    m.off_cpu = 3 * i;
  }
  plant.stats.jitter.reserve(2);
  plant.stats.jitter.add(4);
  plant.stats.releases = 9;
  // A: 2 events (mask 0b101), B: 10 messages of 1 event on a queue of 8 (2 lost), plant: 1
  orc::rt::send_events(mods[0], 0, 5);
  for (int k = 0; k < 10; ++k) orc::rt::send_events(mods[1], k, 1);
  orc::rt::send_events(plant, 0, 8);
  mods[0].received = 2;
  mods[1].received = 8;
  plant.received = 1;
  orc::JsonWriter j;
  if (!j.open(path)) return;
  orc::rt::write_thread_facts(j, mods, table, "P", plant, false, 4, 6, 11);
  std::cout << "closed " << j.close() << "\n";
}

void automaton(orc::Micros tick, orc::Micros offset, orc::Micros span, long backlog) {
  std::atomic<bool> stop{false}, modules_done{false};
  std::atomic<long> left{backlog}, drains{0};
  orc::rt::PeriodicStats st;
  st.jitter.reserve(span / tick + 2);
  const orc::Micros t0 = orc::rt::now_us() + 2000;
  std::thread th([&] {
    orc::rt::run_automaton(t0, tick, offset, t0 + span + 1, stop, modules_done, st, [&]() noexcept {
      ++drains;
      if (!modules_done.load() || left.load() == 0) return false;
      --left;
      return true;
    });
  });
  orc::rt::sleep_until(t0 + span + 3 * tick);  // the periodic part has ended: the modules end now
  modules_done.store(true);
  th.join();
  std::cout << "automaton releases " << st.releases << " skipped " << st.skipped << " drains " << drains.load()
            << " left " << left.load() << "\n";
}

}  // namespace

int main() {
  orc::rt::EventLog log;
  FakeQueues queues;
  orc::rt::InstantSorter<4> sorter;
  std::vector<orc::rt::TraceRow<kColumns>> rows;
  std::vector<std::string> names;  // the log keeps pointers: the names live here
  names.reserve(100000);
  std::string cmd;
  while (std::cin >> cmd) {
    if (cmd == "log") {
      long cap;
      std::cin >> cap;
      log.reserve(cap);
    } else if (cmd == "add") {
      long long t;
      std::string name;
      std::cin >> t >> name;
      names.push_back(name);
      log.add(t, names.back().c_str());
    } else if (cmd == "sort") {
      log.sort_by_instant();
      for (long k = 0; k < log.size(); ++k) std::cout << "entry " << log.t(k) << " " << log.name(k) << "\n";
      std::cout << "overflow " << log.overflow() << "\n";
    } else if (cmd == "msg") {
      int th;
      long long t;
      unsigned long long mask;
      std::cin >> th >> t >> mask;
      queues.q[static_cast<std::size_t>(th)].push_back(orc::rt::EventMsg{t, mask});
    } else if (cmd == "drain") {
      const bool taken = sorter.drain(
          kThreads, [&](int i, orc::rt::EventMsg& m) { return queues.pop(i, m); },
          [](int th, orc::rt::EventMask mask, orc::Micros t) { std::cout << "deliver " << th << " " << mask << " " << t << "\n"; },
          [](orc::Micros t) { std::cout << "react " << t << "\n"; });
      std::cout << "taken " << taken << "\n";
    } else if (cmd == "row") {
      long long t;
      std::string state;
      std::cin >> t >> state;
      names.push_back(state);
      orc::rt::TraceRow<kColumns> r;
      r.v = {double(t), 2.0 * double(t)};
      r.state = names.back().c_str();
      r.t = t;
      rows.push_back(r);
    } else if (cmd == "trace") {
      std::string path;
      long long max_bytes;
      std::cin >> path >> max_bytes;
      const char* const columns[kColumns] = {"t", "twice"};
      long n = static_cast<long>(rows.size());
      const bool ok = orc::rt::write_trace(path.c_str(), columns, rows.data(), n, log, max_bytes);
      std::cout << "rows " << n << " ok " << ok << "\n";
    } else if (cmd == "automaton") {
      long long tick, offset, span;
      long backlog;
      std::cin >> tick >> offset >> span >> backlog;
      automaton(tick, offset, span, backlog);
    } else if (cmd == "summary") {
      std::string path;
      std::cin >> path;
      summary(path.c_str());
    } else {
      std::cerr << "unknown command " << cmd << "\n";
      return 2;
    }
  }
  std::cout << "out_of_order " << sorter.out_of_order() << "\n";
  return 0;
}
