// orc runtime: the real-time target's events after they leave their threads (docs/timing.md
// "Real-time target"): the messages a module or the plant thread sends the automaton, the
// automaton's grouping of them by logical instant, its log of what it received and emitted,
// and the trace written from that log after the run. Header-only; the log and the rows are
// sized before the threads start, nothing here allocates while they run.
#pragma once
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <utility>

#include "csv.hpp"
#include "types.hpp"

namespace orc::rt {

using EventMask = std::uint64_t;  // bit b: a thread's b-th event (orc/codegen/realtime.py MAX_EVENT_BITS)

/// Events one thread raised at logical instant t.
struct EventMsg {
  Micros t = 0;
  EventMask mask = 0;
};

/// The automaton's log of the events it received and emitted: (logical t, name), for the
/// trace's events column and summary.json's lost count; its capacity reserved before the run.
class EventLog {
 public:
  void reserve(long capacity) {
    t_.reset(new Micros[static_cast<std::size_t>(capacity > 0 ? capacity : 1)]);
    name_.reset(new const char*[static_cast<std::size_t>(capacity > 0 ? capacity : 1)]);
    cap_ = capacity;
    n_ = overflow_ = 0;
  }
  /// Logged, or counted as overflow when the log is full.
  void add(Micros at, const char* what) noexcept {
    if (n_ < cap_) {
      t_[static_cast<std::size_t>(n_)] = at;
      name_[static_cast<std::size_t>(n_++)] = what;
    } else {
      ++overflow_;
    }
  }
  /// After the run, for the trace: by instant, stable (an event that reached the automaton after
  /// a later instant, such as a deadline miss heard at the late job's end, goes to its own
  /// instant's row). Insertion sort: the log is in order but for those, and nothing allocates.
  void sort_by_instant() noexcept {
    for (long a = 1; a < n_; ++a)
      for (long b = a; b > 0 && t_[static_cast<std::size_t>(b)] < t_[static_cast<std::size_t>(b - 1)]; --b) {
        std::swap(t_[static_cast<std::size_t>(b)], t_[static_cast<std::size_t>(b - 1)]);
        std::swap(name_[static_cast<std::size_t>(b)], name_[static_cast<std::size_t>(b - 1)]);
      }
  }
  long size() const noexcept { return n_; }
  long overflow() const noexcept { return overflow_; }
  Micros t(long k) const noexcept { return t_[static_cast<std::size_t>(k)]; }
  const char* name(long k) const noexcept { return name_[static_cast<std::size_t>(k)]; }

 private:
  std::unique_ptr<Micros[]> t_;
  std::unique_ptr<const char*[]> name_;
  long n_ = 0, cap_ = 0, overflow_ = 0;
};

/// The automaton thread's reading of its queues: the messages of every thread (at most N at a
/// time), sorted by instant, stable, and delivered so that the events of one logical instant
/// react together, instants in time order.
template <int N>
class InstantSorter {
  static_assert(N > 0, "the pending table holds at least one message");

 public:
  /// Takes what pop(thread, msg) yields from `threads` threads, the last thread's first (the
  /// plant's: at one instant its guards come first, as in logical time), at most N messages;
  /// then deliver(thread, mask, t) for each, and react(t) once per instant. Returns whether
  /// anything was taken.
  template <class Pop, class Deliver, class React>
  bool drain(int threads, Pop&& pop, Deliver&& deliver, React&& react) noexcept {
    int n = 0;
    for (int s = 0; s < threads && n < N; ++s) {
      const int i = s == 0 ? threads - 1 : s - 1;
      while (n < N && pop(i, pending_[static_cast<std::size_t>(n)].msg)) pending_[static_cast<std::size_t>(n++)].thread = i;
    }
    for (int a = 1; a < n; ++a)  // insertion sort, stable (std::stable_sort may allocate)
      for (int b = a; b > 0 && at(b).msg.t < at(b - 1).msg.t; --b) std::swap(at(b), at(b - 1));
    for (int k = 0; k < n;) {
      const Micros t = at(k).msg.t;
      if (t < reacted_) ++out_of_order_;  // an instant after a later one had reacted
      reacted_ = t;
      for (; k < n && at(k).msg.t == t; ++k) deliver(at(k).thread, at(k).msg.mask, t);
      react(t);
    }
    return n > 0;
  }
  /// Instants delivered after a later one had reacted (summary.json's instants_out_of_order).
  long out_of_order() const noexcept { return out_of_order_; }

 private:
  struct Pending {
    int thread = 0;
    EventMsg msg;
  };
  Pending& at(int k) noexcept { return pending_[static_cast<std::size_t>(k)]; }
  std::array<Pending, N> pending_{};
  Micros reacted_ = -1;  // the last instant the automaton reacted at
  long out_of_order_ = 0;
};

/// One trace row the plant thread kept: C columns, the automaton's state, its logical instant.
template <int C>
struct TraceRow {
  std::array<double, C> v{};
  const char* state = "";
  Micros t = 0;
};

/// The events column of the rows after the run: each row lists the logged events of its own
/// instant, as the logical trace does (events of instants without a row are not listed); the
/// last row (the plant's instant after the end) lists every event left, a plant late at the
/// end writing its last row before the ending event's instant.
class EventColumn {
 public:
  explicit EventColumn(const EventLog& log) noexcept : log_(log) {}
  /// The text of the next row, at instant t; last: the run's last row.
  const char* row(Micros t, bool last) noexcept {
    len_ = 0;
    text_[0] = '\0';
    for (; next_ < log_.size() && log_.t(next_) <= t; ++next_) {
      if (last) break;  // the last row: every event left, below
      if (log_.t(next_) == t) append(log_.name(next_));
    }
    for (; last && next_ < log_.size(); ++next_) append(log_.name(next_));
    return text_;
  }

 private:
  /// A name that does not fit is left out whole, as the logical trace's EventList leaves it.
  void append(const char* name) noexcept {
    const int m = std::snprintf(text_ + len_, sizeof text_ - len_, "%s%s", len_ ? " " : "", name);
    if (m > 0 && len_ + static_cast<std::size_t>(m) < sizeof text_)
      len_ += static_cast<std::size_t>(m);
    else
      text_[len_] = '\0';  // snprintf wrote the part that fitted
  }
  const EventLog& log_;
  long next_ = 0;
  std::size_t len_ = 0;
  char text_[512];  // an instant's events: the logical trace's EventList holds no more
};

/// The trace: the C column names, "state", "events", then the rows. Past `max_bytes` (>= 0:
/// SimArgs::max_trace_bytes) the rows after the one that crossed it are not written and `rows`
/// is cut to the rows kept (summary.json's trace_rows). False when the file cannot be written.
template <int C>
bool write_trace(const char* path, const char* const* column_names, const TraceRow<C>* row, long& rows,
                 const EventLog& log, long long max_bytes) noexcept {
  CsvWriter w;
  if (!w.open(path)) return false;
  for (int i = 0; i < C; ++i) w.str(column_names[i]);
  w.str("state");
  w.str("events");
  w.end_row();
  EventColumn events(log);
  for (long k = 0; k < rows; ++k) {
    const TraceRow<C>& r = row[k];
    for (double x : r.v) w.num(x);
    w.str(r.state);
    w.str(events.row(r.t, k == rows - 1));
    w.end_row();
    if (max_bytes >= 0 && w.bytes() > max_bytes && k + 1 < rows) {
      std::fprintf(stderr, "orc: the trace reached --max-trace-bytes %lld: %ld of %ld rows written\n", max_bytes, k + 1, rows);
      rows = k + 1;
      break;
    }
  }
  return w.close();
}

}  // namespace orc::rt
