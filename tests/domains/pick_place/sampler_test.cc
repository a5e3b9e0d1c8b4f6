// Tests of domains/pick_place/sampler: determinism per (seed, index), every value within the
// ranges documented in docs/planning_scenes.md, footprints apart by a finger's width (checked
// with this file's own geometry, not the sampler's), the occupied fraction, one-arm reachability
// (by shoulder distance and by the Panda's inverse kinematics), the flat parameter layout and the
// YAML text read back with core::ConfigNode and loaded as a world.
#include "domains/pick_place/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <Eigen/Dense>

#include "core/config.h"
#include "core/error.h"
#include "core/rng.h"
#include "geometry/urdf.h"
#include "geometry/world.h"
#include "tests/testing/test_paths.h"

namespace dvr::domains::pick_place {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The documented ranges (docs/planning_scenes.md), written out here rather than read from
// SamplerOptions so that a changed default fails this test until the docs follow.
constexpr double kSideLo = 0.03, kSideHi = 0.08;
constexpr double kHeightLo = 0.04, kHeightHi = 0.12;
constexpr double kDiameterLo = 0.03, kDiameterHi = 0.08;
constexpr double kXLo = -1.05, kXHi = 1.05, kYLo = -0.15, kYHi = 0.45;
constexpr double kGoalXLo = -1.0, kGoalXHi = 1.0, kGoalYLo = -0.1, kGoalYHi = 0.4;
constexpr double kGoalHalfLo = 0.05, kGoalHalfHi = 0.06;
constexpr double kClearance = 0.03;    // a Panda finger is 1.8 cm wide
constexpr double kBaseKeepOut = 0.10;  // disc around each base axis, plus the clearance

SamplerOptions mixed(int objects) {
  SamplerOptions o;
  o.objects = objects;
  o.shapes = {"box", "cylinder"};
  return o;
}

bool is_multiple(double v, double step) { return std::fabs(v / step - std::round(v / step)) < 1e-6; }

TEST(SceneSampler, SameSeedGivesByteIdenticalScenesOtherSeedsDiffer) {
  const SamplerOptions options = mixed(3);
  int differing = 0;
  for (std::uint64_t i = 0; i < 20; ++i) {
    const std::string a = scene_yaml(sample_scene(options, 42, i), "s");
    EXPECT_EQ(a, scene_yaml(sample_scene(options, 42, i), "s")) << i;
    differing += a != scene_yaml(sample_scene(options, 43, i), "s");
    if (i > 0) {
      EXPECT_NE(a, scene_yaml(sample_scene(options, 42, i - 1), "s")) << i;
    }
  }
  EXPECT_EQ(differing, 20);
  // The order in which shapes are listed does not change the scenes.
  SamplerOptions reversed = options;
  reversed.shapes = {"cylinder", "box"};
  EXPECT_EQ(scene_yaml(sample_scene(options, 42, 3), "s"), scene_yaml(sample_scene(reversed, 42, 3), "s"));
}

TEST(SceneSampler, SceneOfAnIndexDoesNotDependOnTheOthersOfTheRun) {
  const SamplerOptions options = mixed(2);
  std::vector<std::string> run;
  for (std::uint64_t i = 0; i < 10; ++i) run.push_back(scene_yaml(sample_scene(options, 7, i), "x"));
  EXPECT_EQ(run[5], scene_yaml(sample_scene(options, 7, 5), "x"));
  // Also when sampled after scenes of other seeds and indices.
  sample_scene(options, 1, 99);
  EXPECT_EQ(run[9], scene_yaml(sample_scene(options, 7, 9), "x"));
}

TEST(SceneSampler, EveryValueLiesInItsDocumentedRangeAndIsRounded) {
  std::set<ObjectShape> seen_shapes;
  double lowest_side = 1, highest_side = 0, lowest_x = 1, highest_x = -1;
  for (int objects : {1, 2, 5, 8}) {
    for (std::uint64_t i = 0; i < 150; ++i) {
      const SceneParams p = sample_scene(mixed(objects), 11, i);
      ASSERT_EQ(p.objects.size(), static_cast<std::size_t>(objects));
      EXPECT_GE(p.goal_x, kGoalXLo);
      EXPECT_LE(p.goal_x, kGoalXHi);
      EXPECT_GE(p.goal_y, kGoalYLo);
      EXPECT_LE(p.goal_y, kGoalYHi);
      EXPECT_GE(p.goal_half, kGoalHalfLo);
      EXPECT_LE(p.goal_half, kGoalHalfHi);
      for (double v : {p.goal_x, p.goal_y, p.goal_half}) EXPECT_TRUE(is_multiple(v, 1e-4)) << v;
      for (const ObjectParams& o : p.objects) {
        seen_shapes.insert(o.shape);
        if (o.shape == ObjectShape::kBox) {
          for (int k = 0; k < 2; ++k) {
            EXPECT_GE(o.size[k], kSideLo);
            EXPECT_LE(o.size[k], kSideHi);
            lowest_side = std::min(lowest_side, o.size[k]);
            highest_side = std::max(highest_side, o.size[k]);
          }
        } else {
          EXPECT_EQ(o.size[0], o.size[1]);
          EXPECT_GE(o.size[0], kDiameterLo);
          EXPECT_LE(o.size[0], kDiameterHi);
        }
        EXPECT_GE(o.size[2], kHeightLo);
        EXPECT_LE(o.size[2], kHeightHi);
        EXPECT_GE(o.x, kXLo);
        EXPECT_LE(o.x, kXHi);
        EXPECT_GE(o.y, kYLo);
        EXPECT_LE(o.y, kYHi);
        EXPECT_GE(o.yaw, -1.571);
        EXPECT_LE(o.yaw, 1.571);
        lowest_x = std::min(lowest_x, o.x);
        highest_x = std::max(highest_x, o.x);
        for (double v : {o.size[0], o.size[1], o.size[2], o.x, o.y}) EXPECT_TRUE(is_multiple(v, 1e-4)) << v;
        EXPECT_TRUE(is_multiple(o.yaw, 1e-3)) << o.yaw;
      }
    }
  }
  EXPECT_EQ(seen_shapes.size(), 2u);
  // The ranges are used, not just respected.
  EXPECT_LT(lowest_side, 0.032);
  EXPECT_GT(highest_side, 0.078);
  EXPECT_LT(lowest_x, -1.0);
  EXPECT_GT(highest_x, 1.0);
}

TEST(SceneSampler, BoxesOnlyUnlessCylindersAreAsked) {
  for (std::uint64_t i = 0; i < 50; ++i) {
    for (const ObjectParams& o : sample_scene(SamplerOptions{}, 3, i).objects) EXPECT_EQ(o.shape, ObjectShape::kBox);
  }
  SamplerOptions cylinders;
  cylinders.shapes = {"cylinder"};
  for (std::uint64_t i = 0; i < 50; ++i) {
    for (const ObjectParams& o : sample_scene(cylinders, 3, i).objects) EXPECT_EQ(o.shape, ObjectShape::kCylinder);
  }
}

TEST(SceneSampler, SomeObjectsAreTooWideForTheGripperInOneOrBothDirections) {
  // Sides uniform in [3, 8] cm and a 7 cm graspable width: a box is too wide in exactly one
  // direction with probability 2 * 0.2 * 0.8 = 0.32, in both with 0.04; a cylinder with 0.2.
  int boxes = 0, one_way = 0, both_ways = 0, cylinders = 0, wide_cylinders = 0;
  for (std::uint64_t i = 0; i < 500; ++i) {
    for (const ObjectParams& o : sample_scene(mixed(4), 13, i).objects) {
      const bool wide_x = o.size[0] > 0.07, wide_y = o.size[1] > 0.07;
      if (o.shape == ObjectShape::kBox) {
        ++boxes;
        one_way += wide_x != wide_y;
        both_ways += wide_x && wide_y;
      } else {
        ++cylinders;
        wide_cylinders += wide_x;
      }
    }
  }
  auto expect_binomial = [](int hits, int n, double p) {
    EXPECT_NEAR(hits, n * p, 4 * std::sqrt(n * p * (1 - p))) << hits << " of " << n << ", expected p = " << p;
  };
  expect_binomial(one_way, boxes, 0.32);
  expect_binomial(both_ways, boxes, 0.04);
  expect_binomial(wide_cylinders, cylinders, 0.2);
}

// --- This test's own footprint geometry: rectangles as centre, half sizes and axes; exact
// --- point-to-shape distances; separating axes for overlap.
struct Outline {
  bool round = false;
  Eigen::Vector2d centre;
  Eigen::Vector2d half;  // rectangle half sizes along its axes; round: (r, r)
  Eigen::Matrix2d axes;  // columns: the rectangle's axes in the table frame
};

Outline outline_of(const ObjectParams& o) {
  Outline s;
  s.round = o.shape == ObjectShape::kCylinder;
  s.centre = {o.x, o.y};
  s.half = {0.5 * o.size[0], 0.5 * (s.round ? o.size[0] : o.size[1])};
  s.axes = Eigen::Rotation2Dd(o.yaw).toRotationMatrix();
  return s;
}

Outline square(double cx, double cy, double half) {
  return Outline{false, {cx, cy}, {half, half}, Eigen::Matrix2d::Identity()};
}

// Exact distance from a point to the shape (0 inside).
double distance_to(const Outline& s, const Eigen::Vector2d& p) {
  if (s.round) return std::max(0.0, (p - s.centre).norm() - s.half.x());
  const Eigen::Vector2d local = s.axes.transpose() * (p - s.centre);
  const Eigen::Vector2d outside = (local.cwiseAbs() - s.half).cwiseMax(0.0);
  return outside.norm();
}

// Points on the boundary, at most `spacing` apart along it.
std::vector<Eigen::Vector2d> boundary(const Outline& s, double spacing) {
  std::vector<Eigen::Vector2d> points;
  if (s.round) {
    const int n = static_cast<int>(std::ceil(2 * kPi * s.half.x() / spacing));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      points.push_back(s.centre + s.half.x() * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return points;
  }
  const Eigen::Vector2d c[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d a = s.centre + s.axes * c[e].cwiseProduct(s.half);
    const Eigen::Vector2d b = s.centre + s.axes * c[(e + 1) % 4].cwiseProduct(s.half);
    const int n = static_cast<int>(std::ceil((b - a).norm() / spacing));
    for (int i = 0; i < n; ++i) points.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  return points;
}

// Separating-axis test on the two outlines (discs as their own axis: the centre line).
bool overlap(const Outline& a, const Outline& b) {
  std::vector<Eigen::Vector2d> axes;
  for (const Outline* s : {&a, &b}) {
    if (!s->round) {
      axes.push_back(s->axes.col(0));
      axes.push_back(s->axes.col(1));
    }
  }
  if (a.round || b.round) {
    // For a disc against a rectangle the axis through the disc centre and the closest point of
    // the other shape separates whenever anything does; the exact distance decides directly.
    const Outline& disc = a.round ? a : b;
    const Outline& other = a.round ? b : a;
    return distance_to(other, disc.centre) < disc.half.x();
  }
  auto project = [](const Outline& s, const Eigen::Vector2d& axis) {
    const double c = axis.dot(s.centre);
    const double r = s.half.x() * std::fabs(axis.dot(s.axes.col(0))) + s.half.y() * std::fabs(axis.dot(s.axes.col(1)));
    return std::pair<double, double>(c - r, c + r);
  };
  for (const Eigen::Vector2d& axis : axes) {
    const auto [lo_a, hi_a] = project(a, axis);
    const auto [lo_b, hi_b] = project(b, axis);
    if (hi_a < lo_b || hi_b < lo_a) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> corners(const Outline& s) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
    out.push_back(s.centre + s.axes * c.cwiseProduct(s.half));
  }
  return out;
}

// The exact gap between two outlines that do not overlap. Discs: through the centre. Two convex
// polygons: the closest pair always includes a corner of one of them.
double gap_between(const Outline& a, const Outline& b) {
  if (a.round && b.round) return (a.centre - b.centre).norm() - a.half.x() - b.half.x();
  if (a.round) return distance_to(b, a.centre) - a.half.x();
  if (b.round) return distance_to(a, b.centre) - b.half.x();
  double d = 1e9;
  for (const Eigen::Vector2d& p : corners(a)) d = std::min(d, distance_to(b, p));
  for (const Eigen::Vector2d& p : corners(b)) d = std::min(d, distance_to(a, p));
  return d;
}

struct LayoutCounts {
  int pairs = 0;        // object pairs checked
  int close_pairs = 0;  // of them, less than 2 cm above the clearance
};

// Every rule of the documented layout, checked with this file's geometry.
void expect_valid_layout(const SceneParams& p, double clearance, const std::string& label, LayoutCounts& counts) {
  const Outline goal = square(p.goal_x, p.goal_y, p.goal_half);
  std::vector<Outline> outlines;
  for (const ObjectParams& o : p.objects) outlines.push_back(outline_of(o));
  for (std::size_t a = 0; a < outlines.size(); ++a) {
    const bool on_goal = a == 1 && p.objects[1].x == p.goal_x && p.objects[1].y == p.goal_y;
    if (!on_goal) {
      ASSERT_FALSE(overlap(outlines[a], goal)) << label << " object " << a << " on the goal square";
      EXPECT_GE(gap_between(outlines[a], goal), clearance - 1e-9) << label << " object " << a;
    }
    for (const auto& base : {Eigen::Vector2d(-0.4, -0.3), Eigen::Vector2d(0.4, -0.3)}) {
      EXPECT_GE(distance_to(outlines[a], base), kBaseKeepOut + clearance - 1e-9) << label << " object " << a;
    }
    // Rests on the table top (2.3 x 1.24 m).
    const Outline& s = outlines[a];
    if (s.round) {
      EXPECT_LE(std::fabs(s.centre.x()) + s.half.x(), 1.15 + 1e-12);
      EXPECT_LE(std::fabs(s.centre.y()) + s.half.x(), 0.62 + 1e-12);
    } else {
      for (const Eigen::Vector2d& q : corners(s)) {
        EXPECT_LE(std::fabs(q.x()), 1.15 + 1e-12);
        EXPECT_LE(std::fabs(q.y()), 0.62 + 1e-12);
      }
    }
    for (std::size_t b = a + 1; b < outlines.size(); ++b) {
      ASSERT_FALSE(overlap(outlines[a], outlines[b])) << label << " objects " << a << ", " << b;
      const double gap = gap_between(outlines[a], outlines[b]);
      EXPECT_GE(gap, clearance - 1e-9) << label << " objects " << a << ", " << b;
      ++counts.pairs;
      counts.close_pairs += gap < clearance + 0.02;
    }
  }
}

TEST(SceneSampler, FootprintsNeverOverlapAndLeaveRoomForAFinger) {
  LayoutCounts counts;
  for (int objects : {2, 4, 8}) {
    for (std::uint64_t i = 0; i < 100; ++i) {
      expect_valid_layout(sample_scene(mixed(objects), 5, i), kClearance, "scene " + std::to_string(i), counts);
    }
  }
  EXPECT_GT(counts.pairs, 1000);
  // Dense scenes do pack objects near the limit: the check above is not vacuous.
  EXPECT_GT(counts.close_pairs, 10);
}

TEST(SceneSampler, WithoutClearanceShapesStillNeverOverlap) {
  // Boxes up to 30 cm long and 1 cm thin can cross like a plus sign with every corner away from
  // the other's edges, and a large disc can swallow a small box: with a zero clearance only real
  // overlap tests reject those.
  SamplerOptions o;
  o.objects = 5;
  o.shapes = {"box", "cylinder"};
  o.box_side = {0.01, 0.3};
  o.cylinder_diameter = {0.01, 0.3};
  o.clearance = 0.0;
  o.occupied_fraction = 0.0;
  LayoutCounts counts;
  for (std::uint64_t i = 0; i < 300; ++i) expect_valid_layout(sample_scene(o, 6, i), 0.0, "scene " + std::to_string(i), counts);
  EXPECT_GT(counts.close_pairs, 20);  // pairs within 2 cm: the layouts are tight
}

TEST(SceneSampler, TheOwnGeometryOfThisTestDetectsOverlapAndGaps) {
  // Two unit-ish squares 45 deg apart, corner towards a side: gap = 0.1 - 0.05 * sqrt(2) - 0.05.
  ObjectParams a, b;
  a.size = {0.1, 0.1, 0.1};
  b.size = {0.1, 0.1, 0.1};
  b.x = 0.2;
  b.yaw = kPi / 4;
  EXPECT_NEAR(gap_between(outline_of(a), outline_of(b)), 0.2 - 0.05 - 0.05 * std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(overlap(outline_of(a), outline_of(b)));
  b.x = 0.11;
  EXPECT_TRUE(overlap(outline_of(a), outline_of(b)));
  ObjectParams c;
  c.shape = ObjectShape::kCylinder;
  c.size = {0.04, 0.04, 0.1};
  c.x = 0.08;
  c.y = 0.08;  // the disc centre is 0.03 * sqrt(2) = 0.042 from the square's corner, radius 0.02
  EXPECT_FALSE(overlap(outline_of(a), outline_of(c)));
  EXPECT_NEAR(gap_between(outline_of(c), outline_of(a)), 0.03 * std::sqrt(2.0) - 0.02, 1e-12);
  // Random disjoint pairs: the gap agrees with the closest of dense boundary samples, which lies
  // at most half the sample spacing above it.
  core::Rng rng(5);
  int pairs = 0;
  while (pairs < 300) {
    ObjectParams p, q;
    for (ObjectParams* o : {&p, &q}) {
      o->shape = rng.uniform() < 0.3 ? ObjectShape::kCylinder : ObjectShape::kBox;
      o->size = {rng.uniform(0.02, 0.1), rng.uniform(0.02, 0.1), 0.1};
      if (o->shape == ObjectShape::kCylinder) o->size[1] = o->size[0];
      o->x = rng.uniform(-0.1, 0.1);
      o->y = rng.uniform(-0.1, 0.1);
      o->yaw = rng.uniform(-kPi, kPi);
    }
    if (overlap(outline_of(p), outline_of(q))) continue;
    ++pairs;
    const double spacing = 1e-4, exact = gap_between(outline_of(p), outline_of(q));
    double sampled = 1e9;
    for (const Eigen::Vector2d& point : boundary(outline_of(p), spacing)) sampled = std::min(sampled, distance_to(outline_of(q), point));
    EXPECT_GE(sampled, exact - 1e-12);
    EXPECT_LE(sampled, exact + 0.5 * spacing + 1e-12);
  }
}

TEST(SceneSampler, OccupiedFractionIsBinomial) {
  for (double fraction : {0.5, 0.2}) {
    SamplerOptions o;
    o.occupied_fraction = fraction;
    int occupied = 0;
    const int n = 400;
    for (std::uint64_t i = 0; i < n; ++i) {
      const SceneParams p = sample_scene(o, 21, i);
      // Occupied means b2 stands with its centre on the goal centre (and b1 is not there).
      const bool on_goal = p.objects[1].x == p.goal_x && p.objects[1].y == p.goal_y;
      EXPECT_FALSE(p.objects[0].x == p.goal_x && p.objects[0].y == p.goal_y);
      EXPECT_EQ(on_goal, p.goal_occupied());
      occupied += on_goal;
    }
    const double sigma = std::sqrt(n * fraction * (1 - fraction));
    EXPECT_NEAR(occupied, n * fraction, 4 * sigma) << fraction;
  }
  SamplerOptions never, always;
  never.occupied_fraction = 0.0;
  always.occupied_fraction = 1.0;
  always.objects = 3;
  for (std::uint64_t i = 0; i < 50; ++i) {
    EXPECT_FALSE(sample_scene(never, 2, i).goal_occupied());
    EXPECT_TRUE(sample_scene(always, 2, i).goal_occupied());
  }
  SamplerOptions single;
  single.objects = 1;
  single.occupied_fraction = 1.0;  // nothing but the target to put there: the goal stays free
  EXPECT_FALSE(sample_scene(single, 2, 0).goal_occupied());
}

// The documented reach model: a top grasp within 0.80 m of the base axis (bases at (+-0.4, -0.3)).
bool reaches(double base_x, double x, double y) { return std::hypot(x - base_x, y + 0.3) <= 0.80; }

TEST(SceneSampler, SomeTargetsAndGoalsAreReachableByOneArmOnly) {
  int left_only = 0, right_only = 0, both = 0, neither = 0, handover = 0, goal_one_arm = 0;
  const int n = 400;
  for (std::uint64_t i = 0; i < n; ++i) {
    const SceneParams p = sample_scene(SamplerOptions{}, 1, i);
    const ObjectParams& b1 = p.objects[0];
    const bool l = reaches(-0.4, b1.x, b1.y), r = reaches(0.4, b1.x, b1.y);
    const bool gl = reaches(-0.4, p.goal_x, p.goal_y), gr = reaches(0.4, p.goal_x, p.goal_y);
    left_only += l && !r;
    right_only += r && !l;
    both += l && r;
    neither += !l && !r;
    goal_one_arm += gl != gr;
    handover += (l && !r && gr && !gl) || (r && !l && gl && !gr);
    const ArmReach model = object_reach(b1), goal_model = goal_reach(p);
    EXPECT_EQ(model.left, l);
    EXPECT_EQ(model.right, r);
    EXPECT_EQ(goal_model.left, gl);
    EXPECT_EQ(goal_model.right, gr);
  }
  EXPECT_GT(left_only, n / 10);
  EXPECT_GT(right_only, n / 10);
  EXPECT_GT(both, n / 10);
  EXPECT_GT(goal_one_arm, n / 10);
  EXPECT_GT(handover, n / 50);  // b1 and the goal on opposite one-arm sides: a handover is needed
  EXPECT_LT(neither, n / 5);    // out of reach of both: no solution, a minority
}

// --handover: b1 and the goal each reached by exactly one arm, not the same one (by this file's
// own reach rule), in about the asked fraction of the scenes; all other rules still hold.
TEST(SceneSampler, HandoverFractionPutsTargetAndGoalOnOppositeOneArmSides) {
  auto needs_handover = [](const SceneParams& p) {
    const ObjectParams& b1 = p.objects[0];
    const bool l = reaches(-0.4, b1.x, b1.y), r = reaches(0.4, b1.x, b1.y);
    const bool gl = reaches(-0.4, p.goal_x, p.goal_y), gr = reaches(0.4, p.goal_x, p.goal_y);
    return (l && !r && gr && !gl) || (r && !l && gl && !gr);
  };
  SamplerOptions always = mixed(3);
  always.handover_fraction = 1.0;
  always.occupied_fraction = 1.0;
  int left_target = 0;
  for (std::uint64_t i = 0; i < 100; ++i) {
    const SceneParams p = sample_scene(always, 5, i);
    EXPECT_TRUE(needs_handover(p)) << i;
    // With margins: the arm that reaches b1 reaches no TCP that holds b1 (anywhere in its
    // footprint, up to half its diagonal from its origin) with the origin on the goal square, and
    // the goal's arm no corner of b1's footprint (its centre plus half the diagonal, a disc's
    // bound too).
    const ObjectParams& b1 = p.objects[0];
    const double b1_arm = reaches(-0.4, b1.x, b1.y) ? -0.4 : 0.4;
    const double dx = std::max(std::fabs(p.goal_x - b1_arm) - p.goal_half, 0.0);
    const double dy = std::max(std::fabs(p.goal_y + 0.3) - p.goal_half, 0.0);
    // Beyond reach: 2 cm past the model radius, where ReachModelMatchesTopGraspInverseKinematics
    // finds no top grasp.
    EXPECT_GT(std::hypot(dx, dy) - 0.5 * std::hypot(b1.size[0], b1.size[1]), 0.82) << i;
    EXPECT_GT(std::hypot(b1.x + b1_arm, b1.y + 0.3) - 0.5 * std::hypot(b1.size[0], b1.size[1]), 0.82) << i;
    EXPECT_TRUE(p.goal_occupied()) << i;  // the occupant stands on a one-arm goal
    left_target += reaches(-0.4, p.objects[0].x, p.objects[0].y);
  }
  EXPECT_GT(left_target, 20);  // both sides occur
  EXPECT_LT(left_target, 80);
  // Half the scenes drawn under the rule, the others as by default, where a handover is needed by
  // chance at a rate q measured here: p = 0.5 + 0.5 q of the scenes need one.
  const int n = 400;
  int by_chance = 0;
  for (std::uint64_t i = 0; i < n; ++i) by_chance += needs_handover(sample_scene(SamplerOptions{}, 6, i));
  const double p = 0.5 + 0.5 * by_chance / n;
  SamplerOptions half;
  half.handover_fraction = 0.5;
  int handovers = 0;
  for (std::uint64_t i = 0; i < n; ++i) handovers += needs_handover(sample_scene(half, 6, i));
  EXPECT_NEAR(handovers, n * p, 5 * std::sqrt(n * p * (1 - p))) << by_chance;  // both counts' noise
}

// Damped least squares for a top grasp: the tcp at `target` (base frame) with the hand's z axis
// pointing down, from several random starts within the joint limits.
bool top_grasp_ik(geometry::KinematicTree& tree, int tcp, const Eigen::Vector3d& target, core::Rng& rng) {
  const int n = tree.num_coordinates();
  const Eigen::VectorXd lo = tree.lower_limits(), hi = tree.upper_limits();
  Eigen::MatrixXd jp(3, n), ja(3, n), j(6, n);
  for (int start = 0; start < 30; ++start) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = rng.uniform(lo[i], hi[i]);
    for (int it = 0; it < 300; ++it) {
      tree.forward(q);
      const Eigen::Isometry3d& pose = tree.pose(tcp);
      Eigen::VectorXd e(6);
      e.head<3>() = target - pose.translation();
      e.tail<3>() = Eigen::Vector3d(0, 0, -1) - pose.linear().col(2);
      if (e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3) return true;
      tree.position_jacobian(tcp, Eigen::Vector3d::Zero(), jp);
      tree.axis_jacobian(tcp, Eigen::Vector3d::UnitZ(), ja);
      j << jp, ja;
      const Eigen::MatrixXd jjt = j * j.transpose() + 1e-4 * Eigen::MatrixXd::Identity(6, 6);
      q += j.transpose() * jjt.ldlt().solve(e);
      q = q.cwiseMax(lo).cwiseMin(hi);
    }
  }
  return false;
}

TEST(SceneSampler, ReachModelMatchesTopGraspInverseKinematics) {
  // The Panda alone, base at the origin; points straight ahead, diagonally and sideways (towards a
  // table end), at the lowest and highest object tops.
  geometry::KinematicTree tree = geometry::load_urdf_file(testing::source_dir() + "/domains/assets/panda.urdf");
  const int tcp = tree.frame_index("tcp");
  core::Rng rng(17);
  for (double z : {0.04, 0.12}) {
    for (double heading : {0.0, kPi / 4, kPi / 2, -kPi / 2}) {
      const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0.0);
      // Within the model radius (minus 2 cm) a top grasp exists ...
      for (double r : {0.2, 0.45, kTopGraspReach - 0.02}) {
        EXPECT_TRUE(top_grasp_ik(tree, tcp, r * dir + Eigen::Vector3d(0, 0, z), rng))
            << "z " << z << " heading " << heading << " r " << r;
      }
      // ... and 2 cm beyond it none does.
      EXPECT_FALSE(top_grasp_ik(tree, tcp, (kTopGraspReach + 0.02) * dir + Eigen::Vector3d(0, 0, z), rng))
          << "z " << z << " heading " << heading;
    }
  }
}

// The measurement behind the reach table of docs/planning_scenes.md (not a check; run with
// --gtest_also_run_disabled_tests --gtest_filter='*MeasureTopGraspReach*'): the largest
// horizontal distance from the base axis at which the inverse kinematics above finds a top grasp,
// by bisection, next to the shoulder-distance model's radius.
TEST(SceneSampler, DISABLED_MeasureTopGraspReach) {
  geometry::KinematicTree tree = geometry::load_urdf_file(testing::source_dir() + "/domains/assets/panda.urdf");
  const int tcp = tree.frame_index("tcp");
  core::Rng rng(23);
  for (double z : {0.04, 0.08, 0.12}) {
    const double model_radius = std::sqrt(0.855 * 0.855 - (0.333 - z) * (0.333 - z));
    for (double degrees : {0.0, 45.0, 90.0}) {
      const double heading = degrees * kPi / 180;
      const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0.0);
      double lo = 0.4, hi = 1.0;
      while (hi - lo > 0.002) {
        const double mid = 0.5 * (lo + hi);
        (top_grasp_ik(tree, tcp, mid * dir + Eigen::Vector3d(0, 0, z), rng) ? lo : hi) = mid;
      }
      double inner_lo = 0.0, inner_hi = 0.4;  // the nearest top grasp (self-collisions ignored)
      while (inner_hi - inner_lo > 0.002) {
        const double mid = 0.5 * (inner_lo + inner_hi);
        (top_grasp_ik(tree, tcp, mid * dir + Eigen::Vector3d(0, 0, z), rng) ? inner_hi : inner_lo) = mid;
      }
      std::printf("top %.2f m, heading %3.0f deg: IK reach %.3f .. %.3f m, shoulder-distance model %.3f m\n", z,
                  degrees, inner_hi, lo, model_radius);
    }
  }
}

TEST(SceneSampler, FlatLayoutRoundTripsByteForByte) {
  for (std::uint64_t i = 0; i < 100; ++i) {
    const SceneParams p = sample_scene(mixed(1 + static_cast<int>(i % 8)), 9, i);
    const int n = static_cast<int>(p.objects.size());
    const std::vector<double> v = p.flatten();
    ASSERT_EQ(static_cast<int>(v.size()), 7 * n + 3);
    EXPECT_EQ(scene_yaml(SceneParams::unflatten(v, n), "r"), scene_yaml(p, "r"));
  }
  // Two boxes: the paper's 14 parameters first (per box 3 sizes, x, y, yaw; goal x, y).
  const SceneParams p = sample_scene(SamplerOptions{}, 9, 0);
  const std::vector<double> v = p.flatten();
  ASSERT_EQ(v.size(), 17u);
  for (int b = 0; b < 2; ++b) {
    const ObjectParams& o = p.objects[b];
    EXPECT_EQ(std::vector<double>(v.begin() + 6 * b, v.begin() + 6 * b + 6),
              (std::vector<double>{o.size[0], o.size[1], o.size[2], o.x, o.y, o.yaw}));
  }
  EXPECT_EQ(v[12], p.goal_x);
  EXPECT_EQ(v[13], p.goal_y);
  EXPECT_EQ(v[14], p.goal_half);
  EXPECT_EQ(v[15], 0.0);
  EXPECT_EQ(v[16], 0.0);
}

std::string key_of_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.location().key;
  }
  return "(no InputError)";
}

TEST(SceneSampler, BadFlatVectorsAreInputErrors) {
  std::vector<double> v = sample_scene(SamplerOptions{}, 9, 0).flatten();
  EXPECT_EQ(key_of_error([&] { SceneParams::unflatten(v, 3); }), "params");
  std::vector<double> bad = v;
  bad[15] = 2.0;  // shape code
  EXPECT_EQ(key_of_error([&] { SceneParams::unflatten(bad, 2); }), "params");
  bad = v;
  bad[0] = -0.01;
  EXPECT_EQ(key_of_error([&] { SceneParams::unflatten(bad, 2); }), "params");
  bad = v;
  bad[15] = 1.0;  // a cylinder with two different diameters
  bad[1] = bad[0] + 0.01;
  EXPECT_EQ(key_of_error([&] { SceneParams::unflatten(bad, 2); }), "params");
}

TEST(SceneSampler, YamlReadsBackToTheSampledValues) {
  for (std::uint64_t i = 0; i < 40; ++i) {
    const SceneParams p = sample_scene(mixed(3), 4, i);
    const std::string name = scene_name(4, i);
    const core::ConfigNode root = core::ConfigNode::load_string(scene_yaml(p, name), name + ".yaml");
    EXPECT_EQ(root.get<std::string>("name"), name);
    EXPECT_EQ(root.get<std::string>("domain"), "pick_place");
    const core::ConfigNode world = root["world"];
    EXPECT_EQ(world.get<std::string>("name"), name);
    ASSERT_EQ(world["robots"].size(), 2u);
    EXPECT_EQ(world["robots"][0].get<std::string>("urdf"), "dvr:panda.urdf");
    EXPECT_EQ(world["robots"][0].get<std::string>("prefix"), "left_");
    EXPECT_EQ(world["robots"][1]["pose"]["xyz"].as_vector<double>(), (std::vector<double>{0.4, -0.3, 0}));
    const core::ConfigNode objects = world["objects"];
    ASSERT_EQ(objects.size(), p.objects.size());
    for (std::size_t k = 0; k < p.objects.size(); ++k) {
      const ObjectParams& o = p.objects[k];
      const core::ConfigNode obj = objects[k];
      EXPECT_EQ(obj.get<std::string>("name"), "b" + std::to_string(k + 1));
      EXPECT_EQ(obj.get<std::string>("parent"), "table");
      // Exact equality: the printed numbers read back to the very doubles that were checked.
      EXPECT_EQ(obj["pose"]["xyz"].as_vector<double>(), (std::vector<double>{o.x, o.y, 0.5 * o.size[2]}));
      EXPECT_EQ(obj["pose"]["rpy"].as_vector<double>(), (std::vector<double>{0, 0, o.yaw}));
      const core::ConfigNode shape = obj["shapes"][0]["shape"];
      if (o.shape == ObjectShape::kBox) {
        EXPECT_EQ(shape.get<std::string>("type"), "box");
        EXPECT_EQ(shape["size"].as_vector<double>(), (std::vector<double>{o.size[0], o.size[1], o.size[2]}));
      } else {
        EXPECT_EQ(shape.get<std::string>("type"), "cylinder");
        EXPECT_EQ(shape.get<double>("radius"), 0.5 * o.size[0]);
        EXPECT_EQ(shape.get<double>("height"), o.size[2]);
      }
    }
    const core::ConfigNode goal = root["regions"]["goal"];
    EXPECT_EQ(goal.get<std::string>("surface"), "table");
    EXPECT_EQ(goal["center"].as_vector<double>(), (std::vector<double>{p.goal_x, p.goal_y}));
    EXPECT_EQ(goal["half"].as_vector<double>(), (std::vector<double>{p.goal_half, p.goal_half}));
    EXPECT_EQ(root["goal"].get<std::string>("object"), "b1");
    EXPECT_EQ(root["goal"].get<std::string>("region"), "goal");
  }
}

TEST(SceneSampler, WorldOfTheSceneLoadsWithTheObjectsOnTheTable) {
  // Until world files resolve "dvr:" URDF names, point them at the shipped file.
  const SceneParams p = sample_scene(mixed(4), 8, 1);
  std::string text = scene_yaml(p, "w");
  const std::string urdf = testing::source_dir() + "/domains/assets/panda.urdf";
  for (std::size_t at; (at = text.find("dvr:panda.urdf")) != std::string::npos;) text.replace(at, 14, urdf);
  const core::ConfigNode root = core::ConfigNode::load_string(text, "w.yaml");
  geometry::World world = geometry::world_from_config(root["world"], testing::source_dir());
  ASSERT_EQ(world.robots.size(), 2u);
  ASSERT_EQ(world.objects.size(), 4u);
  world.tree.forward(world.home);
  for (std::size_t k = 0; k < 4; ++k) {
    const int frame = world.objects[k];
    EXPECT_EQ(world.tree.frame(frame).name, "b" + std::to_string(k + 1));
    const Eigen::Vector3d at = world.tree.pose(frame).translation();
    EXPECT_NEAR(at.x(), p.objects[k].x, 1e-12);
    EXPECT_NEAR(at.y(), p.objects[k].y, 1e-12);
    // The table top is at z = 0.6; the bottom face rests on it.
    const auto& shape = world.tree.frame(frame).shapes.at(0).shape;
    EXPECT_NEAR(at.z() - 0.5 * shape->height(), 0.6, 1e-12);
    EXPECT_NEAR(shape->height(), p.objects[k].size[2], 1e-12);
  }
}

TEST(SceneSampler, BadOptionsNameTheOption) {
  auto key_for = [](SamplerOptions o) { return key_of_error([&] { sample_scene(o, 1, 0); }); };
  SamplerOptions o;
  o.objects = 0;
  EXPECT_EQ(key_for(o), "objects");
  o.objects = 9;
  EXPECT_EQ(key_for(o), "objects");
  o = SamplerOptions{};
  o.shapes = {"box", "teapot"};
  EXPECT_EQ(key_for(o), "shapes");
  o.shapes = {};
  EXPECT_EQ(key_for(o), "shapes");
  o = SamplerOptions{};
  o.occupied_fraction = 1.5;
  EXPECT_EQ(key_for(o), "occupied_fraction");
  o.occupied_fraction = std::nan("");
  EXPECT_EQ(key_for(o), "occupied_fraction");
  o = SamplerOptions{};
  o.handover_fraction = -0.5;
  EXPECT_EQ(key_for(o), "handover_fraction");
  o.handover_fraction = 2;
  EXPECT_EQ(key_for(o), "handover_fraction");
  o = SamplerOptions{};
  o.box_side = {0.08, 0.03};
  EXPECT_EQ(key_for(o), "box_side");
  o = SamplerOptions{};
  o.goal_half = {0.0, 0.05};
  EXPECT_EQ(key_for(o), "goal_half");
  // The message says what was expected and what was found.
  o = SamplerOptions{};
  o.objects = 12;
  try {
    o.validate();
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1..8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("12"), std::string::npos) << e.what();
  }
}

TEST(SceneSampler, NamesCarryTheSeedAndASixDigitIndex) {
  EXPECT_EQ(scene_name(42, 7), "s42_000007");
  EXPECT_EQ(scene_name(0, 1234567), "s0_1234567");
}

}  // namespace
}  // namespace dvr::domains::pick_place
