// Signed distance between two posed shapes (meters): negative under penetration (minus the
// penetration depth), with world witness points, the unit normal and the gradient with respect
// to both poses. Separated pairs: FCL 0.7 GJK (libccd, nearest points on), its answer checked
// against the shapes' support functions; a failed check retries FCL's own GJK, then falls back
// to CGAL's exact polytope distance, so that a wrong number is never returned silently.
// Penetrating pairs: separating axes (exact for polytopes and sphere-swept shapes; cylinders use
// an inscribed 64-gon and report kApproximate with a bound). FCL's EPA is not used: in FCL 0.7
// it can fail an assert() and abort the process. Sphere/capsule pairs are analytic.
// Compounds: the minimum over all pairs of parts.
//
// Gradient convention (twist = [v; w], world coordinates): a pose T = (R, t) is perturbed as
// T(e) = (exp(e [w]x) R, t + e v), i.e. the frame origin moves with velocity v and the frame turns
// with angular velocity w about its own origin. Then
//   d distance / d twist_b = [ n ; (p_b - t_b) x n ],   d distance / d twist_a = [ -n ; -(p_a - t_a) x n ]
// where n is the unit normal from A to B (moving B along n increases the distance), p_a, p_b the
// world witness points. Through a kinematic chain: d dist/dq = n^T (J_pos(p_b) - J_pos(p_a)).
// Valid away from degenerate configurations (touching faces, several nearest pairs).
#pragma once

#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/shape.h"

namespace dvr::geometry {

// A shape prepared for distance queries: the FCL geometry of each convex part, built once.
// Copies share the prepared data. Thread-safe for concurrent queries.
class DistanceShape {
 public:
  explicit DistanceShape(ShapePtr shape);
  ~DistanceShape();
  DistanceShape(const DistanceShape&);
  DistanceShape& operator=(const DistanceShape&);

  const Shape& shape() const { return *shape_; }
  const ShapePtr& shape_ptr() const { return shape_; }

  struct Impl;  // FCL objects (pimpl: no FCL in public headers)
  const Impl& impl() const { return *impl_; }

 private:
  ShapePtr shape_;
  std::shared_ptr<const Impl> impl_;
};

enum class DistanceMethod {
  kAnalytic,     // closed form (sphere / capsule pairs)
  kFcl,          // FCL GJK/EPA, accepted by the support-function check
  kExact,        // exact polytope computation (CGAL distance or separating axes)
  kApproximate,  // exact computation on a polytope approximation of a cylinder (see error_bound)
};

const char* to_string(DistanceMethod method);

struct DistanceOptions {
  enum class Mode {
    kAuto,       // analytic where possible, else FCL with check and fallback
    kFclOnly,    // raw FCL answer (for testing and benchmarks), no check or fallback
    kExactOnly,  // the fallback path only (no FCL)
  };
  Mode mode = Mode::kAuto;
  // Absolute tolerance (m) of the check of FCL answers against the support functions.
  double check_tolerance = 1e-6;
};

struct DistanceResult {
  double distance = 0.0;                                       // signed, m
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();           // world witness on A
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();           // world witness on B
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();           // unit, from A to B
  Eigen::Matrix<double, 6, 1> gradient_a = Eigen::Matrix<double, 6, 1>::Zero();  // see header
  Eigen::Matrix<double, 6, 1> gradient_b = Eigen::Matrix<double, 6, 1>::Zero();
  int part_a = -1, part_b = -1;  // index of the nearest compound parts (-1 for convex shapes)
  DistanceMethod method = DistanceMethod::kFcl;
  bool fcl_rejected = false;     // FCL answered but failed the check (or threw); fallback used
  double error_bound = 0.0;      // > 0 only for kApproximate
};

// Signed distance between A at pose_a and B at pose_b. Throws core::InternalError only when no
// method gives a consistent answer (never observed; it would be a bug).
DistanceResult signed_distance(const DistanceShape& a, const Eigen::Isometry3d& pose_a,
                               const DistanceShape& b, const Eigen::Isometry3d& pose_b,
                               const DistanceOptions& options = {});
// Convenience overload; prepares the shapes on every call (allocates: not for hot paths).
DistanceResult signed_distance(const ShapePtr& a, const Eigen::Isometry3d& pose_a, const ShapePtr& b,
                               const Eigen::Isometry3d& pose_b, const DistanceOptions& options = {});

// Exact (rational arithmetic, CGAL) Euclidean distance between the convex hulls of two point
// sets, with realizing points. Zero when the hulls intersect. For tests and the fallback.
double exact_hull_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                           Eigen::Vector3d* point_a = nullptr, Eigen::Vector3d* point_b = nullptr);

}  // namespace dvr::geometry
