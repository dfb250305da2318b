// orc runtime (test builds only, -DORC_COUNT_ALLOC): counts global operator new calls while
// alloc_counting() is true, from any thread (atomics: the real-time target's threads allocate,
// or not, at once). Included once, by the task's translation unit.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace orc {
inline std::atomic<bool>& alloc_counting() noexcept {
  static std::atomic<bool> on{false};
  return on;
}
inline std::atomic<std::size_t>& alloc_count() noexcept {
  static std::atomic<std::size_t> n{0};
  return n;
}
}  // namespace orc

// Not inlined: GCC would see malloc in new and free in delete at a call site and warn
// (-Wmismatched-new-delete), though the pair is consistent.
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (orc::alloc_counting().load(std::memory_order_relaxed)) orc::alloc_count().fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
