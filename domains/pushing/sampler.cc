#include "domains/pushing/sampler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include <Eigen/Core>

#include "core/error.h"
#include "core/rng.h"

namespace dvr::domains::pushing {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxObjects = 5;
// The object region and the table (2.3 x 1.24 m, its frame at the top's centre).
constexpr double kXMin = -0.35, kXMax = 0.35, kYMin = 0.15, kYMax = 0.50;
constexpr double kTableHalfX = 1.15, kTableHalfY = 0.62;
constexpr double kClearance = 0.02;
// The arm's base axis at (0, -0.3); the hook's start box (grip end at (0.3, -0.05), shaft along
// +y for 0.36 m, blade from x 0.285 to 0.425 at its far end), both with keep-outs.
const Eigen::Vector2d kBase(0.0, -0.3);
constexpr double kBaseKeepOut = 0.30;
constexpr double kHookXMin = 0.285, kHookXMax = 0.425, kHookYMin = -0.05, kHookYMax = 0.31;
constexpr int kPoseAttempts = 400, kSceneAttempts = 200;
constexpr double kLengthScale = 1e4, kAngleScale = 1e3;

double unit(core::Rng& rng) { return static_cast<double>(rng.engine()() >> 11) * 0x1.0p-53; }
double uniform(core::Rng& rng, double lo, double hi) { return lo + (hi - lo) * unit(rng); }
double quantize(double v, double scale) { return std::round(v * scale) / scale + 0.0; }
double length(core::Rng& rng, double lo, double hi) { return std::clamp(quantize(uniform(rng, lo, hi), kLengthScale), lo, hi); }
double angle(double v) { return quantize(std::remainder(v, 2 * kPi), kAngleScale); }

PushShape shape_from_name(const std::string& s) {
  if (s == "box") return PushShape::kBox;
  if (s == "triangle") return PushShape::kTriangle;
  if (s == "pentagon") return PushShape::kPentagon;
  throw core::InputError({"", 0, 0, "shapes"}, core::expected_got("box, triangle or pentagon", "'" + s + "'"));
}

double radius(const PushObjectParams& o) {
  return o.shape == PushShape::kBox ? 0.5 * std::hypot(o.a, o.b) : o.a;
}

double box_distance(const Eigen::Vector2d& p, double x0, double x1, double y0, double y1) {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1}), dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

// Whether a disc of radius r at p is clear of the arm, the hook and the `placed` objects.
bool clear(const Eigen::Vector2d& p, double r, const std::vector<PushObjectParams>& placed) {
  if ((p - kBase).norm() < kBaseKeepOut + r) return false;
  if (box_distance(p, kHookXMin, kHookXMax, kHookYMin, kHookYMax) < r + kClearance) return false;
  for (const PushObjectParams& o : placed) {
    if ((p - Eigen::Vector2d(o.x, o.y)).norm() < r + radius(o) + kClearance) return false;
  }
  return true;
}

bool try_sample(const PushSamplerOptions& opt, const std::vector<PushShape>& shapes, core::Rng& rng, PushSceneParams& s) {
  s.objects.clear();
  for (int i = 0; i < opt.objects; ++i) {
    PushObjectParams o;
    o.shape = shapes[static_cast<std::size_t>(rng.engine()() % shapes.size())];
    if (o.shape == PushShape::kBox) {
      o.a = length(rng, 0.09, 0.14);
      o.b = length(rng, 0.09, 0.14);
    } else {
      o.a = o.shape == PushShape::kTriangle ? length(rng, 0.07, 0.09) : length(rng, 0.065, 0.085);
      o.b = 0.0;
    }
    o.height = length(rng, 0.06, 0.10);
    bool placed = false;
    for (int k = 0; k < kPoseAttempts && !placed; ++k) {
      o.x = length(rng, kXMin, kXMax);
      o.y = length(rng, kYMin, kYMax);
      o.yaw = angle(uniform(rng, -kPi, kPi));
      placed = clear({o.x, o.y}, radius(o), s.objects);
    }
    if (!placed) return false;
    s.objects.push_back(o);
  }
  const PushObjectParams& t = s.objects.front();
  const std::vector<PushObjectParams> others(s.objects.begin() + 1, s.objects.end());
  const double r = radius(t);
  for (int k = 0; k < kPoseAttempts; ++k) {
    const double d = uniform(rng, 0.05, 0.20), dir = uniform(rng, -kPi, kPi);
    s.goal_x = quantize(t.x + d * std::cos(dir), kLengthScale);
    s.goal_y = quantize(t.y + d * std::sin(dir), kLengthScale);
    s.goal_yaw = angle(t.yaw + uniform(rng, -0.5, 0.5));
    const Eigen::Vector2d g(s.goal_x, s.goal_y);
    const bool on_table = std::abs(g.x()) + r <= kTableHalfX && std::abs(g.y()) + r <= kTableHalfY;
    if (on_table && clear(g, r, others)) return true;
  }
  return false;
}

std::string number(double v) {
  DVR_DEMAND(std::isfinite(v), "non-finite scene value " << v);
  v += 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  if (std::strtod(buffer, nullptr) != v) std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

std::vector<double> PushSceneParams::flatten() const {
  std::vector<double> v;
  for (const PushObjectParams& o : objects) {
    v.insert(v.end(), {static_cast<double>(static_cast<int>(o.shape)), o.a, o.b, o.height, o.x, o.y, o.yaw});
  }
  v.insert(v.end(), {goal_x, goal_y, goal_yaw});
  return v;
}

PushSceneParams PushSceneParams::unflatten(const std::vector<double>& v) {
  const int n = (static_cast<int>(v.size()) - 3) / 7;
  if (n < 1 || static_cast<int>(v.size()) != 7 * n + 3) {
    throw core::InputError({"", 0, 0, "params"}, core::expected_got("7 N + 3 pushing scene parameters", std::to_string(v.size())));
  }
  PushSceneParams p;
  for (int i = 0; i < n; ++i) {
    const double* o = v.data() + 7 * i;
    if (o[0] != 0.0 && o[0] != 1.0 && o[0] != 2.0) {
      throw core::InputError({"", 0, 0, "params"}, core::expected_got("shape code 0, 1 or 2", std::to_string(o[0])));
    }
    PushObjectParams q;
    q.shape = static_cast<PushShape>(static_cast<int>(o[0]));
    q.a = o[1];
    q.b = o[2];
    q.height = o[3];
    q.x = o[4];
    q.y = o[5];
    q.yaw = o[6];
    p.objects.push_back(q);
  }
  p.goal_x = v[v.size() - 3];
  p.goal_y = v[v.size() - 2];
  p.goal_yaw = v[v.size() - 1];
  return p;
}

void PushSamplerOptions::validate() const {
  if (objects < 1 || objects > kMaxObjects) {
    throw core::InputError({"", 0, 0, "objects"}, core::expected_got("1 .. 5 objects", std::to_string(objects)));
  }
  if (shapes.empty()) throw core::InputError({"", 0, 0, "shapes"}, "at least one shape of box, triangle, pentagon");
  for (const std::string& s : shapes) shape_from_name(s);
}

PushSceneParams sample_push_scene(const PushSamplerOptions& options, std::uint64_t seed, std::uint64_t index) {
  options.validate();
  std::set<PushShape> unique;
  for (const std::string& s : options.shapes) unique.insert(shape_from_name(s));
  const std::vector<PushShape> shapes(unique.begin(), unique.end());
  core::Rng rng = core::Rng(seed).fork(index);
  PushSceneParams scene;
  for (int attempt = 0; attempt < kSceneAttempts; ++attempt) {
    if (try_sample(options, shapes, rng, scene)) return scene;
  }
  throw core::Error("pushing scene " + std::to_string(index) + " of seed " + std::to_string(seed) +
                    ": no clear layout of " + std::to_string(options.objects) + " objects");
}

std::string push_scene_yaml(const PushSceneParams& p, const std::string& name) {
  DVR_DEMAND(!p.objects.empty(), "a pushing scene needs an object");
  std::string out = "# one pushing scene (dvr scenes sample --domain pushing, docs/planning_scenes.md): " +
                    std::to_string(p.objects.size()) + (p.objects.size() == 1 ? " object" : " objects") + "\n";
  out += "name: " + name + "\ndomain: pushing\nworld:\n  name: " + name + "\n";
  out += "  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, "
         "-0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]\n";
  out += "  robots:\n    - {urdf: \"dvr:panda.urdf\", prefix: \"\", parent: table, pose: {xyz: [0, -0.3, 0], rpy: [0, 0, "
         "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n";
  out += "  objects:\n";
  out += "    - {name: hook, parent: table, pose: {xyz: [0.3, -0.05, 0.015]}}\n";
  out += "    - {name: hook_shaft, parent: hook, pose: {xyz: [0, 0.18, 0]}, shapes: [{shape: {type: box, size: [0.03, 0.36, 0.03]}}]}\n";
  out += "    - {name: hook_blade, parent: hook, pose: {xyz: [0.055, 0.345, 0]}, shapes: [{shape: {type: box, size: [0.14, 0.03, 0.03]}}]}\n";
  for (std::size_t i = 0; i < p.objects.size(); ++i) {
    const PushObjectParams& o = p.objects[i];
    std::string shape;
    if (o.shape == PushShape::kBox) {
      shape = "{type: box, size: [" + number(o.a) + ", " + number(o.b) + ", " + number(o.height) + "]}";
    } else {
      shape = "{type: regular_prism, sides: " + std::string(o.shape == PushShape::kTriangle ? "3" : "5") +
              ", radius: " + number(o.a) + ", height: " + number(o.height) + "}";
    }
    out += "    - {name: o" + std::to_string(i + 1) + ", parent: table, pose: {xyz: [" + number(o.x) + ", " + number(o.y) +
           ", " + number(0.5 * o.height) + "], rpy: [0, 0, " + number(o.yaw) + "]}, shapes: [{shape: " + shape + "}]}\n";
  }
  out += "tool: hook\ngoal: {object: o1, pose: [" + number(p.goal_x) + ", " + number(p.goal_y) + ", " + number(p.goal_yaw) + "]}\n";
  return out;
}

}  // namespace dvr::domains::pushing
