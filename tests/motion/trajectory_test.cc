// Trajectories: the JSON written for a solved path reads back to the same joint paths, object
// poses and switch slices; and a solved path keeps the collision margin to an obstacle between
// start and goal, checked independently with geometry::signed_distance at the slices and at
// interpolated points between them.
#include "motion/trajectory.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "geometry/distance.h"
#include "domains/pick_place/motion_scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::motion {
namespace {

domains::pick_place::MotionScene scene(const std::string& name) { return domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/" + name + ".yaml"); }

BoundOptions options(int steps) {
  BoundOptions o;
  o.steps_per_phase = steps;
  o.solver_options.max_iterations = 500;
  return o;
}

TEST(TrajectoryTest, JsonReadsBackToTheSolvedPath) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  const domains::pick_place::MotionScene s = scene("pick_place");
  const BoundResult r = solve_path(s.builder(), 2, options(5));
  ASSERT_TRUE(r.feasible) << r.summary();
  const Trajectory traj = make_trajectory(r, s.world, s.name);
  const std::string file = dvr::testing::scratch_dir() + "/motion_trajectory.json";
  traj.write_json(file);
  const nlohmann::json j = nlohmann::json::parse(core::read_file(file));
  const PathProblem& p = *r.problem;
  EXPECT_EQ(j["scene"], "pick_place");
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_NEAR(j["tau"].get<double>(), 0.2, 1e-12);
  ASSERT_EQ(j["joints"].size(), 14u);
  EXPECT_EQ(j["joints"][7], "right_joint1");
  ASSERT_EQ(j["slices"].size(), static_cast<std::size_t>(p.num_slices() + 1));  // start + slices
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int t = -1; t < p.num_slices(); ++t) {
    const nlohmann::json& e = j["slices"][static_cast<std::size_t>(t + 1)];
    EXPECT_EQ(e["slice"].get<int>(), t);
    const Eigen::VectorXd joints = p.joints(r.solver.x, t);
    for (int k = 0; k < joints.size(); ++k) EXPECT_NEAR(e["q"][static_cast<std::size_t>(k)].get<double>(), joints[k], 1e-12);
    p.slice_kinematics(r.solver.x, t, tree, q);
    const Eigen::Isometry3d box = tree.pose(tree.frame_index("box"));
    const auto xyz = e["objects"]["box"]["xyz"].get<std::vector<double>>();
    const auto quat = e["objects"]["box"]["quat"].get<std::vector<double>>();  // w, x, y, z
    EXPECT_NEAR((Eigen::Vector3d(xyz[0], xyz[1], xyz[2]) - box.translation()).norm(), 0.0, 1e-12);
    const Eigen::Quaterniond qb(quat[0], quat[1], quat[2], quat[3]);
    EXPECT_NEAR(qb.angularDistance(Eigen::Quaterniond(box.linear())), 0.0, 1e-9);
    const auto tcp = e["tcp"]["right_tcp"].get<std::vector<double>>();
    EXPECT_NEAR((Eigen::Vector3d(tcp[0], tcp[1], tcp[2]) - tree.pose(tree.frame_index("right_tcp")).translation()).norm(),
                0.0, 1e-12);
  }
  // Two switches: grasp at the end of phase 1 (slice 4), placement at the end of phase 2 (9).
  ASSERT_EQ(j["switches"].size(), 2u);
  EXPECT_EQ(j["switches"][0]["slice"].get<int>(), 4);
  EXPECT_EQ(j["switches"][0]["frame"], "box");
  EXPECT_EQ(j["switches"][0]["parent"], "right_tcp");
  EXPECT_EQ(j["switches"][1]["slice"].get<int>(), 9);
  EXPECT_EQ(j["switches"][1]["parent"], "table");
  // The box is at rest before the grasp and moves with the gripper afterwards.
  EXPECT_EQ(j["slices"][0]["objects"]["box"]["xyz"], j["slices"][4]["objects"]["box"]["xyz"]);
  EXPECT_NE(j["slices"][5]["objects"]["box"]["xyz"], j["slices"][4]["objects"]["box"]["xyz"]);
}

// Minimum signed distance between the wall and every robot link and the box over the path:
// at the slices, and at `between` interpolated configurations between consecutive slices
// (joints linear, switch values of the later slice's mode).
double min_wall_distance(const BoundResult& r, int between) {
  const PathProblem& p = *r.problem;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  double lowest = 1e9;
  for (int t = 0; t < p.num_slices(); ++t) {
    const Eigen::VectorXd qa = p.joints(r.solver.x, t - 1), qb = p.joints(r.solver.x, t);
    for (int k = 0; k <= between; ++k) {
      const double a = between == 0 ? 1.0 : static_cast<double>(k + 1) / (between + 1);
      std::vector<double> x = r.solver.x;
      const Eigen::VectorXd qi = (1.0 - a) * qa + a * qb;
      for (int j = 0; j < p.num_active(); ++j) x[static_cast<std::size_t>(p.slice_variable(t, j))] = qi[j];
      p.slice_kinematics(x, t, tree, q);
      const geometry::Frame& wall = tree.frame(tree.frame_index("wall"));
      const Eigen::Isometry3d wall_pose = tree.pose(tree.frame_index("wall")) * wall.shapes.front().pose;
      for (const geometry::Frame& f : tree.frames()) {
        const bool robot = f.name.rfind("left_", 0) == 0 || f.name.rfind("right_", 0) == 0;
        if (!(robot || f.name == "box") || f.name == "left_link0" || f.name == "right_link0") continue;
        for (const geometry::AttachedShape& s : f.shapes) {
          const double d = geometry::signed_distance(s.shape, tree.pose(tree.frame_index(f.name)) * s.pose,
                                                     wall.shapes.front().shape, wall_pose)
                               .distance;
          lowest = std::min(lowest, d);
        }
      }
    }
  }
  return lowest;
}

// The obstacle scene and its 2-action sequence bound at `steps` per phase (the paths below start
// from it). Built in place and never moved: the bound's problem was built from the scene.
struct ObstacleStart {
  explicit ObstacleStart(int steps)
      : motion_scene(scene("obstacle")), opts(options(steps)), seq(solve_sequence_bound(motion_scene.builder(), 2, opts)) {}
  domains::pick_place::MotionScene motion_scene;
  BoundOptions opts;
  BoundResult seq;
};

TEST(TrajectoryTest, ObstacleBetweenStartAndGoalIsAvoided) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  // Rows constrain the slices only: at 10 steps per phase the interpolated configurations
  // between two slices came 6 mm into the wall; at 20 they keep clear.
  ObstacleStart start(20);
  auto& [s, o, seq] = start;
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(r.feasible) << r.summary();
  const double margin = r.problem->spec().collisions.margin;
  EXPECT_GE(min_wall_distance(r, 0), margin - 1e-3);  // at the slices: the rows' margin
  EXPECT_GT(min_wall_distance(r, 3), 0.0);            // between slices: no contact
  // The wall is really in the way: without collision rows the same path goes through it.
  o.collisions = false;
  const BoundResult blind = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(blind.feasible) << blind.summary();
  EXPECT_LT(min_wall_distance(blind, 0), 0.0);
}


// BoundOptions::collision_between_substeps: at 10 steps per phase, where the rows at the slices
// alone let the path come into the wall between two slices, the check adds rows between slices
// and the path keeps clear at 16 interpolated points per interval (min_wall_distance above, an
// interpolation of its own).
TEST(TrajectoryTest, RowsBetweenSlicesKeepTheObstacleClearAtTenStepsPerPhase) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  ObstacleStart start(10);
  auto& [s, o, seq] = start;
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult slices_only = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(slices_only.feasible) << slices_only.summary();
  EXPECT_LT(min_wall_distance(slices_only, 15), 0.0);  // the case the option is for
  o.collision_between_substeps = 8;
  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(r.feasible) << r.summary();
  EXPECT_GT(r.problem->num_between_slice_rows(), 0);
  EXPECT_GE(min_wall_distance(r, 0), r.problem->spec().collisions.margin - 1e-3);
  EXPECT_GT(min_wall_distance(r, 15), 0.0);
}

// BoundOptions::collision_round_duals: the re-solves of the collision rounds start from the
// last solve's multipliers (Ipopt's warm start). The verdict and the clearance are those of the
// cold re-solves, and the rounds do run differently (the multipliers reach the solver).
TEST(TrajectoryTest, CollisionRoundsFromTheLastMultipliersKeepTheObstacleClear) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  ObstacleStart start(10);
  auto& [s, o, seq] = start;
  ASSERT_TRUE(seq.feasible) << seq.summary();
  o.collision_between_substeps = 8;
  const BoundResult cold = solve_path(s.builder(), 2, o, &seq);
  o.collision_round_duals = true;
  const BoundResult warm = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(cold.feasible) << cold.summary();
  ASSERT_TRUE(warm.feasible) << warm.summary();
  ASSERT_GT(warm.collision_rounds, 0);
  EXPECT_GE(min_wall_distance(warm, 0), warm.problem->spec().collisions.margin - 1e-3);
  EXPECT_GT(min_wall_distance(warm, 15), 0.0);
  EXPECT_NE(warm.solver.iterations, cold.solver.iterations);
}

// BoundOptions::collision_rounds 0: the first solution is checked but not solved again, so the
// path that the slice rows alone let into the wall between two slices (above) is infeasible,
// with a violation between slices against the wall; the check runs at the substeps' points only.
TEST(TrajectoryTest, WithoutCollisionRoundsAPathThroughTheWallBetweenSlicesIsInfeasible) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  ObstacleStart start(10);
  auto& [s, o, seq] = start;
  ASSERT_TRUE(seq.feasible) << seq.summary();
  o.collision_rounds = 0;
  const BoundResult unchecked = solve_path(s.builder(), 2, o, &seq);
  ASSERT_TRUE(unchecked.feasible) << unchecked.summary();   // no check between slices: "feasible"
  const double depth = -min_wall_distance(unchecked, 15);
  ASSERT_GT(depth, 2e-3);  // it passes through the wall by more than the tolerance
  o.collision_between_substeps = 8;
  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  EXPECT_FALSE(r.feasible) << r.summary();
  EXPECT_EQ(r.collision_rounds, 0);
  EXPECT_EQ(r.problem->num_between_slice_rows(), 0);
  int between = 0;
  for (const auto& v : r.violations) {
    if (v.label.rfind("collision_between(", 0) != 0) continue;
    ++between;
    EXPECT_NE(v.label.find("wall"), std::string::npos) << v.label;
    EXPECT_GT(v.value, 1e-3) << v.label;        // deeper than the tolerance
    EXPECT_LE(v.value, depth + 1e-9) << v.label;  // and no deeper than the finer check finds
  }
  EXPECT_GT(between, 0) << r.summary();
}

}  // namespace
}  // namespace dvr::motion
