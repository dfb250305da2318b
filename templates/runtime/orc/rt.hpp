// orc runtime: the real-time target's primitives (docs/timing.md "Real-time
// target"). Module tasks become POSIX threads released at absolute instants by
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) (no drift: a late release does not shift the
// next ones); SCHED_FIFO with the task's priorities where permitted, the default policy
// otherwise (the caller says so). Ports are lock-free: a triple buffer for latest-value links
// (the writer never waits, the reader gets the latest complete value, never a torn one) and a
// bounded single-producer single-consumer queue for events. Every buffer is sized before the
// threads start; nothing is allocated while they run.
#pragma once
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <memory>

#include "types.hpp"

namespace orc::rt {

/// Latest-value link: three slots; the writer fills its back slot then swaps it with the
/// middle one (marking it fresh); the reader swaps its front slot with a fresh middle one.
template <class T>
class TripleBuffer {
 public:
  void write(const T& v) noexcept {
    slot_[back_] = v;
    const unsigned char old = middle_.exchange(static_cast<unsigned char>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }
  /// The latest value written (or the initial one); true when it is new since the last read.
  bool read(T& out) noexcept {
    bool fresh = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (fresh) {
      const unsigned char old = middle_.exchange(static_cast<unsigned char>(front_), std::memory_order_acq_rel);
      front_ = old & kIndex;
    }
    out = slot_[front_];
    return fresh;
  }
  void reset(const T& v) noexcept {  // before the threads start
    for (T& s : slot_) s = v;
  }
  /// A value written and not yet read (the reader's async/sync wait; the writer's sync/sync one).
  bool fresh() const noexcept { return (middle_.load(std::memory_order_acquire) & kFresh) != 0; }

 private:
  static constexpr unsigned char kFresh = 4, kIndex = 3;
  std::array<T, 3> slot_{};
  alignas(64) std::atomic<unsigned char> middle_{1};
  alignas(64) unsigned char back_ = 0;   // the writer's
  alignas(64) unsigned char front_ = 2;  // the reader's
};

/// Waits until ready() (polling every 20 us of sleep, so a thread of the same CPU can run) or
/// until `stop`; returns ready(). A synchronised link's wait: bounded by the end of the run.
template <class Ready>
bool wait_until(const std::atomic<bool>& stop, Ready&& ready) noexcept {
  const timespec pause{0, 20000};
  while (!ready()) {
    if (stop.load(std::memory_order_acquire)) return false;
    nanosleep(&pause, nullptr);
  }
  return true;
}

/// Events to the automaton thread: bounded, single producer, single consumer, ordered. A push
/// on a full queue fails (the caller counts it as a lost event).
template <class T, int N>
class SpscQueue {
  static_assert(N > 0 && (N & (N - 1)) == 0, "capacity: a power of two");

 public:
  bool push(const T& v) noexcept {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= static_cast<std::uint64_t>(N)) return false;
    buf_[h & (N - 1)] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& out) noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = buf_[t & (N - 1)];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

 private:
  std::array<T, N> buf_{};
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

inline Micros now_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Micros>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

/// Sleeps until the absolute CLOCK_MONOTONIC instant t_us (through signals).
inline void sleep_until(Micros t_us) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1000000);
  ts.tv_nsec = static_cast<long>((t_us % 1000000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// Release lateness of one periodic thread (us, actual wake-up minus its release instant),
/// preallocated for `capacity` releases; percentiles computed after the run.
class JitterLog {
 public:
  void reserve(long capacity) { buf_.reset(new Micros[static_cast<std::size_t>(capacity > 0 ? capacity : 1)]); cap_ = capacity; }
  void add(Micros late_us) noexcept {
    if (n_ < cap_) buf_[static_cast<std::size_t>(n_++)] = late_us;
  }
  long count() const noexcept { return n_; }
  /// The q-quantile (0..1, nearest rank) of the recorded lateness; sorts the log (after the run).
  Micros quantile(double q) noexcept {
    if (n_ == 0) return -1;
    std::sort(buf_.get(), buf_.get() + n_);
    long k = static_cast<long>(q * static_cast<double>(n_) + 0.999999) - 1;
    k = std::clamp(k, 0L, n_ - 1);
    return buf_[static_cast<std::size_t>(k)];
  }

 private:
  std::unique_ptr<Micros[]> buf_;
  long cap_ = 0, n_ = 0;
};

/// A thread created before the loop starts; SCHED_FIFO at `fifo_priority` (1..99) when the
/// system permits it. Returns 0, or the error of pthread_create; `fifo` says which policy.
inline int start_thread(pthread_t& th, void* (*body)(void*), void* arg, int fifo_priority, bool& fifo) noexcept {
  const int rc = pthread_create(&th, nullptr, body, arg);
  if (rc != 0) return rc;
  sched_param sp{};
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  sp.sched_priority = std::clamp(fifo_priority, lo, hi);
  fifo = pthread_setschedparam(th, SCHED_FIFO, &sp) == 0;  // EPERM without privileges
  return 0;
}

/// The CPUs this process may run on (sched_getaffinity), in increasing order; their count.
inline int allowed_cpus(std::array<int, CPU_SETSIZE>& cpus) noexcept {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return 0;
  int n = 0;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed)) cpus[static_cast<std::size_t>(n++)] = c;
  return n;
}

/// Pins thread `th` to the CPU of the task's declared processor number `processor` (its index
/// in `processors`): the processor-th allowed CPU, modulo their count (more declared processors
/// than CPUs share them). Returns that CPU, or -1 when the system refuses.
inline int pin_thread(pthread_t th, int processor) noexcept {
  std::array<int, CPU_SETSIZE> cpus{};
  const int n = allowed_cpus(cpus);
  if (n == 0) return -1;
  const int cpu = cpus[static_cast<std::size_t>(processor % n)];
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  return pthread_setaffinity_np(th, sizeof one, &one) == 0 ? cpu : -1;
}

/// Counts of one periodic thread: releases run; deadline misses (jobs completing after their
/// next release, the implicit deadline); releases skipped because the job before them was still
/// running (those before the end of the run); its lateness log.
struct PeriodicStats {
  long releases = 0, misses = 0, skipped = 0;
  JitterLog jitter;
};

/// The loop of one periodic thread: job k is released at t0 + offset + k period (absolute, us)
/// until `end_us` or `stop`; body(k, release_us) runs the job. A late job makes the thread skip
/// the releases it overran (the next job starts at its own release), unless `catch_up` (a
/// simulated plant, whose time must advance by one step per release): then the overdue
/// releases run at once, each late by what it waited. A deadline miss also calls
/// on_miss(k, overrun_release_us) after the late job, with the first release it overran (a
/// module's `M.deadline_miss` event). No allocation.
template <class Body, class Miss>
void run_periodic(Micros t0_us, Micros period_us, Micros offset_us, Micros end_us, const std::atomic<bool>& stop,
                  PeriodicStats& st, Body&& body, Miss&& on_miss, bool catch_up) noexcept {
  const long last = (end_us - t0_us - offset_us + period_us - 1) / period_us;  // releases before end_us
  for (long k = 0; k < last && !stop.load(std::memory_order_acquire);) {
    const Micros release = t0_us + offset_us + k * period_us;
    sleep_until(release);
    st.jitter.add(now_us() - release);
    ++st.releases;
    body(k, release);
    const Micros done = now_us();
    const long after = catch_up ? k + 1 : (done - t0_us - offset_us) / period_us + 1;  // the first release after done
    const long next = std::max(after, k + 1);
    if (done > release + period_us) {
      ++st.misses;
      on_miss(k, release + period_us);
    }
    st.skipped += std::min(next, last) - (k + 1);
    k = next;
  }
}

template <class Body>
void run_periodic(Micros t0_us, Micros period_us, Micros offset_us, Micros end_us, const std::atomic<bool>& stop,
                  PeriodicStats& st, Body&& body, bool catch_up = false) noexcept {
  run_periodic(t0_us, period_us, offset_us, end_us, stop, st, body, [](long, Micros) noexcept {}, catch_up);
}

/// SCHED_FIFO priorities from ranks (0 first): the plant above every module, then by rank.
constexpr int fifo_priority(int rank, int modules) noexcept { return 10 + (modules - rank); }

/// orc::EventLinks shared by threads: the writer's thread posts latch k (release), the reader's
/// takes it (acquire: what the writer wrote before the post is visible), each exactly once.
template <int N>
struct AtomicEventLinks {
  std::array<std::atomic<bool>, N> pending{};
  void post(int k) noexcept { pending[static_cast<std::size_t>(k)].store(true, std::memory_order_release); }
  bool take(int k) noexcept { return pending[static_cast<std::size_t>(k)].exchange(false, std::memory_order_acq_rel); }
};

}  // namespace orc::rt
