// The LGP tree: lazily expanded nodes over the interned state space of one task. A node stores
// its state id, incoming action, depth, per-bound-level results (pose, sequence, path), its last
// prediction and a handle to its predictor state, and flags; it is 56 bytes. Children of a node
// are contiguous. Expansion skips children that cannot reach the goal within max_length, so
// every node lies on a path to some leaf (a node whose state satisfies the goal).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "logic/interfaces.h"
#include "logic/state_space.h"

namespace dvr::logic {

using NodeId = std::uint32_t;
constexpr NodeId kNoNode = 0xFFFFFFFFu;
constexpr ActionId kNoAction = 0xFFFFFFFFu;

enum class BoundStatus : std::uint8_t { kUnknown = 0, kFeasible = 1, kInfeasible = 2 };

struct Node {
  NodeId parent = kNoNode;
  NodeId first_child = kNoNode;
  ActionId action = kNoAction;
  StateId state = 0;
  std::uint32_t predictor_handle = 0xFFFFFFFFu;  // index into the tree's predictor states
  float prediction = 0;                           // last predictor value for this node
  float cost[kNumBoundLevels] = {0, 0, 0};
  float time[kNumBoundLevels] = {0, 0, 0};
  std::uint16_t depth = 0;
  std::uint16_t num_children = 0;
  std::uint8_t flags = 0;
  std::uint8_t bounds = 0;  // 2 bits per level: BoundStatus

  static constexpr std::uint8_t kExpanded = 1;
  static constexpr std::uint8_t kGoal = 2;
  static constexpr std::uint8_t kPruned = 4;
  static constexpr std::uint8_t kPredicted = 8;

  bool expanded() const { return flags & kExpanded; }
  bool is_leaf() const { return flags & kGoal; }
  bool pruned() const { return flags & kPruned; }
  bool predicted() const { return flags & kPredicted; }
  BoundStatus bound(BoundLevel level) const {
    return static_cast<BoundStatus>((bounds >> (2 * static_cast<int>(level))) & 3);
  }
};

class Tree {
 public:
  // Precondition: 0 <= max_length < 65535. The task must outlive the tree.
  Tree(const Task& task, int max_length);

  const Task& task() const { return space_.task(); }
  StateSpace& states() { return space_; }
  int max_length() const { return max_length_; }
  NodeId root() const { return 0; }
  std::size_t size() const { return nodes_.size(); }
  const Node& node(NodeId id) const { return nodes_[id]; }
  // False when no goal-reaching sequence of length <= max_length exists.
  bool has_leaves() const { return has_leaves_; }

  // Not a leaf, not pruned, not yet expanded and shallower than max_length.
  bool can_expand(NodeId id) const;
  // Creates the children once; returns [first, last). Precondition: can_expand(id).
  std::pair<NodeId, NodeId> expand(NodeId id);

  // The action sequence from the root to `id`.
  std::vector<ActionId> sequence(NodeId id) const;
  void sequence(NodeId id, std::vector<ActionId>& out) const;
  std::string sequence_text(NodeId id) const;  // "(grasp ...) (place ...)"

  // Bound results, cached per node.
  void set_bound(NodeId id, BoundLevel level, const Evaluation& evaluation);
  const std::string& bound_reason(NodeId id, BoundLevel level) const;  // "" when none
  // Marks `id` and every existing descendant pruned (an infeasible bound rules out the subtree).
  void prune_subtree(NodeId id);

  // Predictions: the value plus the opaque state, released when no longer needed.
  void set_prediction(NodeId id, double value, PredictorState state);
  const PredictorState& predictor_state(NodeId id) const;
  void release_predictor_state(NodeId id);

  // Bytes held by nodes and the side tables (not the pointees of predictor states).
  std::size_t node_bytes() const;
  std::size_t memory_bytes() const;

 private:
  StateSpace space_;
  int max_length_;
  bool has_leaves_ = false;
  std::vector<Node> nodes_;
  std::vector<PredictorState> predictor_states_;
  std::vector<std::uint32_t> free_handles_;
  std::unordered_map<std::uint64_t, std::string> reasons_;  // key = node * 4 + level
};

}  // namespace dvr::logic
