// An ellipsoid {x : (x/a)^2 + (y/b)^2 + (z/c)^2 <= 1} in its own frame: a round convex shape that
// dvr does not ship. Everything the geometry layer asks of a shape (AABB, support points, which
// drive world bounds and footprints, line intersections for the rasterizer) comes from the
// unit-sphere map x = A u with A = diag(a, b, c). No FCL geometry is provided, so signed
// distances to it are refused by geometry/distance.cc with a message naming the type.
#include <algorithm>
#include <cmath>

#include "extension.h"

namespace dvr_extension {
namespace {

using dvr::geometry::Aabb;

constexpr double kPi = 3.14159265358979323846;

class Ellipsoid final : public dvr::geometry::Shape {
 public:
  explicit Ellipsoid(const Eigen::Vector3d& semi_axes) : a_(semi_axes) {
    for (int i = 0; i < 3; ++i) {
      if (!(std::isfinite(a_[i]) && a_[i] > 0.0)) {
        throw dvr::core::InputError({}, "ellipsoid semi-axes must be positive and finite");
      }
    }
  }
  std::string type() const override { return "ellipsoid"; }
  Aabb local_aabb() const override { return Aabb{-a_, a_}; }
  double volume() const override { return 4.0 / 3.0 * kPi * a_.prod(); }
  // Support of A * ball along d: A^2 d / |A d|.
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const override {
    const Eigen::Vector3d ad = a_.cwiseProduct(direction);
    const double norm = ad.norm();
    if (norm == 0.0) return Eigen::Vector3d::Zero();
    return a_.cwiseProduct(ad) / norm;
  }
  double height() const override { return 2.0 * a_.z(); }
  double bounding_radius() const override { return a_.maxCoeff(); }
  // |A^-1 (o + t v)|^2 = 1, a quadratic in t.
  bool intersect_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t_in,
                      double* t_out) const override {
    const Eigen::Vector3d o = origin.cwiseQuotient(a_);
    const Eigen::Vector3d v = direction.cwiseQuotient(a_);
    const double qa = v.squaredNorm();
    const double qb = 2.0 * o.dot(v);
    const double qc = o.squaredNorm() - 1.0;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (qa == 0.0 || disc < 0.0) return false;
    const double root = std::sqrt(disc);
    *t_in = (-qb - root) / (2.0 * qa);
    *t_out = (-qb + root) / (2.0 * qa);
    return true;
  }

 private:
  Eigen::Vector3d a_;
};

}  // namespace

void register_ellipsoid_shape(dvr::geometry::ShapeRegistry& registry) {
  registry.add("ellipsoid", [](const dvr::core::ConfigNode& node) -> std::unique_ptr<dvr::geometry::Shape> {
    node.require_only_keys({"type", "semi_axes"});
    const dvr::core::ConfigNode axes = node["semi_axes"];
    const auto v = axes.as_vector<double>(3);
    for (double x : v) {
      if (!(std::isfinite(x) && x > 0.0)) {
        axes.fail(dvr::core::expected_got("three positive semi-axes", "[" + axes[0].scalar_text() + ", " +
                                                                          axes[1].scalar_text() + ", " +
                                                                          axes[2].scalar_text() + "]"));
      }
    }
    return std::make_unique<Ellipsoid>(Eigen::Vector3d(v[0], v[1], v[2]));
  }, "ellipsoid: semi_axes: [a, b, c] along x, y, z, centred");
}

}  // namespace dvr_extension
