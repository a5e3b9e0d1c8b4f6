#include "motion/timing.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace dvr::motion {

int Timing::slice(double phase_time) const {
  if (phase_time < 0.0) return num_slices() - 1;
  const int t = static_cast<int>(std::lround(phase_time * steps_per_phase)) - 1;
  return std::clamp(t, 0, num_slices() - 1);
}

int Timing::action_of_slice(int t) const {
  // A small tolerance for the slice arithmetic: slice k * steps - 1 ends exactly at time k.
  return std::max(1, static_cast<int>(std::ceil(time_of_slice(t) - 1e-9)));
}

void Timing::validate() const {
  if (phases < 1) throw core::InputError({"", 0, 0, "timing.phases"}, "phases must be >= 1, got " + std::to_string(phases));
  if (steps_per_phase < 1) {
    throw core::InputError({"", 0, 0, "timing.steps_per_phase"}, "steps_per_phase must be >= 1, got " + std::to_string(steps_per_phase));
  }
  if (!(phase_duration > 0.0) || !std::isfinite(phase_duration)) {
    throw core::InputError({"", 0, 0, "timing.phase_duration"}, "phase_duration must be a positive number");
  }
  if (order < 1 || order > 2) throw core::InputError({"", 0, 0, "timing.order"}, "order must be 1 or 2, got " + std::to_string(order));
}

std::string Timing::describe() const {
  std::ostringstream out;
  out << phases << " phases x " << steps_per_phase << " steps, " << phase_duration << " s/phase, order " << order;
  return out.str();
}

}  // namespace dvr::motion
