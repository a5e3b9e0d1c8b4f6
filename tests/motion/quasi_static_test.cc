// Quasi-static planar pushing (motion/quasi_static.h) and moving switches (Switch::moving) on the
// toy arm: the variable layout of a moving planar joint, hand-derived mass properties, the model's
// rows against values computed by hand, and every Jacobian (joints, per-slice switch coordinates,
// contact variables) against finite differences.
#include "motion/quasi_static.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "motion/contact.h"
#include "motion/path_problem.h"
#include "tests/motion/toy_world.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::motion {
namespace {

using solvers::RowType;

const Timing kTiming{1, 4, 1.0, 2};

// The toy box on a moving planar joint of the root from phase time 0.5 (slices 1 .. 3), pushed
// by link2 over the same interval.
PathSpec pushed_box_spec() {
  PathSpec spec = testing::toy_spec();
  spec.control_scale = 0.0;
  spec.stop_at_end = false;
  Switch sw;
  sw.name = "slide";
  sw.time = 0.5;
  sw.frame = "box";
  sw.parent = spec.tree.frame(0).name;
  sw.type = geometry::JointType::kPlanar;
  sw.moving = true;
  spec.switches.push_back(sw);
  ContactSpec c;
  c.a = "link2";
  c.b = "box";
  c.from = 0.5;
  c.to = 1.0;
  spec.contacts.push_back(c);
  return spec;
}

TEST(MovingSwitch, HasOneVariableBlockPerSliceUpToTheEnd) {
  PathSpec spec = pushed_box_spec();
  spec.contacts.clear();
  PathProblem p(spec, kTiming);
  // 4 slices x 3 joints, then slices 1 .. 3 x 3 planar coordinates.
  ASSERT_EQ(p.program().num_variables(), 12 + 9);
  EXPECT_EQ(p.switch_slice(0), 1);
  EXPECT_EQ(p.switch_last_slice(0), 3);
  EXPECT_EQ(p.switch_variable(0, 0), 12);
  EXPECT_EQ(p.switch_variable_at(0, 2, 3), 20);
  EXPECT_EQ(p.switch_variable_at(0, 0, 0), -1);
  EXPECT_EQ(p.program().variable(15).name, "slide@2/" + p.mode_tree(1).coordinate(p.mode_tree(1).frame(p.spec().frame("box")).q_index).name);
  // The box moves with its slice's coordinates.
  std::vector<double> x = p.initial_guess();
  x[static_cast<std::size_t>(p.switch_variable_at(0, 0, 3))] += 0.1;
  geometry::KinematicTree t2, t3;
  Eigen::VectorXd q;
  p.slice_kinematics(x, 2, t2, q);
  p.slice_kinematics(x, 3, t3, q);
  const int box = p.spec().frame("box");
  EXPECT_NEAR((t3.pose(box).translation() - t2.pose(box).translation()).norm(), 0.1, 1e-12);
}

// The path's guess from two keys per phase (phase times 0.5 and 1.0 = slices 1 and 3 of 4): the
// joints linear from the start through both keys; the moving joint from its no-jump value at its
// first slice (1) to its key at slice 3 (the key at 0.5 falls on the first slice and is left out).
TEST(MovingSwitch, GuessInterpolatesKeysPerHalfPhaseAndTheMovingJoint) {
  PathSpec spec = pushed_box_spec();
  spec.contacts.clear();
  PathProblem p(spec, kTiming);
  const Eigen::Vector3d start(0.3, 0.4, 0.5), k0(1.0, 0.0, -1.0), k1(2.0, 2.0, 1.0);
  const Eigen::VectorXd init = p.switch_values(p.initial_guess(), 0);
  const Eigen::Vector3d va(5.0, 5.0, 5.0), vb = init + Eigen::Vector3d(0.2, -0.4, 0.6);
  // (The switch's single value, which a moving switch with keys ignores, is far off.)
  const std::vector<double> x =
      p.interpolated_guess({k0, k1}, {{0, Eigen::Vector3d(9.0, 9.0, 9.0)}}, {{0, {{0.5, va}, {1.0, vb}}}}, 2);
  const Eigen::Vector3d expected[4] = {0.5 * (start + k0), k0, 0.5 * (k0 + k1), k1};
  for (int t = 0; t < 4; ++t) EXPECT_LT((p.joints(x, t) - expected[t]).norm(), 1e-12) << "slice " << t;
  EXPECT_LT((p.switch_values_at(x, 0, 1) - init).norm(), 1e-12);
  EXPECT_LT((p.switch_values_at(x, 0, 2) - (0.5 * (init + vb))).norm(), 1e-12);
  EXPECT_LT((p.switch_values_at(x, 0, 3) - vb).norm(), 1e-12);
  // One key per phase (the default) reaches k0 at the phase's end.
  const std::vector<double> y = p.interpolated_guess({k0}, {});
  EXPECT_LT((p.joints(y, 1) - (0.5 * (start + k0))).norm(), 1e-12);
  EXPECT_LT((p.joints(y, 3) - k0).norm(), 1e-12);
}

TEST(MovingSwitch, EndsAtTheNextSwitchOfTheSameFrame) {
  PathSpec spec = pushed_box_spec();
  spec.contacts.clear();
  Switch again = spec.switches[0];
  again.name = "slide2";
  again.time = 0.75;  // slice 2
  spec.switches.push_back(again);
  PathProblem p(spec, kTiming);
  EXPECT_EQ(p.switch_last_slice(0), 2);  // read by the continuity row at slice 2
  EXPECT_EQ(p.switch_last_slice(1), 3);
  EXPECT_EQ(p.program().num_variables(), 12 + 6 + 6);
}

TEST(QuasiStaticBody, BoxMassAndMomentsMatchTheClosedForms) {
  const double a = 0.1, b = 0.2, c = 0.05, rho = 700.0;
  const QuasiStaticBody body = quasi_static_body(*geometry::make_box(Eigen::Vector3d(a, b, c)), rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(body.mass, m, 1e-12);
  EXPECT_NEAR(body.inertia.x(), m * (b * b + c * c) / 12.0, 1e-12);
  EXPECT_NEAR(body.inertia.y(), m * (a * a + c * c) / 12.0, 1e-12);
  EXPECT_NEAR(body.inertia.z(), m * (a * a + b * b) / 12.0, 1e-12);
  EXPECT_NEAR(body.center.norm(), 0.0, 1e-12);
}

TEST(QuasiStaticBody, RightTriangleCentroidAndPolarMoment) {
  // Legs 0.3 (x) and 0.15 (y) at the origin: centroid (0.1, 0.05); about it
  // int x^2 dA = a^3 b / 36, int y^2 dA = a b^3 / 36.
  const double a = 0.3, b = 0.15, h = 0.1, rho = 400.0;
  const geometry::ShapePtr prism = geometry::make_prism({{0, 0}, {a, 0}, {0, b}}, h);
  const QuasiStaticBody body = quasi_static_body(*prism, rho);
  const double area = 0.5 * a * b, m = rho * area * h;
  EXPECT_NEAR(body.mass, m, 1e-9);
  EXPECT_NEAR(body.center.x(), a / 3.0, 1e-12);
  EXPECT_NEAR(body.center.y(), b / 3.0, 1e-12);
  EXPECT_NEAR(body.inertia.z(), rho * h * (a * a * a * b + a * b * b * b) / 36.0, 1e-12);
}

TEST(QuasiStaticConstants, RejectNonPositiveValues) {
  QuasiStaticConstants c;
  EXPECT_NO_THROW(c.validate());
  c.k = 0.0;
  EXPECT_THROW(c.validate(), core::InputError);
  c = {};
  c.mu = std::nan("");
  EXPECT_THROW(c.validate(), core::InputError);
}

class QuasiStaticTest : public ::testing::Test {
 protected:
  PathSpec spec = pushed_box_spec();
  int box = spec.frame("box");
  QuasiStaticBody body = quasi_static_body(*geometry::make_box(Eigen::Vector3d(0.05, 0.05, 0.05)), 1000.0);
  QuasiStaticConstants constants{0.7, 1.3, 1000.0};

  // Rows of the feature at slice t of problem p under x (its single evaluator instance there).
  Eigen::VectorXd rows_at(const PathProblem& p, const std::vector<double>& x, int t) {
    for (const auto& e : p.program().evaluators()) {
      if (e->name() != "qs@" + std::to_string(t)) continue;
      std::vector<double> local(e->variables().size());
      for (std::size_t i = 0; i < local.size(); ++i) local[i] = x[static_cast<std::size_t>(e->variables()[i])];
      Eigen::VectorXd y(e->num_rows());
      e->evaluate(local.data(), y.data(), nullptr);
      return y;
    }
    ADD_FAILURE() << "no evaluator qs@" << t;
    return {};
  }
};

TEST_F(QuasiStaticTest, RowsEqualTheHandComputedTwistMinusTheScaledWrench) {
  spec.add("qs", quasi_static("qs", box, {0}, body, constants, kTiming.tau()), 0.5, 1.0, RowType::kEquality);
  PathProblem p(spec, kTiming);
  std::vector<double> x = p.initial_guess();
  // At slice 2: the box moved 1 cm along x and turned 0.02 rad since slice 1; a force of 3 N
  // along y applied 2 cm along x from the centre.
  const int t = 2;
  x[static_cast<std::size_t>(p.switch_variable_at(0, 0, t))] += 0.01;
  x[static_cast<std::size_t>(p.switch_variable_at(0, 2, t))] += 0.02;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  p.slice_kinematics(x, t, tree, q);
  const Eigen::Vector3d centre = tree.pose(box).translation();
  const Eigen::Vector3d poa = centre + Eigen::Vector3d(0.02, 0.0, 0.0);
  for (int d = 0; d < 3; ++d) {
    x[static_cast<std::size_t>(p.contact_variable(0, t, d))] = poa[d];
    x[static_cast<std::size_t>(p.contact_variable(0, t, 3 + d))] = d == 1 ? 3.0 : 0.0;
  }
  const Eigen::VectorXd y = rows_at(p, x, t);
  const double tau = kTiming.tau();
  ASSERT_EQ(y.size(), 6);
  EXPECT_NEAR(y[0], 0.7 * 0.01 / tau, 1e-9);
  EXPECT_NEAR(y[1], 0.7 * 0.0 - 1.3 * 3.0 / body.mass, 1e-9);
  EXPECT_NEAR(y[2], 0.0, 1e-12);
  EXPECT_NEAR(y[3], 0.0, 1e-9);
  EXPECT_NEAR(y[4], 0.0, 1e-9);
  // Torque about z: 0.02 x 3 = 0.06 N m.
  EXPECT_NEAR(y[5], 0.7 * 0.02 / tau - 1.3 * 0.06 / body.inertia.z(), 1e-9);
  // Without force the row is the twist alone: at rest, zero.
  const std::vector<double> x0 = p.initial_guess();
  EXPECT_NEAR(rows_at(p, x0, t).norm(), 0.0, 1e-12);
}

// The program's Jacobians against finite differences at three random points (every variable
// moved by up to 0.3; a force along the normal's lambda drawn from [0.5, 3]).
void expect_fd_at_random_points(const PathProblem& p) {
  dvr::testing::DerivativeCheckOptions o;
  o.step = 1e-6;
  o.absolute_tolerance = 1e-5;
  o.relative_tolerance = 1e-5;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    core::Rng rng(seed);
    std::vector<double> x = p.initial_guess();
    for (double& v : x) v += rng.uniform(-0.3, 0.3);
    if (p.spec().contacts[0].force_along_normal) {
      for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
        x[static_cast<std::size_t>(p.contact_variable(0, t, 3))] = rng.uniform(0.5, 3.0);
      }
    }
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), x, o)) << "seed " << seed;
  }
}

TEST_F(QuasiStaticTest, JacobiansMatchFiniteDifferences) {
  spec.add("qs", quasi_static("qs", box, {0}, body, constants, kTiming.tau()), 0.5, 1.0, RowType::kSumOfSquares);
  expect_fd_at_random_points(PathProblem(spec, kTiming));
}

// The force as lambda along the inward normal of the box's +x face (ContactSpec::
// force_along_normal): the force turns with the box's yaw, so the rows depend on the planar
// joint through the force as well (the chain rule of the path problem).
TEST_F(QuasiStaticTest, JacobiansMatchFiniteDifferencesWithAForceAlongTheNormal) {
  spec.contacts[0].face = ContactFace{Eigen::Vector3d(0.025, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                      Eigen::Vector2d(0.025, 0.025)};
  spec.contacts[0].force_along_normal = true;
  spec.add("qs", quasi_static("qs", box, {0}, body, constants, kTiming.tau()), 0.5, 1.0, RowType::kSumOfSquares);
  expect_fd_at_random_points(PathProblem(spec, kTiming));
}

TEST_F(QuasiStaticTest, JacobiansMatchFiniteDifferencesOnATiltedFreeBody) {
  // A free (not planar) moving joint: the world inertia turns with the body, every row moves.
  spec.switches[0].type = geometry::JointType::kFree;
  body.inertia = Eigen::Vector3d(0.3, 0.5, 0.7);
  spec.add("qs", quasi_static("qs", box, {0}, body, constants, kTiming.tau()), 0.75, 0.75, RowType::kSumOfSquares);
  PathProblem p(spec, kTiming);
  dvr::testing::DerivativeCheckOptions o;
  o.step = 1e-6;
  o.absolute_tolerance = 1e-5;
  o.relative_tolerance = 1e-5;
  core::Rng rng(7);
  std::vector<double> x = p.initial_guess();
  // Random joints, positions, forces and PoAs; equal rotations at slices 1 and 2 (the angular
  // velocity's Jacobian is exact there).
  for (double& v : x) v += rng.uniform(-0.3, 0.3);
  for (int d = 3; d < 6; ++d) {
    const double w = rng.uniform(-0.5, 0.5);
    x[static_cast<std::size_t>(p.switch_variable_at(0, d, 1))] = w;
    x[static_cast<std::size_t>(p.switch_variable_at(0, d, 2))] = w;
  }
  EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), x, o));
}

}  // namespace
}  // namespace dvr::motion
