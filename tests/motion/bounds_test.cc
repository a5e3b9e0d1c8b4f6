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
  if (const char* h = std::getenv("DVR_HESS")) o.solver_options.backend["hessian_approximation"] = h;
  if (std::getenv("DVR_NOCOLL")) o.collisions = false;
  if (std::getenv("DVR_VERBOSE")) o.solver_options.verbosity = 2;
  return o;
}

#define REQUIRE_SOLVER(id) \
  if (!solvers::solver_available(id)) GTEST_SKIP() << id << ": not available in this build"

TEST(BoundsTest, PickPlaceIsFeasibleAtEveryLevel) {
  REQUIRE_SOLVER("ipopt");
  const Scene s = scene("pick_place");
  const BoundOptions o = options();
  const BoundResult pose = solve_pose_bound(s.builder(), 2, o);
  EXPECT_TRUE(pose.feasible) << pose.summary();
  std::cerr << pose.summary() << "\n";
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  EXPECT_TRUE(seq.feasible) << seq.summary();
  std::cerr << seq.summary() << "\n";
  const BoundResult path = solve_path(s.builder(), 2, o, &seq);
  EXPECT_TRUE(path.feasible) << path.summary();
  std::cerr << path.summary() << "\n";
}

}  // namespace
}  // namespace dvr::motion
