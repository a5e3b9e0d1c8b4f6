// Progress reporting for long loops: a bar with count, rate and ETA on an interactive terminal
// (stderr is a TTY), silent otherwise, so logs and CI output stay clean.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

#include "core/stopwatch.h"

namespace dvr::core {

class ProgressBar {
 public:
  // `total` = 0 means unknown (no ETA). `force` overrides the TTY detection (tests, --progress).
  enum class Mode { kAuto, kAlways, kNever };
  ProgressBar(std::string label, std::size_t total, Mode mode = Mode::kAuto, std::FILE* out = stderr);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Advances by `n` items; redraws at most ~10 times a second.
  void advance(std::size_t n = 1);
  // Sets the absolute count (e.g. after resuming with finished work).
  void set(std::size_t done);
  // Draws the final state and a newline (idempotent; also done by the destructor).
  void finish();

  bool enabled() const { return enabled_; }
  std::size_t done() const { return done_; }
  // The line that would be drawn now (exposed for tests).
  std::string render_line() const;

 private:
  void draw(bool force);
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t start_done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::FILE* out_;
  Stopwatch watch_;
  double last_draw_ = -1.0;
};

// Formats seconds as "1h02m", "3m05s" or "12.3s".
std::string format_duration(double seconds);

}  // namespace dvr::core
