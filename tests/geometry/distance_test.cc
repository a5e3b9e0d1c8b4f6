// Tests of geometry/distance.h: analytic distances, FCL against CGAL's exact polytope distance,
// finite-difference gradients, the fallback on touching contact, compounds.
#include "geometry/distance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/geometry/geometry_test_util.h"

namespace dvr::geometry {
namespace {

using testutil::random_pose;
using testutil::translation;
constexpr double kPi = 3.14159265358979323846;

// The same configuration seen through an arbitrary rigid motion must give the same distance.
Eigen::Isometry3d some_frame() {
  core::Rng rng(99);
  return random_pose(rng, 1.0);
}

void expect_distance(const ShapePtr& a, const Eigen::Isometry3d& pa, const ShapePtr& b, const Eigen::Isometry3d& pb,
                     double expected, double tol = 1e-9) {
  for (const Eigen::Isometry3d& frame : {Eigen::Isometry3d::Identity(), some_frame()}) {
    const DistanceResult r = signed_distance(a, frame * pa, b, frame * pb);
    EXPECT_NEAR(r.distance, expected, tol) << a->type() << "-" << b->type() << " via " << to_string(r.method);
    // Witness points are `distance` apart along the unit normal.
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9);
    EXPECT_TRUE(((r.point_b - r.point_a) - r.distance * r.normal).norm() < 1e-6)
        << (r.point_b - r.point_a).transpose() << " vs " << r.distance * r.normal.transpose();
  }
}

TEST(Distance, SphereSphereSeparatedAndPenetrating) {
  expect_distance(make_sphere(0.1), translation(0, 0, 0), make_sphere(0.2), translation(0.5, 0, 0), 0.2);
  expect_distance(make_sphere(0.1), translation(0, 0, 0), make_sphere(0.2), translation(0.25, 0, 0), -0.05);
  const auto r = signed_distance(make_sphere(0.1), translation(0, 0, 0), make_sphere(0.2), translation(0, 0.5, 0));
  EXPECT_EQ(r.method, DistanceMethod::kAnalytic);
  EXPECT_TRUE(r.normal.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(r.point_a.isApprox(Eigen::Vector3d(0, 0.1, 0)));
}

TEST(Distance, SphereBoxFaceCornerAndPenetration) {
  const auto box = make_box({0.4, 0.4, 0.4});
  expect_distance(box, translation(0, 0, 0), make_sphere(0.1), translation(0.5, 0, 0), 0.2);
  expect_distance(box, translation(0, 0, 0), make_sphere(0.1), translation(0.25, 0, 0), -0.05, 1e-6);
  // Nearest to the corner (0.2, 0.2, 0.2).
  expect_distance(box, translation(0, 0, 0), make_sphere(0.1), translation(0.5, 0.6, 0.7),
                  std::sqrt(0.09 + 0.16 + 0.25) - 0.1);
  // Yawed 45 degrees: the box corner reaches 0.2 sqrt(2) along x.
  expect_distance(box, testutil::yaw_pose(0, 0, 0, kPi / 4), make_sphere(0.1), translation(0.5, 0, 0),
                  0.5 - 0.2 * std::sqrt(2.0) - 0.1);
}

TEST(Distance, AxisAlignedBoxesSeparatedAndPenetrating) {
  const auto a = make_box({0.2, 0.2, 0.2}), b = make_box({0.2, 0.1, 0.3});
  expect_distance(a, translation(0, 0, 0), b, translation(0.3, 0.05, 0), 0.1);
  expect_distance(a, translation(0, 0, 0), b, translation(0.3, 0.4, 0.0), std::hypot(0.1, 0.25));
  // Overlap 0.05 along x, 0.15 along y: depth is the smaller one.
  expect_distance(a, translation(0, 0, 0), b, translation(0.15, 0.0, 0.0), -0.05, 1e-6);
  expect_distance(a, translation(0, 0, 0), b, translation(0.02, 0.13, 0.01), -0.02, 1e-6);
}

TEST(Distance, CapsulePairsSeparatedCrossingAndRotated) {
  const auto a = make_capsule(0.05, 0.4), b = make_capsule(0.1, 0.2);
  // Parallel, side by side.
  expect_distance(a, translation(0, 0, 0), b, translation(0.5, 0, 0), 0.35);
  // End to end along z: tips at 0.2 + 0.05 and 0.5 - 0.1 - 0.1.
  expect_distance(a, translation(0, 0, 0), b, translation(0, 0, 0.5), 0.3 - 0.25);
  // Crossing at right angles with axes 0.1 apart: penetration 0.05.
  Eigen::Isometry3d crossing = translation(0, 0.1, 0);
  crossing.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  expect_distance(a, translation(0, 0, 0), b, crossing, 0.1 - 0.15);
  // Axes crossing exactly: depth is the sum of radii.
  crossing.translation().setZero();
  expect_distance(a, translation(0, 0, 0), b, crossing, -0.15);
}

TEST(Distance, CapsuleBoxAndCylinderBox) {
  // Vertical capsule above a box top at z = 0.1: tip at 0.5 - 0.15 - 0.05.
  expect_distance(make_box({0.4, 0.4, 0.2}), translation(0, 0, 0), make_capsule(0.05, 0.3), translation(0.1, 0.1, 0.5),
                  0.5 - 0.15 - 0.05 - 0.1, 1e-6);
  // Lying capsule penetrating the box top by 0.02.
  Eigen::Isometry3d lying = translation(0, 0, 0.13);
  lying.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  expect_distance(make_box({0.4, 0.4, 0.2}), translation(0, 0, 0), make_capsule(0.05, 0.3), lying, -0.02, 1e-6);
  // Upright cylinder next to a box.
  expect_distance(make_cylinder(0.05, 0.2), translation(0, 0, 0), make_box({0.1, 0.1, 0.1}), translation(0.2, 0, 0),
                  0.1, 1e-6);
}

TEST(Distance, FclAgreesWithCgalExactDistanceOnRandomPrisms) {
  core::Rng rng(2024);
  int separated = 0, penetrating_checked = 0;
  DistanceOptions fcl_only, exact_only;
  fcl_only.mode = DistanceOptions::Mode::kFclOnly;
  exact_only.mode = DistanceOptions::Mode::kExactOnly;
  for (int trial = 0; trial < 600; ++trial) {
    const auto sa = testutil::random_prism(rng), sb = testutil::random_prism(rng);
    const DistanceShape a(sa), b(sb);
    const auto pa = random_pose(rng, 0.2), pb = random_pose(rng, 0.2);
    const DistanceResult f = signed_distance(a, pa, b, pb, fcl_only);
    // Independent reference: CGAL's exact distance between the two vertex sets' hulls.
    std::vector<Eigen::Vector3d> va, vb;
    for (const auto& v : sa->vertices()) va.push_back(pa * v);
    for (const auto& v : sb->vertices()) vb.push_back(pb * v);
    const double exact = exact_hull_distance(va, vb);
    if (exact > 0.0) {
      ++separated;
      EXPECT_NEAR(f.distance, exact, 1e-6) << "trial " << trial;
      EXPECT_FALSE(f.fcl_rejected);
    } else {
      // Overlap: FCL's GJK must report it; the depth (separating axes) is compared with the
      // largest separation CGAL finds after pushing B out along the reported normal.
      EXPECT_LE(f.distance, 1e-9) << "trial " << trial;
      const DistanceResult e = signed_distance(a, pa, b, pb);
      ASSERT_LT(e.distance, 1e-12);
      std::vector<Eigen::Vector3d> moved;
      const double push = -e.distance + 0.01;
      for (const auto& v : vb) moved.push_back(v + push * e.normal);
      // Moving B by depth + 0.01 along the normal leaves a gap of at most 0.01 (exact for the
      // minimal depth along a facet normal of the Minkowski difference).
      const double gap = exact_hull_distance(va, moved);
      EXPECT_GT(gap, 0.0) << "trial " << trial;
      EXPECT_LE(gap, 0.01 + 1e-9) << "trial " << trial;
      ++penetrating_checked;
    }
    // The default mode always returns the exact answer where separated.
    if (exact > 0.0) {
      EXPECT_NEAR(signed_distance(a, pa, b, pb).distance, exact, 1e-6);
    }
  }
  EXPECT_GE(separated, 500);
  EXPECT_GT(penetrating_checked, 20);
}

// Perturbs a pose by a world twist (v, w) of size e about its own origin (the header's convention).
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& pose, int axis, double e) {
  Eigen::Isometry3d out = pose;
  if (axis < 3) {
    out.translation()[axis] += e;
  } else {
    out.linear() = Eigen::AngleAxisd(e, Eigen::Vector3d::Unit(axis - 3)).toRotationMatrix() * pose.linear();
  }
  return out;
}

TEST(Distance, GradientsMatchFiniteDifferences) {
  core::Rng rng(7);
  const std::vector<ShapePtr> shapes = {make_box({0.1, 0.15, 0.2}), make_sphere(0.06), make_capsule(0.04, 0.15),
                                        make_cylinder(0.05, 0.12), testutil::random_prism(rng),
                                        make_regular_prism(5, 0.08, 0.1)};
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const ShapePtr sa = shapes[rng.integer(0, shapes.size() - 1)], sb = shapes[rng.integer(0, shapes.size() - 1)];
    const DistanceShape a(sa), b(sb);
    const Eigen::Isometry3d pa = random_pose(rng, 0.12), pb = random_pose(rng, 0.12);
    const DistanceResult r = signed_distance(a, pa, b, pb);
    if (std::abs(r.distance) < 2e-3 || r.method == DistanceMethod::kApproximate) continue;
    // FCL's GJK converges to ~1e-10 on curved shapes: a step of 1e-5 keeps that noise small.
    const double e = 1e-5;
    bool smooth = true;
    Eigen::Matrix<double, 6, 1> fd_a, fd_b;
    for (int k = 0; k < 6 && smooth; ++k) {
      fd_b[k] = (signed_distance(a, pa, b, perturbed(pb, k, e)).distance -
                 signed_distance(a, pa, b, perturbed(pb, k, -e)).distance) / (2 * e);
      fd_a[k] = (signed_distance(a, perturbed(pa, k, e), b, pb).distance -
                 signed_distance(a, perturbed(pa, k, -e), b, pb).distance) / (2 * e);
    }
    // Skip the (rare) configurations where the nearest feature pair switches within +-e.
    const double fwd = signed_distance(a, pa, b, perturbed(pb, 0, e)).distance - r.distance;
    const double bwd = r.distance - signed_distance(a, pa, b, perturbed(pb, 0, -e)).distance;
    if (std::abs(fwd - bwd) > 1e-8) continue;
    ++checked;
    EXPECT_TRUE((fd_b - r.gradient_b).norm() < 2e-4) << sa->type() << "-" << sb->type() << " d=" << r.distance
                                                     << "\nfd " << fd_b.transpose() << "\nan " << r.gradient_b.transpose();
    EXPECT_TRUE((fd_a - r.gradient_a).norm() < 2e-4) << sa->type() << "-" << sb->type() << " d=" << r.distance
                                                     << "\nfd " << fd_a.transpose() << "\nan " << r.gradient_a.transpose();
  }
  EXPECT_GT(checked, 60);
}

TEST(Distance, TouchingBoxesAreResolvedByTheFallbackWithAFaceNormal) {
  // Face contact: distance 0, FCL cannot give a normal from coincident witnesses.
  const auto a = make_box({0.2, 0.2, 0.2}), b = make_box({0.2, 0.2, 0.2});
  const DistanceResult r = signed_distance(a, translation(0, 0, 0), b, translation(0.2, 0.05, 0));
  EXPECT_NEAR(r.distance, 0.0, 1e-12);
  EXPECT_TRUE(r.normal.isApprox(Eigen::Vector3d::UnitX(), 1e-9)) << r.normal.transpose();
  EXPECT_EQ(r.method, DistanceMethod::kExact);
  EXPECT_TRUE(r.fcl_rejected);
}

TEST(Distance, ExactFallbackAgreesWithAnalyticCases) {
  DistanceOptions exact;
  exact.mode = DistanceOptions::Mode::kExactOnly;
  const auto box = make_box({0.4, 0.4, 0.4});
  EXPECT_NEAR(signed_distance(box, translation(0, 0, 0), make_sphere(0.1), translation(0.5, 0.6, 0.7), exact).distance,
              std::sqrt(0.5) - 0.1, 1e-12);
  EXPECT_NEAR(signed_distance(box, translation(0, 0, 0), make_sphere(0.1), translation(0.12, 0.0, 0.05), exact).distance,
              -(0.08 + 0.1), 1e-12);
  EXPECT_NEAR(signed_distance(box, translation(0, 0, 0), make_capsule(0.05, 0.3), translation(0.1, 0.1, 0.5), exact).distance,
              0.5 - 0.15 - 0.05 - 0.2, 1e-12);
  // Cylinders are approximated by an inscribed polygon, with a bound.
  const auto r = signed_distance(make_cylinder(0.05, 0.2), translation(0, 0, 0), box, translation(0.3, 0.01, 0), exact);
  EXPECT_EQ(r.method, DistanceMethod::kApproximate);
  EXPECT_NEAR(r.distance, 0.05, r.error_bound + 1e-12);
  EXPECT_GT(r.error_bound, 0.0);
}

TEST(Distance, CompoundIsTheMinimumOverItsParts) {
  const auto hook = make_compound({{"shaft", translation(0, 0, 0), make_box({0.4, 0.02, 0.02})},
                                   {"tip", translation(0.19, 0.05, 0), make_box({0.02, 0.1, 0.02})}});
  // A sphere just above the tip's end (tip spans y in [0, 0.1]).
  const DistanceResult r = signed_distance(hook, Eigen::Isometry3d::Identity(), make_sphere(0.01), translation(0.19, 0.2, 0));
  EXPECT_NEAR(r.distance, 0.2 - 0.1 - 0.01, 1e-9);
  EXPECT_EQ(r.part_a, 1);
  EXPECT_EQ(r.part_b, -1);
  // Gradient with respect to the compound's own frame: moving the hook along +y closes the gap.
  EXPECT_NEAR(r.gradient_a[1], -1.0, 1e-9);
}

}  // namespace
}  // namespace dvr::geometry

namespace dvr::geometry {
namespace {

TEST(Distance, GjkEarlyStopOnParallelFacesIsCaughtAndCorrected) {
  // Upright box and square prism with parallel vertical faces: libccd's GJK returns a
  // non-nearest pair here (several millimetres too far); the check must catch it.
  const auto box = make_box({0.06, 0.05, 0.08});
  const auto prism = make_regular_prism(4, 0.04, 0.06);
  const Eigen::Isometry3d pa = testutil::yaw_pose(-0.3, 0.15, 0.04, 0.0);
  const Eigen::Isometry3d pb = testutil::yaw_pose(-0.1, 0.15 * std::cos(3.0), 0.04, 0.7);
  std::vector<Eigen::Vector3d> va, vb;
  for (const auto& v : box->vertices()) va.push_back(pa * v);
  for (const auto& v : prism->vertices()) vb.push_back(pb * v);
  const double exact = exact_hull_distance(va, vb);
  const DistanceResult r = signed_distance(box, pa, prism, pb);
  EXPECT_NEAR(r.distance, exact, 1e-9);
  EXPECT_NEAR((r.point_b - r.point_a).norm(), exact, 1e-9);
}

}  // namespace
}  // namespace dvr::geometry
