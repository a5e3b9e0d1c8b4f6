// Which shape pairs of a kinematic mode are kept apart by collision-avoidance rows:
//   robot links vs static shapes (the table), robot vs robot (different arms), robot vs objects,
//   objects vs objects. Excluded: links that move with fewer than 3 joints (near the base, they
//   cannot reach anything but their own mount), links of the same robot, objects vs static shapes
//   (objects rest on the table), the fingers of every gripper vs objects (grasp contact), and the
//   hand of a gripper vs the object it holds in this mode (an object whose frame lies in the
//   gripper's subtree), so that a held object is checked against everything but its gripper.
// Pairs are decided once per mode; at evaluation the broadphase cut-off culls far pairs.
#pragma once

#include <map>
#include <memory>
#include <utility>

#include "geometry/kinematics.h"
#include "motion/features.h"
#include "motion/path_problem.h"

namespace dvr::motion {

// Prepared shapes shared across modes (keyed by the shape object).
using CollisionShapeCache = std::map<const geometry::Shape*, geometry::DistanceShape>;

// Throws core::InputError for unknown frame names in `spec`.
std::shared_ptr<CollisionFeature> make_collision_feature(const geometry::KinematicTree& tree, const CollisionSpec& spec,
                                                         CollisionShapeCache& cache);

}  // namespace dvr::motion
