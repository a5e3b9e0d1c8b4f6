// Planning scene files (YAML): a world, surface regions, a domain and its goal, e.g.
//   name: direct
//   domain: pick_place
//   world: ../../assets/dual_panda_world.yaml   # or an inline world (geometry/world.h format)
//   regions:
//     goal: {surface: table, center: [0.5, 0.2], half: [0.06, 0.06]}
//   goal: {object: b1, region: goal}            # domain keys (pick_place: goal)
//   collisions: true                            # optional
// The movable objects are the world's `objects`. Format and examples: docs/planning_scenes.md.
// Errors: core::InputError naming file, line and key.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "core/config.h"
#include "motion/motion_world.h"
#include "planning/domain.h"

namespace dvr::planning {

struct PlanningScene {
  std::string name;
  std::string source;  // the scene file (for messages)
  std::shared_ptr<const Domain> domain;
  motion::MotionWorld world;
  std::map<std::string, motion::Region> regions;
  bool collisions = true;
  std::shared_ptr<const void> data;  // the domain's parsed keys (its own type)

  template <typename T>
  const T& domain_data() const {
    DVR_DEMAND(data != nullptr, "scene '" << name << "' has no domain data");
    return *static_cast<const T*>(data.get());
  }
};

PlanningScene load_planning_scene(const std::string& path);
// From YAML text (`source_name` in messages; relative world and URDF paths from `base_dir`).
PlanningScene planning_scene_from_string(const std::string& text, const std::string& source_name,
                                         const std::string& base_dir);
PlanningScene planning_scene_from_config(const core::ConfigNode& root, const std::string& base_dir);

// Reads one region map entry ({surface, center, half}); checks the surface frame exists.
motion::Region parse_region(const core::ConfigNode& node, const motion::MotionWorld& world);

}  // namespace dvr::planning
