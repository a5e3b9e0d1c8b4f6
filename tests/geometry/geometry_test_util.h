// Random shapes and poses shared by the geometry tests.
#pragma once

#include <vector>

#include "core/rng.h"
#include "geometry/shape.h"

namespace dvr::geometry::testutil {

inline std::vector<Eigen::Vector2d> random_points(core::Rng& rng, int n, double half) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(rng.uniform(-half, half), rng.uniform(-half, half));
  return pts;
}

inline ShapePtr random_prism(core::Rng& rng, double half = 0.1) {
  return make_prism(random_points(rng, static_cast<int>(rng.integer(3, 10)), half), rng.uniform(0.02, 0.2));
}

inline Eigen::Matrix3d random_rotation(core::Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

inline Eigen::Isometry3d random_pose(core::Rng& rng, double spread) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = random_rotation(rng);
  t.translation() = Eigen::Vector3d(rng.uniform(-spread, spread), rng.uniform(-spread, spread), rng.uniform(-spread, spread));
  return t;
}

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

inline Eigen::Isometry3d yaw_pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = translation(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

}  // namespace dvr::geometry::testutil
