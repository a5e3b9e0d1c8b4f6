// Counts the goal-reaching action sequences of a task per length, by depth-first search over
// interned states: the tree itself is never stored (memory is the state space plus a stack of
// max_length entries). A sequence ends the first time the goal holds.
#pragma once

#include <cstdint>
#include <vector>

#include "logic/task.h"

namespace dvr::logic {

struct CountResult {
  std::vector<std::uint64_t> per_length;  // index = sequence length, 0..max_length
  std::uint64_t nodes_visited = 0;        // non-goal tree nodes entered by the search
  std::size_t distinct_states = 0;
  std::uint64_t total() const;
};

// Precondition: 0 <= max_length < 65535.
CountResult count_goal_sequences(const Task& task, int max_length);

}  // namespace dvr::logic
