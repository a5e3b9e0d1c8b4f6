// Shapes: support functions, bounds, line intersection, side faces, construction and the
// registry of shape types read from scene files.
#include "geometry/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace dvr::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double sign_or_one(double v) { return v < 0.0 ? -1.0 : 1.0; }

void require_positive(double value, const std::string& what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw core::InputError({}, what + ": " + core::expected_got("a positive finite number", std::to_string(value)));
  }
}

void require_non_negative(double value, const std::string& what) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw core::InputError({}, what + ": " + core::expected_got("a non-negative finite number", std::to_string(value)));
  }
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Removes vertices that are (nearly) duplicates of a neighbour or (nearly) collinear with their
// neighbours, so that every remaining edge has a well-defined outward normal.
std::vector<Eigen::Vector2d> clean_polygon(std::vector<Eigen::Vector2d> poly) {
  double scale = 0.0;
  for (const auto& p : poly) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double length_tol = 1e-9 * std::max(scale, 1e-3);
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
      const auto& prev = poly[(i + poly.size() - 1) % poly.size()];
      const auto& cur = poly[i];
      const auto& next = poly[(i + 1) % poly.size()];
      const Eigen::Vector2d e1 = cur - prev, e2 = next - cur;
      const bool short_edge = e1.norm() < length_tol;
      const bool collinear = cross2(e1, e2) <= 1e-12 * e1.norm() * e2.norm();
      if (short_edge || collinear) {
        poly.erase(poly.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
  }
  return poly;
}

// Polytope helpers shared by boxes and prisms (a convex CCW polygon extruded by height).
std::vector<HalfSpace> prism_planes(const std::vector<Eigen::Vector2d>& poly, double height) {
  std::vector<HalfSpace> out;
  out.reserve(poly.size() + 2);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();
    out.push_back({Eigen::Vector3d(n.x(), n.y(), 0.0), n.dot(poly[i])});
  }
  out.push_back({Eigen::Vector3d::UnitZ(), 0.5 * height});
  out.push_back({-Eigen::Vector3d::UnitZ(), 0.5 * height});
  return out;
}

std::vector<SideFace> polygon_faces(const std::vector<Eigen::Vector2d>& poly) {
  std::vector<SideFace> out;
  out.reserve(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    SideFace f;
    f.index = static_cast<int>(i);
    f.a = poly[i];
    f.b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = f.b - f.a;
    f.normal = Eigen::Vector2d(e.y(), -e.x()).normalized();
    out.push_back(f);
  }
  return out;
}

std::vector<Eigen::Vector3d> prism_vertices(const std::vector<Eigen::Vector2d>& poly, double height) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(2 * poly.size());
  for (double z : {-0.5 * height, 0.5 * height}) {
    for (const auto& p : poly) out.emplace_back(p.x(), p.y(), z);
  }
  return out;
}

// Line against the slab |z| <= half.
bool clip_slab_z(double half, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* lo, double* hi) {
  if (std::abs(d.z()) < 1e-300) {
    if (std::abs(o.z()) > half) return false;
    *lo = -kInf;
    *hi = kInf;
    return true;
  }
  double a = (-half - o.z()) / d.z(), b = (half - o.z()) / d.z();
  if (a > b) std::swap(a, b);
  *lo = a;
  *hi = b;
  return true;
}

// Line against a ball centred at c.
bool clip_ball(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               double* t_in, double* t_out) {
  const Eigen::Vector3d m = o - c;
  const double a = d.squaredNorm();
  const double b = m.dot(d);
  const double cc = m.squaredNorm() - r * r;
  const double disc = b * b - a * cc;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  *t_in = (-b - s) / a;
  *t_out = (-b + s) / a;
  return true;
}

// Line against the infinite cylinder x^2 + y^2 <= r^2.
bool clip_infinite_cylinder(double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* lo,
                            double* hi) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a < 1e-300) {
    if (c > 0.0) return false;
    *lo = -kInf;
    *hi = kInf;
    return true;
  }
  const double b = o.x() * d.x() + o.y() * d.y();
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  *lo = (-b - s) / a;
  *hi = (-b + s) / a;
  return true;
}

bool clip_finite_cylinder(double r, double half, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          double* t_in, double* t_out) {
  double a0, a1, b0, b1;
  if (!clip_slab_z(half, o, d, &a0, &a1)) return false;
  if (!clip_infinite_cylinder(r, o, d, &b0, &b1)) return false;
  *t_in = std::max(a0, b0);
  *t_out = std::min(a1, b1);
  return *t_in <= *t_out;
}

Aabb aabb_from_support(const Shape& shape, const Eigen::Isometry3d& pose) {
  Aabb box;
  const Eigen::Matrix3d rt = pose.linear().transpose();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = rt.col(i);
    box.hi[i] = (pose * shape.support(axis))[i];
    box.lo[i] = (pose * shape.support(-axis))[i];
  }
  return box;
}

}  // namespace

double polygon_area(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) twice += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * twice;
}

// ---------------------------------------------------------------------------------------- Shape

Aabb Shape::aabb(const Eigen::Isometry3d& pose) const {
  // Support points along the world axes give the tight box of any convex shape, without
  // allocating (this runs on every pose update of a collision world).
  if (is_compound()) {
    Aabb box{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
    for (const auto& part : parts()) {
      const Aabb b = part.shape->aabb(pose * part.pose);
      box.lo = box.lo.cwiseMin(b.lo);
      box.hi = box.hi.cwiseMax(b.hi);
    }
    return box;
  }
  return aabb_from_support(*this, pose);
}

std::vector<Eigen::Vector2d> Shape::footprint(const Eigen::Isometry3d& pose) const {
  std::vector<Eigen::Vector2d> points;
  if (is_compound()) {
    for (const auto& part : parts()) {
      for (const auto& p : part.shape->footprint(pose * part.pose)) points.push_back(p);
    }
  } else if (is_polytope()) {
    for (const auto& v : vertices()) points.push_back((pose * v).head<2>());
  } else {
    const Eigen::Matrix3d rt = pose.linear().transpose();
    for (int k = 0; k < kRoundSegments; ++k) {
      const double a = 2.0 * kPi * k / kRoundSegments;
      const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
      points.push_back((pose * support(rt * dir)).head<2>());
    }
  }
  return clean_polygon(convex_hull_2d(points));
}

const std::vector<CompoundPart>& Shape::parts() const {
  static const std::vector<CompoundPart> kNone;
  return kNone;
}

// ------------------------------------------------------------------------------------------ Box

Box::Box(const Eigen::Vector3d& size) : size_(size) {
  for (int i = 0; i < 3; ++i) require_positive(size[i], "box size");
}

Aabb Box::local_aabb() const { return {-0.5 * size_, 0.5 * size_}; }

Eigen::Vector3d Box::support(const Eigen::Vector3d& d) const {
  return 0.5 * Eigen::Vector3d(sign_or_one(d.x()) * size_.x(), sign_or_one(d.y()) * size_.y(),
                               sign_or_one(d.z()) * size_.z());
}

namespace {
std::vector<Eigen::Vector2d> box_polygon(const Eigen::Vector3d& size) {
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  // Face 0 is +x, then +y, -x, -y (CCW).
  return {{hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}};
}
}  // namespace

std::vector<SideFace> Box::side_faces() const { return polygon_faces(box_polygon(size_)); }
std::vector<Eigen::Vector3d> Box::vertices() const { return prism_vertices(box_polygon(size_), size_.z()); }
std::vector<HalfSpace> Box::half_spaces() const { return prism_planes(box_polygon(size_), size_.z()); }

bool Box::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in, double* t_out) const {
  double lo = -kInf, hi = kInf;
  for (int i = 0; i < 3; ++i) {
    const double h = 0.5 * size_[i];
    if (std::abs(d[i]) < 1e-300) {
      if (std::abs(o[i]) > h) return false;
      continue;
    }
    double a = (-h - o[i]) / d[i], b = (h - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (lo > hi) return false;
  }
  *t_in = lo;
  *t_out = hi;
  return true;
}

// ------------------------------------------------------------------------------------- Cylinder

Cylinder::Cylinder(double radius, double height) : radius_(radius), height_(height) {
  require_positive(radius, "cylinder radius");
  require_positive(height, "cylinder height");
}

Aabb Cylinder::local_aabb() const {
  const Eigen::Vector3d h(radius_, radius_, 0.5 * height_);
  return {-h, h};
}

double Cylinder::volume() const { return kPi * radius_ * radius_ * height_; }
double Cylinder::bounding_radius() const { return std::hypot(radius_, 0.5 * height_); }

Eigen::Vector3d Cylinder::support(const Eigen::Vector3d& d) const {
  const double r = std::hypot(d.x(), d.y());
  Eigen::Vector3d p(radius_, 0.0, sign_or_one(d.z()) * 0.5 * height_);
  if (r > 0.0) {
    p.x() = radius_ * d.x() / r;
    p.y() = radius_ * d.y() / r;
  }
  return p;
}

bool Cylinder::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in,
                              double* t_out) const {
  return clip_finite_cylinder(radius_, 0.5 * height_, o, d, t_in, t_out);
}

// --------------------------------------------------------------------------------------- Sphere

Sphere::Sphere(double radius) : radius_(radius) { require_positive(radius, "sphere radius"); }

Aabb Sphere::local_aabb() const { return {Eigen::Vector3d::Constant(-radius_), Eigen::Vector3d::Constant(radius_)}; }
double Sphere::volume() const { return 4.0 / 3.0 * kPi * radius_ * radius_ * radius_; }

Eigen::Vector3d Sphere::support(const Eigen::Vector3d& d) const {
  const double n = d.norm();
  if (n == 0.0) return Eigen::Vector3d(radius_, 0.0, 0.0);
  return radius_ / n * d;
}

bool Sphere::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in, double* t_out) const {
  return clip_ball(Eigen::Vector3d::Zero(), radius_, o, d, t_in, t_out);
}

// -------------------------------------------------------------------------------------- Capsule

Capsule::Capsule(double radius, double length) : radius_(radius), length_(length) {
  require_positive(radius, "capsule radius");
  require_non_negative(length, "capsule length");
}

Aabb Capsule::local_aabb() const {
  const Eigen::Vector3d h(radius_, radius_, 0.5 * length_ + radius_);
  return {-h, h};
}

double Capsule::volume() const {
  return kPi * radius_ * radius_ * length_ + 4.0 / 3.0 * kPi * radius_ * radius_ * radius_;
}

Eigen::Vector3d Capsule::support(const Eigen::Vector3d& d) const {
  const double n = d.norm();
  Eigen::Vector3d p = n > 0.0 ? Eigen::Vector3d(radius_ / n * d) : Eigen::Vector3d(radius_, 0.0, 0.0);
  p.z() += sign_or_one(d.z()) * 0.5 * length_;
  return p;
}

bool Capsule::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in, double* t_out) const {
  // The capsule is convex, so its chord is the hull of the chords of its three pieces.
  double lo = kInf, hi = -kInf, a, b;
  bool hit = false;
  if (length_ > 0.0 && clip_finite_cylinder(radius_, 0.5 * length_, o, d, &a, &b)) {
    lo = std::min(lo, a), hi = std::max(hi, b), hit = true;
  }
  for (double z : {-0.5 * length_, 0.5 * length_}) {
    if (clip_ball(Eigen::Vector3d(0, 0, z), radius_, o, d, &a, &b)) lo = std::min(lo, a), hi = std::max(hi, b), hit = true;
  }
  if (!hit) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}

// ---------------------------------------------------------------------------------------- Prism

Prism::Prism(std::vector<Eigen::Vector2d> polygon, double height)
    : polygon_(std::move(polygon)), height_(height), area_(polygon_area(polygon_)) {
  require_positive(height, "prism height");
  DVR_DEMAND(polygon_.size() >= 3 && area_ > 0.0, "prism polygon must be convex and CCW");
}

Aabb Prism::local_aabb() const {
  Aabb box{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
  for (const auto& p : polygon_) {
    box.lo.head<2>() = box.lo.head<2>().cwiseMin(p);
    box.hi.head<2>() = box.hi.head<2>().cwiseMax(p);
  }
  box.lo.z() = -0.5 * height_;
  box.hi.z() = 0.5 * height_;
  return box;
}

Eigen::Vector3d Prism::support(const Eigen::Vector3d& d) const {
  std::size_t best = 0;
  double best_dot = -kInf;
  for (std::size_t i = 0; i < polygon_.size(); ++i) {
    const double v = polygon_[i].x() * d.x() + polygon_[i].y() * d.y();
    if (v > best_dot) best_dot = v, best = i;
  }
  return Eigen::Vector3d(polygon_[best].x(), polygon_[best].y(), sign_or_one(d.z()) * 0.5 * height_);
}

std::vector<SideFace> Prism::side_faces() const { return polygon_faces(polygon_); }

double Prism::bounding_radius() const {
  double r = 0.0;
  for (const auto& p : polygon_) r = std::max(r, p.norm());
  return std::hypot(r, 0.5 * height_);
}

std::vector<Eigen::Vector3d> Prism::vertices() const { return prism_vertices(polygon_, height_); }
std::vector<HalfSpace> Prism::half_spaces() const { return prism_planes(polygon_, height_); }

bool Prism::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in, double* t_out) const {
  double lo, hi;
  if (!clip_slab_z(0.5 * height_, o, d, &lo, &hi)) return false;
  const std::size_t n = polygon_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon_[i];
    const Eigen::Vector2d e = polygon_[(i + 1) % n] - a;
    // Inside when cross(e, p - a) >= 0 (left of the CCW edge); unnormalized plane is enough.
    const double num = e.x() * (o.y() - a.y()) - e.y() * (o.x() - a.x());
    const double rate = e.x() * d.y() - e.y() * d.x();
    if (std::abs(rate) < 1e-300) {
      if (num < 0.0) return false;
      continue;
    }
    const double t = -num / rate;
    if (rate > 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  *t_in = lo;
  *t_out = hi;
  return true;
}

// ------------------------------------------------------------------------------------- Compound

Compound::Compound(std::vector<CompoundPart> parts) : parts_(std::move(parts)) {}

Aabb Compound::local_aabb() const { return aabb(Eigen::Isometry3d::Identity()); }

double Compound::volume() const {
  double v = 0.0;
  for (const auto& p : parts_) v += p.shape->volume();
  return v;
}

Eigen::Vector3d Compound::support(const Eigen::Vector3d& d) const {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_dot = -kInf;
  for (const auto& p : parts_) {
    const Eigen::Vector3d s = p.pose * p.shape->support(p.pose.linear().transpose() * d);
    if (s.dot(d) > best_dot) best_dot = s.dot(d), best = s;
  }
  return best;
}

double Compound::height() const {
  const Aabb b = local_aabb();
  return b.hi.z() - b.lo.z();
}

double Compound::bounding_radius() const {
  double r = 0.0;
  for (const auto& p : parts_) r = std::max(r, p.pose.translation().norm() + p.shape->bounding_radius());
  return r;
}

bool Compound::intersect_line(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_in,
                              double* t_out) const {
  double lo = kInf, hi = -kInf;
  bool hit = false;
  for (const auto& p : parts_) {
    const Eigen::Isometry3d inv = p.pose.inverse();
    double a, b;
    if (p.shape->intersect_line(inv * o, inv.linear() * d, &a, &b)) lo = std::min(lo, a), hi = std::max(hi, b), hit = true;
  }
  if (!hit) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}

// -------------------------------------------------------------------------------------- makers

ShapePtr make_box(const Eigen::Vector3d& size) { return std::make_shared<Box>(size); }
ShapePtr make_cylinder(double radius, double height) { return std::make_shared<Cylinder>(radius, height); }
ShapePtr make_sphere(double radius) { return std::make_shared<Sphere>(radius); }
ShapePtr make_capsule(double radius, double length) { return std::make_shared<Capsule>(radius, length); }

ShapePtr make_prism(const std::vector<Eigen::Vector2d>& points, double height) {
  require_positive(height, "prism height");
  for (const auto& p : points) {
    if (!p.allFinite()) throw core::InputError({}, "prism points: every coordinate must be finite");
  }
  std::vector<Eigen::Vector2d> hull = clean_polygon(convex_hull_2d(points));
  if (hull.size() < 3) {
    throw core::InputError({}, "prism points: degenerate convex hull: " +
                                   core::expected_got("at least 3 non-collinear points",
                                                      std::to_string(hull.size()) + " hull points"));
  }
  double scale = 0.0;
  for (const auto& p : hull) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double area = polygon_area(hull);
  if (!(area > 1e-12 * std::max(scale * scale, 1e-6))) {
    throw core::InputError({}, "prism points: degenerate convex hull: " +
                                   core::expected_got("a positive area", std::to_string(area)));
  }
  return std::make_shared<Prism>(std::move(hull), height);
}

ShapePtr make_regular_prism(int sides, double circumradius, double height) {
  if (sides < 3) {
    throw core::InputError({}, "regular prism sides: " + core::expected_got("an integer >= 3", std::to_string(sides)));
  }
  require_positive(circumradius, "regular prism radius");
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * kPi * k / sides;
    points.emplace_back(circumradius * std::cos(a), circumradius * std::sin(a));
  }
  return make_prism(points, height);
}

ShapePtr make_compound(std::vector<CompoundPart> parts) {
  if (parts.empty()) throw core::InputError({}, "compound parts: expected at least one part, got none");
  std::vector<CompoundPart> flat;
  for (auto& part : parts) {
    if (!part.shape) throw core::InputError({}, "compound part '" + part.name + "': missing shape");
    if (part.shape->is_compound()) {
      for (const auto& inner : part.shape->parts()) {
        flat.push_back({part.name + "/" + inner.name, part.pose * inner.pose, inner.shape});
      }
    } else {
      flat.push_back(std::move(part));
    }
  }
  std::set<std::string> names;
  for (const auto& part : flat) {
    if (part.name.empty()) throw core::InputError({}, "compound part: empty name");
    if (!names.insert(part.name).second) throw core::InputError({}, "compound part '" + part.name + "': name used twice");
  }
  return std::make_shared<Compound>(std::move(flat));
}

// ------------------------------------------------------------------------------ configuration

namespace {

double positive(const core::ConfigNode& node, const std::string& key) {
  const core::ConfigNode child = node[key];
  const double v = child.as<double>();
  if (!(std::isfinite(v) && v > 0.0)) child.fail(core::expected_got("a positive number", child.scalar_text()));
  return v;
}

// Runs a maker and moves its InputError onto the node's location.
template <typename F>
ShapePtr at(const core::ConfigNode& node, F&& make) {
  try {
    return make();
  } catch (const core::InputError& e) {
    if (!e.location().file.empty()) throw;
    node.fail(e.message());
  }
}

void add_builtin_shapes(ShapeRegistry& registry) {
  registry.add("box", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "size"});
    const core::ConfigNode size = node["size"];
    const auto v = size.as_vector<double>(3);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(std::isfinite(v[i]) && v[i] > 0.0)) {
        size.fail(core::expected_got("three positive extents", "[" + size[0].scalar_text() + ", " +
                                                                   size[1].scalar_text() + ", " + size[2].scalar_text() + "]"));
      }
    }
    return std::make_unique<Box>(Eigen::Vector3d(v[0], v[1], v[2]));
  }, "box with full extents size: [x, y, z], centred");
  registry.add("cylinder", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "radius", "height"});
    return std::make_unique<Cylinder>(positive(node, "radius"), positive(node, "height"));
  }, "cylinder along z: radius, height");
  registry.add("sphere", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "radius"});
    return std::make_unique<Sphere>(positive(node, "radius"));
  }, "sphere: radius");
  registry.add("capsule", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "radius", "length"});
    const double r = positive(node, "radius");
    const core::ConfigNode len = node["length"];
    const double l = len.as<double>();
    if (!(std::isfinite(l) && l >= 0.0)) len.fail(core::expected_got("a non-negative number", len.scalar_text()));
    return std::make_unique<Capsule>(r, l);
  }, "capsule along z: radius, length of the core segment");
  registry.add("prism", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "points", "height"});
    const double h = positive(node, "height");
    const core::ConfigNode pts = node["points"];
    std::vector<Eigen::Vector2d> points;
    for (const auto& item : pts.items()) {
      const auto v = item.as_vector<double>(2);
      points.emplace_back(v[0], v[1]);
    }
    ShapePtr s = at(pts, [&] { return make_prism(points, h); });
    return std::make_unique<Prism>(static_cast<const Prism&>(*s));
  }, "convex hull of points: [[x, y], ...] extruded by height along z");
  registry.add("regular_prism", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "sides", "radius", "height"});
    const core::ConfigNode sides = node["sides"];
    const int n = sides.as<int>();
    if (n < 3) sides.fail(core::expected_got("an integer >= 3", sides.scalar_text()));
    ShapePtr s = make_regular_prism(n, positive(node, "radius"), positive(node, "height"));
    return std::make_unique<Prism>(static_cast<const Prism&>(*s));
  }, "regular polygon prism: sides, radius (circumradius), height");
  registry.add("compound", [](const core::ConfigNode& node) -> std::unique_ptr<Shape> {
    node.require_only_keys({"type", "parts"});
    const core::ConfigNode parts_node = node["parts"];
    std::vector<CompoundPart> parts;
    for (const auto& item : parts_node.items()) {
      item.require_only_keys({"name", "pose", "shape"});
      CompoundPart part;
      part.name = item.get<std::string>("name");
      if (auto pose = item.find("pose")) part.pose = pose_from_config(*pose);
      part.shape = shape_from_config(item["shape"]);
      parts.push_back(std::move(part));
    }
    ShapePtr s = at(parts_node, [&] { return make_compound(std::move(parts)); });
    return std::make_unique<Compound>(s->parts());
  }, "rigid set of named convex parts: parts: [{name, pose, shape}, ...]");
}

}  // namespace

ShapeRegistry& shape_registry() {
  static ShapeRegistry* registry = [] {
    auto* r = new ShapeRegistry("shape type");
    add_builtin_shapes(*r);
    return r;
  }();
  return *registry;
}

ShapePtr shape_from_config(const core::ConfigNode& node) {
  if (!node.is_map()) node.fail(core::expected_got("a shape map such as {type: box, size: [..]}", node.scalar_text()));
  const core::ConfigNode type = node["type"];
  const std::string name = type.as<std::string>();
  return ShapePtr(shape_registry().create(name, node, type.location()));
}

Eigen::Isometry3d pose_from_config(const core::ConfigNode& node) {
  node.require_only_keys({"xyz", "rpy", "quat"});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (auto xyz = node.find("xyz")) {
    const auto v = xyz->as_vector<double>(3);
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  const auto rpy = node.find("rpy");
  const auto quat = node.find("quat");
  if (rpy && quat) quat->fail("give either rpy or quat, not both");
  if (rpy) {
    const auto v = rpy->as_vector<double>(3);
    pose.linear() = (Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[1], Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(v[0], Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  }
  if (quat) {
    const auto v = quat->as_vector<double>(4);
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    if (!(q.norm() > 1e-9)) quat->fail(core::expected_got("a non-zero quaternion [w, x, y, z]", "a zero one"));
    pose.linear() = q.normalized().toRotationMatrix();
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(pose.translation()[i])) node.fail("pose values must be finite");
  }
  return pose;
}

}  // namespace dvr::geometry
