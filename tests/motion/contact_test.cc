// Contact variables, contact features and the collision policy inside a contact, on the toy arm
// (tests/motion/toy_world.h): Jacobians with respect to joints, switch coordinates and contact
// variables against finite differences, hand-derived feature values, the variable layout and
// the avoidance rows of the contact pair.
#include "motion/contact.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "geometry/distance.h"
#include "motion/path_problem.h"
#include "solvers/solver.h"
#include "tests/motion/toy_world.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::motion {
namespace {

using solvers::RowType;

constexpr double kHalf = 0.025;  // half extent of the toy box

// The toy arm with the box re-attached to link1 (free joint) from phase time 0.5, so that the
// contact frames A = link2 and B = box both move with the joints (and B with the switch block),
// and a contact between them over [0.5, 1]: slices 1 .. 3 of Timing{1, 4}.
PathSpec contact_spec(bool moving_box = true) {
  PathSpec spec = testing::toy_spec();
  spec.control_scale = 0.0;
  spec.stop_at_end = false;
  if (moving_box) {
    Switch sw;
    sw.time = 0.5;
    sw.frame = "box";
    sw.parent = "link1";
    spec.switches.push_back(sw);
  }
  ContactSpec c;
  c.a = "link2";
  c.b = "box";
  c.from = 0.5;
  c.to = 1.0;
  spec.contacts.push_back(c);
  return spec;
}

const Timing kTiming{1, 4, 1.0, 2};

// x with joints and switch coordinates perturbed, each slice's PoA at `local` in the box frame
// (plus noise of `poa_noise`) and random forces.
std::vector<double> perturbed(const PathProblem& p, std::uint64_t seed, const Eigen::Vector3d& local,
                              double poa_noise) {
  core::Rng rng(seed);
  std::vector<double> x = p.initial_guess();
  const int first_contact = p.num_contacts() > 0 ? p.contact_variable(0, p.contact_first_slice(0), 0) : p.program().num_variables();
  for (int v = 0; v < first_contact; ++v) x[static_cast<std::size_t>(v)] += rng.uniform(-0.2, 0.2);
  const int box = p.spec().frame("box");
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
    p.slice_kinematics(x, t, tree, q);
    const Eigen::Vector3d noise(rng.uniform(-poa_noise, poa_noise), rng.uniform(-poa_noise, poa_noise),
                                rng.uniform(-poa_noise, poa_noise));
    const Eigen::Vector3d poa = tree.pose(box) * (local + noise);
    for (int d = 0; d < 3; ++d) {
      x[static_cast<std::size_t>(p.contact_variable(0, t, d))] = poa[d];
      const int force = p.contact_variable(0, t, 3 + d);  // a force along the normal: lambda alone
      if (force >= 0) x[static_cast<std::size_t>(force)] = rng.uniform(-2.0, 2.0);
    }
  }
  return x;
}

// Every evaluator of a problem with `feature` over the contact interval against finite
// differences (step and tolerances as for FCL-based features when `fcl`).
void expect_fd(FeaturePtr feature, const Eigen::Vector3d& local, double poa_noise, bool fcl, bool moving_box = true,
               const std::optional<ContactFace>& along_normal_of = std::nullopt) {
  PathSpec spec = contact_spec(moving_box);
  if (along_normal_of) {
    spec.contacts[0].face = along_normal_of;
    spec.contacts[0].force_along_normal = true;
  }
  spec.add("f", std::move(feature), 0.5, 1.0, RowType::kSumOfSquares);
  PathProblem p(spec, kTiming);
  dvr::testing::DerivativeCheckOptions o;
  o.step = fcl ? 1e-4 : 1e-6;
  o.absolute_tolerance = fcl ? 1e-5 : 1e-6;
  o.relative_tolerance = 1e-4;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(p.program(), perturbed(p, seed, local, poa_noise), o));
  }
}

// The rows of the evaluator called `name` at x.
std::vector<double> evaluator_rows(const PathProblem& p, const std::vector<double>& x, const std::string& name) {
  for (const auto& e : p.program().evaluators()) {
    if (e->name() != name) continue;
    std::vector<double> local, rows(static_cast<std::size_t>(e->num_rows()));
    for (int v : e->variables()) local.push_back(x[static_cast<std::size_t>(v)]);
    e->evaluate(local.data(), rows.data(), nullptr);
    return rows;
  }
  ADD_FAILURE() << "no evaluator " << name;
  return {};
}

class ContactTest : public ::testing::Test {
 protected:
  PathSpec spec = contact_spec();
  int link2 = spec.frame("link2");
  int box = spec.frame("box");
  CollisionShape box_shape = frame_shape(spec.tree, box);
  CollisionShape link_shape = frame_shape(spec.tree, link2);
  ContactFace face_x{Eigen::Vector3d(kHalf, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                     Eigen::Vector2d(kHalf, kHalf)};
  // A PoA just outside the box's +x face (its nearest feature is the face).
  Eigen::Vector3d near_face{kHalf + 0.004, 0.006, -0.003};
};

TEST_F(ContactTest, VariableLayoutAppendsSixPerSliceAndLeavesTheRestUnchanged) {
  PathSpec plain = spec;
  plain.contacts.clear();
  PathProblem without(plain, kTiming), with(spec, kTiming);
  const int n = without.program().num_variables();
  ASSERT_EQ(with.program().num_variables(), n + 6 * 3);
  for (int v = 0; v < n; ++v) EXPECT_EQ(with.program().variable(v).name, without.program().variable(v).name);
  EXPECT_EQ(with.contact_first_slice(0), 1);
  EXPECT_EQ(with.contact_last_slice(0), 3);
  EXPECT_EQ(with.contact_variable(0, 0, 0), -1);
  EXPECT_EQ(with.contact_variable(0, 1, 0), n);
  EXPECT_EQ(with.contact_variable(0, 3, 5), n + 17);
  EXPECT_EQ(with.program().variable(n + 9).name, "contact0@2/fx");
  EXPECT_EQ(with.program().evaluators().size(), without.program().evaluators().size());
  const std::vector<double> x0 = without.initial_guess(), x1 = with.initial_guess();
  for (int v = 0; v < n; ++v) EXPECT_EQ(x1[static_cast<std::size_t>(v)], x0[static_cast<std::size_t>(v)]);
}

TEST_F(ContactTest, InitialPoaIsMidwayBetweenTheShapesAndForceZero) {
  PathProblem p(spec, kTiming);
  const std::vector<double> x = p.initial_guess();
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int t = 1; t <= 3; ++t) {
    p.slice_kinematics(x, t, tree, q);
    const geometry::DistanceResult r = geometry::signed_distance(
        link_shape.shape, tree.pose(link2) * link_shape.pose, box_shape.shape, tree.pose(box) * box_shape.pose);
    ASSERT_GT(r.distance, 0.01);
    const Eigen::Matrix<double, 6, 1> v = p.contact_values(x, 0, t);
    const geometry::ShapePtr dot = geometry::make_sphere(1e-6);
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translation() = v.head<3>();
    // The midpoint of the closest points is half the distance from each shape.
    EXPECT_NEAR(geometry::signed_distance(link_shape.shape.shape_ptr(), tree.pose(link2) * link_shape.pose, dot, at).distance,
                0.5 * r.distance, 1e-5);
    EXPECT_NEAR(geometry::signed_distance(box_shape.shape.shape_ptr(), tree.pose(box) * box_shape.pose, dot, at).distance,
                0.5 * r.distance, 1e-5);
    EXPECT_EQ(v.tail<3>().norm(), 0.0);
  }
}

TEST_F(ContactTest, BadDeclarationsAreInputErrors) {
  PathSpec s = spec;
  s.contacts[0].b = "no_such_frame";
  EXPECT_THROW(PathProblem(s, kTiming), core::InputError);
  s = spec;
  s.contacts[0].from = 0.75;
  s.contacts[0].to = 0.5;
  EXPECT_THROW(PathProblem(s, kTiming), core::InputError);
  s = spec;
  s.contacts[0].b = "link2";
  EXPECT_THROW(PathProblem(s, kTiming), core::InputError);
  s = spec;
  s.add("undeclared", contact_force("f", 1), 0.5, 1.0, RowType::kSumOfSquares);
  EXPECT_ANY_THROW(PathProblem(s, kTiming));
  EXPECT_THROW(frame_shape(spec.tree, spec.frame("tip")), core::InputError);
}

// Hand-derived values at the start configuration (box at rest at (0.4, 0.4, 0), axis-aligned).
TEST_F(ContactTest, FeatureValuesAtAKnownPoint) {
  SliceState s;
  s.tree = spec.tree;
  s.q = spec.start;
  s.contact.resize(6);
  s.contact << 0.4 + kHalf, 0.41, 0.0, -2.0, 0.5, 0.0;  // on the +x face, 1 cm along +y
  SliceState* states[1] = {&s};
  double y[5];
  auto f = contact_face("face", 0, box, face_x);
  f->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], 0.0, 1e-12);
  EXPECT_NEAR(y[1], 0.01 - kHalf, 1e-12);
  EXPECT_NEAR(y[2], -0.01 - kHalf, 1e-12);
  EXPECT_NEAR(y[3], -kHalf, 1e-12);
  EXPECT_NEAR(y[4], -kHalf, 1e-12);
  contact_push("push", 0, box_shape, face_x)->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], -2.0, 1e-12);  // 2 N into the box: pushes (<= 0)
  contact_tangential("tan", 0, box_shape, face_x)->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], 0.5, 1e-12);
  EXPECT_NEAR(y[1], 0.0, 1e-12);
  // Without a face the normal is the box's at the PoA: the same push, tangential norm 0.5.
  contact_push("push", 0, box_shape)->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], -2.0, 1e-6);
  contact_tangential("tan", 0, box_shape)->evaluate(states, y, nullptr);
  EXPECT_NEAR(std::hypot(y[0], y[1]), 0.5, 1e-6);
  auto d = contact_surface_distance("on_box", 0, box_shape);
  d->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], 0.0, 1e-6);
  s.contact[0] = 0.4 + kHalf + 0.01;
  d->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], 0.01, 1e-6);
  s.contact[0] = 0.4 + kHalf - 0.005;
  d->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], -0.005, 1e-6);
  contact_point_relative("rel", 0, box)->evaluate(states, y, nullptr);
  EXPECT_NEAR(y[0], kHalf - 0.005, 1e-12);
  EXPECT_NEAR(y[1], 0.01, 1e-12);
  contact_force("f", 0)->evaluate(states, y, nullptr);
  EXPECT_EQ(y[0], -2.0);
  EXPECT_EQ(y[1], 0.5);
}

TEST_F(ContactTest, SideFaceOfABoxMatchesTheHandWrittenFace) {
  const std::vector<geometry::SideFace> faces = box_shape.shape.shape().side_faces();
  bool found = false;
  for (const geometry::SideFace& sf : faces) {
    const ContactFace f = side_face(box_shape.shape.shape(), sf.index);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.normal.dot(f.u), 0.0, 1e-12);
    EXPECT_NEAR(f.half.x(), kHalf, 1e-12);
    EXPECT_NEAR(f.half.y(), kHalf, 1e-12);
    EXPECT_NEAR(f.center.dot(f.normal), kHalf, 1e-12);  // the face plane
    if ((f.normal - Eigen::Vector3d::UnitX()).norm() < 1e-12) {
      found = true;
      EXPECT_NEAR((f.center - face_x.center).norm(), 0.0, 1e-12);
      EXPECT_NEAR(std::abs(f.u.dot(face_x.u)), 1.0, 1e-12);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_THROW(side_face(box_shape.shape.shape(), 4), core::InputError);
  EXPECT_THROW(side_face(link_shape.shape.shape(), 0), core::InputError);
}

// Finite-difference Jacobians: joints, the box's free-joint switch block and contact variables.
TEST_F(ContactTest, PointAndForceJacobians) {
  expect_fd(contact_point("p", 0), near_face, 0.05, false);
  expect_fd(contact_force("f", 0), near_face, 0.05, false);
}
TEST_F(ContactTest, TouchJacobian) {
  expect_fd(negative_distance("touch", link2, link_shape.shape, link_shape.pose, box, box_shape.shape, box_shape.pose),
            near_face, 0.0, true);
}
TEST_F(ContactTest, PoaOnSurfaceJacobians) {
  // Outside both shapes (the distance is smooth there), anywhere around the box.
  expect_fd(contact_surface_distance("on_box", 0, box_shape), Eigen::Vector3d(0.05, 0.02, 0.01), 0.02, true);
  expect_fd(contact_surface_distance("on_link", 0, link_shape), Eigen::Vector3d(0.05, 0.02, 0.01), 0.02, true);
}
TEST_F(ContactTest, PoaOnFaceJacobian) {
  expect_fd(contact_face("face", 0, box, face_x, 0.002), near_face, 0.05, false);
}
TEST_F(ContactTest, PushAndNormalForceJacobians) {
  expect_fd(contact_push("push", 0, box_shape, face_x), near_face, 0.05, false);
  expect_fd(contact_tangential("tan", 0, box_shape, face_x), near_face, 0.05, false);
  // The shape's normal at the PoA: near the +x face (a flat face, locally constant normal).
  expect_fd(contact_push("push", 0, box_shape), near_face, 0.002, true);
  expect_fd(contact_tangential("tan", 0, box_shape), near_face, 0.002, true);
}
TEST_F(ContactTest, RegulariserJacobians) {
  const double tau = kTiming.tau();
  expect_fd(difference(contact_force("f", 0), 2, tau), near_face, 0.05, false);
  expect_fd(difference(contact_point("p", 0), 2, tau), near_face, 0.05, false);
  expect_fd(difference(contact_point_relative("slide_box", 0, box), 1, tau), near_face, 0.05, false);
  expect_fd(difference(contact_point_relative("slide_link", 0, link2), 1, tau), near_face, 0.05, false);
  // Rows selected and squared keep their contact columns.
  expect_fd(squared(select_rows(contact_face("face", 0, box, face_x), {0, 3})), near_face, 0.05, false);
}

TEST_F(ContactTest, ContactFeaturesAsConstraintsHaveCheckedHessians) {
  // Equality and inequality rows get finite-difference Hessians of their analytic Jacobians.
  PathSpec s = spec;
  s.add("face", select_rows(contact_face("face", 0, box, face_x), {0}), 0.5, 1.0, RowType::kEquality);
  s.add("push", contact_push("push", 0, box_shape, face_x), 0.5, 1.0, RowType::kInequality);
  PathProblem p(s, kTiming);
  dvr::testing::DerivativeCheckOptions o;
  o.step = 1e-5;
  o.absolute_tolerance = 1e-4;
  o.relative_tolerance = 1e-3;
  const std::vector<double> x = perturbed(p, 5, near_face, 0.01);
  int checked = 0;
  for (const auto& e : p.program().evaluators()) {
    if (!e->has_hessian() || e->name().rfind("switch", 0) == 0) continue;
    std::vector<double> local;
    for (int v : e->variables()) local.push_back(x[static_cast<std::size_t>(v)]);
    const std::vector<double> w(static_cast<std::size_t>(e->num_rows()), 0.7);
    EXPECT_TRUE(dvr::testing::hessian_matches_finite_differences(*e, local, w, o));
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// Number of avoidance rows of the pair (link2, box) per slice.
std::vector<int> pair_rows(const PathProblem& p) {
  std::vector<int> rows(static_cast<std::size_t>(p.num_slices()), 0);
  for (const auto& e : p.program().evaluators()) {
    for (int r = 0; r < e->num_rows(); ++r) {
      const std::string label = e->row_label(r);
      if (label.rfind("collision(link2/", 0) != 0 || label.find(",box/") == std::string::npos) continue;
      const int t = std::stoi(label.substr(label.find('@') + 1));
      ++rows[static_cast<std::size_t>(t)];
    }
  }
  return rows;
}

TEST_F(ContactTest, AvoidanceRowsOfTheContactPairGiveWayInsideTheInterval) {
  PathSpec s = contact_spec(false);
  s.collisions.enabled = true;
  s.collisions.robot_roots = {"link0"};
  s.collisions.objects = {"box"};
  s.collisions.cutoff = 10.0;  // every allowed pair gets a row
  PathSpec plain = s;
  plain.contacts.clear();
  PathProblem without(plain, kTiming), with(s, kTiming);
  EXPECT_EQ(pair_rows(without), std::vector<int>({1, 1, 1, 1}));
  EXPECT_EQ(pair_rows(with), std::vector<int>({1, 0, 0, 0}));
  EXPECT_EQ(with.num_collision_rows(), without.num_collision_rows() - 3);
  // The re-check skips the pair inside the interval too (tolerance -1: every pair within 1 m).
  std::vector<double> x = with.initial_guess();
  const std::vector<PathProblem::CollisionViolation> all = without.collision_violations(x, -1.0);
  const std::vector<PathProblem::CollisionViolation> kept = with.collision_violations(x, -1.0);
  int pair_all = 0, pair_kept = 0;
  for (const auto& v : all) pair_all += v.pair == "link2/capsule,box/box";
  for (const auto& v : kept) pair_kept += v.pair == "link2/capsule,box/box";
  EXPECT_EQ(pair_all, 4);
  EXPECT_EQ(pair_kept, 1);
}

// Through the path problem (the values the evaluators load): without a face the push and
// tangential rows follow the face of the box nearest to the PoA.
TEST_F(ContactTest, NormalWithoutAFaceFollowsThePoaInAProblem) {
  PathSpec s = contact_spec(false);
  s.add("push", contact_push("push", 0, box_shape), 0.5, 1.0, RowType::kEquality);
  s.add("tan", contact_tangential("tan", 0, box_shape), 0.5, 1.0, RowType::kEquality);
  PathProblem p(s, kTiming);
  std::vector<double> x = p.initial_guess();
  auto rows_at = [&](const std::string& name) { return evaluator_rows(p, x, name); };
  const Eigen::Vector3d center(0.4, 0.4, 0.0), f(-1.0, 0.3, 0.2);
  auto set = [&](const Eigen::Vector3d& poa) {
    for (int d = 0; d < 3; ++d) {
      x[static_cast<std::size_t>(p.contact_variable(0, 2, d))] = poa[d];
      x[static_cast<std::size_t>(p.contact_variable(0, 2, 3 + d))] = f[d];
    }
  };
  set(center + Eigen::Vector3d(kHalf + 0.01, 0.005, 0.0));  // off the +x face
  EXPECT_NEAR(rows_at("push@2")[0], f.x(), 1e-6);
  std::vector<double> tan = rows_at("tan@2");
  EXPECT_NEAR(std::hypot(tan[0], tan[1]), std::hypot(f.y(), f.z()), 1e-6);
  set(center + Eigen::Vector3d(0.005, kHalf + 0.01, 0.0));  // off the +y face
  EXPECT_NEAR(rows_at("push@2")[0], f.y(), 1e-6);
  tan = rows_at("tan@2");
  EXPECT_NEAR(std::hypot(tan[0], tan[1]), std::hypot(f.x(), f.z()), 1e-6);
}

// A small solve: a ball on the arm's tip pushes the (static) box's -y face with at least 1 N over the second half,
// with collision rows elsewhere; the solution satisfies every contact feature and the force is
// the cheapest normal push.
TEST_F(ContactTest, SolvedPushTouchesTheFaceWithANormalForce) {
  if (!solvers::solver_available("ipopt")) GTEST_SKIP() << "ipopt: not available in this build";
  PathSpec s = contact_spec(false);
  // A ball on the tip pushes (a point contact; the capsule's side would need to lie flat on the face).
  // It sticks out 6 cm beyond the link, whose avoidance rows with the box stay.
  const int pusher = s.tree.add_frame("pusher", s.frame("tip"), Eigen::Isometry3d(Eigen::Translation3d(0.06, 0, 0)));
  s.tree.add_shape(pusher, {"ball", geometry::make_sphere(0.015), Eigen::Isometry3d::Identity()});
  s.contacts[0].a = "pusher";
  const CollisionShape ball = frame_shape(s.tree, pusher);
  s.contacts[0].face =
      ContactFace{Eigen::Vector3d(0, -kHalf, 0), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector2d(kHalf, kHalf)};
  const ContactFace& face = *s.contacts[0].face;
  const double tol = 1e-3;
  s.add("touch", negative_distance("touch", pusher, ball.shape, ball.pose, box, box_shape.shape, box_shape.pose),
        0.5, 1.0, RowType::kEquality);
  s.add("on_ball", contact_surface_distance("on_ball", 0, ball), 0.5, 1.0, RowType::kInequality, 1.0,
        Eigen::VectorXd::Constant(1, tol));
  s.add("plane", select_rows(contact_face("face", 0, box, face, 0.005), {0}), 0.5, 1.0, RowType::kEquality);
  s.add("edges", select_rows(contact_face("face", 0, box, face, 0.005), {1, 2, 3, 4}), 0.5, 1.0, RowType::kInequality);
  s.add("push", contact_push("push", 0, box_shape, face), 0.5, 1.0, RowType::kInequality, 1.0,
        Eigen::VectorXd::Constant(1, -1.0));
  s.add("normal", contact_tangential("normal", 0, box_shape, face), 0.5, 1.0, RowType::kEquality);
  s.add("force", contact_force("force", 0), 0.5, 1.0, RowType::kSumOfSquares, 0.3);
  const Timing timing{1, 10, 1.0, 2};
  s.add("slide", difference(contact_point_relative("slide", 0, box), 1, timing.tau()), 0.5, 1.0,
        RowType::kSumOfSquares, 0.1);
  s.collisions.enabled = true;
  s.collisions.robot_roots = {"link0"};
  s.collisions.objects = {"box"};
  PathProblem p(s, timing);
  auto solver = solvers::make_solver("ipopt");
  solvers::Options options;
  options.feasibility_tolerance = 1e-6;
  const solvers::Result r = solver->solve(p.program(), p.initial_guess(), options);
  std::string violated;
  for (const solvers::Violation& v : r.violations) violated += " " + v.label + "=" + std::to_string(v.value);
  ASSERT_TRUE(r.success()) << r.message << " max violation " << r.max_violation << ":" << violated;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  const geometry::ShapePtr dot = geometry::make_sphere(1e-6);
  for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
    p.slice_kinematics(r.x, t, tree, q);
    const Eigen::Isometry3d wa = tree.pose(pusher) * ball.pose, wb = tree.pose(box) * box_shape.pose;
    EXPECT_NEAR(geometry::signed_distance(ball.shape, wa, box_shape.shape, wb).distance, 0.0, 1e-5) << t;
    const Eigen::Matrix<double, 6, 1> v = p.contact_values(r.x, 0, t);
    const Eigen::Vector3d local = tree.pose(box).inverse() * Eigen::Vector3d(v.head<3>());
    EXPECT_NEAR(local.y(), -kHalf, 1e-5) << t;
    EXPECT_LE(std::abs(local.x()), kHalf - 0.005 + 1e-5) << t;
    EXPECT_LE(std::abs(local.z()), kHalf - 0.005 + 1e-5) << t;
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translation() = v.head<3>();
    EXPECT_LE(geometry::signed_distance(ball.shape.shape_ptr(), wa, dot, at).distance, tol + 1e-5) << t;
    // 1 N along +y (into the box through its -y face), nothing tangential.
    EXPECT_NEAR((v.tail<3>() - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-4) << t;
  }
  EXPECT_TRUE(p.collision_violations(r.x, 1e-4).empty());
}

// PathProblem::project_normal_forces: with the box turned by the joints (it rides on link1 from
// the switch), every force of a normal-only face contact becomes (n . f) n with n the face normal
// turned by the box's pose at that slice; the PoA and every other variable stay; a contact that
// is not normal-only is left alone.
TEST_F(ContactTest, NormalForceProjectionKeepsTheNormalComponentAtEverySlice) {
  PathSpec s = spec;
  s.contacts[0].face = face_x;
  s.contacts[0].normal_force_only = true;
  PathProblem p(s, kTiming);
  const std::vector<double> x = perturbed(p, 7, near_face, 0.0);
  std::vector<double> y = x;
  ASSERT_TRUE(p.project_normal_forces(y));
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
    SCOPED_TRACE("slice " + std::to_string(t));
    p.slice_kinematics(x, t, tree, q);
    const Eigen::Vector3d n = tree.pose(box).linear() * Eigen::Vector3d::UnitX();  // face_x's normal
    const Eigen::Matrix<double, 6, 1> before = p.contact_values(x, 0, t), after = p.contact_values(y, 0, t);
    const Eigen::Vector3d f = before.tail<3>(), g = after.tail<3>();
    EXPECT_LT((g - n.dot(f) * n).norm(), 1e-12);
    EXPECT_LT((g - g.dot(n) * n).norm(), 1e-12);  // no tangential part left
    EXPECT_GT((f - f.dot(n) * n).norm(), 0.1);    // there was one (random forces of up to 2 N)
    EXPECT_EQ(after.head<3>(), before.head<3>());
  }
  for (std::size_t v = 0; v < x.size(); ++v) {
    bool force = false;
    for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
      for (int d = 3; d < 6; ++d) force = force || p.contact_variable(0, t, d) == static_cast<int>(v);
    }
    if (!force) {
      EXPECT_EQ(y[v], x[v]) << "variable " << v;
    }
  }
  // Without the flag (or without a face) nothing is projected.
  PathSpec plain = spec;
  plain.contacts[0].face = face_x;
  PathProblem unflagged(plain, kTiming);
  std::vector<double> z = perturbed(unflagged, 7, near_face, 0.0);
  const std::vector<double> z0 = z;
  EXPECT_FALSE(unflagged.project_normal_forces(z));
  EXPECT_EQ(z, z0);
}

// ContactSpec::force_along_normal: 4 variables per slice (p, lambda >= 0), and the force every
// feature reads is lambda times the face's inward normal turned by the box's pose at that slice
// (the box rides on link1, so it turns with the joints): normal and pushing exactly.
TEST_F(ContactTest, ForceAlongTheNormalIsLambdaTimesTheTurnedInwardNormal) {
  PathSpec s = spec;
  s.contacts[0].face = face_x;
  s.contacts[0].force_along_normal = true;
  s.add("f", contact_force("f", 0), 0.5, 1.0, RowType::kSumOfSquares);
  s.add("tan", contact_tangential("tan", 0, box_shape, face_x), 0.5, 1.0, RowType::kEquality);
  s.add("push", contact_push("push", 0, box_shape, face_x), 0.5, 1.0, RowType::kInequality);
  PathSpec plain = spec;
  plain.contacts.clear();
  PathProblem p(s, kTiming), without(plain, kTiming);
  const int n = without.program().num_variables();
  ASSERT_EQ(p.program().num_variables(), n + 4 * 3);
  EXPECT_EQ(p.contact_variable(0, 1, 3), n + 3);
  EXPECT_EQ(p.contact_variable(0, 1, 4), -1);
  EXPECT_EQ(p.contact_variable(0, 3, 2), n + 10);
  EXPECT_EQ(p.program().variable(n + 7).name, "contact0@2/lambda");
  EXPECT_EQ(p.program().variable(n + 7).lower, 0.0);
  EXPECT_EQ(p.program().variable(n + 6).lower, -solvers::kInf);
  std::vector<double> x = perturbed(p, 11, near_face, 0.0);
  for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
    x[static_cast<std::size_t>(p.contact_variable(0, t, 3))] = 0.5 + 0.25 * t;
  }
  auto rows_of = [&](const std::string& name) { return evaluator_rows(p, x, name); };
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  for (int t = p.contact_first_slice(0); t <= p.contact_last_slice(0); ++t) {
    SCOPED_TRACE("slice " + std::to_string(t));
    p.slice_kinematics(x, t, tree, q);
    const double lambda = x[static_cast<std::size_t>(p.contact_variable(0, t, 3))];
    const Eigen::Vector3d inward = -(tree.pose(box).linear() * face_x.normal);
    ASSERT_GT((inward + Eigen::Vector3d::UnitX()).norm(), 0.05);  // the joints turned the box
    const Eigen::Vector3d f = p.contact_values(x, 0, t).tail<3>();
    EXPECT_LT((f - lambda * inward).norm(), 1e-12);
    const std::vector<double> fe = rows_of("f@" + std::to_string(t));  // what the features read
    ASSERT_EQ(fe.size(), 3u);
    EXPECT_LT((Eigen::Vector3d(fe[0], fe[1], fe[2]) - f).norm(), 1e-12);
    const std::vector<double> tan = rows_of("tan@" + std::to_string(t));
    EXPECT_LT(std::hypot(tan[0], tan[1]), 1e-12);
    EXPECT_NEAR(rows_of("push@" + std::to_string(t))[0], -lambda, 1e-12);
  }
  // Nothing to project; a force along the normal needs a face.
  std::vector<double> y = x;
  EXPECT_FALSE(p.project_normal_forces(y));
  PathSpec faceless = spec;
  faceless.contacts[0].force_along_normal = true;
  EXPECT_THROW(PathProblem(faceless, kTiming), core::InputError);
}

// The chain rule through lambda and the box's rotation (joints and the box's free switch block).
TEST_F(ContactTest, ForceAlongTheNormalJacobians) {
  const double tau = kTiming.tau();
  expect_fd(contact_force("f", 0), near_face, 0.05, false, true, face_x);
  expect_fd(difference(contact_force("f", 0), 2, tau), near_face, 0.05, false, true, face_x);
  expect_fd(contact_push("push", 0, box_shape, face_x), near_face, 0.05, false, true, face_x);
  // Rows selected and squared keep the chain rule through lambda.
  expect_fd(squared(contact_force("f", 0)), near_face, 0.05, false, true, face_x);
}

}  // namespace
}  // namespace dvr::motion
