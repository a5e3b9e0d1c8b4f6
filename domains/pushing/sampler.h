// Sampled pushing scenes (dvr scenes sample --domain pushing, datagen, eval): the single-arm
// table of the shipped scenes, the hook at its fixed start pose, and 1..5 objects, o1 the target.
// Ranges (table frame, m and rad; every value rounded to 0.1 mm / 1 mrad):
//   shapes: box (sides 0.09 .. 0.14, height 0.06 .. 0.10), triangle (regular, circumradius
//           0.07 .. 0.09, at least 10.5 cm across), pentagon (circumradius 0.065 .. 0.085, at
//           least 11.8 cm across): all wider than the gripper opens (7 cm);
//   object positions: x in [-0.35, 0.35], y in [0.15, 0.50], any yaw; bounding circles 2 cm apart,
//           clear of the hook (its bounding box plus 2 cm) and 0.3 m from the arm's base axis;
//   goal of o1: 5 .. 20 cm from its start in any direction, its yaw changed by up to 0.5 rad; its
//           bounding circle on the table region above and clear of the other objects and the hook.
// Byte-identical for the same (seed, index, options); each index independent of the others.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dvr::domains::pushing {

enum class PushShape { kBox = 0, kTriangle = 1, kPentagon = 2 };

struct PushObjectParams {
  PushShape shape = PushShape::kBox;
  double a = 0.1, b = 0.1;  // box: side lengths; prisms: a = circumradius, b = 0
  double height = 0.08;
  double x = 0.0, y = 0.3, yaw = 0.0;
};

struct PushSceneParams {
  std::vector<PushObjectParams> objects;  // objects[0] is the target o1
  double goal_x = 0.0, goal_y = 0.4, goal_yaw = 0.0;
  // 7 values per object (shape code, a, b, height, x, y, yaw), then goal x, y, yaw.
  std::vector<double> flatten() const;
  // Throws core::InputError (key params) for a vector of the wrong size or an unknown shape code.
  static PushSceneParams unflatten(const std::vector<double>& values);
};

struct PushSamplerOptions {
  int objects = 1;                                 // 1 .. 5
  std::vector<std::string> shapes = {"box", "triangle"};  // of box, triangle, pentagon
  // Throws core::InputError naming the key (objects, shapes).
  void validate() const;
};

PushSceneParams sample_push_scene(const PushSamplerOptions& options, std::uint64_t seed, std::uint64_t index);
// The planning scene file of `p` (domain pushing), named `name`.
std::string push_scene_yaml(const PushSceneParams& p, const std::string& name);

}  // namespace dvr::domains::pushing
