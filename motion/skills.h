// Manipulation skills built from features and switches, reused by the domains: top grasp of a
// box or cylinder in grasp mode 1..4, placing an object upright on a surface region, handover to
// the other gripper, and reaching a target position. Each adds objectives and (for grasp, place,
// handover) one kinematic switch at phase time `time` to a PathSpec. Frames follow the Panda
// convention of the world files: <robot>_link0 (base), <robot>_hand, <robot>_tcp (z out of the
// fingers, y the finger closing axis), <robot>_joint1..7.
// Throws core::InputError for unknown robots, objects or frames, and grasp modes outside 1..4.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/world.h"
#include "motion/path_problem.h"

namespace dvr::motion {

struct RobotInfo {
  std::string name;  // "left"
  std::string base, hand, tcp;
  std::vector<std::string> joints;
};

// A world with its robots and movable objects named for the skills.
struct MotionWorld {
  geometry::World world;
  std::vector<RobotInfo> robots;
  std::vector<std::string> objects;
  std::string table = "table";
  const RobotInfo& robot(const std::string& name) const;
  // Full extents of an object's first shape (its local AABB).
  Eigen::Vector3d object_size(const std::string& object) const;
  // Lowest point of an object's shapes in its own frame (z; negative below the origin).
  double object_bottom(const std::string& object) const;
};

// Robots from the world's URDF prefixes ("left_" -> robot "left"), objects from its objects.
MotionWorld make_motion_world(geometry::World world);

// The start of every spec: tree, home configuration, all robots' arm joints active, control
// costs, collision avoidance (margin, cut-off) over the whole path when `collisions`.
PathSpec base_spec(const MotionWorld& world, bool collisions = true);

struct Region {
  std::string surface = "table";  // frame whose x-y plane holds the region
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half = Eigen::Vector2d(0.1, 0.1);
};

// Gripper constants (Panda hand).
constexpr double kMaxGraspWidth = 0.07;  // m, object width the fingers can close on (0.08 opening)
constexpr double kGraspDepth = 0.02;     // m, TCP below the top face in a top grasp
constexpr double kGraspFaceMargin = 0.015;

// Top grasp: gripper z against the object's z, finger closing axis along +x, -x, +y, -y of the
// object for modes 1..4; TCP centred along the closing axis, anywhere along the other axis within
// the top face (margin kGraspFaceMargin), kGraspDepth below the top. The object is re-attached to
// the TCP with a free joint at `time`.
void top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
               int mode, double time);
// Place upright on a region: the object re-attached to the surface with a planar joint (x, y,
// yaw left to the optimizer), its bottom on the surface frame's x-y plane (the surface top, as
// for the table frame), its origin inside the region with `margin`.
void place_on(PathSpec& spec, const MotionWorld& world, const std::string& object, const Region& region,
              double time, double margin = 0.0);
// Handover: `robot` takes `object` (held by the other gripper) with a side grasp: its TCP z along
// +x, -x, +y, -y of the object for modes 1..4, closing axis along the other horizontal axis, TCP
// centred horizontally and in the lower part of the object.
void handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
              int mode, double time);
// TCP at a world position, pointing down, at `time` (equalities).
void reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const Eigen::Vector3d& position,
           double time);

}  // namespace dvr::motion
