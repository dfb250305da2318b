// orc runtime (test builds only, -DORC_COUNT_ALLOC): counts global operator new calls while
// alloc_counting() is true. Included once, by the task's translation unit.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>

namespace orc {
inline bool& alloc_counting() noexcept {
  static bool on = false;
  return on;
}
inline std::size_t& alloc_count() noexcept {
  static std::size_t n = 0;
  return n;
}
}  // namespace orc

// Not inlined: GCC would see malloc in new and free in delete at a call site and warn
// (-Wmismatched-new-delete), though the pair is consistent.
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (orc::alloc_counting()) ++orc::alloc_count();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
