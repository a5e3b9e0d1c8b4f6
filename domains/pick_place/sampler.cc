#include "domains/pick_place/sampler.h"

#include "planning/domain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/error.h"
#include "core/rng.h"

namespace dvr::domains::pick_place {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxObjects = 8;
// The table top (2.3 x 1.24 m) in its own frame: every footprint must rest on it.
constexpr double kTableHalfX = 1.15;
constexpr double kTableHalfY = 0.62;
// Keep-out disc around each arm base axis: link0 and link1 are capsules of radius 0.06 around
// the axis (link0 reaches 0.15 m backwards, away from the objects); 0.1 leaves room for the
// elbow of a folded arm. The options' clearance is added on top.
constexpr double kBaseRadius = 0.10;
// Redraws: one object's pose up to kPoseAttempts times, then the whole scene (sizes too).
constexpr int kPoseAttempts = 400;
constexpr int kSceneAttempts = 200;
// Rounding of sampled values: 0.1 mm and 1 mrad, so that 6 significant digits print them exactly.
// Given as steps per unit: k / 10000 is the double nearest to the decimal, k * 1e-4 may not be.
constexpr double kLengthScale = 1e4;
constexpr double kAngleScale = 1e3;

core::InputError option_error(const std::string& key, const std::string& message) {
  return core::InputError(core::InputLocation{"", 0, 0, key}, message);
}

std::string fmt(double v, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// Our own uniform draw from the raw 64-bit engine: std::uniform_real_distribution is
// implementation-defined, and datasets should be byte-identical across standard libraries.
double unit(core::Rng& rng) { return static_cast<double>(rng.engine()() >> 11) * 0x1.0p-53; }
double uniform(core::Rng& rng, const Range& r) { return r.lo + (r.hi - r.lo) * unit(rng); }

// Rounds to a multiple of 1 / scale; "+ 0.0" turns -0 into 0 so that no file prints "-0".
double quantize(double v, double scale) { return std::round(v * scale) / scale + 0.0; }
// A uniform draw rounded to 0.1 mm, kept inside the range.
double quantized(core::Rng& rng, const Range& r) {
  return std::clamp(quantize(uniform(rng, r), kLengthScale), r.lo, r.hi);
}
double sampled_yaw(core::Rng& rng) {
  // Boxes look the same after a half turn, so [-pi/2, pi/2) covers every orientation.
  return quantize(-kPi / 2 + kPi * unit(rng), kAngleScale);
}

void validate_range(const Range& r, const std::string& key, bool positive) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi) {
    throw option_error(key, core::expected_got("a range lo <= hi", "[" + fmt(r.lo) + ", " + fmt(r.hi) + "]"));
  }
  if (positive && !(r.lo > 0.0)) throw option_error(key, core::expected_got("positive lengths", fmt(r.lo)));
}

// --- Footprints: convex outlines seen from above (rectangles or discs). -----------------------
struct Vec2 {
  double x, y;
};
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

struct Footprint {
  bool disc = false;
  Vec2 centre{0, 0};
  double radius = 0.0;             // disc
  std::array<Vec2, 4> corners{};   // rectangle, counter-clockwise
};

Footprint rectangle(double cx, double cy, double half_x, double half_y, double yaw) {
  Footprint f;
  f.centre = {cx, cy};
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double local[4][2] = {{-half_x, -half_y}, {half_x, -half_y}, {half_x, half_y}, {-half_x, half_y}};
  for (int i = 0; i < 4; ++i) {
    f.corners[i] = {cx + c * local[i][0] - s * local[i][1], cy + s * local[i][0] + c * local[i][1]};
  }
  return f;
}

Footprint disc(double cx, double cy, double radius) {
  Footprint f;
  f.disc = true;
  f.centre = {cx, cy};
  f.radius = radius;
  return f;
}

Footprint footprint_of(const ObjectParams& o) {
  if (o.shape == ObjectShape::kCylinder) return disc(o.x, o.y, 0.5 * o.size[0]);
  return rectangle(o.x, o.y, 0.5 * o.size[0], 0.5 * o.size[1], o.yaw);
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - Vec2{a.x + t * ab.x, a.y + t * ab.y});
}

// 0 inside the (counter-clockwise) rectangle.
double point_rectangle_distance(Vec2 p, const Footprint& r) {
  bool inside = true;
  double d = 1e300;
  for (int i = 0; i < 4; ++i) {
    const Vec2 a = r.corners[i], b = r.corners[(i + 1) % 4];
    inside = inside && cross(b - a, p - a) >= 0.0;
    d = std::min(d, point_segment_distance(p, a, b));
  }
  return inside ? 0.0 : d;
}

bool rectangles_overlap(const Footprint& a, const Footprint& b) {
  // Separating axes: the edge normals of both rectangles.
  for (const Footprint* f : {&a, &b}) {
    for (int i = 0; i < 2; ++i) {
      const Vec2 edge = f->corners[i + 1] - f->corners[i];
      const Vec2 axis{-edge.y, edge.x};
      double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
      for (int k = 0; k < 4; ++k) {
        lo_a = std::min(lo_a, dot(axis, a.corners[k]));
        hi_a = std::max(hi_a, dot(axis, a.corners[k]));
        lo_b = std::min(lo_b, dot(axis, b.corners[k]));
        hi_b = std::max(hi_b, dot(axis, b.corners[k]));
      }
      if (hi_a < lo_b || hi_b < lo_a) return false;
    }
  }
  return true;
}

// Euclidean gap between two footprints when they are apart, 0 when they touch, negative (not a
// penetration depth) when they overlap: a zero clearance must still reject overlaps.
double gap(const Footprint& a, const Footprint& b) {
  if (a.disc && b.disc) return norm(a.centre - b.centre) - a.radius - b.radius;
  if (a.disc) return point_rectangle_distance(a.centre, b) - a.radius;
  if (b.disc) return point_rectangle_distance(b.centre, a) - b.radius;
  if (rectangles_overlap(a, b)) return -1.0;
  // Disjoint convex polygons: the closest pair involves a corner of one and an edge of the other.
  double d = 1e300;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) {
      d = std::min(d, point_segment_distance(a.corners[i], b.corners[k], b.corners[(k + 1) % 4]));
      d = std::min(d, point_segment_distance(b.corners[i], a.corners[k], a.corners[(k + 1) % 4]));
    }
  }
  return d;
}

bool on_table(const Footprint& f) {
  if (f.disc) {
    return std::fabs(f.centre.x) + f.radius <= kTableHalfX && std::fabs(f.centre.y) + f.radius <= kTableHalfY;
  }
  for (const Vec2& c : f.corners) {
    if (std::fabs(c.x) > kTableHalfX || std::fabs(c.y) > kTableHalfY) return false;
  }
  return true;
}

ObjectShape shape_from_name(const std::string& name) {
  if (name == "box") return ObjectShape::kBox;
  if (name == "cylinder") return ObjectShape::kCylinder;
  throw option_error("shapes", core::expected_got("box or cylinder", "'" + name + "'"));
}

// One attempt at a whole scene; false when some object found no free pose.
bool try_sample(const SamplerOptions& o, const std::vector<ObjectShape>& shapes, core::Rng& rng, SceneParams& scene) {
  const double clearance = o.clearance;
  const bool occupied = o.objects >= 2 && unit(rng) < o.occupied_fraction;
  // No draw at fraction 0: the scenes of the default options keep their bytes.
  const bool handover = o.handover_fraction > 0.0 && unit(rng) < o.handover_fraction;
  // A handover scene's goal centre is reached by one arm, and the other arm is beyond reach
  // (kTopGraspBeyondReach) of every point of the largest goal square around it by more than the
  // largest object's half diagonal (redrawn until so). A top grasp holds b1 with the TCP anywhere in its footprint
  // (off the centre by up to 1.9 cm on a 6.8 cm box), so without that margin the far arm could
  // set b1's origin down on the goal's near edge; with it, b1 set down anywhere on the goal is
  // out of that arm's reach.
  auto one_arm = [](ArmReach r) { return r.left != r.right; };
  auto base_of = [](bool left) { return left ? kLeftBase : kRightBase; };
  double tcp_offset = 0.0;  // the farthest a TCP inside any object's footprint is from its origin
  for (ObjectShape shape : shapes) {
    tcp_offset = std::max(tcp_offset, shape == ObjectShape::kBox ? 0.5 * std::hypot(o.box_side.hi, o.box_side.hi)
                                                                 : 0.5 * o.cylinder_diameter.hi);
  }
  bool goal_found = false;
  for (int attempt = 0; attempt < kPoseAttempts && !goal_found; ++attempt) {
    scene.goal_x = quantized(rng, o.goal_x);
    scene.goal_y = quantized(rng, o.goal_y);
    if (!handover) {
      goal_found = true;
      break;
    }
    const ArmReach r = reach_point(scene.goal_x, scene.goal_y);
    const auto far = base_of(!r.left);
    const double dx = std::max(std::fabs(scene.goal_x - far[0]) - o.goal_half.hi, 0.0);
    const double dy = std::max(std::fabs(scene.goal_y - far[1]) - o.goal_half.hi, 0.0);
    goal_found = one_arm(r) && std::hypot(dx, dy) - tcp_offset > kTopGraspBeyondReach;
  }
  if (!goal_found) return false;
  const ArmReach goal_arm = reach_point(scene.goal_x, scene.goal_y);
  scene.goal_half = quantized(rng, o.goal_half);
  scene.objects.assign(static_cast<std::size_t>(o.objects), ObjectParams{});
  // Sizes are drawn once per scene attempt and kept while the poses are redrawn, so that the size
  // distribution stays uniform (redrawing sizes on collisions would favour small objects).
  for (ObjectParams& obj : scene.objects) {
    const std::size_t pick = std::min(shapes.size() - 1, static_cast<std::size_t>(unit(rng) * static_cast<double>(shapes.size())));
    obj.shape = shapes[pick];
    if (obj.shape == ObjectShape::kBox) {
      obj.size[0] = quantized(rng, o.box_side);
      obj.size[1] = quantized(rng, o.box_side);
      obj.size[2] = quantized(rng, o.box_height);
    } else {
      obj.size[0] = obj.size[1] = quantized(rng, o.cylinder_diameter);
      obj.size[2] = quantized(rng, o.cylinder_height);
    }
  }

  const Footprint goal = rectangle(scene.goal_x, scene.goal_y, scene.goal_half, scene.goal_half, 0.0);
  const Footprint bases[2] = {disc(kLeftBase[0], kLeftBase[1], kBaseRadius), disc(kRightBase[0], kRightBase[1], kBaseRadius)};
  std::vector<Footprint> placed;
  auto fits = [&](const Footprint& f, bool on_goal) {
    if (!on_table(f)) return false;
    for (const Footprint& base : bases) {
      if (gap(f, base) < clearance) return false;
    }
    if (!on_goal && gap(f, goal) < clearance) return false;
    for (const Footprint& other : placed) {
      if (gap(f, other) < clearance) return false;
    }
    return true;
  };

  // The goal's occupant goes first: its pose is forced, the others then keep clear of it.
  std::vector<std::size_t> order;
  if (occupied) order.push_back(1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (!(occupied && i == 1)) order.push_back(i);
  }
  for (std::size_t i : order) {
    ObjectParams& obj = scene.objects[i];
    const bool on_goal = occupied && i == 1;
    bool found = false;
    for (int attempt = 0; attempt < kPoseAttempts && !found; ++attempt) {
      if (on_goal) {
        obj.x = scene.goal_x;
        obj.y = scene.goal_y;
      } else {
        obj.x = quantized(rng, o.x);
        obj.y = quantized(rng, o.y);
      }
      obj.yaw = sampled_yaw(rng);
      // In a handover scene b1's centre is reached by the arm that does not reach the goal, and
      // no point of b1's footprint by the goal's arm.
      if (handover && i == 0) {
        const ArmReach r = object_reach(obj);
        const auto goal_base = base_of(goal_arm.left);
        const double half_diagonal = 0.5 * std::hypot(obj.size[0], obj.size[1]);
        if (!one_arm(r) || r.left == goal_arm.left ||
            std::hypot(obj.x - goal_base[0], obj.y - goal_base[1]) - half_diagonal <= kTopGraspBeyondReach) {
          continue;
        }
      }
      const Footprint f = footprint_of(obj);
      if (fits(f, on_goal)) {
        placed.push_back(f);
        found = true;
      }
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace

const char* shape_name(ObjectShape shape) { return shape == ObjectShape::kCylinder ? "cylinder" : "box"; }

void SamplerOptions::validate() const {
  if (objects < 1 || objects > kMaxObjects) {
    throw option_error("objects", core::expected_got("1.." + std::to_string(kMaxObjects), std::to_string(objects)));
  }
  if (shapes.empty()) throw option_error("shapes", core::expected_got("at least one of box, cylinder", "none"));
  for (const std::string& s : shapes) shape_from_name(s);
  if (!(occupied_fraction >= 0.0 && occupied_fraction <= 1.0)) {
    throw option_error("occupied_fraction", core::expected_got("a fraction in [0, 1]", fmt(occupied_fraction)));
  }
  if (!(handover_fraction >= 0.0 && handover_fraction <= 1.0)) {
    throw option_error("handover_fraction", core::expected_got("a fraction in [0, 1]", fmt(handover_fraction)));
  }
  validate_range(box_side, "box_side", true);
  validate_range(box_height, "box_height", true);
  validate_range(cylinder_diameter, "cylinder_diameter", true);
  validate_range(cylinder_height, "cylinder_height", true);
  validate_range(x, "x", false);
  validate_range(y, "y", false);
  validate_range(goal_x, "goal_x", false);
  validate_range(goal_y, "goal_y", false);
  validate_range(goal_half, "goal_half", true);
  if (!(clearance >= 0.0) || !std::isfinite(clearance)) {
    throw option_error("clearance", core::expected_got("a non-negative length", fmt(clearance)));
  }
}

bool SceneParams::goal_occupied() const {
  for (std::size_t i = 1; i < objects.size(); ++i) {
    if (objects[i].x == goal_x && objects[i].y == goal_y) return true;
  }
  return false;
}

std::vector<double> SceneParams::flatten() const {
  const int n = static_cast<int>(objects.size());
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(flat_size(n)));
  for (const ObjectParams& o : objects) {
    v.insert(v.end(), {o.size[0], o.size[1], o.size[2], o.x, o.y, o.yaw});
  }
  v.insert(v.end(), {goal_x, goal_y, goal_half});
  for (const ObjectParams& o : objects) v.push_back(static_cast<double>(static_cast<int>(o.shape)));
  return v;
}

SceneParams SceneParams::unflatten(const std::vector<double>& v, int objects) {
  auto bad = [](const std::string& message) { return option_error("params", message); };
  if (objects < 1) throw bad(core::expected_got("at least one object", std::to_string(objects)));
  if (static_cast<int>(v.size()) != flat_size(objects)) {
    throw bad(core::expected_got(std::to_string(flat_size(objects)) + " values for " + std::to_string(objects) + " objects",
                                 std::to_string(v.size())));
  }
  SceneParams p;
  const std::size_t n = static_cast<std::size_t>(objects);
  p.goal_x = v[6 * n];
  p.goal_y = v[6 * n + 1];
  p.goal_half = v[6 * n + 2];
  if (!(p.goal_half > 0.0)) throw bad("goal half side must be positive, got " + fmt(p.goal_half));
  for (std::size_t i = 0; i < n; ++i) {
    ObjectParams o;
    const double code = v[6 * n + 3 + i];
    if (code == 0.0) {
      o.shape = ObjectShape::kBox;
    } else if (code == 1.0) {
      o.shape = ObjectShape::kCylinder;
    } else {
      throw bad("object " + std::to_string(i) + ": shape code " + core::expected_got("0 (box) or 1 (cylinder)", fmt(code)));
    }
    o.size = {v[6 * i], v[6 * i + 1], v[6 * i + 2]};
    o.x = v[6 * i + 3];
    o.y = v[6 * i + 4];
    o.yaw = v[6 * i + 5];
    for (double s : o.size) {
      if (!(s > 0.0) || !std::isfinite(s)) throw bad("object " + std::to_string(i) + ": sizes must be positive, got " + fmt(s));
    }
    if (o.shape == ObjectShape::kCylinder && o.size[0] != o.size[1]) {
      throw bad("object " + std::to_string(i) + ": a cylinder's two diameters differ (" + fmt(o.size[0]) + ", " +
                fmt(o.size[1]) + ")");
    }
    p.objects.push_back(o);
  }
  return p;
}

SceneParams sample_scene(const SamplerOptions& options, std::uint64_t seed, std::uint64_t index) {
  options.validate();
  // Sorted and deduplicated: "cylinder,box" and "box,cylinder" give the same scenes.
  std::set<ObjectShape> unique;
  for (const std::string& s : options.shapes) unique.insert(shape_from_name(s));
  const std::vector<ObjectShape> shapes(unique.begin(), unique.end());
  core::Rng rng = core::Rng(seed).fork(index);
  SceneParams scene;
  for (int attempt = 0; attempt < kSceneAttempts; ++attempt) {
    if (try_sample(options, shapes, rng, scene)) return scene;
  }
  throw core::Error("scene " + std::to_string(index) + " of seed " + std::to_string(seed) + ": no overlap-free layout of " +
                    std::to_string(options.objects) + " objects in " + std::to_string(kSceneAttempts) +
                    " attempts (ranges too tight?)");
}

namespace {

// The shortest of "%.6g" and "%.17g" that reads back to exactly `v`: the file is the truth.
std::string number(double v) {
  DVR_DEMAND(std::isfinite(v), "non-finite scene value " << v);
  v += 0.0;  // no "-0"
  std::string text = fmt(v, "%.6g");
  if (std::strtod(text.c_str(), nullptr) != v) text = fmt(v, "%.17g");
  return text;
}

const char* reach_text(ArmReach r) {
  if (r.left && r.right) return "both arms";
  if (r.left) return "the left arm only";
  if (r.right) return "the right arm only";
  return "neither arm";
}

}  // namespace

std::string scene_yaml(const SceneParams& p, const std::string& name) {
  DVR_DEMAND(!name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                  std::string::npos,
             "scene name '" << name << "' is not a plain identifier");
  DVR_DEMAND(!p.objects.empty(), "a scene needs at least one object");
  std::string out;
  out += "# one planning scene: a world, regions, a goal\n";
  out += "# sampled (dvr scenes sample, docs/planning_scenes.md): " + std::to_string(p.objects.size()) +
         (p.objects.size() == 1 ? " object" : " objects") + ", goal " + (p.goal_occupied() ? "occupied by b2" : "free") +
         "; reach model: b1 by " + reach_text(object_reach(p.objects[0])) + ", the goal by " + reach_text(goal_reach(p)) +
         "\n";
  out += "name: " + name + "\n";
  out += "domain: pick_place\n";
  out += "world:\n";
  out += "  name: " + name + "\n";
  out += "  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, "
         "-0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]\n";
  out += "  robots:\n";
  out += "    - {urdf: \"dvr:panda.urdf\", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, "
         "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n";
  out += "    - {urdf: \"dvr:panda.urdf\", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, "
         "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n";
  out += "  objects:\n";
  for (std::size_t i = 0; i < p.objects.size(); ++i) {
    const ObjectParams& o = p.objects[i];
    std::string shape;
    if (o.shape == ObjectShape::kCylinder) {
      shape = "{type: cylinder, radius: " + number(0.5 * o.size[0]) + ", height: " + number(o.size[2]) + "}";
    } else {
      shape = "{type: box, size: [" + number(o.size[0]) + ", " + number(o.size[1]) + ", " + number(o.size[2]) + "]}";
    }
    out += "    - {name: b" + std::to_string(i + 1) + ", parent: table, pose: {xyz: [" + number(o.x) + ", " + number(o.y) +
           ", " + number(0.5 * o.size[2]) + "], rpy: [0, 0, " + number(o.yaw) + "]}, shapes: [{shape: " + shape + "}]}\n";
  }
  out += "regions:\n";
  out += "  goal: {surface: table, center: [" + number(p.goal_x) + ", " + number(p.goal_y) + "], half: [" +
         number(p.goal_half) + ", " + number(p.goal_half) + "]}\n";
  out += "goal: {object: b1, region: goal}\n";
  return out;
}

std::string scene_name(std::uint64_t seed, std::uint64_t index) { return planning::sampled_scene_name(seed, index); }

ArmReach reach_point(double x, double y) {
  auto within = [&](const std::array<double, 2>& base) {
    const double dx = x - base[0], dy = y - base[1];
    return dx * dx + dy * dy <= kTopGraspReach * kTopGraspReach;
  };
  return ArmReach{within(kLeftBase), within(kRightBase)};
}

ArmReach object_reach(const ObjectParams& o) { return reach_point(o.x, o.y); }

ArmReach goal_reach(const SceneParams& p) { return reach_point(p.goal_x, p.goal_y); }

}  // namespace dvr::domains::pick_place
