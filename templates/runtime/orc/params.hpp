// orc runtime: the parameter file (orc/classes/runtime_params.py) and batch tables.
// A parameter file is `orc-params 1 <shape> <slots>`, one line per slot `<key> <n> v1 .. vn`,
// then `end`. The shape (a hash of every slot's key, kind and count) must be the one the binary
// was generated for; then each key and count in order, every number finite and the whole line
// used. Anything else is refused with a message before the run starts. Read once, before the
// control loop (the allocations here are outside it).
#pragma once
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "types.hpp"

namespace orc {

struct ParamSet {
  std::vector<std::string> keys;
  std::vector<std::vector<double>> values;
};

class ParamReader {
 public:
  explicit ParamReader(const ParamSet& set) : set_(set) {}
  /// The next slot must be `key` with exactly n values.
  bool next(const char* key, int n, const double*& out) noexcept {
    if (!error_.empty()) return false;
    if (i_ >= set_.keys.size()) return fail(std::string("missing the slot '") + key + "'");
    if (set_.keys[i_] != key) return fail("slot " + std::to_string(i_ + 1) + " is '" + set_.keys[i_] + "', expected '" + key + "'");
    if (static_cast<int>(set_.values[i_].size()) != n)
      return fail("'" + set_.keys[i_] + "' has " + std::to_string(set_.values[i_].size()) + " values, expected " + std::to_string(n));
    out = set_.values[i_++].data();
    return true;
  }
  bool scalar(const char* key, double& v) noexcept {
    const double* p = nullptr;
    if (!next(key, 1, p)) return false;
    v = p[0];
    return true;
  }
  bool flag(const char* key, bool& v) noexcept {
    const double* p = nullptr;
    if (!next(key, 1, p)) return false;
    v = p[0] != 0.0;
    return true;
  }
  bool micros(const char* key, Micros& v) noexcept {
    const double* p = nullptr;
    if (!next(key, 1, p)) return false;
    if (!(p[0] >= 0.0 && p[0] < 4.6e12)) return fail(std::string("'") + key + "' is not a time limit in s");
    v = static_cast<Micros>(std::llround(p[0] * 1e6));
    return true;
  }
  template <class M>
  bool matrix(const char* key, M& m) noexcept {  // row by row
    const double* p = nullptr;
    if (!next(key, static_cast<int>(m.rows() * m.cols()), p)) return false;
    for (int r = 0; r < m.rows(); ++r)
      for (int c = 0; c < m.cols(); ++c) m(r, c) = *p++;
    return true;
  }
  template <std::size_t N>
  bool array(const char* key, std::array<double, N>& a) noexcept {
    const double* p = nullptr;
    if (!next(key, static_cast<int>(N), p)) return false;
    for (std::size_t k = 0; k < N; ++k) a[k] = p[k];
    return true;
  }
  bool done() noexcept {
    if (error_.empty() && i_ != set_.keys.size()) fail("more slots than the binary reads");
    return error_.empty();
  }
  const std::string& error() const noexcept { return error_; }

 private:
  bool fail(std::string e) {
    if (error_.empty()) error_ = std::move(e);
    return false;
  }
  const ParamSet& set_;
  std::size_t i_ = 0;
  std::string error_;
};

/// Parses parameter blocks from a text: a parameter file holds one; a batch table holds
/// `run <index> <trace: 0|1>` before each block. Errors name the line.
class ParamText {
 public:
  explicit ParamText(const char* shape) : shape_(shape) {}
  bool load(const char* path) {
    std::FILE* f = std::fopen(path, "r");
    if (f == nullptr) return fail(0, std::string("cannot read it: ") + std::strerror(errno));
    std::string line;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, f) != nullptr) {
      line += buf;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        lines_.push_back(line);
        line.clear();
      }
      if (line.size() > (std::size_t{1} << 26)) break;
    }
    std::fclose(f);
    if (!line.empty()) lines_.push_back(line);
    return true;
  }
  /// The block starting at line `at` (0-based), into `set`; `at` moves past its `end`.
  bool block(std::size_t& at, ParamSet& set) {
    if (at >= lines_.size()) return fail(at, "expected a parameter block, found the end of the file");
    char fmt[16] = {}, shape[40] = {};
    int version = 0, slots = -1, used = 0;
    if (std::sscanf(lines_[at].c_str(), "%15s %d %39s %d%n", fmt, &version, shape, &slots, &used) != 4 ||
        std::strcmp(fmt, "orc-params") || version != 1 || lines_[at][static_cast<std::size_t>(used)] != '\0')
      return fail(at, "not an 'orc-params 1 SHAPE SLOTS' header");
    if (std::strcmp(shape, shape_) != 0)
      return fail(at, std::string("its shape ") + shape + " is not this simulator's (" + shape_ +
                          "): the parameters of another task or build");
    ++at;
    for (int s = 0; s < slots; ++s, ++at) {
      if (at >= lines_.size() || lines_[at] == "end") return fail(at, "fewer slots than the header's count");
      if (!slot(lines_[at], set)) return fail(at, why_);
    }
    if (at >= lines_.size() || lines_[at] != "end") return fail(at, "expected 'end' after the slots");
    ++at;
    return true;
  }
  /// A batch table: `run INDEX TRACE` then a block, repeated.
  bool batch(std::vector<ParamSet>& sets, std::vector<long>& index, std::vector<bool>& trace) {
    std::size_t at = 0;
    while (at < lines_.size()) {
      long i = -1;
      int t = -1, used = 0;
      if (std::sscanf(lines_[at].c_str(), "run %ld %d%n", &i, &t, &used) != 2 || i < 0 || (t != 0 && t != 1) ||
          lines_[at][static_cast<std::size_t>(used)] != '\0')
        return fail(at, "expected 'run INDEX 0|1'");
      ++at;
      sets.emplace_back();
      if (!block(at, sets.back())) return false;
      index.push_back(i);
      trace.push_back(t == 1);
    }
    return true;
  }
  std::size_t lines() const noexcept { return lines_.size(); }
  const std::string& error() const noexcept { return error_; }

 private:
  bool slot(const std::string& text, ParamSet& set) {
    const char* s = text.c_str();
    const char* sp = std::strchr(s, ' ');
    if (sp == nullptr || sp == s) return why("not 'KEY COUNT VALUES...'");
    set.keys.emplace_back(s, static_cast<std::size_t>(sp - s));
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(sp + 1, &end, 10);
    if (end == sp + 1 || n < 0 || n > 100000 || errno) return why("'" + set.keys.back() + "': not a count");
    set.values.emplace_back();
    for (long k = 0; k < n; ++k) {
      const char* from = end;
      if (*from != ' ') return why("'" + set.keys.back() + "': fewer values than its count");
      const double v = std::strtod(from + 1, &end);
      if (end == from + 1 || std::isnan(v)) return why("'" + set.keys.back() + "': value " + std::to_string(k + 1) + " is not a number");
      set.values.back().push_back(v);
    }
    if (*end != '\0') return why("'" + set.keys.back() + "': more values than its count");
    return true;
  }
  bool why(std::string e) {
    why_ = std::move(e);
    return false;
  }
  bool fail(std::size_t line, std::string e) {
    error_ = (line ? "line " + std::to_string(line + 1) + ": " : std::string()) + e;
    return false;
  }
  const char* shape_;
  std::vector<std::string> lines_;
  std::string error_, why_;
};

/// After its parameters are loaded, a module may derive what it holds from them
/// (`void params_loaded() noexcept`, e.g. a trajectory from its coefficient block).
template <class M>
auto after_params_impl(M& m, int) noexcept -> decltype(m.params_loaded(), void()) {
  m.params_loaded();
}
template <class M>
void after_params_impl(M&, long) noexcept {}
template <class M>
void after_params(M& m) noexcept {
  after_params_impl(m, 0);
}

}  // namespace orc
