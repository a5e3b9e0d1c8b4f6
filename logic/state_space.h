// Interned symbolic states of one Task: each distinct bitset is stored once and named by a dense
// StateId; successors (action, child state) are computed once per state and cached, so trees and
// counters that revisit a state pay only for copying its edge list. Also computes exact
// goal distances within a horizon, used to skip children that cannot reach the goal in time.
// Not thread-safe. Edge pointers stay valid until the next call that computes new successors.
#pragma once

#include <cstdint>
#include <vector>

#include "logic/task.h"

namespace dvr::logic {

using StateId = std::uint32_t;
constexpr std::uint16_t kUnreachable = 0xFFFF;

struct Edge {
  ActionId action;
  StateId target;
};

class StateSpace {
 public:
  explicit StateSpace(const Task& task);

  const Task& task() const { return task_; }
  StateId initial() const { return initial_; }
  StateId intern(const Word* bits);
  const Word* bits(StateId s) const { return bits_.data() + static_cast<std::size_t>(s) * words_; }
  std::size_t size() const { return goal_.size(); }
  bool is_goal(StateId s) const { return goal_[s] != 0; }

  // Successors in action-id order (computed on first use). Goal states are terminal: a sequence
  // ends the first time the goal holds, so they have no successors.
  struct EdgeRange {
    const Edge* begin;
    const Edge* end;
    std::size_t size() const { return static_cast<std::size_t>(end - begin); }
  };
  EdgeRange successors(StateId s);
  // Number of successors that are goal states.
  std::uint32_t goal_successors(StateId s);

  // Explores every state within `horizon` steps of `root` and records, for each, the length of
  // the shortest goal-reaching sequence (kUnreachable when longer than `horizon`). Exact for any
  // state reached from `root` in d steps and asked about with a remaining budget of horizon - d.
  void compute_goal_distances(StateId root, int horizon);
  std::uint16_t goal_distance(StateId s) const { return s < distance_.size() ? distance_[s] : kUnreachable; }

  std::size_t memory_bytes() const;

 private:
  struct Cache {
    std::uint32_t begin = 0;
    std::uint32_t count = 0;
    std::uint32_t goal_count = 0;
    bool computed = false;
  };
  void compute_successors(StateId s);
  std::uint64_t hash(const Word* bits) const;
  void grow_table();

  const Task& task_;
  int words_;
  std::vector<Word> bits_;
  std::vector<std::uint8_t> goal_;
  std::vector<Cache> cache_;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> table_;  // open addressing, kEmptySlot or a StateId
  std::vector<std::uint16_t> distance_;
  std::vector<Word> scratch_;
  std::vector<ActionId> applicable_;
  StateId initial_ = 0;
};

}  // namespace dvr::logic
