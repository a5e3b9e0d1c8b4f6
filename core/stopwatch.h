// Wall-clock stopwatch and deadline (steady clock, seconds as double).
#pragma once

#include <chrono>
#include <limits>

namespace dvr::core {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void reset() { start_ = Clock::now(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double milliseconds() const { return seconds() * 1e3; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// A time budget measured from construction; a non-positive or infinite budget never expires.
class Deadline {
 public:
  explicit Deadline(double budget_seconds = std::numeric_limits<double>::infinity())
      : budget_(budget_seconds) {}
  bool expired() const { return budget_ > 0 && budget_ < std::numeric_limits<double>::infinity() && watch_.seconds() >= budget_; }
  double remaining() const { return budget_ - watch_.seconds(); }
  double budget() const { return budget_; }
  double elapsed() const { return watch_.seconds(); }

 private:
  double budget_;
  Stopwatch watch_;
};

}  // namespace dvr::core
