#include "motion/path_problem.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "solvers/assembly.h"
#include "solvers/solver.h"
#include "domains/pick_place/motion_scene.h"
#include "tests/motion/toy_world.h"
#include "tests/testing/test_paths.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::motion {
namespace {

using solvers::RowType;

std::vector<double> random_point(const PathProblem& p, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<double> x = p.initial_guess();
  for (double& v : x) v += rng.uniform(-0.3, 0.3);
  return x;
}

TEST(PathProblemTest, VariableLayoutHasOneBlockPerSliceAndPerSwitch) {
  PathSpec spec = testing::toy_spec();
  Switch sw;
  sw.time = 1.0;
  sw.frame = "box";
  sw.parent = "tip";
  spec.switches.push_back(sw);
  Timing timing{2, 5, 1.0, 2};
  PathProblem p(spec, timing);
  // 10 slices x 3 joints + one 6-dof free joint block (not a copy per slice).
  EXPECT_EQ(p.program().num_variables(), 10 * 3 + 6);
  EXPECT_EQ(p.slice_variable(0, 0), 0);
  EXPECT_EQ(p.slice_variable(9, 2), 29);
  EXPECT_EQ(p.switch_variable(0, 0), 30);
  EXPECT_EQ(p.switch_slice(0), 4);
  EXPECT_EQ(p.mode_of_slice(3), 0);
  EXPECT_EQ(p.mode_of_slice(4), 1);
  EXPECT_EQ(p.program().variable(7).name, "q2/j1");
}

TEST(PathProblemTest, JacobianIsExactlyAsSparseAsTheMarkovStructure) {
  PathSpec spec = testing::toy_spec();
  const int tip = spec.frame("tip");
  spec.add("reach", frame_position("tip_pos", tip), 2.0, 2.0, RowType::kEquality, 1.0,
           Eigen::Vector3d(0.5, 0.3, 0.0));
  Timing timing{2, 5, 1.0, 2};
  PathProblem p(spec, timing);
  solvers::ProgramAssembly a(p.program());
  // Acceleration rows of joint j at slice t touch slices max(0, t-2) .. t: 1 + 2 + 8 * 3 = 27 per
  // joint; zero velocity at the end: 3 rows x 2; the tip position: 3 rows x 3 joints.
  EXPECT_EQ(a.num_residuals(), 30);
  EXPECT_EQ(static_cast<int>(a.residual_jacobian_rows().size()), 3 * 27);
  EXPECT_EQ(a.num_equalities(), 3 + 3);
  EXPECT_EQ(static_cast<int>(a.constraint_jacobian_rows().size()), 3 * 2 + 3 * 3);
}

TEST(PathProblemTest, FirstOrderTimingHalvesTheControlStencil) {
  PathSpec spec = testing::toy_spec();
  spec.stop_at_end = false;
  Timing timing{3, 4, 1.0, 1};
  PathProblem p(spec, timing);
  solvers::ProgramAssembly a(p.program());
  EXPECT_EQ(a.num_residuals(), 12 * 3);
  EXPECT_EQ(static_cast<int>(a.residual_jacobian_rows().size()), 3 * (1 + 11 * 2));
  EXPECT_EQ(a.num_constraints(), 0);
}

TEST(PathProblemTest, AssembledJacobianMatchesFiniteDifferences) {
  PathSpec spec = testing::toy_spec();
  const int tip = spec.frame("tip"), box = spec.frame("box");
  Switch sw;
  sw.time = 1.0;
  sw.frame = "box";
  sw.parent = "tip";
  spec.switches.push_back(sw);
  spec.add("grasp", position_difference("tip_box", tip, box), 1.0, 1.0, RowType::kEquality);
  spec.add("carry", frame_position("box_pos", box), 2.0, 2.0, RowType::kEquality, 1.0, Eigen::Vector3d(0.2, 0.5, 0));
  spec.add("box_vel", difference(frame_position("box_pos", box), 1, 0.2), 0.0, -1.0, RowType::kSumOfSquares, 0.1);
  spec.collisions.enabled = true;
  spec.collisions.robot_roots = {"link0"};
  spec.collisions.objects = {"box"};
  spec.collisions.cutoff = 10.0;  // no culling: every pair row is differentiated
  Timing timing{2, 4, 1.0, 2};
  PathProblem p(spec, timing);
  // FCL's GJK witness points are accurate to about 1e-7 m: a larger step keeps the
  // finite-difference noise of the collision rows below the tolerance.
  dvr::testing::DerivativeCheckOptions options;
  options.step = 1e-4;
  options.relative_tolerance = 1e-4;
  options.absolute_tolerance = 1e-5;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), random_point(p, seed), options));
  }
}

TEST(PathProblemTest, ForwardKinematicsRunsOncePerSlicePerEvaluation) {
  PathSpec spec = testing::toy_spec();
  const int tip = spec.frame("tip");
  spec.add("pos", frame_position("tip_pos", tip), 0.0, -1.0, RowType::kSumOfSquares);
  spec.add("vel", difference(frame_position("tip_pos", tip), 1, 0.1), 0.0, -1.0, RowType::kSumOfSquares);
  Timing timing{2, 5, 1.0, 2};
  PathProblem p(spec, timing);
  solvers::ProgramAssembly a(p.program());
  std::vector<double> x = random_point(p, 7);
  a.evaluate(x.data(), true);
  // 10 slices + the constant prefix slice -1 (computed once, never again).
  EXPECT_EQ(p.forward_count(), 11);
  for (double& v : x) v += 0.01;
  a.evaluate(x.data(), true);
  EXPECT_EQ(p.forward_count(), 21);
  x[0] += 0.01;  // only slice 0 changes
  a.evaluate(x.data(), false);
  EXPECT_EQ(p.forward_count(), 22);
}

TEST(PathProblemTest, SwitchCarriesTheBoxToItsTarget) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  PathSpec spec = testing::toy_spec();
  const int tip = spec.frame("tip"), box = spec.frame("box");
  Switch sw;
  sw.time = 1.0;
  sw.frame = "box";
  sw.parent = "tip";
  spec.switches.push_back(sw);
  // Tip within 1 cm of the box centre (inequalities: an equality would repeat the continuity
  // rows in z, where the planar arm cannot move, and make the constraints rank-deficient).
  spec.add("grasp", inside_box("tip_in_box", tip, Eigen::Vector3d::Zero(), box, Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Constant(0.01), 0.0),
           1.0, 1.0, RowType::kInequality);
  const Eigen::Vector3d goal(-0.2, 0.5, 0.0);
  spec.add("carry", frame_position("box_pos", box), 2.0, 2.0, RowType::kEquality, 1.0, goal);
  Timing timing{2, 10, 1.0, 2};
  PathProblem p(spec, timing);
  auto solver = solvers::make_solver("ipopt");
  solvers::Options options;
  options.feasibility_tolerance = 1e-6;
  const solvers::Result r = solver->solve(p.program(), p.initial_guess(), options);
  ASSERT_TRUE(r.success()) << r.message << " max violation " << r.max_violation;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  p.slice_kinematics(r.x, 19, tree, q);
  EXPECT_NEAR((tree.pose(box).translation() - goal).norm(), 0.0, 1e-5);
  // The box does not move before the grasp and rides with the tip afterwards.
  p.slice_kinematics(r.x, 2, tree, q);
  EXPECT_NEAR((tree.pose(box).translation() - Eigen::Vector3d(0.4, 0.4, 0.0)).norm(), 0.0, 1e-9);
  p.slice_kinematics(r.x, 9, tree, q);
  EXPECT_LE((tree.pose(tip).translation() - Eigen::Vector3d(0.4, 0.4, 0.0)).cwiseAbs().maxCoeff(), 0.01 + 1e-6);
}

// The finite-difference second derivatives of the constraint rows (grasps, handover, placement,
// pose continuity at the switches) against central differences of their analytic Jacobians.
TEST(PathProblemTest, ConstraintHessiansMatchFiniteDifferences) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/handover.yaml");
  PathSpec spec = scene.spec(static_cast<int>(scene.actions.size()));
  spec.collisions.enabled = false;
  PathProblem p(spec, Timing{static_cast<int>(scene.actions.size()), 2, 1.0, 2});
  dvr::testing::DerivativeCheckOptions options;
  options.step = 1e-5;
  options.relative_tolerance = 1e-4;
  options.absolute_tolerance = 1e-5;
  int with_hessian = 0;
  for (const auto& e : p.program().evaluators()) with_hessian += e->has_hessian() ? 1 : 0;
  EXPECT_GT(with_hessian, 10);
  for (std::uint64_t seed : {4u, 5u}) {
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), random_point(p, seed), options));
  }
}

// Each collision row is its own evaluator, so its finite-difference curvature perturbs only the
// joints of its pair's two chains: the Hessian block of a row between links of one arm and the
// table (or the other arm) has joints of the robots it names only, whatever other pairs its
// slice has.
TEST(PathProblemTest, EachCollisionRowIsAnEvaluatorOverItsPairsChainsOnly) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/handover.yaml");
  PathSpec spec = scene.spec(static_cast<int>(scene.actions.size()));
  spec.collisions.cutoff = 10.0;  // every allowed pair gets a row at every slice
  const PathProblem p(spec, Timing{static_cast<int>(scene.actions.size()), 2, 1.0, 2});
  ASSERT_GT(p.num_collision_rows(), 0);
  std::map<int, std::string> joint_of;  // global variable -> active joint name
  for (int t = 0; t < p.num_slices(); ++t) {
    for (int j = 0; j < p.num_active(); ++j) {
      if (p.slice_variable(t, j) >= 0) joint_of[p.slice_variable(t, j)] = spec.active[static_cast<std::size_t>(j)];
    }
  }
  int rows = 0, checked = 0, both_arms = 0;
  for (const auto& e : p.program().evaluators()) {
    if (e->name().rfind("collision@", 0) != 0) continue;
    ASSERT_EQ(e->num_rows(), 1) << e->name();
    ++rows;
    const std::string label = e->row_label(0);  // collision(shape a,shape b)@t
    const std::string pair = label.substr(0, label.find('@'));
    const std::size_t comma = pair.find(',');
    const std::string a = pair.substr(pair.find('(') + 1, comma - pair.find('(') - 1);
    const std::string b = pair.substr(comma + 1, pair.size() - comma - 2);
    auto robot = [](const std::string& shape) -> std::string {
      for (const char* prefix : {"left_", "right_"}) {
        if (shape.rfind(prefix, 0) == 0) return prefix;
      }
      return shape.rfind("table", 0) == 0 ? "static" : "";
    };
    const std::string ra = robot(a), rb = robot(b);
    if (ra.empty() || rb.empty()) continue;  // a held or resting object: its chain is a gripper's
    ASSERT_TRUE(e->has_hessian()) << label;
    std::set<int> curved;  // global variables of the row's Hessian block
    for (const auto& [i, j] : e->hessian_sparsity()) {
      curved.insert(e->variables()[static_cast<std::size_t>(i)]);
      curved.insert(e->variables()[static_cast<std::size_t>(j)]);
    }
    std::set<std::string> robots;
    for (int v : curved) {
      ASSERT_TRUE(joint_of.count(v)) << label << ": variable " << v << " is not an arm joint";
      robots.insert(joint_of[v].substr(0, joint_of[v].find('_') + 1));
    }
    for (const std::string& r : robots) EXPECT_TRUE(r == ra || r == rb) << label << " has joints of " << r;
    EXPECT_FALSE(robots.empty()) << label;
    both_arms += robots.size() == 2 ? 1 : 0;
    ++checked;
  }
  EXPECT_EQ(rows, p.num_collision_rows());
  EXPECT_GT(checked, 10);
  EXPECT_GT(both_arms, 0);  // arm-vs-arm rows couple the two arms, and only they do
}

// CollisionSpec::curvature_slack: a collision row whose distance exceeds margin + slack at the
// Hessian's point adds no curvature; every other row (nearer, or any non-collision evaluator)
// has exactly the Hessian it has without the slack.
TEST(PathProblemTest, CollisionRowsFartherThanTheCurvatureSlackAddNoCurvature) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/handover.yaml");
  PathSpec spec = scene.spec(static_cast<int>(scene.actions.size()));
  spec.collisions.cutoff = 10.0;  // every allowed pair gets a row at every slice: near and far ones
  const Timing timing{static_cast<int>(scene.actions.size()), 2, 1.0, 2};
  const PathProblem full(spec, timing);
  const double slack = 0.4;  // splits this scene's rows into near and far ones at the point below
  spec.collisions.curvature_slack = slack;
  const PathProblem cut(spec, timing);
  ASSERT_EQ(full.program().evaluators().size(), cut.program().evaluators().size());
  const std::vector<double> x = random_point(full, 11);
  int far = 0, far_curved = 0, near = 0, other = 0;
  for (std::size_t k = 0; k < full.program().evaluators().size(); ++k) {
    const solvers::Evaluator& a = *full.program().evaluators()[k];
    const solvers::Evaluator& b = *cut.program().evaluators()[k];
    ASSERT_EQ(a.name(), b.name());
    if (!a.has_hessian()) continue;
    std::vector<double> xl;
    for (int i : a.variables()) xl.push_back(x[static_cast<std::size_t>(i)]);
    std::vector<double> rows(static_cast<std::size_t>(a.num_rows())), jac(a.jacobian_sparsity().size());
    const std::vector<double> w(rows.size(), 1.0);
    std::vector<double> ha(a.hessian_sparsity().size()), hb(ha.size());
    a.evaluate(xl.data(), rows.data(), jac.data());
    a.hessian(xl.data(), w.data(), ha.data());
    b.evaluate(xl.data(), rows.data(), jac.data());
    b.hessian(xl.data(), w.data(), hb.data());
    const bool collision = a.name().rfind("collision@", 0) == 0;
    if (collision && rows[0] < -slack) {  // row = margin - distance: farther than the slack
      ++far;
      EXPECT_EQ(hb, std::vector<double>(hb.size(), 0.0)) << a.row_label(0) << " at " << rows[0];
      if (std::any_of(ha.begin(), ha.end(), [](double v) { return v != 0.0; })) ++far_curved;
    } else {
      ++(collision ? near : other);
      EXPECT_EQ(ha, hb) << a.name();
    }
  }
  EXPECT_GT(far, 10);
  EXPECT_GT(far_curved, 10);  // the curvature the slack removes is not zero
  EXPECT_GT(near, 10);
  EXPECT_GT(other, 10);
}

// Objective::curvature: an objective with it off gets no second derivatives (its evaluators
// have no Hessian), while every other constraint keeps its own.
TEST(PathProblemTest, ObjectiveCurvatureOffDropsOnlyItsHessians) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/handover.yaml");
  PathSpec spec = scene.spec(static_cast<int>(scene.actions.size()));
  spec.collisions.enabled = false;
  const Timing timing{static_cast<int>(scene.actions.size()), 2, 1.0, 2};
  auto hessians = [&](const PathSpec& s) {
    std::map<std::string, int> count;  // objective name -> evaluators with a Hessian
    const PathProblem p(s, timing);
    for (const auto& e : p.program().evaluators()) {
      if (e->has_hessian()) ++count[e->name().substr(0, e->name().find('@'))];
    }
    return count;
  };
  const std::map<std::string, int> on = hessians(spec);
  // The first nonlinear constraint objective (one with Hessians).
  std::size_t chosen = spec.objectives.size();
  for (std::size_t i = 0; i < spec.objectives.size() && chosen == spec.objectives.size(); ++i) {
    if (on.count(spec.objectives[i].name)) chosen = i;
  }
  ASSERT_LT(chosen, spec.objectives.size());
  const std::string name = spec.objectives[chosen].name;
  spec.objectives[chosen].curvature = false;
  std::map<std::string, int> off = hessians(spec);
  EXPECT_EQ(off.count(name), 0u) << name;
  std::map<std::string, int> expected = on;
  expected.erase(name);
  EXPECT_EQ(off, expected);
  EXPECT_FALSE(expected.empty());
}

// The constraint Hessians reuse the Jacobian of the last evaluation when it was at the same
// point, and leave the shared slice states at that point: the same values with and without the
// reuse, and every evaluator's rows afterwards as before.
TEST(PathProblemTest, ConstraintHessianReuseIsExact) {
  const domains::pick_place::MotionScene scene = domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/handover.yaml");
  PathSpec spec = scene.spec(static_cast<int>(scene.actions.size()));
  PathProblem p(spec, Timing{static_cast<int>(scene.actions.size()), 2, 1.0, 2});
  const std::vector<double> x = random_point(p, 7), y = random_point(p, 8);
  auto local = [](const solvers::Evaluator& e, const std::vector<double>& v) {
    std::vector<double> out;
    for (int i : e.variables()) out.push_back(v[static_cast<std::size_t>(i)]);
    return out;
  };
  auto all_rows = [&] {
    std::vector<double> out;
    for (const auto& e : p.program().evaluators()) {
      std::vector<double> r(static_cast<std::size_t>(e->num_rows()));
      e->evaluate(local(*e, x).data(), r.data(), nullptr);
      out.insert(out.end(), r.begin(), r.end());
    }
    return out;
  };
  const std::vector<double> before = all_rows();
  int checked = 0;
  for (const auto& e : p.program().evaluators()) {
    if (!e->has_hessian()) continue;
    const std::vector<double> xl = local(*e, x), yl = local(*e, y);
    std::vector<double> w(static_cast<std::size_t>(e->num_rows()));
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 + 0.25 * static_cast<double>(i);
    std::vector<double> rows(w.size()), jac(e->jacobian_sparsity().size());
    const std::size_t nh = e->hessian_sparsity().size();
    std::vector<double> miss(nh), hit(nh);
    e->evaluate(yl.data(), rows.data(), jac.data());
    e->hessian(xl.data(), w.data(), miss.data());
    e->evaluate(xl.data(), rows.data(), jac.data());
    e->hessian(xl.data(), w.data(), hit.data());
    EXPECT_EQ(miss, hit) << e->name();
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_EQ(all_rows(), before);
}


// The toy arm straight (j1 = j2 = 0) swept by j0 from 0.5 rad before the box's bearing (45
// degrees; the box spans 0.375-0.425 m in x and y) to 0.5 rad after it within one interval. Only
// link2 moves with three joints, so only its capsule (radius 2 cm, from 0.6 to 0.9 m along the
// arm) is a candidate against the box. Both slices are far from the box. Halfway the centre of
// the capsule's inner cap lies on the bearing at 0.6 m, (0.42426, 0.42426): inside the box,
// 0.425 - 0.6 cos 45 = 0.74 mm from two faces, so the signed distance is -(0.02 + 0.00074) m.
struct SweptArm {
  PathSpec spec = testing::toy_spec();
  Timing timing{1, 2, 1.0, 2};
  static constexpr double kBearing = M_PI / 4;
  SweptArm() {
    spec.collisions.enabled = true;
    spec.collisions.robot_roots = {"link0"};
    spec.collisions.objects = {"box"};
  }
  std::vector<double> sweep(const PathProblem& p) const {
    std::vector<double> x = p.initial_guess();
    for (int j = 0; j < 3; ++j) {
      x[static_cast<std::size_t>(p.slice_variable(0, j))] = j == 0 ? kBearing - 0.5 : 0.0;
      x[static_cast<std::size_t>(p.slice_variable(1, j))] = j == 0 ? kBearing + 0.5 : 0.0;
    }
    return x;
  }
};

TEST(PathProblemTest, BetweenSliceCheckFindsALinkSweptThroughTheBox) {
  const SweptArm arm;
  const PathProblem p(arm.spec, arm.timing);
  const std::vector<double> x = arm.sweep(p);
  EXPECT_TRUE(p.collision_violations(x, 1e-3).empty());  // what the rows see: the slices are clear
  const auto found = p.between_slice_collisions(x, 4, arm.spec.collisions.margin);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].slice, 0);
  EXPECT_DOUBLE_EQ(found[0].fraction, 0.5);
  EXPECT_NE(found[0].pair.find("link2"), std::string::npos) << found[0].pair;
  EXPECT_NE(found[0].pair.find("box"), std::string::npos) << found[0].pair;
  EXPECT_NEAR(found[0].distance, -(0.02 + 0.425 - 0.6 * std::cos(SweptArm::kBearing)), 1e-6);
  EXPECT_FALSE(found[0].has_row);
  // A quarter of the way the cap's centre is 0.25 rad off the bearing, (0.517, 0.305): 9.5 cm
  // clear. At thirds (0.167 rad off, (0.488, 0.348)) it is 4.9 cm clear and the sweep is missed:
  // the check sees its points only.
  EXPECT_TRUE(p.between_slice_collisions(x, 3, arm.spec.collisions.margin).empty());
  EXPECT_TRUE(p.between_slice_collisions(x, 1, arm.spec.collisions.margin).empty());
  // every_point is for pairs entering or leaving a contact: here the closest point only, of the
  // three that penetrate at 32 substeps (BetweenSliceCheckOfAContactsEndsUsesItsOwnGrid).
  EXPECT_EQ(p.between_slice_collisions(x, 32, arm.spec.collisions.margin, 0, true).size(), 1u);
}

// Rows between slices: the pair's distance at the interpolated configuration, whose Jacobian
// reads both slices' joints with the interpolation weights (finite differences), and the point
// is marked as having its row.
TEST(PathProblemTest, BetweenSliceRowsReadBothSlicesWithTheirWeights) {
  SweptArm arm;
  arm.spec.collisions.cutoff = 0.0;  // no rows at the slices: the program is the new rows only
  PathProblem p(arm.spec, arm.timing);
  const std::vector<double> x = arm.sweep(p);
  auto found = p.between_slice_collisions(x, 4, arm.spec.collisions.margin);
  ASSERT_EQ(found.size(), 1u);
  PathProblem::CollisionViolation quarter = found[0];
  quarter.fraction = 0.25;  // an asymmetric point: weights 3/4 and 1/4
  const int before = static_cast<int>(p.program().evaluators().size());
  EXPECT_EQ(p.add_between_slice_rows({found[0], quarter}), 2);
  EXPECT_EQ(p.add_between_slice_rows({found[0]}), 0);  // has its row already
  EXPECT_EQ(p.num_between_slice_rows(), 2);
  ASSERT_EQ(static_cast<int>(p.program().evaluators().size()), before + 2);
  EXPECT_TRUE(p.between_slice_collisions(x, 4, arm.spec.collisions.margin)[0].has_row);
  // The halfway row's value is margin - distance of the check.
  const solvers::Evaluator& half = *p.program().evaluators()[static_cast<std::size_t>(before)];
  EXPECT_EQ(half.name(), "collision_between@0");
  std::vector<double> xl;
  for (int i : half.variables()) xl.push_back(x[static_cast<std::size_t>(i)]);
  EXPECT_EQ(half.num_local_variables(), 6);  // j0-j2 of slices 0 and 1
  std::vector<double> row(1);
  half.evaluate(xl.data(), row.data(), nullptr);
  EXPECT_NEAR(row[0], arm.spec.collisions.margin - found[0].distance, 1e-9);
  dvr::testing::DerivativeCheckOptions options;
  options.step = 1e-4;
  options.relative_tolerance = 1e-4;
  options.absolute_tolerance = 1e-5;
  for (std::uint64_t seed : {1u, 2u}) {
    std::vector<double> y = x;
    core::Rng rng(seed);
    for (double& v : y) v += rng.uniform(-0.05, 0.05);
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), y, options));
  }
}

// A declared contact of the swept pair (link2 against the box) changes what the check asks of the
// interval (0, 1): entering the contact (its first slice is 1) or leaving it (its last slice is
// 0), the link may reach the contact's penetration and no deeper, and no margin applies; inside
// the contact (both slices) the interval is not checked. The sweep's halfway point is
// 2.074 cm deep (SweptArm).
TEST(PathProblemTest, BetweenSliceCheckLetsAPartComingToAContactReachItsPenetrationOnly) {
  const double depth = 0.02 + 0.425 - 0.6 * std::cos(SweptArm::kBearing);
  auto check = [](double from, double to, double penetration, double limit) {
    SweptArm arm;
    ContactSpec contact;
    contact.a = "link2";
    contact.b = "box";
    contact.from = from;
    contact.to = to;
    contact.penetration = penetration;
    arm.spec.contacts.push_back(contact);
    const PathProblem p(arm.spec, arm.timing);
    return p.between_slice_collisions(arm.sweep(p), 4, limit);
  };
  const double margin = SweptArm().spec.collisions.margin;
  for (const auto& [from, to] : {std::pair{1.0, 1.0}, std::pair{0.5, 0.5}}) {  // entering, leaving
    SCOPED_TRACE(from);
    const auto deep = check(from, to, 0.01, margin);
    ASSERT_EQ(deep.size(), 1u);
    EXPECT_NEAR(deep[0].distance, -depth, 1e-6);
    EXPECT_DOUBLE_EQ(deep[0].fraction, 0.5);
    EXPECT_TRUE(check(from, to, 0.021, margin).empty());  // within the contact's penetration
    // The final check's limit, -1 mm: the point passes with 1.98 cm penetration (2.074 cm is less
    // than 1 mm beyond it), not with 1.96 cm.
    EXPECT_TRUE(check(from, to, 0.0198, -1e-3).empty());
    EXPECT_EQ(check(from, to, 0.0196, -1e-3).size(), 1u);
  }
  EXPECT_TRUE(check(0.5, 1.0, 0.0, margin).empty());  // in contact at both slices
}

// Intervals entering or leaving a contact are checked at their own grid for the contact's pair:
// at thirds the sweep is missed, at quarters found (SweptArm), whichever the other grid is.
TEST(PathProblemTest, BetweenSliceCheckOfAContactsEndsUsesItsOwnGrid) {
  SweptArm arm;
  ContactSpec contact;
  contact.a = "link2";
  contact.b = "box";
  contact.from = 1.0;
  contact.to = 1.0;
  arm.spec.contacts.push_back(contact);
  const PathProblem p(arm.spec, arm.timing);
  const std::vector<double> x = arm.sweep(p);
  const double margin = arm.spec.collisions.margin;
  const auto found = p.between_slice_collisions(x, 3, margin, 4);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].substeps, 4);
  EXPECT_DOUBLE_EQ(found[0].fraction, 0.5);
  EXPECT_EQ(p.between_slice_collisions(x, 0, margin, 4).size(), 1u);  // the contact's ends only
  EXPECT_TRUE(p.between_slice_collisions(x, 4, margin, 3).empty());
  EXPECT_EQ(p.between_slice_collisions(x, 4, margin, 0).size(), 1u);  // 0: the same grid
  // every_point: at 32 substeps the cap's centre is 0.03125 rad off the bearing at 15/32 and
  // 17/32, (0.4107, 0.4373): 1.23 cm beyond the box's edge, 0.77 cm deep with its 2 cm radius; at
  // 14/32 (0.0625 rad, (0.397, 0.450)) 0.5 cm clear. So three points, the closest one without.
  const auto every = p.between_slice_collisions(x, 0, margin, 32, true);
  ASSERT_EQ(every.size(), 3u);
  std::set<double> fractions;
  for (const auto& v : every) fractions.insert(v.fraction * 32);
  EXPECT_EQ(fractions, (std::set<double>{15, 16, 17}));
  EXPECT_EQ(p.between_slice_collisions(x, 0, margin, 32, false).size(), 1u);
}

// The row at a point entering a contact asks for d >= -penetration: its value is
// -penetration - d.
TEST(PathProblemTest, BetweenSliceRowsEnteringAContactAllowItsPenetration) {
  SweptArm arm;
  arm.spec.collisions.cutoff = 0.0;
  ContactSpec contact;
  contact.a = "link2";
  contact.b = "box";
  contact.from = 1.0;
  contact.to = 1.0;
  contact.penetration = 0.005;
  arm.spec.contacts.push_back(contact);
  PathProblem p(arm.spec, arm.timing);
  const std::vector<double> x = arm.sweep(p);
  const auto found = p.between_slice_collisions(x, 4, arm.spec.collisions.margin);
  ASSERT_EQ(found.size(), 1u);
  const int before = static_cast<int>(p.program().evaluators().size());
  ASSERT_EQ(p.add_between_slice_rows(found), 1);
  const solvers::Evaluator& row_at_half = *p.program().evaluators()[static_cast<std::size_t>(before)];
  EXPECT_EQ(row_at_half.name(), "collision_between@0");
  std::vector<double> xl;
  for (int i : row_at_half.variables()) xl.push_back(x[static_cast<std::size_t>(i)]);
  std::vector<double> row(1);
  row_at_half.evaluate(xl.data(), row.data(), nullptr);
  EXPECT_NEAR(row[0], -0.005 - found[0].distance, 1e-9);
}

// A contact's penetration is a depth, never negative.
TEST(PathProblemTest, ANegativeContactPenetrationIsAnError) {
  SweptArm arm;
  ContactSpec contact;
  contact.name = "touch";
  contact.a = "link2";
  contact.b = "box";
  contact.from = 1.0;
  contact.to = 1.0;
  contact.penetration = -0.001;
  arm.spec.contacts.push_back(contact);
  try {
    const PathProblem p(arm.spec, arm.timing);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("touch: penetration must be >= 0 m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvr::motion
