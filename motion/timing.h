// Time discretization of a path problem: `phases` phases (one per action), `steps_per_phase`
// slices each, `phase_duration` seconds per phase, and the Markov order k (1: velocities,
// 2: accelerations) of the control costs. Slices are numbered 0 .. num_slices()-1; slice t ends
// at phase time (t + 1) / steps_per_phase. The k slices -k .. -1 before slice 0 hold the fixed
// start configuration (the "prefix"). Times in phase units convert to slices by
// slice(time) = round(time * steps_per_phase) - 1, clipped to [0, num_slices() - 1].
// Throws core::InputError (via validate()) for non-positive counts/durations or order outside 1..2.
#pragma once

#include <string>

namespace dvr::motion {

struct Timing {
  int phases = 1;
  int steps_per_phase = 10;
  double phase_duration = 1.0;  // seconds
  int order = 2;                // Markov order k of the control costs (1 or 2)

  int num_slices() const { return phases * steps_per_phase; }
  double tau() const { return phase_duration / steps_per_phase; }  // seconds per slice
  // Slice whose end is nearest to `phase_time` (negative times mean "the last slice").
  int slice(double phase_time) const;
  // Phase time at the end of slice t.
  double time_of_slice(int t) const { return (t + 1.0) / steps_per_phase; }
  // The action (1-based) whose phase holds the end of slice t: phase time (i - 1, i] is action i
  // (slices before the first phase's end count as action 1).
  int action_of_slice(int t) const;
  void validate() const;
  std::string describe() const;
};

}  // namespace dvr::motion
