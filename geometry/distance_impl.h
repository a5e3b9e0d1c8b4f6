// Internal to dvr_geometry (includes FCL): the prepared parts of a DistanceShape and the
// per-part distance routine shared by distance.cc and collision_world.cc. Not a public header.
#pragma once

#include <memory>
#include <vector>

#include <fcl/geometry/collision_geometry.h>

#include "geometry/distance.h"

namespace dvr::geometry::detail {

// One convex part, with what every distance method needs.
struct PreparedPart {
  const Shape* shape = nullptr;                           // convex, owned by the DistanceShape
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the owning shape's frame
  // The FCL geometry used for the query: for spheres and capsules their core (a point or a
  // segment as an fcl::Convex, so that GJK terminates exactly; the radius is added after);
  // null for user polytopes, which go to the exact path.
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  enum class Kind { kSphere, kCapsule, kOther } kind = Kind::kOther;
  double radius = 0.0;       // sphere / capsule radius
  double half_length = 0.0;  // capsule half segment
  // Fallback representation: the part is hull(core_points) swept by a ball of core_radius.
  std::vector<Eigen::Vector3d> core_points;   // part frame
  double core_radius = 0.0;
  std::vector<Eigen::Vector3d> face_normals;  // part frame, for separating axes
  std::vector<Eigen::Vector3d> edge_dirs;     // part frame
  double approximation_error = 0.0;           // > 0 when the core approximates a round shape
};

// A part-pair answer in world coordinates (no gradient yet).
struct PartDistance {
  double distance = 0.0;
  Eigen::Vector3d point_a, point_b, normal;
  DistanceMethod method = DistanceMethod::kFcl;
  bool fcl_rejected = false;
  double error_bound = 0.0;
};

PartDistance part_distance(const PreparedPart& a, const Eigen::Isometry3d& world_a, const PreparedPart& b,
                           const Eigen::Isometry3d& world_b, const DistanceOptions& options);

// Fills the gradient fields of `result` from its witness points and normal.
void fill_gradients(const Eigen::Isometry3d& pose_a, const Eigen::Isometry3d& pose_b, DistanceResult* result);

}  // namespace dvr::geometry::detail

namespace dvr::geometry {
struct DistanceShape::Impl {
  std::vector<detail::PreparedPart> parts;
};
}  // namespace dvr::geometry
