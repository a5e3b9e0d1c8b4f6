// Pick-and-place skills built from motion features and switches: top grasp of a box or cylinder
// in grasp mode 1..4, placing an object upright on a surface region, handover to the other
// gripper (a side grasp of a tall object, or a second top grasp beside the giver's on a flat,
// elongated one), and reaching a target position. Each adds objectives and (for grasp, place,
// handover) one kinematic switch at phase time `time` to a PathSpec.
// The grasp model follows the Panda hand's geometry (domains/assets/panda.urdf, panda.md): finger
// boxes 0.018 x 0.015 x 0.045 m at hand z 0.0592..0.1042, the TCP at hand z 0.1034, the palm
// capsule (radius 0.04 around hand z 0.04) ending at hand z 0.08. See docs/architecture.md,
// "Skills".
// Throws core::InputError for unknown robots, objects or frames, grasp modes outside 1..4 and a
// handover of an object that no other gripper holds.
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>

#include "motion/motion_world.h"

namespace dvr::domains::pick_place {

using motion::MotionWorld;
using motion::PathSpec;
using motion::Region;

// Gripper constants (Panda hand), m.
constexpr double kMaxGraspWidth = 0.07;       // object width the fingers can close on (0.08 opening)
// A grasp's depth: how far the TCP lies inside the grasped face (below the top for a top grasp,
// behind the approached side face for a side grasp). The finger pads end 0.8 mm beyond the TCP,
// so the fingers overlap the object's faces by depth + 0.8 mm.
constexpr double kMinGraspDepth = 0.01;       // the fingers overlap the faces by >= 1.08 cm
constexpr double kMaxGraspDepth = 0.02;       // the face stays 3.4 mm clear of the palm capsule
constexpr double kFingertipBeyondTcp = 0.0008;  // finger boxes end at hand z 0.1042, the TCP is at 0.1034
constexpr double kGraspFaceMargin = 0.015;    // TCP from the edges along the free axis (finger half width 0.009)
constexpr double kPalmRadius = 0.04;          // the palm capsule's radius (around the hand's y axis)
constexpr double kPalmBehindTcp = 0.0634;     // its axis at hand z 0.04, the TCP at 0.1034
constexpr double kFingerOpening = 0.04;       // each finger's inner face from the hand's centre (open)
constexpr double kFingerThickness = 0.015;    // along the closing axis
// Side grasps (handovers of tall objects): the TCP at least kPalmRadius + the collision margin
// above the object's bottom (the palm, below the TCP when the hand is horizontal, must clear the
// surface the taker sets the object down on) and kSideGraspBelowTop below its top (under a
// giver's top grasp: its fingertips reach kMaxGraspDepth + 0.8 mm below the top, then the taker's
// finger half width 0.009 and the margin). Objects lower than their sum get the top-top handover.
constexpr double kSideGraspBelowTop = 0.04;
// Top-top handovers: the two TCPs at least this far apart along the common free axis. Implied by
// the path's collision rows: both palm capsules (radius 0.04, parallel axes) keep the 0.01 margin,
// and their heights differ by at most kMaxGraspDepth - kMinGraspDepth, so sqrt(0.09^2 - 0.01^2) =
// 0.0894 m; 0.088 keeps the row a relaxation of the collision rows.
constexpr double kTopHandoverSeparation = 0.088;

// How a gripper holds an object (what a handover of it needs to know).
struct Hold {
  enum class Kind { kTop, kSide };
  std::string robot;
  Kind kind = Kind::kTop;
  int mode = 1;
};
// Who holds what, by object name (a plan's bookkeeping while its actions become skills).
using Holds = std::map<std::string, Hold>;

// Top grasp: gripper z against the object's z, finger closing axis along +x, -x, +y, -y of the
// object for modes 1..4; TCP centred along the closing axis, anywhere along the other axis within
// the top face (margin kGraspFaceMargin), kMinGraspDepth..kMaxGraspDepth below the top and with
// the fingertips at least the collision margin above the object's bottom (the surface it rests
// on and is later set down on). The object is re-attached to the TCP with a free joint at `time`.
Hold top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
               int mode, double time);
// Place upright on a region: the object re-attached to the surface with a planar joint (x, y,
// yaw left to the optimizer), its bottom on the surface frame's x-y plane (the surface top, as
// for the table frame), its origin inside the region with `margin`.
void place_on(PathSpec& spec, const MotionWorld& world, const std::string& object, const Region& region,
              double time, double margin = 0.0);
// Handover: `robot` takes `object` from `giver` (another gripper). The variant follows from the
// object's height (side_handover_possible):
//   side grasp (tall objects): the taker's TCP z along +x, -x, +y, -y of the object for modes
//     1..4, closing axis the other horizontal axis (TCP centred along it), kMinGraspDepth..
//     kMaxGraspDepth behind the approached face, between kPalmRadius + margin above the bottom
//     and kSideGraspBelowTop below the top. When the taker approaches a face that the giver's
//     fingers are on (its approach axis is the giver's closing axis), its palm must pass under
//     them: if even the most favourable depths and offsets leave the palm capsule closer than
//     the margin to the giver's finger (a 2-D distance in the approach-vertical plane), the
//     constant row `.palm_under_fingers` says so;
//   top grasp (flat objects): the taker's grasp as top_grasp in mode 1..4, its TCP at least
//     kTopHandoverSeparation from the giver's along the common free axis (either side). A giver
//     holding from the top with the other closing axis leaves no room (the palms cross): the
//     skill then adds a constant violated row `.crossed_hands`; an object whose free range is
//     shorter than the separation gets the constant row `.length`.
Hold handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
              int mode, double time, const Hold& giver);
// Whether a handover of `object` uses the side grasp (its height leaves a side-grasp window).
bool side_handover_possible(const MotionWorld& world, const std::string& object, double margin);
// Grasps `object` with `robot` in `mode`: a handover when another gripper holds it (per
// `holds`), a top grasp otherwise; records the new hold.
void grasp(PathSpec& spec, const MotionWorld& world, Holds& holds, const std::string& robot,
           const std::string& object, int mode, double time);
// Reachability (a necessary condition, no NLP): the Panda's link7 origin lies at most
// |link2 -> link4| + |link4 -> link5| + |link5 -> link7| = 0.3266 + 0.3928 + 0.088 = 0.8074 m
// from the shoulder (link2's origin, on joint 1's axis; each distance is invariant under the
// joints between the links), and 0.2104 m behind the TCP along the TCP's z (flange 0.107 + TCP
// 0.1034); both measured on the world's tree, so they follow its URDF.
// Where the TCP can be at an action, in `frame` coordinates (z up): within `radius` of the
// rectangle center +- half (x-y), at a height in [z_lo, z_hi], the hand pointing down (top
// grasp: link7 straight above the TCP) or horizontal (side grasp: link7 at the TCP's height).
struct TcpRegion {
  std::string frame;
  Eigen::Vector2d center = Eigen::Vector2d::Zero(), half = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_lo = 0.0, z_hi = 0.0;
  bool hand_down = true;
};
// How much farther than its reach bound `robot`'s shoulder is from link7 for every TCP position
// of the region (m; <= 0 when the region is not excluded).
double reach_shortfall(const MotionWorld& world, const std::string& robot, const TcpRegion& region);
// The TCP region of a top grasp (hold kTop) or a side grasp (kSide) of `object` whose origin lies
// in `place` (a surface region; half zero for a known position) with its bottom `bottom_height`
// above the surface.
TcpRegion grasp_tcp_region(const MotionWorld& world, const std::string& object, const Region& place,
                           Hold::Kind kind, double margin, double bottom_height = 0.0);
// Adds the constant row `tag`.reach = the shortfall at `time` when the region is out of reach
// (constant rows decide every bound level without a solve, motion/bounds.h).
void require_reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const TcpRegion& region,
                   const std::string& tag, double time);
// An occupied region (a necessary condition, no NLP): placing `object` upright with its origin in
// `region` keeps it the collision margin from `other` (resting upright on the region's surface at
// its start pose, a box or a cylinder) only if some point of the region is at least `object`'s
// inscribed radius (half its smaller side) + margin from `other`'s footprint; the distance to a
// convex footprint is largest at a corner of the region. Returns by how much every point is too
// close (m; <= 0: not excluded, also for other shapes or poses).
double placement_blocked(const MotionWorld& world, const std::string& object, const Region& region,
                         const std::string& other, double margin);
// TCP at a world position, pointing down, at `time` (equalities).
void reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const Eigen::Vector3d& position,
           double time);

}  // namespace dvr::domains::pick_place
