// A planar three-link arm (revolute z joints, 0.3 m links) with a tip frame and a small box,
// built programmatically, for path-problem tests that need no URDF.
#pragma once

#include "geometry/kinematics.h"
#include "geometry/shape.h"
#include "motion/path_problem.h"

namespace dvr::motion::testing {

inline PathSpec toy_spec() {
  using geometry::JointSpec;
  using geometry::JointType;
  PathSpec spec;
  geometry::KinematicTree& tree = spec.tree;
  JointSpec rev;
  rev.type = JointType::kRevolute;
  rev.lower = {-3.0};
  rev.upper = {3.0};
  int parent = geometry::KinematicTree::kRoot;
  for (int i = 0; i < 3; ++i) {
    rev.name = "j" + std::to_string(i);
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    if (i > 0) origin.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
    parent = tree.add_frame("link" + std::to_string(i), parent, origin, rev);
    tree.add_shape(parent, {"capsule", geometry::make_capsule(0.02, 0.3),
                            Eigen::Isometry3d(Eigen::Translation3d(0.15, 0.0, 0.0) *
                                              Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()))});
  }
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  tree.add_frame("tip", parent, tip);
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
  box.translation() = Eigen::Vector3d(0.4, 0.4, 0.0);
  const int b = tree.add_frame("box", geometry::KinematicTree::kRoot, box);
  tree.add_shape(b, {"box", geometry::make_box(Eigen::Vector3d(0.05, 0.05, 0.05)), Eigen::Isometry3d::Identity()});
  spec.start = Eigen::VectorXd::Zero(tree.num_coordinates());
  spec.start << 0.3, 0.4, 0.5;
  spec.active = {"j0", "j1", "j2"};
  return spec;
}

}  // namespace dvr::motion::testing
