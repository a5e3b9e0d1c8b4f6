#include "logic/tree.h"

#include <algorithm>

#include "core/error.h"

namespace dvr::logic {

Tree::Tree(const Task& task, int max_length) : space_(task), max_length_(max_length) {
  DVR_DEMAND(max_length >= 0 && max_length < kUnreachable, "max_length = " << max_length);
  space_.compute_goal_distances(space_.initial(), max_length);
  Node root;
  root.state = space_.initial();
  if (space_.is_goal(root.state)) root.flags |= Node::kGoal;
  has_leaves_ = space_.goal_distance(root.state) <= max_length;
  nodes_.push_back(root);
}

bool Tree::can_expand(NodeId id) const {
  const Node& n = nodes_[id];
  return !(n.flags & (Node::kExpanded | Node::kGoal | Node::kPruned)) && n.depth < max_length_ &&
         space_.goal_distance(n.state) <= max_length_ - n.depth;
}

std::pair<NodeId, NodeId> Tree::expand(NodeId id) {
  DVR_DEMAND(can_expand(id), "node " << id << " cannot be expanded");
  const std::uint16_t child_depth = static_cast<std::uint16_t>(nodes_[id].depth + 1);
  const int remaining = max_length_ - child_depth;
  auto edges = space_.successors(nodes_[id].state);
  const NodeId first = static_cast<NodeId>(nodes_.size());
  DVR_DEMAND(nodes_.size() + edges.size() < kNoNode, "tree too large");
  DVR_DEMAND(edges.size() <= 0xFFFF, "more than 65535 applicable actions in one state");
  for (const Edge* e = edges.begin; e != edges.end; ++e) {
    const bool goal = space_.is_goal(e->target);
    if (!goal && space_.goal_distance(e->target) > remaining) continue;
    Node child;
    child.parent = id;
    child.action = e->action;
    child.state = e->target;
    child.depth = child_depth;
    child.flags = goal ? Node::kGoal : 0;
    nodes_.push_back(child);
  }
  Node& parent = nodes_[id];
  parent.flags |= Node::kExpanded;
  parent.first_child = first;
  parent.num_children = static_cast<std::uint16_t>(nodes_.size() - first);
  return {first, static_cast<NodeId>(nodes_.size())};
}

void Tree::sequence(NodeId id, std::vector<ActionId>& out) const {
  out.resize(nodes_[id].depth);
  for (NodeId n = id; nodes_[n].parent != kNoNode; n = nodes_[n].parent) out[nodes_[n].depth - 1] = nodes_[n].action;
}

std::vector<ActionId> Tree::sequence(NodeId id) const {
  std::vector<ActionId> out;
  sequence(id, out);
  return out;
}

std::string Tree::sequence_text(NodeId id) const {
  std::string out;
  for (ActionId a : sequence(id)) out += (out.empty() ? "" : " ") + task().action_name(a);
  return out;
}

void Tree::set_bound(NodeId id, BoundLevel level, const Evaluation& evaluation) {
  Node& n = nodes_[id];
  const int l = static_cast<int>(level);
  const auto status = evaluation.feasible ? BoundStatus::kFeasible : BoundStatus::kInfeasible;
  n.bounds = static_cast<std::uint8_t>((n.bounds & ~(3 << (2 * l))) | (static_cast<int>(status) << (2 * l)));
  n.cost[l] = static_cast<float>(evaluation.cost);
  n.time[l] = static_cast<float>(evaluation.time);
  if (!evaluation.reason.empty()) reasons_[static_cast<std::uint64_t>(id) * 4 + l] = evaluation.reason;
}

const std::string& Tree::bound_reason(NodeId id, BoundLevel level) const {
  static const std::string kNone;
  auto it = reasons_.find(static_cast<std::uint64_t>(id) * 4 + static_cast<int>(level));
  return it == reasons_.end() ? kNone : it->second;
}

void Tree::prune_subtree(NodeId id) {
  std::vector<NodeId> stack{id};
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    Node& node = nodes_[n];
    node.flags |= Node::kPruned;
    release_predictor_state(n);
    if (node.expanded()) {
      for (NodeId c = node.first_child; c < node.first_child + node.num_children; ++c) stack.push_back(c);
    }
  }
}

void Tree::set_prediction(NodeId id, double value, PredictorState state) {
  Node& n = nodes_[id];
  n.prediction = static_cast<float>(value);
  n.flags |= Node::kPredicted;
  if (n.predictor_handle == 0xFFFFFFFFu) {
    if (!free_handles_.empty()) {
      n.predictor_handle = free_handles_.back();
      free_handles_.pop_back();
    } else {
      n.predictor_handle = static_cast<std::uint32_t>(predictor_states_.size());
      predictor_states_.emplace_back();
    }
  }
  predictor_states_[n.predictor_handle] = std::move(state);
}

const PredictorState& Tree::predictor_state(NodeId id) const {
  static const PredictorState kNull;
  const Node& n = nodes_[id];
  return n.predictor_handle == 0xFFFFFFFFu ? kNull : predictor_states_[n.predictor_handle];
}

void Tree::release_predictor_state(NodeId id) {
  Node& n = nodes_[id];
  if (n.predictor_handle == 0xFFFFFFFFu) return;
  predictor_states_[n.predictor_handle].reset();
  free_handles_.push_back(n.predictor_handle);
  n.predictor_handle = 0xFFFFFFFFu;
}

std::size_t Tree::node_bytes() const { return nodes_.capacity() * sizeof(Node); }

std::size_t Tree::memory_bytes() const {
  std::size_t reasons = reasons_.size() * (sizeof(std::string) + 32);
  for (const auto& kv : reasons_) reasons += kv.second.capacity();
  return node_bytes() + predictor_states_.capacity() * sizeof(PredictorState) +
         free_handles_.capacity() * sizeof(std::uint32_t) + reasons + space_.memory_bytes();
}

}  // namespace dvr::logic
