// Tests of geometry/collision_world.h: the broadphase answer equals brute force, exclusions,
// pose updates, and that far pairs never reach the narrow phase.
#include "geometry/collision_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "tests/geometry/geometry_test_util.h"

namespace dvr::geometry {
namespace {

using testutil::translation;

void fill_random_world(CollisionWorld* world, core::Rng& rng, int n, double spread) {
  for (int i = 0; i < n; ++i) {
    ShapePtr shape;
    switch (i % 4) {
      case 0: shape = make_capsule(0.03, 0.2); break;
      case 1: shape = make_box({0.1, 0.08, 0.06}); break;
      case 2: shape = testutil::random_prism(rng, 0.06); break;
      default: shape = make_sphere(0.04); break;
    }
    world->add("o" + std::to_string(i), shape, testutil::random_pose(rng, spread));
  }
}

TEST(CollisionWorld, BroadphaseQueryEqualsBruteForce) {
  core::Rng rng(8);
  CollisionWorld world;
  fill_random_world(&world, rng, 30, 0.6);
  std::vector<CollisionWorld::PairDistance> fast, slow;
  for (int step = 0; step < 10; ++step) {
    for (double cutoff : {0.0, 0.05, 0.2}) {
      world.query(cutoff, &fast);
      world.query_brute_force(cutoff, &slow);
      ASSERT_EQ(fast.size(), slow.size()) << "cutoff " << cutoff;
      for (std::size_t i = 0; i < fast.size(); ++i) {
        EXPECT_EQ(fast[i].a, slow[i].a);
        EXPECT_EQ(fast[i].b, slow[i].b);
        EXPECT_DOUBLE_EQ(fast[i].result.distance, slow[i].result.distance);
        EXPECT_LT(fast[i].result.distance, cutoff);
      }
    }
    // Move everything and ask again: poses are updated in place.
    for (int i = 0; i < world.size(); ++i) world.set_pose(i, testutil::random_pose(rng, 0.6));
  }
}

// World bounds of the shapes fill_random_world makes, derived here from each shape's own
// parameters (polytope corners, capsule end points, sphere centre), not from Shape::aabb.
Aabb independent_bounds(const Shape& shape, const Eigen::Isometry3d& pose) {
  std::vector<Eigen::Vector3d> points;
  double pad = 0.0;
  if (const auto* prism = dynamic_cast<const Prism*>(&shape)) {
    for (const Eigen::Vector2d& p : prism->polygon()) {
      for (double z : {-0.5, 0.5}) points.push_back(pose * Eigen::Vector3d(p.x(), p.y(), z * prism->height()));
    }
  } else if (const auto* box = dynamic_cast<const Box*>(&shape)) {
    for (int m = 0; m < 8; ++m) {
      const Eigen::Vector3d s = 0.5 * box->size();
      points.push_back(pose * Eigen::Vector3d(m & 1 ? s.x() : -s.x(), m & 2 ? s.y() : -s.y(), m & 4 ? s.z() : -s.z()));
    }
  } else if (const auto* capsule = dynamic_cast<const Capsule*>(&shape)) {
    points.push_back(pose * Eigen::Vector3d(0, 0, 0.5 * capsule->length()));
    points.push_back(pose * Eigen::Vector3d(0, 0, -0.5 * capsule->length()));
    pad = capsule->radius();
  } else if (const auto* sphere = dynamic_cast<const Sphere*>(&shape)) {
    points.push_back(pose.translation());
    pad = sphere->radius();
  } else {
    ADD_FAILURE() << "no independent bounds for " << shape.type();
    return {};
  }
  Aabb b{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
  for (const auto& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  b.lo.array() -= pad;
  b.hi.array() += pad;
  return b;
}

// candidates(): every included pair whose world AABBs are within the cut-off per axis, the
// bounds computed here independently of Shape::aabb (and so every pair closer than the cut-off),
// and no other.
TEST(CollisionWorld, BroadphaseCandidatesAreThePairsWithNearBounds) {
  core::Rng rng(21);
  CollisionWorld world;
  fill_random_world(&world, rng, 24, 0.8);
  world.exclude_pair(0, 1);
  world.exclude_pair(2, 7);
  std::vector<std::pair<int, int>> found;
  std::vector<CollisionWorld::PairDistance> close;
  for (double cutoff : {0.02, 0.1, 0.3}) {
    world.candidates(cutoff, &found);
    std::vector<std::pair<int, int>> expected;
    for (int a = 0; a < world.size(); ++a) {
      for (int b = a + 1; b < world.size(); ++b) {
        if (world.is_excluded(a, b)) continue;
        const Aabb ba = independent_bounds(world.shape(a).shape(), world.pose(a));
        const Aabb bb = independent_bounds(world.shape(b).shape(), world.pose(b));
        bool near = true;
        for (int k = 0; k < 3; ++k) near = near && std::max(ba.lo[k] - bb.hi[k], bb.lo[k] - ba.hi[k]) < cutoff;
        if (near) expected.emplace_back(a, b);
      }
    }
    EXPECT_EQ(found, expected) << "cutoff " << cutoff;
    EXPECT_LT(found.size(), static_cast<std::size_t>(world.size() * (world.size() - 1) / 2 - 2)) << "nothing culled";
    world.query_brute_force(cutoff, &close);
    for (const auto& p : close) {
      EXPECT_TRUE(std::binary_search(found.begin(), found.end(), std::make_pair(p.a, p.b))) << p.a << "," << p.b;
    }
  }
  world.candidates(std::numeric_limits<double>::infinity(), &found);
  EXPECT_EQ(found.size(), static_cast<std::size_t>(world.size() * (world.size() - 1) / 2 - 2));
}

// Two triangular prisms whose tips (vertical edges at y = 0) are exactly 5 cm apart along x: at
// a cut-off 1 mm above the gap the pair is a candidate and reported at distance 0.05; bounds
// shrunk by a millimetre or more would cull it.
TEST(CollisionWorld, PrismsJustInsideTheCutoffAreReported) {
  const double gap = 0.05;
  CollisionWorld world;
  world.add("a", make_prism({{0.1, 0.0}, {-0.05, 0.05}, {-0.05, -0.05}}, 0.04), translation(0, 0, 0));
  world.add("b", make_prism({{-0.1, 0.0}, {0.05, -0.05}, {0.05, 0.05}}, 0.04), translation(0.2 + gap, 0, 0));
  std::vector<std::pair<int, int>> found;
  world.candidates(gap + 1e-3, &found);
  EXPECT_EQ(found, (std::vector<std::pair<int, int>>{{0, 1}}));
  world.candidates(gap - 1e-3, &found);
  EXPECT_TRUE(found.empty());
  std::vector<CollisionWorld::PairDistance> out;
  world.query(gap + 1e-3, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].result.distance, gap, 1e-9);
}

TEST(CollisionWorld, FarPairsNeverReachTheNarrowPhase) {
  CollisionWorld world;
  // A row of spheres 1 m apart, plus one pair 0.05 apart.
  for (int i = 0; i < 10; ++i) world.add("s" + std::to_string(i), make_sphere(0.1), translation(i * 1.0, 0, 0));
  world.add("near", make_sphere(0.1), translation(0, 0.25, 0));
  std::vector<CollisionWorld::PairDistance> out;
  world.query(0.1, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].a, 0);
  EXPECT_EQ(out[0].b, world.find("near"));
  EXPECT_NEAR(out[0].result.distance, 0.05, 1e-12);
  EXPECT_EQ(world.last_narrow_phase_calls(), 1);
  // With a cut-off of 0.85 neighbours in the row (gap 0.8) come in too.
  world.query(0.85, &out);
  EXPECT_EQ(out.size(), 1u + 9u + 1u);  // the near pair, 9 row neighbours, near-s1 (gap ~0.83)
}

TEST(CollisionWorld, ExcludedPairsAreNotReported) {
  CollisionWorld world;
  const int gripper = world.add("gripper", make_box({0.1, 0.1, 0.1}), translation(0, 0, 0));
  const int object = world.add("object", make_sphere(0.05), translation(0.05, 0, 0));  // penetrating
  const int table = world.add("table", make_box({1, 1, 0.02}), translation(0, 0, -0.1));
  world.exclude_pair(object, gripper);
  EXPECT_TRUE(world.is_excluded(gripper, object));
  std::vector<CollisionWorld::PairDistance> out;
  world.query(0.1, &out);
  for (const auto& p : out) EXPECT_FALSE(p.a == gripper && p.b == object);
  EXPECT_EQ(out.size(), 2u);  // gripper-table and object-table (gaps 0.04 and 0.04)
  world.include_pair(gripper, object);
  world.query(0.1, &out);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_LT(out[0].result.distance, 0.0);
  EXPECT_EQ(world.closest_pair().b, object);
  EXPECT_EQ(world.name(table), "table");
}

}  // namespace
}  // namespace dvr::geometry
