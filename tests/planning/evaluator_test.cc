// The cached skeleton evaluator on real geometry: every prefix is solved at most once per level,
// the pose bound of a child chains from its parent's, the path starts from the cached sequence
// bound, and infeasible parents and sequence bounds decide without a solve.
#include "planning/evaluator.h"

#include <gtest/gtest.h>

#include "core/interrupt.h"

#include "tests/testing/test_paths.h"

namespace dvr::planning {
namespace {

using core::BoundLevel;
constexpr auto kPose = static_cast<std::size_t>(BoundLevel::kPose);
constexpr auto kSeq = static_cast<std::size_t>(BoundLevel::kSequence);
constexpr auto kPath = static_cast<std::size_t>(BoundLevel::kPath);
const core::Deadline kNoBudget;

PlanningScene scene(const std::string& name) {
  return load_planning_scene(dvr::testing::source_dir() + "/domains/pick_place/scenes/" + name + ".yaml");
}

std::vector<logic::ActionId> actions(const logic::Task& task, const std::vector<std::string>& names) {
  std::vector<logic::ActionId> out;
  for (const std::string& n : names) out.push_back(task.find_action(n));
  return out;
}

TEST(SceneEvaluator, SolvesEachPrefixOncePerLevel) {
  const PlanningScene s = scene("direct");
  const logic::Task task = s.domain->make_task(s);
  SceneEvaluator ev(s, task, motion::BoundOptions{});
  const auto seq = actions(task, {"(grasp right b1 m1)", "(place right b1 goal)"});

  // The pose bound of the 2-action prefix needs its parent's first: two solves.
  logic::Evaluation e = ev.evaluate(task, seq, BoundLevel::kPose, kNoBudget);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_EQ(ev.counters().solves[kPose], 2);
  ASSERT_NE(ev.cached_bound({seq[0]}, BoundLevel::kPose), nullptr);
  EXPECT_TRUE(ev.cached_bound({seq[0]}, BoundLevel::kPose)->feasible);
  // The parent's pose bound is now cached: asking for it costs no solve.
  e = ev.evaluate(task, {seq[0]}, BoundLevel::kPose, kNoBudget);
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(ev.counters().solves[kPose], 2);
  EXPECT_EQ(ev.counters().cached[kPose], 1);

  // The path solves its sequence bound once and starts from it.
  e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_GT(e.cost, 0.0);
  EXPECT_EQ(ev.counters().solves[kSeq], 1);
  EXPECT_EQ(ev.counters().solves[kPath], 1);
  e = ev.evaluate(task, seq, BoundLevel::kSequence, kNoBudget);
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(ev.counters().solves[kSeq], 1);  // cached
  e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(ev.counters().solves[kPath], 1);  // cached
  EXPECT_EQ(ev.counters().cached[kPath], 1);

  // Only what later solves need is kept; the feasible path is kept whole (for its trajectory).
  const motion::BoundResult* pose = ev.cached_bound(seq, BoundLevel::kPose);
  ASSERT_NE(pose, nullptr);
  EXPECT_EQ(pose->problem, nullptr);
  EXPECT_EQ(pose->keys.size(), 2u);
  auto path = ev.solved_path(seq);
  ASSERT_NE(path, nullptr);
  EXPECT_TRUE(path->feasible);
  EXPECT_NE(path->problem, nullptr);
  EXPECT_EQ(ev.solved_path({seq[0]}), nullptr);
}

TEST(SceneEvaluator, InfeasibleParentsAndSequenceBoundsDecideWithoutASolve) {
  const PlanningScene s = scene("too_wide");
  const logic::Task task = s.domain->make_task(s);
  SceneEvaluator ev(s, task, motion::BoundOptions{});
  const auto seq = actions(task, {"(grasp left b1 m3)", "(place left b1 goal)"});
  logic::Evaluation e = ev.evaluate(task, seq, BoundLevel::kPose, kNoBudget);
  EXPECT_FALSE(e.feasible);
  EXPECT_NE(e.reason.find(".width"), std::string::npos) << e.reason;  // the reason names the row
  EXPECT_EQ(ev.counters().solves[kPose], 1);  // the parent only
  EXPECT_EQ(ev.counters().decided[kPose], 1);
  e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(ev.counters().solves[kSeq], 1);
  EXPECT_EQ(ev.counters().solves[kPath], 0);  // the sequence bound decided
  EXPECT_EQ(ev.counters().decided[kPath], 1);
  EXPECT_EQ(ev.solved_path(seq), nullptr);
  // The refuting row (the grasp's width, a constant) lies in the first action: the sequence
  // bound and the path name the 1-action prefix, whose own bound is infeasible without a solve.
  EXPECT_EQ(e.refuted_prefix, 1);
  e = ev.evaluate(task, seq, BoundLevel::kSequence, kNoBudget);
  EXPECT_EQ(e.refuted_prefix, 1);
  e = ev.evaluate(task, {seq[0]}, BoundLevel::kSequence, kNoBudget);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.refuted_prefix, 1);
  EXPECT_EQ(ev.counters().solves[kSeq], 2);
}

// A goal occupied since the start refutes the place on it by a constant row of that action (the
// last): the sequence names itself, and its 1-action prefix is feasible.
TEST(SceneEvaluator, AnOccupiedGoalIsRefutedByTheRowsOfThePlaceItself) {
  const PlanningScene s = scene("occupied");
  const logic::Task task = s.domain->make_task(s);
  SceneEvaluator ev(s, task, motion::BoundOptions{});
  const auto seq = actions(task, {"(grasp right b1 m1)", "(place right b1 goal)"});
  logic::Evaluation e = ev.evaluate(task, seq, BoundLevel::kSequence, kNoBudget);
  ASSERT_FALSE(e.feasible);
  EXPECT_NE(e.reason.find(".occupied"), std::string::npos) << e.reason;
  EXPECT_EQ(e.refuted_prefix, 2);
  e = ev.evaluate(task, {seq[0]}, BoundLevel::kSequence, kNoBudget);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_EQ(e.refuted_prefix, 0);
  // Its sequence bound is a relaxation of the path, unless the options solve infeasible paths.
  EXPECT_TRUE(ev.sequence_bound_is_relaxation());
  motion::BoundOptions keys_only;
  keys_only.solve_infeasible_paths = true;
  EXPECT_FALSE(SceneEvaluator(s, task, keys_only).sequence_bound_is_relaxation());
}

// A solve that the caller's deadline cuts short is no verdict: reported as stopped, counted as a
// solve but not as infeasible, and not cached, so that a later call with time solves it again
// and finds the sequence feasible. The budget is far below one Ipopt solve of this path.
TEST(SceneEvaluator, ADeadlineStopsTheSolveWithoutAVerdictAndCachesNothing) {
  const PlanningScene s = scene("direct");
  const logic::Task task = s.domain->make_task(s);
  SceneEvaluator ev(s, task, motion::BoundOptions{});
  const auto seq = actions(task, {"(grasp right b1 m1)", "(place right b1 goal)"});
  for (const BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
    logic::Evaluation e = ev.evaluate(task, seq, level, core::Deadline(1e-4));
    EXPECT_TRUE(e.stopped) << core::bound_level_name(level);
    EXPECT_FALSE(e.feasible) << core::bound_level_name(level);
  }
  EXPECT_EQ(ev.counters().infeasible[kPose] + ev.counters().infeasible[kSeq] + ev.counters().infeasible[kPath], 0);
  EXPECT_EQ(ev.cached_bound(seq, BoundLevel::kPose), nullptr);
  EXPECT_EQ(ev.cached_bound(seq, BoundLevel::kSequence), nullptr);
  EXPECT_EQ(ev.solved_path(seq), nullptr);
  logic::Evaluation e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  EXPECT_FALSE(e.stopped);
  EXPECT_TRUE(e.feasible) << e.reason;
  ASSERT_NE(ev.cached_bound(seq, BoundLevel::kSequence), nullptr);
  EXPECT_TRUE(ev.cached_bound(seq, BoundLevel::kSequence)->feasible);
}

// An interrupt stops a solve the same way (the backend returns at its next iteration).
TEST(SceneEvaluator, AnInterruptStopsTheSolveWithoutAVerdict) {
  const PlanningScene s = scene("direct");
  const logic::Task task = s.domain->make_task(s);
  SceneEvaluator ev(s, task, motion::BoundOptions{});
  const auto seq = actions(task, {"(grasp right b1 m1)", "(place right b1 goal)"});
  core::request_interrupt();
  logic::Evaluation e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  core::clear_interrupt();
  EXPECT_TRUE(e.stopped);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(ev.cached_bound(seq, BoundLevel::kSequence), nullptr);
  e = ev.evaluate(task, seq, BoundLevel::kPath, kNoBudget);
  EXPECT_FALSE(e.stopped);
  EXPECT_TRUE(e.feasible) << e.reason;
}

}  // namespace
}  // namespace dvr::planning
