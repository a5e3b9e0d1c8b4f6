// Wall-clock stopwatch and deadline (steady clock, seconds as double); a deadline can count the
// calling thread's CPU time instead.
#pragma once

#include <chrono>
#include <ctime>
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

// CPU seconds used by the calling thread so far.
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// What a Deadline counts: wall-clock time, or the CPU time of the thread that constructed it
// (and asks it; a budget that does not grow while other processes hold the cores).
enum class TimeBase { kWall, kThreadCpu };

// A time budget measured from construction; a non-positive or infinite budget never expires.
class Deadline {
 public:
  explicit Deadline(double budget_seconds = std::numeric_limits<double>::infinity(), TimeBase base = TimeBase::kWall)
      : budget_(budget_seconds), base_(base), cpu_start_(base == TimeBase::kThreadCpu ? thread_cpu_seconds() : 0.0) {}
  bool expired() const { return budget_ > 0 && budget_ < std::numeric_limits<double>::infinity() && elapsed() >= budget_; }
  double remaining() const { return budget_ - elapsed(); }
  double budget() const { return budget_; }
  double elapsed() const { return base_ == TimeBase::kWall ? watch_.seconds() : thread_cpu_seconds() - cpu_start_; }

 private:
  double budget_;
  TimeBase base_;
  double cpu_start_;
  Stopwatch watch_;
};

}  // namespace dvr::core
