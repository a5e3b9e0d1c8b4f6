#include "motion/bounds.h"

#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "domains/pick_place/motion_scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::motion {
namespace {

domains::pick_place::MotionScene scene(const std::string& name) { return domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/" + name + ".yaml"); }

// The shipped defaults (motion/configs/bounds.yaml) with every level solved by `solver`.
BoundOptions options(const std::string& solver = "ipopt") {
  BoundOptions o;
  o.use_backend(solver);
  o.steps_per_phase = 5;
  o.solver_options.max_iterations = 500;
  return o;
}

#define REQUIRE_SOLVER(id) \
  if (!solvers::solver_available(id)) {                               \
    GTEST_SKIP() << id << ": not available in this build";             \
  }

TEST(BoundsTest, PickPlaceIsFeasibleAtEveryLevel) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  const BoundOptions o = options();
  const BoundResult pose = solve_pose_bound(s.builder(), 2, o);
  EXPECT_TRUE(pose.feasible) << pose.summary();
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  EXPECT_TRUE(seq.feasible) << seq.summary();
  const BoundResult path = solve_path(s.builder(), 2, o, &seq);
  EXPECT_TRUE(path.feasible) << path.summary();
}

TEST(BoundsTest, BoxOutOfReachIsInfeasibleAtEveryLevel) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("infeasible");
  const BoundOptions o = options();
  for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
    const BoundResult r = solve_bound(level, s.builder(), 2, o);
    EXPECT_FALSE(r.feasible) << r.summary();
    EXPECT_FALSE(r.violations.empty()) << r.summary();
    // The path is not solved: its sequence bound, a relaxation, is already infeasible.
    if (level == BoundLevel::kPath) {
      EXPECT_TRUE(r.from_sequence_bound) << r.summary();
      EXPECT_EQ(r.level, BoundLevel::kPath);
      EXPECT_EQ(r.problem->num_slices(), 2 * o.steps_per_phase);
    }
    // Violations are reported by feature and slice.
    if (!r.violations.empty()) {
      EXPECT_NE(r.violations.front().label.find("@"), std::string::npos);
    }
    // The box beyond reach shows in the grasp's rows, the first action's.
    EXPECT_EQ(r.violated_actions(), std::vector<int>{1}) << r.summary();
  }
}

// Slice t ends at phase time (t + 1) / steps: with 10 steps, slices 0-9 are action 1 and slice
// 19 (time 2.0) is action 2's last; with 1 step (a sequence bound) slice k - 1 is action k.
TEST(BoundsTest, ViolatedActionsMapEachRowSliceToItsAction) {
  BoundResult r;
  r.num_actions = 4;
  r.key_slices_per_phase = 10;
  auto row = [](const std::string& label) { return solvers::Violation{label, solvers::RowType::kInequality, 0.01}; };
  r.violations = {row("place(b1,table)[-x]@39"), row("grasp(right,b1,2).depth[+z]@29"), row("switch1(b1)[x]@19"),
                  row("collision(right_hand,b2)@20"), row("place(b1,table)[-y]@39"), row("a bound without a slice"),
                  row("odd@slice"), row("late@40")};
  EXPECT_EQ(r.violated_actions(), (std::vector<int>{2, 3, 4}));
  r.violations = {row("reach@0"), row("reach@9"), row("reach@10")};
  EXPECT_EQ(r.violated_actions(), (std::vector<int>{1, 2}));
  r.key_slices_per_phase = 1;
  r.violations = {row("grasp@0"), row("place@3")};
  EXPECT_EQ(r.violated_actions(), (std::vector<int>{1, 4}));
  r.feasible = true;
  EXPECT_TRUE(r.violated_actions().empty());
}

// Solved anyway, the path itself is infeasible. An infeasible path verdict of Ipopt always
// comes from its default options: the tuned attempt (the default file's first path attempt)
// fails and the fallback, Ipopt's defaults, confirms.
TEST(BoundsTest, OutOfReachPathSolvedAnywayIsInfeasible) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("infeasible");
  BoundOptions o = options();
  o.solve_infeasible_paths = true;
  const BoundResult r = solve_path(s.builder(), 2, o);
  EXPECT_FALSE(r.feasible) << r.summary();
  EXPECT_FALSE(r.from_sequence_bound);
  ASSERT_EQ(r.attempts.size(), 2u) << r.summary();
  EXPECT_EQ(r.deciding_attempt, 1);
  for (const auto& a : r.attempts) {
    EXPECT_EQ(a.solver, "ipopt");
    EXPECT_FALSE(a.feasible);
  }
  EXPECT_EQ(r.solver.iterations, r.attempts[0].iterations + r.attempts[1].iterations);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_NE(r.violations.front().label.find("@"), std::string::npos);
}

TEST(BoundsTest, ReachTargetPose) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  const Eigen::Vector3d target(0.5, 0.1, 0.9);
  SpecBuilder build = [&](int) {
    PathSpec spec = base_spec(s.world, true);
    domains::pick_place::reach(spec, s.world, "right", target, 1.0);
    return spec;
  };
  const BoundResult r = solve_path(build, 1, options());
  ASSERT_TRUE(r.feasible) << r.summary();
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, r.problem->num_slices() - 1, tree, q);
  const Eigen::Isometry3d tcp = tree.pose(tree.frame_index("right_tcp"));
  EXPECT_NEAR((tcp.translation() - target).norm(), 0.0, 1e-3);
  EXPECT_LT(tcp.linear().col(2).z(), -0.999);
}

// Pose of `frame` at the last slice of a solved path.
Eigen::Isometry3d final_pose(const BoundResult& r, const std::string& frame) {
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, r.problem->num_slices() - 1, tree, q);
  return tree.pose(tree.frame_index(frame));
}

// The object ends upright, its origin `height` above the region's surface frame, inside the region.
void expect_placed(const BoundResult& r, const domains::pick_place::MotionScene& s, const std::string& region, double height,
                   const std::string& object = "box") {
  const Region& goal = s.regions.at(region);
  const Eigen::Isometry3d box = final_pose(r, object);
  const Eigen::Vector3d local = final_pose(r, goal.surface).inverse(Eigen::Isometry) * box.translation();
  EXPECT_LE(std::abs(local.x() - goal.center.x()), goal.half.x() + 1e-3);
  EXPECT_LE(std::abs(local.y() - goal.center.y()), goal.half.y() + 1e-3);
  EXPECT_NEAR(local.z(), height, 1e-3);
  EXPECT_GT(box.linear().col(2).z(), 0.999);
}

TEST(BoundsTest, PickPlaceEndsWithTheBoxUprightOnTheGoal) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  const BoundResult r = solve_path(s.builder(), 2, options());
  ASSERT_TRUE(r.feasible) << r.summary();
  expect_placed(r, s, "goal", 0.03);
  EXPECT_NEAR(final_pose(r, "box").translation().z(), 0.6 + 0.03, 1e-3);
}

// The placement height comes from the surface frame: on a 12 cm platform the box (6 cm high)
// ends with its origin 3 cm above the platform top, upright, inside the region.
TEST(BoundsTest, PlacesOnARaisedSurfaceAtItsHeight) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("shelf");
  const BoundResult r = solve_path(s.builder(), 2, options());
  ASSERT_TRUE(r.feasible) << r.summary();
  EXPECT_NEAR(final_pose(r, "shelf").translation().z(), 0.6 + 0.12, 1e-12);
  expect_placed(r, s, "goal", 0.03);
  EXPECT_NEAR(final_pose(r, "box").translation().z(), 0.6 + 0.12 + 0.03, 1e-3);
  // The box was lifted: at the start it rests on the table 12 cm lower.
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, 0, tree, q);
  EXPECT_NEAR(tree.pose(tree.frame_index("box")).translation().z(), 0.63, 1e-9);
}

// A cylinder (top grasp, fingers closing along its y): feasible at every level, carried with the
// TCP over its top face (1-2 cm below the top, within the radius), placed upright on the goal.
TEST(BoundsTest, CylinderIsPickedFromTheTopAndPlacedUpright) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("cylinder");
  const BoundOptions o = options();
  EXPECT_TRUE(solve_pose_bound(s.builder(), 2, o).feasible);
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(r.feasible) << r.summary();
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, r.problem->switch_slice(0) + 1, tree, q);
  const Eigen::Isometry3d can = tree.pose(tree.frame_index("can"));
  const Eigen::Isometry3d tcp = tree.pose(tree.frame_index("right_tcp"));
  const Eigen::Vector3d in_can = can.inverse(Eigen::Isometry) * tcp.translation();
  // kMinGraspDepth .. kMaxGraspDepth below the top (the 10 cm can leaves the fingers far from the table).
  EXPECT_GE(in_can.z(), 0.05 - domains::pick_place::kMaxGraspDepth - 1e-3);
  EXPECT_LE(in_can.z(), 0.05 - domains::pick_place::kMinGraspDepth + 1e-3);
  EXPECT_LE(in_can.head<2>().norm(), 0.03);
  EXPECT_LT(tcp.linear().col(2).dot(can.linear().col(2)), -0.999);  // pointing down onto the top
  EXPECT_NEAR(std::abs(tcp.linear().col(1).dot(can.linear().col(1))), 1.0, 1e-3);  // mode 3: closing along y
  expect_placed(r, s, "goal", 0.05, "can");
}

// The 4-action handover: grasp(left), handover(right), place(goal), reach(left).
TEST(BoundsTest, HandoverMovesTheBoxFromTheLeftArmToTheRightArm) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("handover");
  ASSERT_EQ(s.actions.size(), 4u);
  const BoundOptions o = options();
  EXPECT_TRUE(solve_pose_bound(s.builder(), 4, o).feasible);
  const BoundResult seq = solve_sequence_bound(s.builder(), 4, o);
  EXPECT_TRUE(seq.feasible) << seq.summary();
  const BoundResult r = solve_path(s.builder(), 4, o, &seq);
  ASSERT_TRUE(r.feasible) << r.summary();
  const PathProblem& p = *r.problem;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  // Before the handover the box rides with the left TCP, afterwards with the right one, and it
  // ends upright on the goal.
  const int handover = p.switch_slice(1), place = p.switch_slice(2);
  auto box_in_tcp = [&](int t, const std::string& tcp) {
    p.slice_kinematics(r.solver.x, t, tree, q);
    return Eigen::Isometry3d(tree.pose(tree.frame_index(tcp)).inverse(Eigen::Isometry) * tree.pose(tree.frame_index("box")));
  };
  const Eigen::Isometry3d left_a = box_in_tcp(p.switch_slice(0), "left_tcp");
  const Eigen::Isometry3d left_b = box_in_tcp(handover - 1, "left_tcp");
  EXPECT_LT((left_a.matrix() - left_b.matrix()).norm(), 1e-6);
  const Eigen::Isometry3d right_a = box_in_tcp(handover, "right_tcp");
  const Eigen::Isometry3d right_b = box_in_tcp(place - 1, "right_tcp");
  EXPECT_LT((right_a.matrix() - right_b.matrix()).norm(), 1e-6);
  // At the handover slice both grippers hold the box: its pose (now on the right TCP) is where
  // the left grasp puts it (continuity, not a jump).
  EXPECT_LT((box_in_tcp(handover, "left_tcp").matrix() - left_b.matrix()).norm(), 2e-3);
  expect_placed(r, s, "goal", 0.1);  // the 20 cm box's origin is at half its height
}

// BoundOptions::collision_curvature_slack reaches every level's problem, and with curvature only
// for collision rows within 1 cm of the margin Ipopt still solves the shipped pick-place and
// handover paths, whose trajectories keep every collision pair clear (re-checked on all pairs).
TEST(BoundsTest, CollisionCurvatureNearContactOnlyStillSolvesTheShippedPaths) {
  REQUIRE_SOLVER("ipopt");
  for (const auto& [name, n] : {std::pair<std::string, int>{"pick_place", 2}, {"handover", 4}}) {
    const domains::pick_place::MotionScene s = scene(name);
    BoundOptions o = options();
    o.collision_curvature_slack = 0.01;
    const BoundResult seq = solve_sequence_bound(s.builder(), n, o);
    ASSERT_TRUE(seq.feasible) << name << ": " << seq.summary();
    const BoundResult r = solve_path(s.builder(), n, o, &seq);
    ASSERT_TRUE(r.feasible) << name << ": " << r.summary();
    EXPECT_EQ(r.problem->spec().collisions.curvature_slack, 0.01) << name;
    EXPECT_GT(r.problem->num_collision_rows(), 0) << name;
    EXPECT_TRUE(r.problem->collision_violations(r.solver.x, o.feasibility_tolerance).empty()) << name;
    expect_placed(r, s, "goal", name == "handover" ? 0.1 : 0.03);
  }
}

// The scene needs both arms: the box is out of the right arm's reach and the goal out of the
// left arm's, already at the pose bound (the relaxation), so no single-arm skeleton exists.
TEST(BoundsTest, HandoverSceneNeedsBothArms) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("handover");
  domains::pick_place::MotionScene right_picks = s;
  right_picks.actions = {s.actions[0]};
  right_picks.actions[0].robot = "right";
  EXPECT_FALSE(solve_pose_bound(right_picks.builder(), 1, options()).feasible);
  domains::pick_place::MotionScene left_places = s;
  left_places.actions = {s.actions[0], s.actions[2]};
  EXPECT_TRUE(solve_pose_bound(left_places.builder(), 1, options()).feasible);
  EXPECT_FALSE(solve_pose_bound(left_places.builder(), 2, options()).feasible);
  EXPECT_FALSE(solve_sequence_bound(left_places.builder(), 2, options()).feasible);
}

// BoundOptions::key_collisions: the sequence bound's keys then keep the table pairs (robot links
// and held objects vs static shapes) apart by the margin (checked at the solution against every
// pair of the key problem).
TEST(BoundsTest, KeyCollisionsKeepSequenceKeysClear) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("handover");
  BoundOptions o = options();
  o.key_collisions = true;
  const BoundResult with = solve_sequence_bound(s.builder(), 4, o);
  ASSERT_TRUE(with.feasible) << with.summary();
  EXPECT_TRUE(with.problem->spec().collisions.enabled);
  EXPECT_TRUE(with.problem->collision_violations(with.solver.x, o.feasibility_tolerance).empty());
  o.key_collisions = false;
  const BoundResult without = solve_sequence_bound(s.builder(), 4, o);
  ASSERT_TRUE(without.feasible) << without.summary();
  EXPECT_FALSE(without.problem->spec().collisions.enabled);
}

// A key that needs the hand in the table: the TCP 5 mm above the table top, pointing down, puts
// the fingertips 4.2 mm above it, closer than the 1 cm margin. Without key collisions the
// sequence bound accepts it (and its keys collide, checked by a key problem with the pairs);
// with them it is rejected, as is the path.
TEST(BoundsTest, KeyCollisionsRejectAHandInTheTable) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  SpecBuilder build = [&](int) {
    PathSpec spec = base_spec(s.world, true);
    domains::pick_place::reach(spec, s.world, "right", Eigen::Vector3d(0.5, 0.1, 0.6 + 0.005), 1.0);
    return spec;
  };
  BoundOptions o = options();
  o.key_collisions = false;
  const BoundResult without = solve_sequence_bound(build, 1, o);
  ASSERT_TRUE(without.feasible) << without.summary();
  PathSpec spec = build(1);
  spec.stop_at_end = false;
  spec.collisions.curvature = false;
  const PathProblem checker(spec, Timing{1, 1, o.phase_duration, 1});
  ASSERT_EQ(checker.program().num_variables(), without.problem->program().num_variables());
  bool finger_in_table = false;
  for (const auto& v : checker.collision_violations(without.solver.x, o.feasibility_tolerance)) {
    finger_in_table = finger_in_table || (v.pair.find("right_finger") != std::string::npos &&
                                          v.pair.find("table") != std::string::npos && v.distance < 0.005);
  }
  EXPECT_TRUE(finger_in_table);
  o.key_collisions = true;
  const BoundResult with = solve_sequence_bound(build, 1, o);
  EXPECT_FALSE(with.feasible) << with.summary();
  const BoundResult path = solve_path(build, 1, o, &with);
  EXPECT_FALSE(path.feasible);
  o.solve_infeasible_paths = true;
  const BoundResult solved = solve_path(build, 1, o, &with);
  EXPECT_FALSE(solved.feasible) << solved.summary();
}

// BoundOptions::path_start_key_collisions: the path starts from keys solved with collision rows
// when those are feasible (the handover: feasible, and the path is), else from the sequence
// bound's own keys (the hand in the table: infeasible with the rows, and the path stays
// infeasible: only the start changes, never a verdict).
TEST(BoundsTest, PathStartsFromCollisionFreeKeysWhenThereAreAny) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("handover");
  BoundOptions o = options();
  o.path_start_key_collisions = true;
  const BoundResult seq = solve_sequence_bound(s.builder(), 4, o);
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult path = solve_path(s.builder(), 4, o, &seq);
  EXPECT_TRUE(path.feasible) << path.summary();
  EXPECT_TRUE(path.started_from_key_collisions);
  o.path_start_key_collisions = false;
  EXPECT_FALSE(solve_path(s.builder(), 4, o, &seq).started_from_key_collisions);

  const domains::pick_place::MotionScene p = scene("pick_place");
  SpecBuilder in_table = [&](int) {
    PathSpec spec = base_spec(p.world, true);
    domains::pick_place::reach(spec, p.world, "right", Eigen::Vector3d(0.5, 0.1, 0.6 + 0.005), 1.0);
    return spec;
  };
  o.path_start_key_collisions = true;
  const BoundResult free = solve_sequence_bound(in_table, 1, o);
  ASSERT_TRUE(free.feasible) << free.summary();
  const BoundResult stuck = solve_path(in_table, 1, o, &free);
  EXPECT_FALSE(stuck.started_from_key_collisions);
  EXPECT_FALSE(stuck.feasible) << stuck.summary();
}

// The key solve with collision rows starts from the sequence bound's keys: keys that already
// clear those rows (the pick-and-place scene's grasp and placement, well above the table) are the
// path's start as they are, so the path is bit for bit the one solved from the sequence bound
// without the option. (Solved again from the start configuration, they would be other keys.)
TEST(BoundsTest, KeysClearOfTheKeyCollisionRowsAreThePathStartAsTheyAre) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  BoundOptions o = options();
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  ASSERT_TRUE(seq.feasible) << seq.summary();
  o.path_start_key_collisions = true;
  const BoundResult with = solve_path(s.builder(), 2, o, &seq);
  o.path_start_key_collisions = false;
  const BoundResult without = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(with.feasible) << with.summary();
  EXPECT_TRUE(with.started_from_key_collisions);
  EXPECT_FALSE(without.started_from_key_collisions);
  EXPECT_EQ(with.solver.iterations, without.solver.iterations);
  EXPECT_EQ(with.solver.x, without.solver.x);
}

// The same verdicts with every backend (speed may differ), at every level, on 5-step paths.
// nlopt/slsqp is dense (about 10 s for the handover path); ceres/auglag counts inner
// trust-region iterations, hence its larger limit. The handover's pose bound is compared on its
// first two actions (grasp and handover): the pose bound is not a relaxation, each backend fixes
// the earlier keys at its own greedy solutions, and with the goal at the edge of the right arm's
// reach the later placement then succeeds or misses by a millimetre depending on the backend.
TEST(BoundsTest, BackendsAgreeOnFeasibility) {
  for (const std::string id : {"ipopt", "nlopt/slsqp", "ceres/auglag"}) {
    if (!solvers::solver_available(id)) {
      std::cerr << id << ": not available in this build, skipped\n";
      continue;
    }
    BoundOptions o = options(id);
    o.solver_options.max_iterations = 0;  // each backend's own limit
    for (const std::string name : {"pick_place", "handover", "infeasible"}) {
      const domains::pick_place::MotionScene s = scene(name);
      const int n = static_cast<int>(s.actions.size());
      const bool expected = name != "infeasible";
      for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
        if (id == "ipopt" && name == "handover" && level == BoundLevel::kPath) continue;  // HandoverMoves...
        const int actions = name == "handover" && level == BoundLevel::kPose ? 2 : n;
        const BoundResult r = solve_bound(level, s.builder(), actions, o);
        EXPECT_EQ(r.feasible, expected) << id << " " << name << " " << r.summary();
      }
    }
  }
}

// A backend that solves nothing: it records the time limit it is given and returns as if that
// limit had run out at its start point (infeasible there).
std::vector<double>& recorded_time_limits() {
  static std::vector<double> limits;
  return limits;
}

class TimeLimitRecorder final : public solvers::Solver {
 public:
  std::string id() const override { return "test/time_limit_recorder"; }
  std::string version() const override { return "0"; }
  solvers::Capabilities capabilities() const override { return {true, true, true, true, false, true, ""}; }
  solvers::BackendDefaults defaults() const override { return {}; }
  void validate_options(const std::map<std::string, std::string>&) const override {}
  solvers::Result solve(const solvers::Program&, const std::vector<double>& x0, const solvers::Options& o) override {
    recorded_time_limits().push_back(o.time_limit_seconds);
    solvers::Result r;
    r.status = solvers::Status::kTimeLimit;
    r.x = x0;
    r.max_violation = 1.0;
    r.solver_id = id();
    return r;
  }
};

BoundOptions recorder_options(double deadline_seconds, std::optional<double> attempt_limit) {
  static const bool registered = [] {
    solvers::solver_registry().add("test/time_limit_recorder", [] { return std::make_unique<TimeLimitRecorder>(); });
    return true;
  }();
  (void)registered;
  BoundOptions o = options("test/time_limit_recorder");
  for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
    o.levels.at(level).attempts.front().time_limit_seconds = attempt_limit;
  }
  o.deadline = core::Deadline(deadline_seconds);
  return o;
}

// BoundOptions::deadline caps every attempt's time limit at what is left: a solve it cuts short
// is stopped (no verdict); one cut by the attempt's own smaller limit is an infeasible verdict;
// with the budget spent, no backend is called at all.
TEST(BoundsTest, TheDeadlineCapsEachAttemptsTimeLimit) {
  const domains::pick_place::MotionScene s = scene("pick_place");
  recorded_time_limits().clear();
  BoundResult r = solve_sequence_bound(s.builder(), 2, recorder_options(100.0, std::nullopt));
  ASSERT_EQ(recorded_time_limits().size(), 1u);
  EXPECT_GT(recorded_time_limits()[0], 0.0);
  EXPECT_LE(recorded_time_limits()[0], 100.0);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.stopped) << r.summary();

  recorded_time_limits().clear();
  r = solve_sequence_bound(s.builder(), 2, recorder_options(100.0, 2.0));  // the attempt's own limit binds
  ASSERT_EQ(recorded_time_limits().size(), 1u);
  EXPECT_EQ(recorded_time_limits()[0], 2.0);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.stopped) << r.summary();

  recorded_time_limits().clear();
  r = solve_sequence_bound(s.builder(), 2, recorder_options(500.0, 1000.0));  // the deadline binds
  ASSERT_EQ(recorded_time_limits().size(), 1u);
  EXPECT_LE(recorded_time_limits()[0], 500.0);
  EXPECT_TRUE(r.stopped) << r.summary();

  recorded_time_limits().clear();
  BoundOptions spent = recorder_options(1e-9, std::nullopt);
  while (!spent.deadline.expired()) {
  }
  r = solve_path(s.builder(), 2, spent);
  EXPECT_TRUE(recorded_time_limits().empty());
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.stopped) << r.summary();

  // Without a deadline the attempt's time limit is passed through unchanged (none: 0).
  recorded_time_limits().clear();
  BoundOptions none = recorder_options(1.0, std::nullopt);
  none.deadline = core::Deadline();
  r = solve_sequence_bound(s.builder(), 2, none);
  ASSERT_EQ(recorded_time_limits().size(), 1u);
  EXPECT_EQ(recorded_time_limits()[0], 0.0);
  EXPECT_FALSE(r.stopped);
}

}  // namespace
}  // namespace dvr::motion
