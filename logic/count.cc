#include "logic/count.h"

#include "core/error.h"
#include "logic/state_space.h"

namespace dvr::logic {

std::uint64_t CountResult::total() const {
  std::uint64_t sum = 0;
  for (auto c : per_length) sum += c;
  return sum;
}

CountResult count_goal_sequences(const Task& task, int max_length) {
  DVR_DEMAND(max_length >= 0 && max_length < kUnreachable, "max_length = " << max_length);
  CountResult result;
  result.per_length.assign(max_length + 1, 0);
  StateSpace space(task);
  const StateId root = space.initial();
  if (space.is_goal(root)) {
    result.per_length[0] = 1;
    result.distinct_states = space.size();
    return result;
  }
  space.compute_goal_distances(root, max_length);
  if (space.goal_distance(root) > max_length) {
    result.distinct_states = space.size();
    return result;
  }
  // Stack of (state, next edge index); the depth of an entry is its stack position.
  struct Frame {
    StateId state;
    std::uint32_t next;
  };
  std::vector<Frame> stack;
  stack.reserve(max_length + 1);
  stack.push_back(Frame{root, 0});
  result.nodes_visited = 1;
  while (!stack.empty()) {
    Frame& top = stack.back();
    const int depth = static_cast<int>(stack.size()) - 1;
    if (top.next == 0) {
      // Children of this node that are goals are leaves of length depth + 1.
      result.per_length[depth + 1] += space.goal_successors(top.state);
      if (depth + 1 == max_length) {
        stack.pop_back();
        continue;
      }
    }
    auto edges = space.successors(top.state);
    const int remaining = max_length - depth - 1;  // steps left after the child
    bool pushed = false;
    while (top.next < edges.size()) {
      StateId child = edges.begin[top.next++].target;
      if (space.is_goal(child) || space.goal_distance(child) > remaining) continue;
      stack.push_back(Frame{child, 0});
      ++result.nodes_visited;
      pushed = true;
      break;
    }
    if (!pushed) stack.pop_back();
  }
  result.distinct_states = space.size();
  return result;
}

}  // namespace dvr::logic
