// Typed reading of Options::backend (string-keyed backend options) against a whitelist.
// The constructor throws core::InputError for a key the backend does not know (naming it and
// listing the known ones); the getters throw core::InputError for a malformed or out-of-range
// value ("expected a number, got \"abc\""). Header-only so that any backend can use it.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace dvr::solvers {

class BackendOptions {
 public:
  BackendOptions(std::string solver_id, const std::map<std::string, std::string>& values,
                 std::vector<std::string> known)
      : solver_id_(std::move(solver_id)), values_(values), known_(std::move(known)) {
    for (const auto& kv : values_) {
      bool found = false;
      for (const auto& k : known_) found = found || k == kv.first;
      if (!found) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw core::InputError(location(kv.first), "unknown option '" + kv.first + "' for solver " + solver_id_ +
                                                       " (known: " + (list.empty() ? "none" : list) + ")");
      }
    }
  }

  bool has(const std::string& key) const { return values_.count(key) != 0; }

  // A finite number in [lo, hi].
  double get_double(const std::string& key, double fallback, double lo = -HUGE_VAL, double hi = HUGE_VAL) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    const std::string& text = it->second;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
      throw core::InputError(location(key), core::expected_got("a number", quoted(text)));
    }
    if (v < lo || v > hi) {
      throw core::InputError(location(key), core::expected_got("a number in [" + number(lo) + ", " + number(hi) + "]", quoted(text)));
    }
    return v;
  }

  // An integer in [lo, hi].
  long get_int(const std::string& key, long fallback, long lo = -2147483647L, long hi = 2147483647L) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    const std::string& text = it->second;
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
      throw core::InputError(location(key), core::expected_got("an integer", quoted(text)));
    }
    if (v < lo || v > hi) {
      throw core::InputError(location(key), core::expected_got("an integer in [" + std::to_string(lo) + ", " +
                                                                   std::to_string(hi) + "]", quoted(text)));
    }
    return v;
  }

  // One of `allowed` (exact match).
  std::string get_choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    std::string list;
    for (const auto& a : allowed) {
      if (a == it->second) return a;
      list += (list.empty() ? "" : ", ") + a;
    }
    throw core::InputError(location(key), core::expected_got("one of " + list, quoted(it->second)));
  }

  core::InputLocation location(const std::string& key) const { return core::InputLocation{"", 0, 0, key}; }

 private:
  static std::string quoted(const std::string& s) { return "\"" + s + "\""; }
  static std::string number(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out << v;
    return out.str();
  }

  std::string solver_id_;
  const std::map<std::string, std::string>& values_;
  std::vector<std::string> known_;
};

}  // namespace dvr::solvers
