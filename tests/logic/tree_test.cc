// The LGP tree: compact nodes, lazy expansion that keeps only nodes on paths to leaves, cached
// bounds, subtree pruning and predictor-state handles.
#include "logic/tree.h"

#include <gtest/gtest.h>

#include "domains/pick_place/problem.h"
#include "logic/count.h"

namespace dvr::logic {
namespace {

static_assert(sizeof(Node) < 200, "the issue's memory goal");

const Task& two_boxes() {
  static const Task task = domains::pick_place::make_task({"b1", "b2"}, "b1");
  return task;
}

TEST(Tree, NodeIsSmall) { EXPECT_LE(sizeof(Node), 64u); }

TEST(Tree, FullExpansionHasExactlyTheCountedLeaves) {
  const int max_length = 5;
  Tree tree(two_boxes(), max_length);
  std::vector<std::uint64_t> leaves(max_length + 1, 0);
  for (NodeId id = 0; id < tree.size(); ++id) {
    if (tree.node(id).is_leaf()) {
      ++leaves[tree.node(id).depth];
    } else if (tree.can_expand(id)) {
      tree.expand(id);
    } else {
      // Every created non-leaf node is expandable: dead ends are never created.
      ADD_FAILURE() << "non-leaf node " << id << " at depth " << tree.node(id).depth << " cannot be expanded";
    }
  }
  EXPECT_EQ(leaves, count_goal_sequences(two_boxes(), max_length).per_length);
}

TEST(Tree, ChildrenAreContiguousAndSequencesFollowParents) {
  Tree tree(two_boxes(), 3);
  auto [first, last] = tree.expand(tree.root());
  EXPECT_EQ(last - first, 16u);  // 2 arms x 2 boxes x 4 modes
  EXPECT_EQ(tree.node(tree.root()).first_child, first);
  EXPECT_EQ(tree.node(tree.root()).num_children, 16);
  auto grand = tree.expand(first);
  for (NodeId c = grand.first; c < grand.second; ++c) {
    EXPECT_EQ(tree.node(c).parent, first);
    EXPECT_EQ(tree.node(c).depth, 2);
    EXPECT_EQ(tree.sequence(c).front(), tree.node(first).action);
  }
  EXPECT_EQ(tree.sequence_text(grand.first), "(grasp left b1 m1) (grasp right b1 m1)");
  EXPECT_FALSE(tree.can_expand(tree.root()));
}

TEST(Tree, BoundsAreStoredPerLevelAndPruningMarksTheSubtree) {
  Tree tree(two_boxes(), 4);
  auto kids = tree.expand(tree.root());
  auto grand = tree.expand(kids.first);
  Evaluation infeasible;
  infeasible.reason = "collision";
  Evaluation feasible;
  feasible.feasible = true;
  feasible.cost = 2.5;
  feasible.time = 0.25;
  tree.set_bound(kids.first, BoundLevel::kPose, feasible);
  tree.set_bound(kids.first, BoundLevel::kSequence, infeasible);
  const Node& n = tree.node(kids.first);
  EXPECT_EQ(n.bound(BoundLevel::kPose), BoundStatus::kFeasible);
  EXPECT_EQ(n.bound(BoundLevel::kSequence), BoundStatus::kInfeasible);
  EXPECT_EQ(n.bound(BoundLevel::kPath), BoundStatus::kUnknown);
  EXPECT_FLOAT_EQ(n.cost[0], 2.5f);
  EXPECT_FLOAT_EQ(n.time[0], 0.25f);
  EXPECT_EQ(tree.bound_reason(kids.first, BoundLevel::kSequence), "collision");
  tree.prune_subtree(kids.first);
  for (NodeId c = grand.first; c < grand.second; ++c) EXPECT_TRUE(tree.node(c).pruned());
  EXPECT_FALSE(tree.node(kids.first + 1).pruned());
  EXPECT_FALSE(tree.can_expand(grand.first));
}

TEST(Tree, PredictorStatesAreHeldUntilReleased) {
  Tree tree(two_boxes(), 3);
  auto state = std::make_shared<int>(7);
  std::weak_ptr<int> watch = state;
  tree.set_prediction(tree.root(), 0.25, state);
  state.reset();
  EXPECT_FALSE(watch.expired());
  EXPECT_FLOAT_EQ(tree.node(tree.root()).prediction, 0.25f);
  EXPECT_EQ(*static_cast<const int*>(tree.predictor_state(tree.root()).get()), 7);
  tree.release_predictor_state(tree.root());
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(tree.predictor_state(tree.root()), nullptr);
}

TEST(Tree, NoLeavesWhenTheGoalIsTooFar) {
  Tree tree(two_boxes(), 1);
  EXPECT_FALSE(tree.has_leaves());
  EXPECT_FALSE(tree.can_expand(tree.root()));
}

}  // namespace
}  // namespace dvr::logic
