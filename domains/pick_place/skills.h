// Pick-and-place skills built from motion features and switches: top grasp of a box or cylinder
// in grasp mode 1..4, placing an object upright on a surface region, handover to the other
// gripper, and reaching a target position. Each adds objectives and (for grasp, place, handover)
// one kinematic switch at phase time `time` to a PathSpec.
// Throws core::InputError for unknown robots, objects or frames, and grasp modes outside 1..4.
#pragma once

#include <string>

#include <Eigen/Core>

#include "motion/motion_world.h"

namespace dvr::domains::pick_place {

using motion::MotionWorld;
using motion::PathSpec;
using motion::Region;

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

}  // namespace dvr::domains::pick_place
