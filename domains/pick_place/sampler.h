// Random pick-and-place planning scenes (`dvr scenes sample`, docs/planning_scenes.md, "Sampled
// scenes"): the dual-Panda table, objects b1..bN (boxes or cylinders; b1 is the target) and a
// square goal region, drawn uniformly within documented ranges without initial overlaps; in a
// given fraction of the scenes b2 stands on the goal. Scene `index` of a seed depends only on
// (options, seed, index), so shards and resumed runs reproduce the same files byte for byte.
// Units: meters and radians, in the table frame (origin at the centre of the top surface, z up,
// x across the table, the arm bases at (-0.4, -0.3) and (0.4, -0.3)).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dvr::domains::pick_place {

// A closed interval [lo, hi] of a uniformly sampled quantity.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

struct SamplerOptions {
  int objects = 2;                             // 1..8 (b1..bN)
  std::vector<std::string> shapes = {"box"};   // drawn uniformly per object: "box", "cylinder"
  double occupied_fraction = 0.5;              // chance that b2 stands on the goal (needs >= 2 objects)
  // Chance that the reach model demands a handover: the goal is drawn where exactly one arm
  // reaches it and b1 where only the other arm does. 0 draws nothing extra, so scenes stay the
  // same bytes as without the option.
  double handover_fraction = 0.0;
  // Ranges (why these values: docs/planning_scenes.md).
  Range box_side{0.03, 0.08};           // each horizontal side; the open gripper takes <= 0.07
  Range box_height{0.04, 0.12};
  Range cylinder_diameter{0.03, 0.08};
  Range cylinder_height{0.04, 0.12};
  Range x{-1.05, 1.05};                 // object centres
  Range y{-0.15, 0.45};
  Range goal_x{-1.0, 1.0};              // goal square centre
  Range goal_y{-0.1, 0.4};
  Range goal_half{0.05, 0.06};          // half the goal square's side
  // Minimal free gap between footprints (objects, goal square, arm bases): a finger fits.
  double clearance = 0.03;

  // Throws core::InputError whose key names the offending option ("objects", "shapes",
  // "occupied_fraction", "handover_fraction", "box_side", ...).
  void validate() const;
};

enum class ObjectShape { kBox = 0, kCylinder = 1 };
const char* shape_name(ObjectShape shape);

struct ObjectParams {
  ObjectShape shape = ObjectShape::kBox;
  // Box: side x, side y, height (in the object frame); cylinder: diameter, diameter, height.
  std::array<double, 3> size{0.05, 0.05, 0.05};
  double x = 0.0, y = 0.0;  // centre of the footprint on the table
  double yaw = 0.0;         // rotation about the table's z axis
};

struct SceneParams {
  std::vector<ObjectParams> objects;  // objects[0] is b1, the target
  double goal_x = 0.0, goal_y = 0.0, goal_half = 0.05;

  // True when a non-target object has its centre exactly on the goal centre (how the sampler
  // occupies the goal).
  bool goal_occupied() const;

  // The fixed flat layout (datasets store it), for N objects 7 N + 3 values:
  //   [6 i .. 6 i + 5]  object i: size[0], size[1], size[2], x, y, yaw     (i = 0 .. N-1)
  //   [6 N], [6 N + 1]  goal x, goal y       -> the first 6 N + 2 values are the paper's
  //                                             parameters (14 for two boxes)
  //   [6 N + 2]         goal half side
  //   [6 N + 3 + i]     shape code of object i: 0 box, 1 cylinder
  std::vector<double> flatten() const;
  // Inverse of flatten(); throws core::InputError (key "params") on a wrong length, an unknown
  // shape code, a non-positive size or a cylinder with two different diameters.
  static SceneParams unflatten(const std::vector<double>& values, int objects);
  static int flat_size(int objects) { return 7 * objects + 3; }
};

// Scene `index` of `seed`: draws from core::Rng(seed).fork(index) only. Validates `options`
// (InputError). Sampled values are rounded to 0.1 mm and 1 mrad before any check, so that the
// written file is exactly what was checked. Throws core::Error if no overlap-free layout is found
// (only possible with ranges far tighter than the defaults).
SceneParams sample_scene(const SamplerOptions& options, std::uint64_t seed, std::uint64_t index);

// The planning scene file (docs/planning_scenes.md): world with the table, both Pandas
// (urdf "dvr:panda.urdf") and the objects; region "goal"; goal {object: b1, region: goal}.
// `name` must be a plain identifier ([A-Za-z0-9_-]+). Deterministic text: every number is
// printed with at most 6 significant digits when that reads back to the same double (always the
// case for sampled scenes), with 17 otherwise.
std::string scene_yaml(const SceneParams& params, const std::string& name);

// "s<seed>_<index, 6 digits>", e.g. s42_000007: the scene's name and file stem.
std::string scene_name(std::uint64_t seed, std::uint64_t index);

// The reach model used to document and label scenes (docs/planning_scenes.md): an arm reaches a
// top grasp (tcp at an object's top, hand pointing down) within kTopGraspReach of its base axis,
// horizontally. Measured with the Panda's inverse kinematics: 0.802 m for 4 cm high tops, 0.807 m
// for 12 cm; the shoulder-distance rule (0.855 m from a point 0.333 m above the base) would
// overestimate tall objects by 2 cm. Collisions are not part of the model.
constexpr double kTopGraspReach = 0.80;
// Where no top grasp exists any more, at any object height: the handover rule keeps arms this far
// from what they must not reach (tests/domains/pick_place/sampler_test.cc checks that the inverse
// kinematics finds no top grasp 2 cm beyond kTopGraspReach).
constexpr double kTopGraspBeyondReach = kTopGraspReach + 0.02;
constexpr std::array<double, 2> kLeftBase{-0.4, -0.3};
constexpr std::array<double, 2> kRightBase{0.4, -0.3};

struct ArmReach {
  bool left = false;
  bool right = false;
};
// Whether each arm reaches a top grasp at the table-frame point (x, y).
ArmReach reach_point(double x, double y);
// An object's reach point is the centre of its top face.
ArmReach object_reach(const ObjectParams& object);
// The goal's reach point is its centre (where the hand is when it sets b1 down there).
ArmReach goal_reach(const SceneParams& params);

}  // namespace dvr::domains::pick_place
