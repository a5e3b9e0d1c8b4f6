// Motion scene files (domains/pick_place/motion_scenes/*.yaml, read by `dvr motion solve`): a world (inline, geometry/world.h format) plus a
// task: named regions and an action sequence of skills, e.g.
//   world: {name: .., frames: [..], robots: [..], objects: [..]}
//   regions: {goal: {surface: table, center: [0.3, 0.3], half: [0.08, 0.08]}}
//   actions:
//     - {skill: grasp, robot: right, object: box, mode: 1}
//     - {skill: place, object: box, region: goal}
//     - {skill: handover, robot: left, object: box, mode: 2}
//     - {skill: reach, robot: left, position: [x, y, z]}
// Action i ends at phase time i + 1. Errors: core::InputError with file, line and key.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "domains/pick_place/skills.h"
#include "motion/bounds.h"

namespace dvr::domains::pick_place {

using motion::SpecBuilder;

struct Action {
  std::string skill;   // grasp | place | handover | reach
  std::string robot;
  std::string object;
  int mode = 1;
  std::string region;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::string describe() const;
};

struct MotionScene {
  std::string name;
  std::string source;
  MotionWorld world;
  std::map<std::string, Region> regions;
  std::vector<Action> actions;
  bool collisions = true;

  // Spec of the first n actions (n <= actions.size()).
  PathSpec spec(int num_actions) const;
  SpecBuilder builder() const;
};

MotionScene load_motion_scene(const std::string& path);
// Applies one action at phase time `time` (`holds`: who holds what after the earlier actions,
// updated; a handover needs the giver's hold).
void apply_action(PathSpec& spec, const MotionScene& scene, Holds& holds, const Action& action, double time);

}  // namespace dvr::domains::pick_place
