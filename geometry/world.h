// World files (YAML): a kinematic tree composed of static frames (a table), robots (URDF + name
// prefix + base pose + home configuration) and objects (shapes with poses, attached to a parent
// by a fixed, planar or free joint). Format (docs/extending.md, "Adding a robot"):
//   name: dual_panda_table
//   frames:                                  # static frames, in order (parents first)
//     - name: table
//       parent: world                        # default "world"
//       pose: {xyz: [0, 0, 0.6], rpy: [0, 0, 0]}
//       shapes: [{name: top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]
//   robots:
//     - urdf: panda.urdf                     # relative to the world file's folder, or a
//                                            # built-in robot: "dvr:panda.urdf" (domains/assets)
//       prefix: left_
//       parent: table
//       pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
//       home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]   # one value per robot coordinate
//   objects:                                 # like frames, plus `joint`
//     - name: box_a
//       parent: table
//       joint: fixed                         # fixed (default), planar or free
//       pose: {xyz: [0.9, 0.1, 0.03]}
//       shapes: [{shape: {type: box, size: [0.06, 0.06, 0.06]}}]
// Planar and free objects are initialized like a kinematic switch: their home coordinates are
// (x, y, 0) and (xyz, 0, 0, 0) with the pose's rotation as reference rotation.
// Errors: core::InputError with file, line and key path (URDF errors name the URDF file).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config.h"
#include "geometry/kinematics.h"
#include "geometry/urdf.h"

namespace dvr::geometry {

struct World {
  std::string name;
  std::string source;  // the world file
  KinematicTree tree;
  Eigen::VectorXd home;          // full joint vector (robots' home values, objects' poses)
  std::vector<UrdfRobot> robots;
  std::vector<int> static_frames;  // frames of the `frames:` section
  std::vector<int> objects;        // frames of the `objects:` section
};

// A `urdf:` value with this prefix names a robot description built into the binary.
constexpr const char* kBuiltinPrefix = "dvr:";
// The text of built-in URDF `name` ("panda.urdf"), nullptr when there is none.
const std::string* builtin_urdf(const std::string& name);

World load_world(const std::string& path);
// `base_dir` resolves relative URDF paths.
World world_from_config(const core::ConfigNode& root, const std::string& base_dir);

// Parses "v1,v2,..." into a vector; throws InputError (key `what`) on a malformed number.
Eigen::VectorXd parse_joint_values(const std::string& text, const std::string& what = "--q");

}  // namespace dvr::geometry
