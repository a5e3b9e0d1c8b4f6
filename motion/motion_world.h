// A world prepared for motion problems: its robots (from the URDF prefixes of a world file,
// following the Panda frame convention <robot>_link0 (base), <robot>_hand, <robot>_tcp (z out of
// the fingers, y the finger closing axis), <robot>_joint1..7), its movable objects, surface
// regions, and the start of every path spec (tree, home configuration, active arm joints,
// collision classes). Domains build their skills on top of it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/raster.h"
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

// The reach of a Panda-convention arm (a necessary condition, no NLP): its link7 origin lies at
// most `link7` = |link2 -> link4| + |link4 -> link5| + |link5 -> link7| from `shoulder` (link2's
// origin, on joint 1's axis; each distance is invariant under the joints between the links), and
// `behind_tcp` = |link7 -> TCP| behind the TCP; measured on the world's tree at its home
// configuration, so they follow its URDF. World coordinates.
struct ArmReach {
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  double link7 = 0.0;
  double behind_tcp = 0.0;
  double tcp() const { return link7 + behind_tcp; }  // max |shoulder -> TCP|
};
ArmReach arm_reach(const MotionWorld& world, const std::string& robot);

struct Region {
  std::string surface = "table";  // frame whose x-y plane holds the region
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half = Eigen::Vector2d(0.1, 0.1);
};

// The table top as a region (its top face's x-y extent less `margin`, at least 1 cm half
// extents). Throws core::InputError when the table frame has no shape.
Region table_region(const MotionWorld& world, double margin = 0.0);
// The learned planner's image frame: the whole table top seen from above, resolution x
// resolution pixels, heights from the table top (at the home configuration).
geometry::RasterConfig table_raster_config(const MotionWorld& world, int resolution);

}  // namespace dvr::motion
