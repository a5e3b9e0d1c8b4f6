// The learned planner's images of a pick-and-place scene (learning/scene_images.h), rendered
// top-down over the table top by the geometry rasterizer from the initial scene:
//   action-object image of (grasp A O m) and (place A O S): [depth, mask of O, mask of S's
//   region] (S = table: the table top; goal: the goal square; grasp: zeros);
//   goal image: [depth, mask of the target, mask of the goal square].
// Depth is the height above the table top in metres. Actions with the same object part (O, or
// O and S) share one image.
#pragma once

#include "learning/scene_images.h"
#include "logic/task.h"
#include "planning/scene.h"

namespace dvr::domains::pick_place {

// A region as a 1 mm thin box on its surface (at the surface frame's pose in `tree`'s last
// forward()): the region masks of the images and the goal the 3-D viewer shows.
geometry::RasterItem region_item(const std::string& name, const motion::Region& region,
                                 const geometry::KinematicTree& tree);

learning::SceneImages render_scene_images(const planning::PlanningScene& scene, const logic::Task& task,
                                          const learning::ImageSettings& settings);

}  // namespace dvr::domains::pick_place
