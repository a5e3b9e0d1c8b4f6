// Counts of goal-reaching sequences, against numbers worked out by hand and against a plain
// recursive enumeration that uses only Task::applicable_actions / apply (no interning).
#include "logic/count.h"

#include <gtest/gtest.h>

#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"

namespace dvr::logic {
namespace {

Task pick_place_task(int boxes) {
  std::vector<std::string> names;
  for (int i = 1; i <= boxes; ++i) names.push_back("b" + std::to_string(i));
  return domains::pick_place::make_task(names, "b1");
}

Task pushing_task(int faces) { return domains::pushing::make_task({{"o1", faces}}, "o1"); }

// Reference: enumerate every sequence explicitly, stopping at the first goal state.
void enumerate(const Task& task, const std::vector<Word>& state, int depth, int max_length,
               std::vector<std::uint64_t>& counts) {
  if (task.is_goal(state.data())) {
    ++counts[depth];
    return;
  }
  if (depth == max_length) return;
  std::vector<ActionId> actions;
  task.applicable_actions(state.data(), actions);
  std::vector<Word> next(task.words());
  for (ActionId a : actions) {
    task.apply(state.data(), a, next.data());
    enumerate(task, next, depth + 1, max_length, counts);
  }
}

std::vector<std::uint64_t> reference_counts(const Task& task, int max_length) {
  std::vector<std::uint64_t> counts(max_length + 1, 0);
  std::vector<Word> init(task.initial_state(), task.initial_state() + task.words());
  enumerate(task, init, 0, max_length, counts);
  return counts;
}

TEST(CountGoalSequences, OneBoxLengthsTwoAndThreeByHand) {
  // One box b1 on the table, arms left/right free, 4 grasp modes, goal (on b1 goal).
  // Length 1: no single action puts b1 on goal (it must be grasped first): 0.
  // Length 2: grasp(arm, b1, mode) then place(same arm, b1, goal): 2 arms x 4 modes = 8.
  // Length 3: the last action must be place(arm', b1, goal), so arm' holds b1 after two actions
  //   without the goal having held. grasp-place(table) leaves b1 on the table (no arm holds it),
  //   so the only way is grasp(a, b1, m) then a handover grasp(other arm, b1, m'), then place:
  //   2 arms x 4 modes x 4 modes = 32.
  const Task task = pick_place_task(1);
  const CountResult result = count_goal_sequences(task, 3);
  ASSERT_EQ(result.per_length.size(), 4u);
  EXPECT_EQ(result.per_length[0], 0u);
  EXPECT_EQ(result.per_length[1], 0u);
  EXPECT_EQ(result.per_length[2], 8u);
  EXPECT_EQ(result.per_length[3], 32u);
}

TEST(CountGoalSequences, PushingGivesTwoFPlusTwoFSquared) {
  // grasp(hook); then push(part, o1, face) with 2 parts x F faces, once or twice; then final.
  // Length 3: 2F; length 4: (2F)^2; a third push is not allowed, so nothing longer.
  for (int faces : {4, 3, 5}) {
    const Task task = pushing_task(faces);
    const CountResult result = count_goal_sequences(task, 6);
    EXPECT_EQ(result.per_length[3], static_cast<std::uint64_t>(2 * faces)) << faces;
    EXPECT_EQ(result.per_length[4], static_cast<std::uint64_t>(4 * faces * faces)) << faces;
    EXPECT_EQ(result.per_length[5] + result.per_length[6], 0u) << faces;
    const std::uint64_t expected_total = faces == 4 ? 72 : faces == 3 ? 42 : 110;
    EXPECT_EQ(result.total(), expected_total) << faces;
  }
}

TEST(CountGoalSequences, MatchesPlainEnumeration) {
  for (int boxes : {1, 2, 3}) {
    const Task task = pick_place_task(boxes);
    const int max_length = boxes == 3 ? 4 : 5;
    EXPECT_EQ(count_goal_sequences(task, max_length).per_length, reference_counts(task, max_length)) << boxes;
  }
}

TEST(CountGoalSequences, TwoBoxesLengthThreeByHand) {
  // Two boxes. Length 2: grasp(a, b1, m), place(a, b1, goal): 8, as with one box.
  // Length 3 ending with place(x, b1, goal) after two actions that leave x holding b1:
  //   (i) handover as before: 32;
  //   (ii) grasp(a, b1, m) then the other arm grasps b2 (4 modes), then place(a, b1, goal):
  //        2 x 4 x 4 = 32;
  //   (iii) one arm grasps b2 first (2 x 4), then the other arm grasps b1 (4), then places it:
  //        32. Total 96.
  const Task task = pick_place_task(2);
  const CountResult result = count_goal_sequences(task, 3);
  EXPECT_EQ(result.per_length[2], 8u);
  EXPECT_EQ(result.per_length[3], 96u);
}

TEST(CountGoalSequences, GoalAtTheRootIsTheEmptySequence) {
  const Domain& domain = domains::pick_place::domain();
  const Problem problem = parse_problem(
      "(define (problem p) (:domain pick_place) (:objects b1 - box) (:init (free left) (free right) (on b1 goal))"
      " (:goal (on b1 goal)))",
      "inline", domain);
  const Task task = Task::ground(domain, problem);
  const CountResult result = count_goal_sequences(task, 3);
  EXPECT_EQ(result.per_length[0], 1u);
  EXPECT_EQ(result.total(), 1u);
}

}  // namespace
}  // namespace dvr::logic
