// The allocation counter of ORC_COUNT_ALLOC builds (templates/runtime/orc/alloc_count.hpp) counts
// every operator new of every thread (tests/test_realtime_threads.py): two threads allocate and
// free 10000 ints each while counting; it prints the count (20000 when none is lost).
#include "orc/alloc_count.hpp"
#include <atomic>
#include <cstdio>
#include <thread>
thread_local int* volatile g_sink = nullptr;  // per thread; volatile: the allocations are not elided
std::atomic<bool> g_go{false};
int main() {
  auto work = [] {
    while (!g_go.load()) {}
    for (int i = 0; i < 10000; ++i) { g_sink = new int(i); delete g_sink; }
  };
  std::thread a(work), b(work);
  orc::alloc_counting() = true;
  g_go = true;
  a.join(); b.join();
  orc::alloc_counting() = false;
  std::printf("%zu\n", orc::alloc_count().load());
}
