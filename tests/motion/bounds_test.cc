#include "motion/bounds.h"

#include <cstdlib>
#include <iostream>

#include <gtest/gtest.h>

#include "motion/scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::motion {
namespace {

Scene scene(const std::string& name) { return load_scene(dvr::testing::source_dir() + "/motion/scenes/" + name + ".yaml"); }

BoundOptions options(const std::string& solver = "ipopt") {
  BoundOptions o;
  o.solver = solver;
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
  const Scene s = scene("pick_place");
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
  const Scene s = scene("infeasible");
  const BoundOptions o = options();
  for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
    const BoundResult r = solve_bound(level, s.builder(), 2, o);
    EXPECT_FALSE(r.feasible) << r.summary();
    EXPECT_FALSE(r.violations.empty()) << r.summary();
    // Violations are reported by feature and slice.
    if (!r.violations.empty()) {
      EXPECT_NE(r.violations.front().label.find("@"), std::string::npos);
    }
  }
}

TEST(BoundsTest, ReachTargetPose) {
  REQUIRE_SOLVER("ipopt");
  const Scene s = scene("pick_place");
  const Eigen::Vector3d target(0.5, 0.1, 0.9);
  SpecBuilder build = [&](int) {
    PathSpec spec = base_spec(s.world, true);
    reach(spec, s.world, "right", target, 1.0);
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

TEST(BoundsTest, PickPlaceEndsWithTheBoxUprightOnTheGoal) {
  REQUIRE_SOLVER("ipopt");
  const Scene s = scene("pick_place");
  const BoundResult r = solve_path(s.builder(), 2, options());
  ASSERT_TRUE(r.feasible) << r.summary();
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, r.problem->num_slices() - 1, tree, q);
  const Eigen::Isometry3d box = tree.pose(tree.frame_index("box"));
  const Region& goal = s.regions.at("goal");
  EXPECT_LE(std::abs(box.translation().x() - goal.center.x()), goal.half.x() + 1e-3);
  EXPECT_LE(std::abs(box.translation().y() - goal.center.y()), goal.half.y() + 1e-3);
  EXPECT_NEAR(box.translation().z(), 0.6 + 0.03, 1e-3);
  EXPECT_GT(box.linear().col(2).z(), 0.999);
}

// DISABLED: known failure. Ipopt reaches max violation 5.6e-4 (< the 1e-3 tolerance) but stops
// at the 500-iteration limit (about 10 s) without converging, so the verdict is "infeasible".
TEST(BoundsTest, DISABLED_HandoverMovesTheBoxFromTheLeftArmToTheRightArm) {
  REQUIRE_SOLVER("ipopt");
  const Scene s = scene("handover");
  const BoundResult r = solve_path(s.builder(), 3, options());
  ASSERT_TRUE(r.feasible) << r.summary();
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, r.problem->num_slices() - 1, tree, q);
  const Eigen::Vector3d box = tree.pose(tree.frame_index("box")).translation();
  const Region& goal = s.regions.at("goal");
  EXPECT_LE(std::abs(box.x() - goal.center.x()), goal.half.x() + 1e-3);
  EXPECT_LE(std::abs(box.y() - goal.center.y()), goal.half.y() + 1e-3);
  // Neither arm alone: the pick-and-place with one arm is infeasible already at the pose bound.
  Scene one_arm = s;
  one_arm.actions = {s.actions[0], s.actions[2]};
  EXPECT_FALSE(solve_pose_bound(one_arm.builder(), 2, options()).feasible);
}

// The same verdicts with every available backend (speed may differ).
// DISABLED: known failure. nlopt/slsqp does not converge on the feasible pick-place (pose bound
// of the first action, sequence and path); ceres/auglag was a stub when this was written.
TEST(BoundsTest, DISABLED_BackendsAgreeOnFeasibility) {
  for (const std::string id : {"nlopt/slsqp", "ceres/auglag"}) {
    if (!solvers::solver_available(id)) {
      std::cerr << id << ": not available in this build, skipped\n";
      continue;
    }
    const BoundOptions o = options(id);
    for (const std::string name : {"pick_place", "infeasible"}) {
      const Scene s = scene(name);
      const bool expected = name == "pick_place";
      for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
        const BoundResult r = solve_bound(level, s.builder(), 2, o);
        EXPECT_EQ(r.feasible, expected) << id << " " << name << " " << r.summary();
      }
    }
  }
}

}  // namespace
}  // namespace dvr::motion
