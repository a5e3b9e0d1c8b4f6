// Tests of geometry/shape.h: construction, bounds, support points, side faces, footprints, errors.
#include "geometry/shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/geometry/geometry_test_util.h"

namespace dvr::geometry {
namespace {

using testutil::random_points;
using testutil::yaw_pose;
constexpr double kPi = 3.14159265358979323846;

std::vector<ShapePtr> sample_shapes(core::Rng& rng) {
  return {make_box({0.1, 0.2, 0.3}), make_cylinder(0.05, 0.2), make_sphere(0.07), make_capsule(0.04, 0.1),
          testutil::random_prism(rng), make_regular_prism(5, 0.1, 0.05),
          make_compound({{"a", yaw_pose(0.1, 0, 0, 0.3), make_box({0.1, 0.02, 0.02})},
                         {"b", yaw_pose(0, 0.1, 0.05, 0), make_sphere(0.03)}})};
}

TEST(Shape, VolumesMatchFormulas) {
  EXPECT_NEAR(make_box({0.1, 0.2, 0.3})->volume(), 0.006, 1e-15);
  EXPECT_NEAR(make_cylinder(0.5, 2.0)->volume(), kPi * 0.25 * 2.0, 1e-12);
  EXPECT_NEAR(make_sphere(2.0)->volume(), 32.0 / 3.0 * kPi, 1e-12);
  EXPECT_NEAR(make_capsule(1.0, 2.0)->volume(), 2.0 * kPi + 4.0 / 3.0 * kPi, 1e-12);
  // Triangle (0,0), (2,0), (0,1): area 1.
  EXPECT_NEAR(make_prism({{0, 0}, {2, 0}, {0, 1}}, 0.5)->volume(), 0.5, 1e-12);
  // Regular hexagon of circumradius 1: area 3 sqrt(3) / 2.
  EXPECT_NEAR(make_regular_prism(6, 1.0, 1.0)->volume(), 1.5 * std::sqrt(3.0), 1e-12);
}

TEST(Shape, SupportPointDominatesEverySupportPointAlongItsDirection) {
  // A support point along d is a point of the shape; so support(d) . d >= support(e) . d for all e.
  core::Rng rng(3);
  for (const auto& shape : sample_shapes(rng)) {
    std::vector<Eigen::Vector3d> dirs;
    for (int i = 0; i < 200; ++i) dirs.emplace_back(rng.normal(), rng.normal(), rng.normal());
    for (const auto& d : dirs) {
      const double best = shape->support(d).dot(d);
      for (const auto& e : dirs) EXPECT_LE(shape->support(e).dot(d), best + 1e-12) << shape->type();
    }
  }
}

TEST(Shape, PosedAabbOfRotatedBoxIsAnalytic) {
  const auto box = make_box({0.2, 0.1, 0.3});
  const Aabb b = box->aabb(yaw_pose(1.0, 2.0, 3.0, kPi / 4));
  const double half = (0.1 + 0.05) / std::sqrt(2.0);
  EXPECT_NEAR(b.lo.x(), 1.0 - half, 1e-12);
  EXPECT_NEAR(b.hi.y(), 2.0 + half, 1e-12);
  EXPECT_NEAR(b.hi.z(), 3.15, 1e-12);
  // A capsule lying along x: half extent length/2 + r.
  Eigen::Isometry3d lying = Eigen::Isometry3d::Identity();
  lying.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Aabb c = make_capsule(0.1, 1.0)->aabb(lying);
  EXPECT_NEAR(c.hi.x(), 0.6, 1e-12);
  EXPECT_NEAR(c.hi.z(), 0.1, 1e-12);
}

// The corners of a prism built here from its polygon and height (not from Prism::vertices()).
std::vector<Eigen::Vector3d> prism_corners(const Prism& prism) {
  std::vector<Eigen::Vector3d> corners;
  for (const Eigen::Vector2d& p : prism.polygon()) {
    for (double z : {-0.5, 0.5}) corners.emplace_back(p.x(), p.y(), z * prism.height());
  }
  return corners;
}

// A polytope's support point along d is one of its corners and maximizes d . corner: checked
// against a brute-force maximum over the corners (a scaled support point is not a corner).
TEST(Shape, PrismSupportIsTheBestCornerByBruteForce) {
  core::Rng rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const ShapePtr shape = trial % 5 == 0 ? make_regular_prism(static_cast<int>(rng.integer(3, 9)), 0.1, 0.05)
                                          : testutil::random_prism(rng);
    const auto corners = prism_corners(static_cast<const Prism&>(*shape));
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
      double best = -1e300;
      for (const auto& c : corners) best = std::max(best, c.dot(d));
      const Eigen::Vector3d s = shape->support(d);
      EXPECT_NEAR(s.dot(d), best, 1e-12);
      double nearest = 1e300;
      for (const auto& c : corners) nearest = std::min(nearest, (c - s).norm());
      EXPECT_LT(nearest, 1e-12) << "support point is not a corner";
    }
  }
}

// Local and posed AABBs of prisms and boxes are the hull of their corners, computed here.
TEST(Shape, PolytopeAabbIsTheBoxOfItsCorners) {
  core::Rng rng(19);
  auto expect_box_of = [](const Aabb& box, const std::vector<Eigen::Vector3d>& points, const char* what) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box.lo[k], lo[k], 1e-12) << what << " axis " << k;
      EXPECT_NEAR(box.hi[k], hi[k], 1e-12) << what << " axis " << k;
    }
  };
  for (int trial = 0; trial < 30; ++trial) {
    const ShapePtr shape = testutil::random_prism(rng);
    const auto corners = prism_corners(static_cast<const Prism&>(*shape));
    expect_box_of(shape->local_aabb(), corners, "local");
    const Eigen::Isometry3d pose = testutil::random_pose(rng, 0.5);
    std::vector<Eigen::Vector3d> posed;
    for (const auto& c : corners) posed.push_back(pose * c);
    expect_box_of(shape->aabb(pose), posed, "posed");
  }
  // A box's corners +-size/2.
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  std::vector<Eigen::Vector3d> box_corners;
  for (int m = 0; m < 8; ++m) {
    box_corners.emplace_back((m & 1 ? 0.5 : -0.5) * size.x(), (m & 2 ? 0.5 : -0.5) * size.y(), (m & 4 ? 0.5 : -0.5) * size.z());
  }
  const Eigen::Isometry3d pose = testutil::random_pose(rng, 0.5);
  std::vector<Eigen::Vector3d> posed;
  for (const auto& c : box_corners) posed.push_back(pose * c);
  expect_box_of(make_box(size)->aabb(pose), posed, "box");
}

TEST(Shape, SideFaceNormalsPointOutwardForRandomConvexPolygons) {
  core::Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const auto shape = make_prism(random_points(rng, static_cast<int>(rng.integer(3, 30)), 1.0), 0.1);
    const auto& poly = static_cast<const Prism&>(*shape).polygon();
    const auto faces = shape->side_faces();
    ASSERT_EQ(faces.size(), poly.size());
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& p : poly) centroid += p / static_cast<double>(poly.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const SideFace& f = faces[i];
      EXPECT_EQ(f.index, static_cast<int>(i));
      EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
      EXPECT_NEAR(f.normal.dot(f.b - f.a), 0.0, 1e-12);           // perpendicular to the edge
      EXPECT_TRUE((f.b - faces[(i + 1) % faces.size()].a).norm() == 0.0);  // consecutive, closed
      EXPECT_GT(f.normal.dot(f.a - centroid), 0.0);               // away from the inside
      for (const auto& p : poly) EXPECT_LE(f.normal.dot(p - f.a), 1e-12);  // every vertex behind
    }
  }
}

TEST(Shape, BoxFacesAreThePlusXPlusYMinusXMinusYSides) {
  const auto faces = make_box({0.2, 0.4, 0.1})->side_faces();
  ASSERT_EQ(faces.size(), 4u);
  EXPECT_TRUE(faces[0].normal.isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(faces[1].normal.isApprox(Eigen::Vector2d(0, 1)));
  EXPECT_TRUE(faces[2].normal.isApprox(Eigen::Vector2d(-1, 0)));
  EXPECT_TRUE(faces[3].normal.isApprox(Eigen::Vector2d(0, -1)));
  EXPECT_NEAR(faces[0].a.x(), 0.1, 1e-15);
  EXPECT_NEAR(faces[1].a.y(), 0.2, 1e-15);
}

TEST(Shape, PrismIsTheHullOfItsPoints) {
  // Unit square with interior and collinear points: 4 hull vertices, area 1.
  const auto prism = make_prism({{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.3, 0.6}, {0.2, 0.1}}, 0.2);
  const auto& p = static_cast<const Prism&>(*prism);
  EXPECT_EQ(p.polygon().size(), 4u);
  EXPECT_NEAR(p.area(), 1.0, 1e-15);
  EXPECT_GT(polygon_area(p.polygon()), 0.0);  // CCW
  EXPECT_EQ(make_regular_prism(3, 1.0, 1.0)->side_faces().size(), 3u);
  EXPECT_EQ(make_regular_prism(5, 1.0, 1.0)->side_faces().size(), 5u);
}

TEST(Shape, FootprintAreaMatchesTheShape) {
  core::Rng rng(5);
  // Polytopes standing upright: exact footprint.
  EXPECT_NEAR(polygon_area(make_box({0.2, 0.3, 0.1})->footprint(yaw_pose(0.3, -0.2, 0.05, 0.7))), 0.06, 1e-12);
  const auto prism = testutil::random_prism(rng);
  EXPECT_NEAR(polygon_area(prism->footprint(yaw_pose(0, 0, 0, 1.1))), static_cast<const Prism&>(*prism).area(), 1e-12);
  // A box tipped 90 degrees about x shows its x-z face: 0.2 x 0.1.
  Eigen::Isometry3d tipped = Eigen::Isometry3d::Identity();
  tipped.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(polygon_area(make_box({0.2, 0.3, 0.1})->footprint(tipped)), 0.02, 1e-12);
  // Round shapes: the inscribed polygon of kRoundSegments support points.
  const int n = Shape::kRoundSegments;
  const double inscribed = 0.5 * n * std::sin(2 * kPi / n);
  EXPECT_NEAR(polygon_area(make_cylinder(0.1, 0.3)->footprint(Eigen::Isometry3d::Identity())), inscribed * 0.01, 1e-12);
  const auto fp = make_sphere(1.0)->footprint(yaw_pose(0, 0, 0, 0));
  EXPECT_GT(polygon_area(fp), 0.99 * kPi);
  EXPECT_LE(polygon_area(fp), kPi);
}

TEST(Shape, VerticalLineHitsSphereAtItsPoles) {
  double a, b;
  ASSERT_TRUE(make_sphere(0.5)->intersect_line({0, 0, 10}, {0, 0, -1}, &a, &b));
  EXPECT_NEAR(a, 9.5, 1e-12);
  EXPECT_NEAR(b, 10.5, 1e-12);
  EXPECT_FALSE(make_sphere(0.5)->intersect_line({0.6, 0, 10}, {0, 0, -1}, &a, &b));
  // Capsule along z: top at length/2 + r.
  ASSERT_TRUE(make_capsule(0.1, 0.4)->intersect_line({0.05, 0, 1}, {0, 0, -1}, &a, &b));
  EXPECT_NEAR(a, 1.0 - 0.2 - std::sqrt(0.01 - 0.0025), 1e-12);
  ASSERT_TRUE(make_cylinder(0.1, 0.4)->intersect_line({0.05, 0, 1}, {0, 0, -1}, &a, &b));
  EXPECT_NEAR(a, 0.8, 1e-12);
  EXPECT_FALSE(make_regular_prism(4, 0.1, 0.1)->intersect_line({0.06, 0.06, 1}, {0, 0, -1}, &a, &b));
}

TEST(Shape, InvalidParametersThrowClearErrors) {
  EXPECT_THROW(make_box({0.1, 0.0, 0.1}), core::InputError);
  EXPECT_THROW(make_box({0.1, -1.0, 0.1}), core::InputError);
  EXPECT_THROW(make_cylinder(0.1, std::nan("")), core::InputError);
  EXPECT_THROW(make_sphere(-1), core::InputError);
  EXPECT_THROW(make_capsule(0.1, -0.1), core::InputError);
  EXPECT_THROW(make_regular_prism(2, 1, 1), core::InputError);
  EXPECT_THROW(make_compound({}), core::InputError);
  EXPECT_THROW(make_compound({{"a", {}, make_sphere(1)}, {"a", {}, make_sphere(1)}}), core::InputError);
  try {
    make_prism({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, 0.1);
    FAIL() << "collinear points accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_prism({{0, 0}, {1, 0}}, 0.1), core::InputError);
  EXPECT_THROW(make_prism({{0, 0}, {1, 0}, {0, 1}}, 0.0), core::InputError);
}

TEST(ShapeConfig, BuildsEveryBuiltInType) {
  const auto root = core::ConfigNode::load_string(R"(
box: {type: box, size: [0.1, 0.2, 0.3]}
cyl: {type: cylinder, radius: 0.1, height: 0.2}
sph: {type: sphere, radius: 0.1}
cap: {type: capsule, radius: 0.1, length: 0.3}
pri: {type: prism, points: [[0, 0], [1, 0], [0, 1], [0.2, 0.2]], height: 0.5}
pen: {type: regular_prism, sides: 5, radius: 0.1, height: 0.1}
hook:
  type: compound
  parts:
    - {name: shaft, pose: {xyz: [0, 0, 0]}, shape: {type: box, size: [0.4, 0.02, 0.02]}}
    - {name: tip, pose: {xyz: [0.2, 0.05, 0], rpy: [0, 0, 1.5707963]}, shape: {type: box, size: [0.1, 0.02, 0.02]}}
)", "shapes.yaml");
  EXPECT_NEAR(shape_from_config(root["box"])->volume(), 0.006, 1e-15);
  EXPECT_EQ(shape_from_config(root["cyl"])->type(), "cylinder");
  EXPECT_EQ(shape_from_config(root["sph"])->type(), "sphere");
  EXPECT_EQ(shape_from_config(root["cap"])->type(), "capsule");
  EXPECT_NEAR(shape_from_config(root["pri"])->volume(), 0.25, 1e-15);
  EXPECT_EQ(shape_from_config(root["pen"])->side_faces().size(), 5u);
  const auto hook = shape_from_config(root["hook"]);
  ASSERT_EQ(hook->parts().size(), 2u);
  EXPECT_EQ(hook->parts()[1].name, "tip");
  EXPECT_NEAR(hook->local_aabb().hi.y(), 0.1, 1e-6);
}

std::string error_of(const std::string& yaml) {
  const auto root = core::ConfigNode::load_string(yaml, "scene.yaml");
  try {
    shape_from_config(root["shape"]);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ShapeConfig, BadDefinitionsNameFileLineAndKey) {
  const std::string negative = error_of("shape:\n  type: box\n  size: [0.1, -0.2, 0.1]\n");
  EXPECT_NE(negative.find("scene.yaml:3"), std::string::npos) << negative;
  EXPECT_NE(negative.find("shape.size"), std::string::npos) << negative;
  const std::string unknown = error_of("shape: {type: torus}\n");
  EXPECT_NE(unknown.find("unknown shape type 'torus'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("prism"), std::string::npos) << unknown;  // lists the known ones
  const std::string degenerate = error_of("shape:\n  type: prism\n  height: 0.1\n  points: [[0, 0], [1, 1], [2, 2]]\n");
  EXPECT_NE(degenerate.find("scene.yaml:4"), std::string::npos) << degenerate;
  EXPECT_NE(degenerate.find("shape.points"), std::string::npos) << degenerate;
  EXPECT_NE(degenerate.find("degenerate"), std::string::npos) << degenerate;
  const std::string zero = error_of("shape: {type: cylinder, radius: 0, height: 1}\n");
  EXPECT_NE(zero.find("shape.radius"), std::string::npos) << zero;
  const std::string typo = error_of("shape: {type: sphere, radius: 1, raduis: 2}\n");
  EXPECT_NE(typo.find("raduis"), std::string::npos) << typo;
  const std::string missing = error_of("shape: {type: capsule, radius: 1}\n");
  EXPECT_NE(missing.find("length"), std::string::npos) << missing;
  EXPECT_NE(error_of("shape: {type: compound, parts: []}\n").find("at least one part"), std::string::npos);
}

}  // namespace
}  // namespace dvr::geometry
