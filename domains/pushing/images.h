// The learned planner's images of a pushing scene (learning/scene_images.h), rendered top-down
// over the table top by the geometry rasterizer from the initial scene:
//   (grasp hook):        [depth, mask of the hook (shaft and blade), zeros];
//   (push P O O_fK):     [depth, mask of O, mask of face K of O (a strip one pixel wide on
//                        either side of the face's edge line)]; the part P is in the operator
//                        key (the PDDL @split annotation), not in the image;
//   (final O):           [depth, mask of O, zeros];
//   goal image:          [depth, mask of the target, its footprint at the goal pose].
// Depth is the height above the table top in metres.
#pragma once

#include <string>

#include "learning/scene_images.h"
#include "logic/task.h"
#include "planning/scene.h"

namespace dvr::domains::pushing {

// The target's shapes at the goal pose (table frame x, y, yaw; its start height and tilt), from
// `tree`'s last forward() (the start): the goal image's footprint and the 3-D viewer's goal.
std::vector<geometry::RasterItem> target_at_goal(const geometry::KinematicTree& tree, const std::string& table,
                                                const std::string& target, const Eigen::Vector3d& goal);

learning::SceneImages render_scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                          const learning::ImageSettings& settings, const std::string& tool,
                                          const std::string& target, const Eigen::Vector3d& goal);

}  // namespace dvr::domains::pushing
