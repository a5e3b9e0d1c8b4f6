// Which shape pairs of a kinematic mode are kept apart by collision-avoidance rows (the per-slice
// rules are applied by motion/collision_policy.h).
// Pair classes (robot = the links of one arm that move with >= 3 joints; links near the base
// cannot reach anything but their own mount):
//   robot vs static shapes (the table), robot vs other robots, non-gripper robot links vs
//   objects, objects vs objects: at every slice;
//   a gripper subtree (hand and fingers) vs an object: at every slice except while that gripper
//   holds the object and within a contact window around each grasp / release of it by that
//   gripper (grasping happens in contact);
//   an object vs static shapes: only while a robot holds it, outside a contact window around its
//   pick-up and placement (at rest it touches the table).
// The contact window is max(1, steps_per_phase / 5) slices on either side of the switch slice
// (0 for key-configuration problems with one slice per phase, see motion/bounds.h).
// A path problem makes rows only for the allowed pairs that come within a selection distance at
// a given configuration (motion/path_problem.h add_collision_rows), so the row set is fixed for a
// solve (smooth for Newton-type solvers); solve_path re-checks every allowed pair at the solution.
#pragma once

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "geometry/kinematics.h"
#include "motion/features.h"
#include "motion/path_problem.h"

namespace dvr::motion {

// Prepared shapes shared across modes (keyed by the shape object).
using CollisionShapeCache = std::map<const geometry::Shape*, geometry::DistanceShape>;

enum class PairKind { kRobotStatic, kRobotRobot, kRobotObject, kGripperObject, kObjectObject, kObjectStatic };

struct CollisionCandidates {
  struct Pair {
    int a = -1, b = -1;  // indices into shapes
    PairKind kind = PairKind::kRobotStatic;
    int robot = -1;      // kGripperObject: the gripper's robot (index into CollisionSpec::robot_roots)
    int object = -1;     // kGripperObject, kObjectStatic: the object (index into CollisionSpec::objects)
  };
  std::vector<CollisionShape> shapes;
  std::vector<Pair> pairs;
};

// Every candidate pair of the tree's shapes under the classes above (the slice rules are applied
// by motion/collision_policy.h). Throws core::InputError for unknown frame names in `spec`.
CollisionCandidates collision_candidates(const geometry::KinematicTree& tree, const CollisionSpec& spec,
                                         CollisionShapeCache& cache);

// One feature over the pairs allowed at every slice (robot vs static, robot vs robot, robot vs
// objects, objects vs objects) with the broadphase cut-off of CollisionFeature.
std::shared_ptr<CollisionFeature> make_collision_feature(const geometry::KinematicTree& tree, const CollisionSpec& spec,
                                                         CollisionShapeCache& cache);

}  // namespace dvr::motion
