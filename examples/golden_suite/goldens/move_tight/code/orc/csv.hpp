// orc runtime: a buffered CSV writer (shortest round-trip doubles, std::to_chars, no allocation
// after open). The text is formatted straight into a member array and handed to stdio a
// block at a time: one fwrite per 64 KiB instead of a locked fputc/fwrite per field (about 20 %
// of the trace's cost, docs/performance.md). open(nullptr) is a writer that discards: a run
// that keeps no trace (a batch run's, `--batch`) formats no number.
#pragma once
#include <charconv>
#include <cstdio>
#include <cstring>

namespace orc {

class CsvWriter {
 public:
  CsvWriter() = default;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() { close(); }

  /// A file to write (false when it cannot be opened), or nullptr: write nothing.
  bool open(const char* path) noexcept {
    close();
    first_ = true;
    bytes_ = 0;
    used_ = 0;
    failed_ = false;
    if (path == nullptr) return true;
    f_ = std::fopen(path, "w");
    if (f_ != nullptr) std::setvbuf(f_, nullptr, _IONBF, 0);  // our buffer is the only one
    return f_ != nullptr;
  }
  /// A file is open (false for a discarding writer).
  bool ok() const noexcept { return f_ != nullptr; }

  void str(const char* s) noexcept {
    if (f_ == nullptr) return;
    sep();
    const std::size_t n = std::strlen(s);
    if (room() < n) flush();
    if (room() < n) {  // longer than the buffer: straight through
      failed_ |= std::fwrite(s, 1, n, f_) != n;
    } else {
      std::memcpy(buf_ + used_, s, n);
      used_ += n;
    }
    bytes_ += static_cast<long long>(n);
  }
  void num(double v) noexcept {
    if (f_ == nullptr) return;
    sep();
    if (room() < kNumChars) flush();
    if (v == 0.0) v = 0.0;  // no "-0"
    const auto r = std::to_chars(buf_ + used_, buf_ + used_ + kNumChars, v);
    const auto n = static_cast<std::size_t>(r.ptr - (buf_ + used_));
    used_ += n;
    bytes_ += static_cast<long long>(n);
  }
  void end_row() noexcept {
    if (f_ == nullptr) return;
    put('\n');
    first_ = true;
  }
  /// Bytes written since open (the trace-size cap of SimArgs::max_trace_bytes).
  long long bytes() const noexcept { return bytes_; }
  /// Returns false when a write failed (disk full, ...).
  bool close() noexcept {
    if (f_ == nullptr) return true;
    flush();
    const bool good = !failed_ && std::ferror(f_) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    return good && closed;
  }

 private:
  static constexpr std::size_t kSize = 1 << 16;
  static constexpr std::size_t kNumChars = 32;  // the longest double is 24 characters

  std::size_t room() const noexcept { return kSize - used_; }
  void flush() noexcept {
    if (used_ > 0) failed_ |= std::fwrite(buf_, 1, used_, f_) != used_;
    used_ = 0;
  }
  void put(char c) noexcept {
    if (room() < 1) flush();
    buf_[used_++] = c;
    ++bytes_;
  }
  void sep() noexcept {
    if (!first_) put(',');
    first_ = false;
  }
  std::FILE* f_ = nullptr;
  bool first_ = true;
  bool failed_ = false;
  long long bytes_ = 0;
  std::size_t used_ = 0;
  char buf_[kSize];
};

}  // namespace orc
