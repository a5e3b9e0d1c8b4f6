#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace dvr::core {

std::string format_duration(double seconds) {
  char buf[32];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds >= 3600) {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(seconds / 3600),
                  static_cast<int>(std::fmod(seconds, 3600) / 60));
  } else if (seconds >= 60) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(seconds / 60),
                  static_cast<int>(std::fmod(seconds, 60)));
  } else {
    std::snprintf(buf, sizeof buf, "%.1fs", seconds);
  }
  return buf;
}

ProgressBar::ProgressBar(std::string label, std::size_t total, Mode mode, std::FILE* out)
    : label_(std::move(label)), total_(total), out_(out) {
  switch (mode) {
    case Mode::kAlways: enabled_ = true; break;
    case Mode::kNever: enabled_ = false; break;
    default: enabled_ = out_ != nullptr && isatty(fileno(out_)) != 0; break;
  }
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::size_t n) {
  done_ += n;
  draw(false);
}

void ProgressBar::set(std::size_t done) {
  if (done_ == 0 && watch_.seconds() < 1e-3) start_done_ = done;  // resumed work is not "rate"
  done_ = done;
  draw(false);
}

std::string ProgressBar::render_line() const {
  const double elapsed = watch_.seconds();
  const double rate = elapsed > 0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
  char buf[256];
  if (total_ > 0) {
    const double fraction = std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_));
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '-');
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : NAN;
    std::snprintf(buf, sizeof buf, "%s [%s] %zu/%zu %5.1f%% %.1f/s ETA %s", label_.c_str(), bar.c_str(),
                  done_, total_, 100.0 * fraction, rate, format_duration(eta).c_str());
  } else {
    std::snprintf(buf, sizeof buf, "%s %zu done %.1f/s elapsed %s", label_.c_str(), done_, rate,
                  format_duration(elapsed).c_str());
  }
  return buf;
}

void ProgressBar::draw(bool force) {
  if (!enabled_ || finished_) return;
  const double now = watch_.seconds();
  if (!force && last_draw_ >= 0 && now - last_draw_ < 0.1) return;
  last_draw_ = now;
  std::fprintf(out_, "\r%s\033[K", render_line().c_str());
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (finished_) return;
  draw(true);
  if (enabled_) std::fputc('\n', out_);
  finished_ = true;
}

}  // namespace dvr::core
