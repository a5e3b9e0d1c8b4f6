// Which shape pairs of a kinematic mode are kept apart by collision-avoidance rows:
//   robot links vs static shapes (the table), robot vs robot (different arms), robot vs objects,
//   objects vs objects. Excluded: links that
//   move with fewer than 3 joints (near the base, they cannot reach anything but their own
//   mount), links of the same robot, objects vs static shapes (objects rest on the table at every
//   switch), and the whole gripper subtree (hand and fingers) vs objects: grasp and release
//   happen in contact, so those rows would be violated at every switch slice. A held object is
//   therefore checked against the other arm, the non-gripper links of its own arm and the other
//   objects, not against the table (a known gap, docs/architecture.md).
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
