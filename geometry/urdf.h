// Loading robots from URDF files into a KinematicTree (urdfdom underneath). Supported: links with
// collision geometry (box, cylinder, sphere and the dvr extension <capsule radius=".." length=".."/>:
// a segment along the collision frame's z from -length/2 to +length/2 swept by a sphere of
// `radius`), joints of type revolute, continuous, prismatic and fixed, limits (position and
// velocity) and mimic joints. Visual elements, inertia, transmissions and meshes are ignored
// (a mesh as collision geometry is an error). Several robots can be loaded into one tree with
// name prefixes and base poses.
// Errors: every problem (XML syntax, missing or unknown links, unknown joint types, malformed
// numbers, urdfdom's own complaints) throws core::InputError naming the file, the line of the
// offending element and a key path such as "joint[joint2].parent@link". The file is validated
// in one TinyXML pass before urdfdom parses it, because urdfdom itself only prints to the console
// and returns null; whatever urdfdom still reports is captured from console_bridge into the error.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/kinematics.h"

namespace dvr::geometry {

struct UrdfOptions {
  std::string prefix;                   // prepended to every link (frame), joint and shape name
  int parent = KinematicTree::kRoot;    // frame the URDF's root link is attached to (fixed joint)
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // root link pose in `parent`
};

// What one add_urdf_* call added to the tree.
struct UrdfRobot {
  std::string name;     // <robot name="..">
  std::string source;   // file path (or source name)
  std::string prefix;
  int root_frame = -1;  // the URDF's root link
  std::vector<int> frames;       // every frame added, root first
  std::vector<int> coordinates;  // coordinate indices of its joints at load time, in file order
};

UrdfRobot add_urdf_file(KinematicTree& tree, const std::string& path, const UrdfOptions& options = {});
// `source_name` stands in for the file name in errors.
UrdfRobot add_urdf_string(KinematicTree& tree, const std::string& xml, const std::string& source_name,
                          const UrdfOptions& options = {});
// A tree with a "world" root and the robot attached at the identity.
KinematicTree load_urdf_file(const std::string& path, UrdfRobot* robot = nullptr);

}  // namespace dvr::geometry
