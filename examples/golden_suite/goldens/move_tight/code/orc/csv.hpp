// orc runtime: a buffered CSV writer (shortest round-trip doubles, std::to_chars, no allocation
// after open: the stdio buffer is a member array).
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

  bool open(const char* path) noexcept {
    f_ = std::fopen(path, "w");
    if (f_ != nullptr) std::setvbuf(f_, buf_, _IOFBF, sizeof buf_);
    first_ = true;
    bytes_ = 0;
    return f_ != nullptr;
  }
  bool ok() const noexcept { return f_ != nullptr; }

  void str(const char* s) noexcept {
    sep();
    std::fputs(s, f_);
    bytes_ += static_cast<long long>(std::strlen(s));
  }
  void num(double v) noexcept {
    sep();
    char tmp[32];
    if (v == 0.0) v = 0.0;  // no "-0"
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    std::fwrite(tmp, 1, static_cast<std::size_t>(r.ptr - tmp), f_);
    bytes_ += r.ptr - tmp;
  }
  void end_row() noexcept {
    std::fputc('\n', f_);
    ++bytes_;
    first_ = true;
  }
  /// Bytes written since open (the trace-size cap of SimArgs::max_trace_bytes).
  long long bytes() const noexcept { return bytes_; }
  /// Returns false when a write failed (disk full, ...).
  bool close() noexcept {
    if (f_ == nullptr) return true;
    const bool good = std::ferror(f_) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    return good && closed;
  }

 private:
  void sep() noexcept {
    if (!first_) {
      std::fputc(',', f_);
      ++bytes_;
    }
    first_ = false;
  }
  std::FILE* f_ = nullptr;
  bool first_ = true;
  long long bytes_ = 0;
  char buf_[1 << 16];
};

}  // namespace orc
