// Every feature's Jacobian against central finite differences, on the dual-Panda world with a
// grasp switch (so that free-joint coordinates enter the Jacobians too).
#include "motion/features.h"
#include "motion/collisions.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "geometry/world.h"
#include "motion/path_problem.h"
#include "motion/motion_world.h"
#include "tests/testing/jacobian_check.h"
#include "tests/testing/test_paths.h"

namespace dvr::motion {
namespace {

using solvers::RowType;

MotionWorld panda_world() {
  return make_motion_world(geometry::load_world(dvr::testing::source_dir() + "/domains/assets/dual_panda_world.yaml"));
}

// One objective over two phases with a grasp of box_right by the right TCP at phase 1.
void expect_fd(const MotionWorld& w, FeaturePtr feature, double from = 0.0, double to = -1.0,
               double step = 1e-6, double abs_tol = 1e-6) {
  PathSpec spec = base_spec(w, false);
  spec.control_scale = 0.0;
  spec.stop_at_end = false;
  Switch sw;
  sw.time = 1.0;
  sw.frame = "box_right";
  sw.parent = "right_tcp";
  spec.switches.push_back(sw);
  spec.add("f", std::move(feature), from, to, RowType::kSumOfSquares);
  PathProblem p(spec, Timing{2, 2, 1.0, 2});
  core::Rng rng(11);
  dvr::testing::DerivativeCheckOptions o;
  o.step = step;
  o.absolute_tolerance = abs_tol;
  o.relative_tolerance = 1e-4;
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> x = p.initial_guess();
    for (double& v : x) v += rng.uniform(-0.2, 0.2);
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), x, o));
  }
}

class FeaturesTest : public ::testing::Test {
 protected:
  MotionWorld w = panda_world();
  int tcp = w.world.tree.frame_index("right_tcp");
  int ltcp = w.world.tree.frame_index("left_tcp");
  int box = w.world.tree.frame_index("box_right");
  int table = w.world.tree.frame_index("table");
  int link5 = w.world.tree.frame_index("right_link5");
};

TEST_F(FeaturesTest, JointState) { expect_fd(w, joint_state(14)); }
TEST_F(FeaturesTest, FramePosition) { expect_fd(w, frame_position("p", tcp, Eigen::Vector3d(0.01, 0.02, 0.03))); }
TEST_F(FeaturesTest, PositionDifference) { expect_fd(w, position_difference("d", tcp, ltcp)); }
TEST_F(FeaturesTest, PositionDifferenceWithHeldObject) { expect_fd(w, position_difference("d", box, ltcp), 1.0, -1.0); }
TEST_F(FeaturesTest, RelativePosition) { expect_fd(w, relative_position("r", tcp, link5, Eigen::Vector3d(0.1, 0, 0))); }
TEST_F(FeaturesTest, RelativePositionInHeldObject) { expect_fd(w, relative_position("r", ltcp, box), 1.0, -1.0); }
TEST_F(FeaturesTest, AxisAlignment) {
  expect_fd(w, axis_alignment("a", tcp, Eigen::Vector3d::UnitY(), box, Eigen::Vector3d::UnitX()));
}
TEST_F(FeaturesTest, InsideBox) {
  expect_fd(w, inside_box("in", ltcp, Eigen::Vector3d::Zero(), box, Eigen::Vector3d(0, 0, 0.01),
                          Eigen::Vector3d(0.03, 0.02, 0.01), 0.005));
}
// inside_box's rows at a point placed by hand: the left TCP 1 cm from the box centre along x
// (box_right's frame), half extents (3, 2, 1) cm, margin 5 mm. Rows +-x: 0.01 - 0.03 + 0.005 and
// -0.01 - 0.03 + 0.005; +-y: -0.02 + 0.005; +-z: -0.01 + 0.005. 2.7 cm off centre along x the
// +x row is violated by the margin alone (0.027 - 0.03 + 0.005 = 0.002).
TEST_F(FeaturesTest, InsideBoxRowsAtAHandPlacedPoint) {
  SliceState s;
  s.tree = w.world.tree;
  s.q = w.world.home;
  s.ensure_forward();
  const Eigen::Isometry3d b = s.tree.pose(box);
  const Eigen::Vector3d rel = b.linear().transpose() * (s.tree.pose(ltcp).translation() - b.translation());
  const Eigen::Vector3d half(0.03, 0.02, 0.01);
  SliceState* states[1] = {&s};
  auto rows = [&](const Eigen::Vector3d& offset) {
    FeaturePtr f = inside_box("in", ltcp, Eigen::Vector3d::Zero(), box, rel - offset, half, 0.005);
    f->reserve(s.num_coordinates());
    Eigen::VectorXd y(f->dim());
    f->evaluate(states, y.data(), nullptr);
    return y;
  };
  const Eigen::VectorXd inside = rows(Eigen::Vector3d(0.01, 0.0, 0.0));
  ASSERT_EQ(inside.size(), 6);
  const double expected[6] = {-0.015, -0.035, -0.015, -0.015, -0.005, -0.005};
  for (int r = 0; r < 6; ++r) EXPECT_NEAR(inside[r], expected[r], 1e-12) << "row " << r;
  const Eigen::VectorXd in_margin = rows(Eigen::Vector3d(0.027, 0.0, 0.0));
  EXPECT_NEAR(in_margin[0], 0.002, 1e-12);
  EXPECT_NEAR(in_margin[1], -0.052, 1e-12);
}
TEST_F(FeaturesTest, AboveRegion) {
  expect_fd(w, above_region("above", box, table, Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(0.1, 0.1), 0.01));
}
TEST_F(FeaturesTest, SquaredRows) {
  expect_fd(w, squared(relative_position("r", ltcp, tcp)));
  expect_fd(w, squared(select_rows(relative_position("r", ltcp, box), {0})), 1.0, -1.0);
}
TEST_F(FeaturesTest, PoseEquality) { expect_fd(w, pose_equality("pose", tcp, ltcp)); }
TEST_F(FeaturesTest, RotationTrace) { expect_fd(w, rotation_trace("turn", tcp, box)); }
TEST_F(FeaturesTest, VelocityAndAcceleration) {
  expect_fd(w, difference(frame_position("p", tcp), 1, 0.5));
  expect_fd(w, difference(relative_position("r", ltcp, box), 2, 0.5));
}
TEST_F(FeaturesTest, NegativeDistance) {
  const auto& hand = w.world.tree.frame(w.world.tree.frame_index("right_link7")).shapes.front();
  const auto& obj = w.world.tree.frame(box).shapes.front();
  // FCL witness points are accurate to ~1e-7 m: larger steps and tolerance.
  expect_fd(w,
            negative_distance("d", w.world.tree.frame_index("right_link7"), geometry::DistanceShape(hand.shape),
                              hand.pose, box, geometry::DistanceShape(obj.shape), obj.pose),
            0.0, -1.0, 1e-4, 1e-5);
}
TEST_F(FeaturesTest, CollisionRows) {
  PathSpec spec = base_spec(w, true);
  CollisionShapeCache cache;
  CollisionSpec cs = spec.collisions;
  cs.cutoff = 10.0;  // every pair exact
  expect_fd(w, make_collision_feature(w.world.tree, cs, cache), 0.0, -1.0, 1e-4, 1e-5);
}
TEST_F(FeaturesTest, CollisionCutoffCullsFarPairsWithoutChangingNearOnes) {
  PathSpec spec = base_spec(w, true);
  CollisionShapeCache cache;
  CollisionSpec near = spec.collisions, all = spec.collisions;
  near.cutoff = 0.08;
  all.cutoff = 10.0;
  auto fn = make_collision_feature(w.world.tree, near, cache);
  auto fa = make_collision_feature(w.world.tree, all, cache);
  ASSERT_EQ(fn->dim(), fa->dim());
  ASSERT_GT(fn->dim(), 50);
  SliceState s;
  s.tree = w.world.tree;
  s.q = w.world.home;
  SliceState* states[1] = {&s};
  Eigen::VectorXd yn(fn->dim()), ya(fa->dim());
  fn->evaluate(states, yn.data(), nullptr);
  fa->evaluate(states, ya.data(), nullptr);
  EXPECT_EQ(fa->last_exact_queries(), fa->dim());
  EXPECT_LT(fn->last_exact_queries(), fa->dim() / 3);
  for (int r = 0; r < fn->dim(); ++r) {
    // margin - min(d, cutoff): identical where d < cutoff, clipped elsewhere.
    EXPECT_NEAR(yn[r], std::max(ya[r], near.margin - near.cutoff), 1e-9) << fn->row_name(r);
  }
}

}  // namespace
}  // namespace dvr::motion
