// The cached skeleton evaluator on real geometry: every prefix is solved at most once per level,
// the pose bound of a child chains from its parent's, the path starts from the cached sequence
// bound, and infeasible parents and sequence bounds decide without a solve.
#include "planning/evaluator.h"

#include <gtest/gtest.h>

#include "core/interrupt.h"
#include "motion/bounds.h"
#include "motion/path_problem.h"
#include "planning/planner.h"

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

// A pick_place scene on the two-arm table of the sampler: `objects` are the lines of its objects
// list, `rest` the regions and the goal.
PlanningScene two_arm_scene(const std::string& name, const std::string& objects, const std::string& rest) {
  const std::string text = "name: " + name + "\n" +
      "domain: pick_place\n"
      "world:\n"
      "  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]\n"
      "  robots:\n"
      "    - {urdf: \"dvr:panda.urdf\", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n"
      "    - {urdf: \"dvr:panda.urdf\", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n"
      "  objects:\n" + objects + rest;
  return planning_scene_from_string(text, name + ".yaml", dvr::testing::source_dir());
}

// Two boxes: b1 at the edge of the left arm's reach, 0.83 m from its base and 1.39 m from the
// right arm's, where no constant reach row decides (the sampler's reach model, 0.8 m, says
// neither arm reaches it; sampled scene 104 of seed 1000); b2 within the right arm's reach.
PlanningScene edge_of_reach_scene() {
  return two_arm_scene("edge_of_reach",
      "    - {name: b1, parent: table, pose: {xyz: [-0.8937, 0.3618, 0.0269], rpy: [0, 0, -0.146]}, shapes: [{shape: {type: box, size: [0.0533, 0.0584, 0.0538]}}]}\n"
      "    - {name: b2, parent: table, pose: {xyz: [0.6, 0.1, 0.0538], rpy: [0, 0, 1.39]}, shapes: [{shape: {type: box, size: [0.0605, 0.0431, 0.1076]}}]}\n",
      "regions:\n"
      "  goal: {surface: table, center: [0.3, 0.25], half: [0.0563, 0.0563]}\n"
      "goal: {object: b1, region: goal}\n");
}

// The edge-of-reach scene with the pick_place planner's bound options, evaluated with the
// domain's action relaxations and without them.
struct RelaxedAndSolved {
  static EvaluatorOptions without() {
    EvaluatorOptions o;
    o.relax_actions = false;
    return o;
  }
  PlanningScene scene = edge_of_reach_scene();
  logic::Task task = scene.domain->make_task(scene);
  motion::BoundOptions options = default_planner_config(*scene.domain).bounds;
  SceneEvaluator relaxed{scene, task, options}, solved{scene, task, options, without()};
};

// The first grasp of an object is bounded once, alone, and its infeasible bound refutes every
// prefix that ends with it, at the pose and the sequence level, without a solve: the same
// verdicts as solving each prefix (relax_actions off), from one solve instead of one per prefix.
TEST(SceneEvaluator, AnInfeasibleFirstGraspIsBoundedOnceAndRefutesEveryPrefixEndingWithIt) {
  RelaxedAndSolved t;
  const logic::Task& task = t.task;
  SceneEvaluator &relaxed = t.relaxed, &solved = t.solved;
  const std::vector<std::vector<logic::ActionId>> prefixes = {
      actions(task, {"(grasp right b2 m1)", "(place right b2 table)", "(grasp left b1 m3)"}),
      actions(task, {"(grasp right b2 m2)", "(grasp left b1 m3)"}),
      actions(task, {"(grasp right b2 m3)", "(place right b2 goal)", "(grasp left b1 m3)"}),
  };
  // The grasp alone: infeasible by a solve (no constant row names it: refuted_prefix 0).
  const auto grasp = actions(task, {"(grasp left b1 m3)"});
  const logic::Evaluation alone = solved.evaluate(task, grasp, BoundLevel::kSequence, kNoBudget);
  ASSERT_FALSE(alone.feasible);
  EXPECT_EQ(alone.refuted_prefix, 0) << alone.reason;
  EXPECT_EQ(alone.reason.find(".reach"), std::string::npos) << alone.reason;
  for (const BoundLevel level : {BoundLevel::kSequence, BoundLevel::kPose}) {
    const auto l = static_cast<std::size_t>(level);
    const long solves_before = relaxed.counters().solves[l];
    for (const auto& prefix : prefixes) {
      const logic::Evaluation a = relaxed.evaluate(task, prefix, level, kNoBudget);
      const logic::Evaluation b = solved.evaluate(task, prefix, level, kNoBudget);
      EXPECT_FALSE(b.feasible) << core::bound_level_name(level) << ": " << b.reason;
      EXPECT_FALSE(a.feasible) << core::bound_level_name(level);
      // The refuting action is the last: the prefix itself, whose bound is infeasible.
      EXPECT_EQ(a.refuted_prefix, static_cast<int>(prefix.size())) << core::bound_level_name(level);
      EXPECT_NE(a.reason.find("relaxation (grasp left b1 m3)"), std::string::npos) << a.reason;
    }
    // One solve (the grasp alone) decided all three.
    EXPECT_EQ(relaxed.counters().solves[l] - solves_before, 1) << core::bound_level_name(level);
    EXPECT_EQ(relaxed.counters().decided[l], 3) << core::bound_level_name(level);
    EXPECT_GE(solved.counters().solves[l], 3) << core::bound_level_name(level);
  }
}

// A feasible relaxation decides nothing: the prefix is solved, with the same verdict as without
// relaxations; a grasp after the object was moved (a re-grasp, a handover) is not relaxed.
TEST(SceneEvaluator, AFeasibleFirstGraspLeavesThePrefixToItsOwnSolve) {
  RelaxedAndSolved t;
  const logic::Task& task = t.task;
  SceneEvaluator &relaxed = t.relaxed, &solved = t.solved;
  const auto regrasp = actions(task, {"(grasp right b2 m1)", "(place right b2 table)", "(grasp right b2 m2)"});
  const auto second = actions(task, {"(grasp left b1 m3)", "(grasp right b2 m1)"});
  for (const auto& prefix : {regrasp, second}) {
    const logic::Evaluation a = relaxed.evaluate(task, prefix, BoundLevel::kSequence, kNoBudget);
    const logic::Evaluation b = solved.evaluate(task, prefix, BoundLevel::kSequence, kNoBudget);
    EXPECT_EQ(a.feasible, b.feasible) << a.reason << " | " << b.reason;
    EXPECT_EQ(a.reason.find("relaxation"), std::string::npos) << a.reason;
  }
  // The re-grasp is not relaxed (b2 was moved) and the first grasp (k = 0) is the prefix itself:
  // each prefix is one solve. The second prefix's b2 grasp is relaxed, feasibly: one more solve.
  EXPECT_EQ(relaxed.counters().solves[kSeq], 3);
  EXPECT_EQ(solved.counters().solves[kSeq], 2);
  EXPECT_EQ(relaxed.counters().decided[kSeq], 0);
  ASSERT_NE(relaxed.cached_bound(actions(task, {"(grasp right b2 m1)"}), BoundLevel::kSequence), nullptr);
  EXPECT_TRUE(relaxed.cached_bound(actions(task, {"(grasp right b2 m1)"}), BoundLevel::kSequence)->feasible);
}

// A grasp whose sequence bound Ipopt's first two attempts end at 2.9 mm of grasp depth
// (Infeasible_Problem_Detected) from the start configuration, while the bound of its 2-action
// extension, of which it is a relaxation, is feasible (sampled scene 8 of verdict_bench's seed 37,
// default ranges; docs/benchmarks.md, "Path verdicts"). With the pick_place planner's sequence
// plan the grasp alone is feasible too (its third attempt starts in the restoration phase), so the
// relaxation is consistent with its extension and the sequence's path is found.
TEST(SceneEvaluator, AFeasibleGraspIsNotRefutedByIpoptsStart) {
  const PlanningScene s = two_arm_scene(
      "grasp_at_depth",
      "    - {name: b1, parent: table, pose: {xyz: [0.5419, -0.1474, 0.0312], rpy: [0, 0, 1.279]}, shapes: [{shape: {type: box, size: [0.0593, 0.051, 0.0624]}}]}\n"
      "    - {name: b2, parent: table, pose: {xyz: [-0.1345, -0.0085, 0.04005], rpy: [0, 0, 0.306]}, shapes: [{shape: {type: box, size: [0.0552, 0.0799, 0.0801]}}]}\n",
      "regions:\n"
      "  goal: {surface: table, center: [-0.1345, -0.0085], half: [0.0516, 0.0516]}\n"
      "goal: {object: b1, region: goal}\n");
  const logic::Task task = s.domain->make_task(s);
  const motion::BoundOptions options = default_planner_config(*s.domain).bounds;
  const auto grasp = actions(task, {"(grasp right b1 m2)"});
  const auto both = actions(task, {"(grasp right b1 m2)", "(place right b1 goal)"});
  // The extension alone (no relaxation): feasible, so its first action's bound must be too.
  SceneEvaluator unrelaxed(s, task, options, [] {
    EvaluatorOptions o;
    o.relax_actions = false;
    return o;
  }());
  ASSERT_TRUE(unrelaxed.evaluate(task, both, BoundLevel::kSequence, kNoBudget).feasible);
  SceneEvaluator ev(s, task, options);
  const logic::Evaluation alone = ev.evaluate(task, grasp, BoundLevel::kSequence, kNoBudget);
  EXPECT_TRUE(alone.feasible) << alone.reason;
  const logic::Evaluation path = ev.evaluate(task, both, BoundLevel::kPath, kNoBudget);
  EXPECT_TRUE(path.feasible) << path.reason;
}

// The domain's relaxations: the first grasp of an object after other actions, alone; nothing for
// the first action, a place, a re-grasp or a handover.
TEST(SceneEvaluator, PickPlaceRelaxesOnlyTheFirstGraspOfAnObject) {
  const PlanningScene s = edge_of_reach_scene();
  const logic::Task task = s.domain->make_task(s);
  const auto seq = actions(task, {"(grasp right b2 m1)", "(place right b2 table)", "(grasp left b1 m2)",
                                  "(grasp right b1 m4)", "(place right b1 goal)", "(grasp left b2 m3)"});
  const std::vector<std::vector<logic::ActionId>> expected = {
      {}, {}, {seq[2]}, {} /* handover */, {}, {} /* b2 again */};
  for (int k = 0; k < static_cast<int>(seq.size()); ++k) {
    EXPECT_EQ(s.domain->action_relaxation(s, task, seq, k), expected[static_cast<std::size_t>(k)]) << "action " << k;
  }
  // Only the first k + 1 actions matter.
  const std::vector<logic::ActionId> shorter(seq.begin(), seq.begin() + 3);
  EXPECT_EQ(s.domain->action_relaxation(s, task, shorter, 2), expected[2]);
}


// Sampled scene 167 of seed 1000: b1 at the far left, the goal at the far right, so the left arm
// puts b1 down on the table and the right arm takes it on. Checked at its slices only
// (collision_between_substeps 0), the path of this 4-action plan lets a body pass through another
// between two slices (the left arm's link7 through the right hand between slices 19 and 20, 5
// cm deep, with the build that found it). With the pick_place planner's setting (8 points per
// interval) the path gets rows between slices and is clear even at 32 points per interval.
TEST(SceneEvaluator, PickPlacePathsAreCheckedBetweenSlices) {
  const PlanningScene s = two_arm_scene(
      "between_slices",
      "    - {name: b1, parent: table, pose: {xyz: [-0.9921, -0.0076, 0.0477], rpy: [0, 0, 0.321]}, shapes: [{shape: {type: box, size: [0.0556, 0.0725, 0.0954]}}]}\n"
      "    - {name: b2, parent: table, pose: {xyz: [-0.6691, 0.0038, 0.02275], rpy: [0, 0, 0.488]}, shapes: [{shape: {type: box, size: [0.0773, 0.0717, 0.0455]}}]}\n",
      "regions:\n"
      "  goal: {surface: table, center: [0.8195, 0.2647], half: [0.0567, 0.0567]}\n"
      "goal: {object: b1, region: goal}\n");
  const logic::Task task = s.domain->make_task(s);
  const auto seq = actions(task, {"(grasp left b1 m2)", "(place left b1 table)", "(grasp right b1 m2)",
                                  "(place right b1 goal)"});
  motion::BoundOptions options = default_planner_config(*s.domain).bounds;
  ASSERT_EQ(options.collision_between_substeps, 8);
  const int n = static_cast<int>(seq.size());
  auto path_of = [&](const motion::BoundOptions& o) {
    SceneEvaluator ev(s, task, o);
    const motion::SpecBuilder build = ev.builder(seq);
    const motion::BoundResult key = motion::solve_sequence_bound(build, n, o);
    EXPECT_TRUE(key.feasible) << key.summary();
    return motion::solve_path(build, n, o, &key);
  };
  const motion::BoundResult with = path_of(options);
  ASSERT_TRUE(with.feasible) << with.summary();
  EXPECT_GT(with.problem->num_between_slice_rows(), 0);
  EXPECT_TRUE(with.problem->between_slice_collisions(with.solver.x, 32, -options.feasibility_tolerance).empty());
  options.collision_between_substeps = 0;
  const motion::BoundResult without = path_of(options);
  ASSERT_TRUE(without.feasible) << without.summary();
  EXPECT_EQ(without.problem->num_between_slice_rows(), 0);
  EXPECT_FALSE(without.problem->between_slice_collisions(without.solver.x, 8, 0.0).empty())
      << "the slices' rows alone kept this path clear: the test scene no longer shows the case";
}

}  // namespace
}  // namespace dvr::planning
