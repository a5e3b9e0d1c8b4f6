// Convex shapes (box, cylinder, sphere, capsule, convex prism) and rigid compounds of them, each
// defined in its own frame (meters). They feed the signed distances (geometry/distance.h), the
// top-down rasterizer (geometry/raster.h) and the pushing model (side faces of a footprint).
// make_* and shape_from_config throw core::InputError on invalid parameters (non-positive or
// non-finite sizes, degenerate prism hulls, unknown type names).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/config.h"
#include "core/error.h"
#include "core/registry.h"

namespace dvr::geometry {

// Axis-aligned bounding box; lo <= hi component-wise.
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

// One vertical side face of a prism or box seen from above: its index (stable, CCW order), the
// outward unit normal in the x-y plane of the shape frame, and the edge from a to b (CCW).
struct SideFace {
  int index = 0;
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

class Shape;
using ShapePtr = std::shared_ptr<const Shape>;

// A convex part of a compound: a name (unique within the compound), its pose in the compound's
// frame, and a convex (non-compound) shape.
struct CompoundPart {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  ShapePtr shape;
};

// A plane n.x <= offset bounding a polytope (n unit, outward).
struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

class Shape {  // convex (or a compound of convex parts), defined in its own frame
 public:
  virtual ~Shape() = default;
  // Registry name: "box", "cylinder", "sphere", "capsule", "prism", "compound".
  virtual std::string type() const = 0;
  virtual Aabb local_aabb() const = 0;
  // World AABB of the shape at `pose` (tight for polytopes, spheres and capsules).
  Aabb aabb(const Eigen::Isometry3d& pose) const;
  virtual double volume() const = 0;
  // A point of the shape farthest along `direction` (local frame; direction need not be unit;
  // a zero direction returns some point of the shape).
  virtual Eigen::Vector3d support(const Eigen::Vector3d& direction) const = 0;
  // The shape at `pose` seen from above: a convex x-y polygon in world coordinates, CCW, without
  // repeated points. Exact for polytopes; round shapes are sampled with `kRoundSegments` support
  // directions (the polygon is inscribed in the true outline). Compounds: hull of the parts.
  std::vector<Eigen::Vector2d> footprint(const Eigen::Isometry3d& pose) const;
  // Side faces in the shape frame (boxes and prisms); empty for other shapes.
  virtual std::vector<SideFace> side_faces() const { return {}; }

  // Extent along the local z axis (height of box, prism, cylinder; 2r + length for capsules).
  virtual double height() const = 0;
  // Radius of a ball around the local origin that contains the shape.
  virtual double bounding_radius() const = 0;
  // True for shapes built of flat faces (box, prism); vertices() and half_spaces() are then set.
  virtual bool is_polytope() const { return false; }
  virtual std::vector<Eigen::Vector3d> vertices() const { return {}; }
  virtual std::vector<HalfSpace> half_spaces() const { return {}; }
  // Parts of a compound; empty for convex shapes.
  virtual const std::vector<CompoundPart>& parts() const;
  bool is_compound() const { return !parts().empty(); }

  // Intersection of the line origin + t * direction (local frame, direction non-zero) with the
  // shape: returns false when they miss, else the parameter interval [t_in, t_out].
  // Used by the rasterizer (vertical rays); compounds return the hull of the parts' intervals.
  virtual bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double* t_in, double* t_out) const = 0;

  // Number of support directions used for the outline of round shapes.
  static constexpr int kRoundSegments = 64;
};

// Concrete shapes, exposed for the analytic distance cases and FCL construction.
class Box final : public Shape {
 public:
  explicit Box(const Eigen::Vector3d& size);  // full extents
  const Eigen::Vector3d& size() const { return size_; }
  std::string type() const override { return "box"; }
  Aabb local_aabb() const override;
  double volume() const override { return size_.prod(); }
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  std::vector<SideFace> side_faces() const override;
  double height() const override { return size_.z(); }
  double bounding_radius() const override { return 0.5 * size_.norm(); }
  bool is_polytope() const override { return true; }
  std::vector<Eigen::Vector3d> vertices() const override;
  std::vector<HalfSpace> half_spaces() const override;
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  Eigen::Vector3d size_;
};

class Cylinder final : public Shape {
 public:
  Cylinder(double radius, double height);  // axis z, centred
  double radius() const { return radius_; }
  std::string type() const override { return "cylinder"; }
  Aabb local_aabb() const override;
  double volume() const override;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  double height() const override { return height_; }
  double bounding_radius() const override;
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  double radius_, height_;
};

class Sphere final : public Shape {
 public:
  explicit Sphere(double radius);
  double radius() const { return radius_; }
  std::string type() const override { return "sphere"; }
  Aabb local_aabb() const override;
  double volume() const override;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  double height() const override { return 2.0 * radius_; }
  double bounding_radius() const override { return radius_; }
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  double radius_;
};

class Capsule final : public Shape {
 public:
  Capsule(double radius, double length);  // segment along z from -length/2 to +length/2
  double radius() const { return radius_; }
  double length() const { return length_; }
  std::string type() const override { return "capsule"; }
  Aabb local_aabb() const override;
  double volume() const override;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  double height() const override { return length_ + 2.0 * radius_; }
  double bounding_radius() const override { return 0.5 * length_ + radius_; }
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  double radius_, length_;
};

// A convex polygon in the x-y plane (CCW, no collinear points) extruded along z, centred in z.
class Prism final : public Shape {
 public:
  // `polygon` must already be a strictly convex CCW polygon; use make_prism for raw points.
  Prism(std::vector<Eigen::Vector2d> polygon, double height);
  const std::vector<Eigen::Vector2d>& polygon() const { return polygon_; }
  double area() const { return area_; }
  std::string type() const override { return "prism"; }
  Aabb local_aabb() const override;
  double volume() const override { return area_ * height_; }
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  std::vector<SideFace> side_faces() const override;
  double height() const override { return height_; }
  double bounding_radius() const override;
  bool is_polytope() const override { return true; }
  std::vector<Eigen::Vector3d> vertices() const override;
  std::vector<HalfSpace> half_spaces() const override;
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  std::vector<Eigen::Vector2d> polygon_;
  double height_;
  double area_;
};

// A rigid set of convex parts. Volume is the sum of the parts' volumes (overlaps counted twice).
class Compound final : public Shape {
 public:
  explicit Compound(std::vector<CompoundPart> parts);
  std::string type() const override { return "compound"; }
  Aabb local_aabb() const override;
  double volume() const override;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override;
  double height() const override;
  double bounding_radius() const override;
  const std::vector<CompoundPart>& parts() const override { return parts_; }
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override;

 private:
  std::vector<CompoundPart> parts_;
};

ShapePtr make_box(const Eigen::Vector3d& size);        // full extents, centred at origin
ShapePtr make_cylinder(double radius, double height);  // axis z, centred
ShapePtr make_sphere(double radius);
ShapePtr make_capsule(double radius, double length);   // segment along z from -length/2 to +length/2
// CGAL 2-D convex hull of `points`, extruded along z by `height`, centred in z (x-y coordinates
// are kept: the shape origin is not moved to the centroid). Throws when the hull has fewer than
// 3 points or (near) zero area, or height <= 0.
ShapePtr make_prism(const std::vector<Eigen::Vector2d>& points, double height);
// Regular polygon with `sides` >= 3 vertices on a circle of `circumradius`, first vertex on +x.
ShapePtr make_regular_prism(int sides, double circumradius, double height);
// Parts must be non-empty, named uniquely, and convex (nested compounds are flattened).
ShapePtr make_compound(std::vector<CompoundPart> parts);

// Builds a shape from a scene-file node such as {type: box, size: [0.1, 0.1, 0.1]},
// {type: cylinder, radius: .., height: ..}, {type: sphere, radius: ..},
// {type: capsule, radius: .., length: ..}, {type: prism, points: [[x, y], ...], height: ..},
// {type: regular_prism, sides: 5, radius: .., height: ..},
// {type: compound, parts: [{name: .., pose: {xyz: [..], rpy: [..]}, shape: {...}}, ...]}.
// Errors carry file, line and key path.
ShapePtr shape_from_config(const core::ConfigNode& node);

// A pose from {xyz: [x, y, z], rpy: [roll, pitch, yaw]} (both optional; rpy in radians, applied as
// R = Rz(yaw) Ry(pitch) Rx(roll)) or {xyz: .., quat: [w, x, y, z]}.
Eigen::Isometry3d pose_from_config(const core::ConfigNode& node);

// The registry of shape types, keyed by the `type` name used in scene files. A factory reads its
// parameters from the node (the `type` key included) and reports bad values with node.fail().
// The built-in types are already added; add new ones here (docs/extending.md, "Adding a shape").
using ShapeRegistry = core::Registry<Shape, const core::ConfigNode&>;
ShapeRegistry& shape_registry();

// 2-D convex hull (CGAL, exact predicates): CCW, collinear and duplicate points removed.
std::vector<Eigen::Vector2d> convex_hull_2d(const std::vector<Eigen::Vector2d>& points);
// Signed area of a polygon (positive when CCW).
double polygon_area(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace dvr::geometry
