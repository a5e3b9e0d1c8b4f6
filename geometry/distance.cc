// Signed distances: analytic sphere/capsule pairs, FCL GJK/EPA with a support-function check, and
// the exact fallback (CGAL hull distance when separated, separating axes when penetrating).
#include "geometry/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>

#include "geometry/distance_impl.h"

namespace dvr::geometry {
namespace detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCylinderSides = 64;
// Below this |distance| the normal cannot be read from the witness points (touching contact).
constexpr double kTouching = 1e-9;

Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d other = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return v.cross(other).normalized();
}

// Polygon-prism data for the fallback (box and prism: exact; cylinder: inscribed polygon).
void set_prism_core(PreparedPart* part, const std::vector<Eigen::Vector2d>& poly, double height) {
  const double h = 0.5 * height;
  for (double z : {-h, h}) {
    for (const auto& p : poly) part->core_points.emplace_back(p.x(), p.y(), z);
  }
  part->face_normals.push_back(Eigen::Vector3d::UnitZ());
  part->edge_dirs.push_back(Eigen::Vector3d::UnitZ());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    part->edge_dirs.emplace_back(Eigen::Vector3d(e.x(), e.y(), 0.0).normalized());
    part->face_normals.emplace_back(Eigen::Vector3d(e.y(), -e.x(), 0.0).normalized());
  }
}

std::shared_ptr<fcl::Convexd> fcl_prism(const std::vector<Eigen::Vector2d>& poly, double height) {
  const int n = static_cast<int>(poly.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (double z : {-0.5 * height, 0.5 * height}) {
    for (const auto& p : poly) vertices->emplace_back(p.x(), p.y(), z);
  }
  // Faces as [count, indices...], counter-clockwise seen from outside.
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);
  for (int i = 0; i < n; ++i) faces->push_back(n + i);  // top, CCW from above
  faces->push_back(n);
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);  // bottom
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
}

PreparedPart prepare_part(const Shape& shape, const Eigen::Isometry3d& pose) {
  PreparedPart part;
  part.shape = &shape;
  part.pose = pose;
  if (const auto* box = dynamic_cast<const Box*>(&shape)) {
    part.fcl = std::make_shared<fcl::Boxd>(box->size());
    const auto faces = box->side_faces();
    std::vector<Eigen::Vector2d> poly;
    for (const auto& f : faces) poly.push_back(f.a);
    set_prism_core(&part, poly, box->size().z());
  } else if (const auto* prism = dynamic_cast<const Prism*>(&shape)) {
    part.fcl = fcl_prism(prism->polygon(), prism->height());
    set_prism_core(&part, prism->polygon(), prism->height());
  } else if (const auto* sphere = dynamic_cast<const Sphere*>(&shape)) {
    part.kind = PreparedPart::Kind::kSphere;
    part.radius = sphere->radius();
    part.core_points = {Eigen::Vector3d::Zero()};
    part.core_radius = sphere->radius();
  } else if (const auto* capsule = dynamic_cast<const Capsule*>(&shape)) {
    part.kind = PreparedPart::Kind::kCapsule;
    part.radius = capsule->radius();
    part.half_length = 0.5 * capsule->length();
    part.core_points = {Eigen::Vector3d(0, 0, -part.half_length), Eigen::Vector3d(0, 0, part.half_length)};
    part.core_radius = capsule->radius();
    part.edge_dirs = {Eigen::Vector3d::UnitZ()};
  } else if (const auto* cylinder = dynamic_cast<const Cylinder*>(&shape)) {
    part.fcl = std::make_shared<fcl::Cylinderd>(cylinder->radius(), cylinder->height());
    std::vector<Eigen::Vector2d> poly;
    for (int k = 0; k < kCylinderSides; ++k) {
      const double a = 2.0 * kPi * k / kCylinderSides;
      poly.emplace_back(cylinder->radius() * std::cos(a), cylinder->radius() * std::sin(a));
    }
    set_prism_core(&part, poly, cylinder->height());
    part.approximation_error = cylinder->radius() * (1.0 - std::cos(kPi / kCylinderSides));
  } else {
    // A user shape without a dedicated FCL type: its polytope vertices if it has them.
    DVR_DEMAND(shape.is_polytope(), "shape type '" << shape.type()
                                                   << "' has no FCL mapping: it must be a polytope or a known type");
    part.core_points = shape.vertices();
    for (const auto& h : shape.half_spaces()) part.face_normals.push_back(h.normal);
    // Edge directions: every pair of face normals' cross product covers the edges.
    for (std::size_t i = 0; i < part.face_normals.size(); ++i) {
      for (std::size_t j = i + 1; j < part.face_normals.size(); ++j) {
        const Eigen::Vector3d e = part.face_normals[i].cross(part.face_normals[j]);
        if (e.norm() > 1e-9) part.edge_dirs.push_back(e.normalized());
      }
    }
    return part;
  }
  if (part.kind != PreparedPart::Kind::kOther) {
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(part.core_points);
    part.fcl = std::make_shared<fcl::Convexd>(vertices, 0, std::make_shared<std::vector<int>>());
  }
  if (part.fcl) part.fcl->computeLocalAABB();
  return part;
}

// Support value along dir of the part's FCL geometry (the core for spheres and capsules).
double world_support(const PreparedPart& part, const Eigen::Isometry3d& pose, const Eigen::Vector3d& dir) {
  if (part.kind != PreparedPart::Kind::kOther) {
    double m = -std::numeric_limits<double>::infinity();
    for (const auto& p : part.core_points) m = std::max(m, dir.dot(pose * p));
    return m;
  }
  return dir.dot(pose * part.shape->support(pose.linear().transpose() * dir));
}

// ------------------------------------------------------------------------------ analytic

// Closest points of segments p1 + s d1 and p2 + t d2 (s, t in [0, 1]).
void closest_segment_points(const Eigen::Vector3d& p1, const Eigen::Vector3d& d1, const Eigen::Vector3d& p2,
                            const Eigen::Vector3d& d2, double* s_out, double* t_out) {
  const Eigen::Vector3d r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > eps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *s_out = s;
  *t_out = t;
}

PartDistance analytic_distance(const PreparedPart& a, const Eigen::Isometry3d& wa, const PreparedPart& b,
                               const Eigen::Isometry3d& wb) {
  const Eigen::Vector3d za = wa.linear().col(2) * a.half_length, zb = wb.linear().col(2) * b.half_length;
  const Eigen::Vector3d pa0 = wa.translation() - za, pb0 = wb.translation() - zb;
  double s, t;
  closest_segment_points(pa0, 2.0 * za, pb0, 2.0 * zb, &s, &t);
  const Eigen::Vector3d ca = pa0 + 2.0 * s * za, cb = pb0 + 2.0 * t * zb;
  const Eigen::Vector3d diff = cb - ca;
  const double core = diff.norm();
  PartDistance out;
  if (core > 1e-12) {
    out.normal = diff / core;
  } else {
    // Crossing core segments: the depth is the sum of radii along their common perpendicular.
    Eigen::Vector3d n = za.cross(zb);
    if (n.norm() < 1e-12) n = za.norm() > 1e-12 ? any_perpendicular(za) : (zb.norm() > 1e-12 ? any_perpendicular(zb) : Eigen::Vector3d::UnitZ());
    n.normalize();
    if (n.dot(wb.translation() - wa.translation()) < 0.0) n = -n;
    out.normal = n;
  }
  out.distance = core - a.radius - b.radius;
  out.point_a = ca + a.radius * out.normal;
  out.point_b = cb - b.radius * out.normal;
  out.method = DistanceMethod::kAnalytic;
  return out;
}

// ------------------------------------------------------------------------------ exact fallback

PartDistance exact_distance(const PreparedPart& a, const Eigen::Isometry3d& wa, const PreparedPart& b,
                            const Eigen::Isometry3d& wb) {
  std::vector<Eigen::Vector3d> ca, cb;
  ca.reserve(a.core_points.size());
  cb.reserve(b.core_points.size());
  for (const auto& p : a.core_points) ca.push_back(wa * p);
  for (const auto& p : b.core_points) cb.push_back(wb * p);
  PartDistance out;
  out.method = (a.approximation_error > 0.0 || b.approximation_error > 0.0) ? DistanceMethod::kApproximate
                                                                             : DistanceMethod::kExact;
  out.error_bound = a.approximation_error + b.approximation_error;
  // Separating axes first (cheap): when the cores intersect, the penetration depth is the
  // smallest overlap over the candidate axes (face normals of both, cross products of edge
  // pairs), which contain every facet normal of the Minkowski difference.
  std::vector<Eigen::Vector3d> axes;
  for (const auto& n : a.face_normals) axes.push_back(wa.linear() * n);
  for (const auto& n : b.face_normals) axes.push_back(wb.linear() * n);
  for (const auto& ea : a.edge_dirs) {
    for (const auto& eb : b.edge_dirs) {
      const Eigen::Vector3d c = (wa.linear() * ea).cross(wb.linear() * eb);
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  if (axes.empty()) axes.push_back((wb.translation() - wa.translation()).norm() > 1e-12
                                       ? Eigen::Vector3d((wb.translation() - wa.translation()).normalized())
                                       : Eigen::Vector3d::UnitZ());
  auto support = [](const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& u) {
    double m = -std::numeric_limits<double>::infinity();
    for (const auto& p : pts) m = std::max(m, u.dot(p));
    return m;
  };
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_axis = axes.front();
  for (const auto& axis : axes) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d u = sign * axis;
      const double overlap = support(ca, u) + support(cb, -u);
      if (overlap < best) best = overlap, best_axis = u;
    }
  }
  if (best < -kTouching) {
    // Some axis separates the cores by more than a touching gap: the exact distance needs CGAL.
    // (Resting contact, |best| <= kTouching, keeps the separating-axis answer: it is within
    // kTouching of the truth and avoids the slow exact solver on every query.)
    Eigen::Vector3d qa, qb;
    const double s = exact_hull_distance(ca, cb, &qa, &qb);
    if (s > 1e-12) {
      out.normal = (qb - qa) / s;
      out.distance = s - a.core_radius - b.core_radius;
      out.point_a = qa + a.core_radius * out.normal;
      out.point_b = qb - b.core_radius * out.normal;
      return out;
    }
  }
  out.normal = best_axis;
  const double core_distance = -best;
  out.distance = core_distance - a.core_radius - b.core_radius;
  // Witnesses: the contact features are the cores' support sets along n (A) and -n (B). A
  // vertex on either side fixes the pair; two edges meet at their closest points. This choice
  // makes the pose gradient exact for vertex-face and edge-edge contacts.
  const double feature_tol = 1e-9 * (1.0 + std::abs(best));
  auto support_set = [&](const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& u) {
    std::vector<Eigen::Vector3d> set;
    const double top = support(pts, u);
    for (const auto& p : pts) {
      if (u.dot(p) >= top - feature_tol) set.push_back(p);
    }
    return set;
  };
  const auto fa = support_set(ca, best_axis), fb = support_set(cb, -best_axis);
  Eigen::Vector3d qa, qb;  // core witnesses, qb - qa = core_distance * n
  if (fa.size() == 1) {
    qa = fa.front();
    qb = qa + core_distance * best_axis;
  } else if (fb.size() == 1) {
    qb = fb.front();
    qa = qb - core_distance * best_axis;
  } else if (fa.size() == 2 && fb.size() == 2) {
    double s_param, t_param;
    closest_segment_points(fa[0], fa[1] - fa[0], fb[0], fb[1] - fb[0], &s_param, &t_param);
    const Eigen::Vector3d pa = fa[0] + s_param * (fa[1] - fa[0]), pb = fb[0] + t_param * (fb[1] - fb[0]);
    // Both lie on their support planes; centre them so that the pair is exactly along n.
    const Eigen::Vector3d mid = 0.5 * (pa + pb);
    qa = mid - 0.5 * core_distance * best_axis;
    qb = mid + 0.5 * core_distance * best_axis;
  } else {
    // Face contact (degenerate for the gradient): the centroid of B's face.
    qb = Eigen::Vector3d::Zero();
    for (const auto& p : fb) qb += p / static_cast<double>(fb.size());
    qa = qb - core_distance * best_axis;
  }
  out.point_a = qa + a.core_radius * out.normal;
  out.point_b = qb - b.core_radius * out.normal;
  return out;
}

// ------------------------------------------------------------------------------------- FCL

bool fcl_distance(const PreparedPart& a, const Eigen::Isometry3d& wa, const PreparedPart& b,
                  const Eigen::Isometry3d& wb, PartDistance* out, fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
  // Signed distance stays off: FCL 0.7's EPA can fail an assert() inside libccd_extension
  // (ComputeVisiblePatch) and abort the process. GJK only detects the overlap; the depth comes
  // from the separating-axis computation.
  fcl::DistanceRequestd request(true, false);
  request.gjk_solver_type = solver;
  request.distance_tolerance = 1e-12;
  if (!a.fcl || !b.fcl) return false;
  fcl::DistanceResultd result;
  try {
    fcl::distance(a.fcl.get(), wa, b.fcl.get(), wb, request, result);
  } catch (const std::exception&) {
    return false;
  }
  out->distance = result.min_distance;
  out->point_a = result.nearest_points[0];
  out->point_b = result.nearest_points[1];
  out->method = DistanceMethod::kFcl;
  const Eigen::Vector3d diff = out->point_b - out->point_a;
  if (!std::isfinite(out->distance) || !out->point_a.allFinite() || !out->point_b.allFinite()) return false;
  out->normal = std::abs(out->distance) > kTouching ? Eigen::Vector3d(diff / out->distance) : Eigen::Vector3d::UnitZ();
  return true;
}

// Accepts an FCL answer only when it is consistent with the support functions of both parts:
// the normal it implies must separate (or overlap) them by exactly the reported amount.
bool fcl_answer_consistent(const PreparedPart& a, const Eigen::Isometry3d& wa, const PreparedPart& b,
                           const Eigen::Isometry3d& wb, const PartDistance& r, double tol) {
  const double d = r.distance;
  if (std::abs(d) <= kTouching) return false;  // normal undefined: let the exact path decide
  const Eigen::Vector3d diff = r.point_b - r.point_a;
  if (std::abs(diff.norm() - std::abs(d)) > tol) return false;
  const Eigen::Vector3d& n = r.normal;
  const double ha = world_support(a, wa, n), hb = world_support(b, wb, -n);
  // Witnesses on the supporting planes...
  if (std::abs(n.dot(r.point_a) - ha) > tol || std::abs(-n.dot(r.point_b) - hb) > tol) return false;
  // ...which are `d` apart along n (a gap when separated, an overlap when penetrating).
  const double along = -hb - ha;
  return std::abs(along - d) <= tol;
}

}  // namespace

PartDistance part_distance(const PreparedPart& a, const Eigen::Isometry3d& world_a, const PreparedPart& b,
                           const Eigen::Isometry3d& world_b, const DistanceOptions& options) {
  using Mode = DistanceOptions::Mode;
  if (options.mode == Mode::kExactOnly) return exact_distance(a, world_a, b, world_b);
  if (options.mode == Mode::kFclOnly) {
    PartDistance out;
    if (!fcl_distance(a, world_a, b, world_b, &out)) out.fcl_rejected = true;
    out.point_a += a.core_radius * out.normal;
    out.point_b -= b.core_radius * out.normal;
    out.distance -= a.core_radius + b.core_radius;
    return out;
  }
  const bool round_a = a.kind != PreparedPart::Kind::kOther, round_b = b.kind != PreparedPart::Kind::kOther;
  if (round_a && round_b) return analytic_distance(a, world_a, b, world_b);
  PartDistance out;
  const bool answered = fcl_distance(a, world_a, b, world_b, &out);
  if (answered && out.distance > kTouching &&
      fcl_answer_consistent(a, world_a, b, world_b, out, options.check_tolerance)) {
    // Sweep the cores by their radii (exact: the distance of sphere-swept sets shifts by r).
    out.point_a += a.core_radius * out.normal;
    out.point_b -= b.core_radius * out.normal;
    out.distance -= a.core_radius + b.core_radius;
    return out;
  }
  if (answered && out.distance > kTouching) {
    // libccd's GJK sometimes stops early on parallel faces (an error of millimetres); FCL's own
    // GJK usually gets those right and is far cheaper than the exact solver.
    PartDistance second;
    if (fcl_distance(a, world_a, b, world_b, &second, fcl::GST_INDEP) && second.distance > kTouching &&
        fcl_answer_consistent(a, world_a, b, world_b, second, options.check_tolerance)) {
      second.point_a += a.core_radius * second.normal;
      second.point_b -= b.core_radius * second.normal;
      second.distance -= a.core_radius + b.core_radius;
      second.fcl_rejected = true;
      return second;
    }
  }
  PartDistance exact = exact_distance(a, world_a, b, world_b);
  // A reported overlap (distance <= 0) is FCL's normal answer, not a failure.
  exact.fcl_rejected = !(answered && out.distance <= 0.0 && exact.distance < 0.0);
  return exact;
}

void fill_gradients(const Eigen::Isometry3d& pose_a, const Eigen::Isometry3d& pose_b, DistanceResult* r) {
  const Eigen::Vector3d& n = r->normal;
  r->gradient_b.head<3>() = n;
  r->gradient_b.tail<3>() = (r->point_b - pose_b.translation()).cross(n);
  r->gradient_a.head<3>() = -n;
  r->gradient_a.tail<3>() = -(r->point_a - pose_a.translation()).cross(n);
}

}  // namespace detail

const char* to_string(DistanceMethod method) {
  switch (method) {
    case DistanceMethod::kAnalytic: return "analytic";
    case DistanceMethod::kFcl: return "fcl";
    case DistanceMethod::kExact: return "exact";
    case DistanceMethod::kApproximate: return "approximate";
  }
  return "?";
}

DistanceShape::DistanceShape(ShapePtr shape) : shape_(std::move(shape)) {
  DVR_DEMAND(shape_ != nullptr, "DistanceShape needs a shape");
  auto impl = std::make_shared<Impl>();
  if (shape_->is_compound()) {
    for (const auto& part : shape_->parts()) impl->parts.push_back(detail::prepare_part(*part.shape, part.pose));
  } else {
    impl->parts.push_back(detail::prepare_part(*shape_, Eigen::Isometry3d::Identity()));
  }
  impl_ = std::move(impl);
}

DistanceShape::~DistanceShape() = default;
DistanceShape::DistanceShape(const DistanceShape&) = default;
DistanceShape& DistanceShape::operator=(const DistanceShape&) = default;

DistanceResult signed_distance(const DistanceShape& a, const Eigen::Isometry3d& pose_a, const DistanceShape& b,
                               const Eigen::Isometry3d& pose_b, const DistanceOptions& options) {
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  const auto& parts_a = a.impl().parts;
  const auto& parts_b = b.impl().parts;
  for (std::size_t i = 0; i < parts_a.size(); ++i) {
    const Eigen::Isometry3d wa = pose_a * parts_a[i].pose;
    for (std::size_t j = 0; j < parts_b.size(); ++j) {
      const Eigen::Isometry3d wb = pose_b * parts_b[j].pose;
      const detail::PartDistance r = detail::part_distance(parts_a[i], wa, parts_b[j], wb, options);
      if (r.distance < best.distance || (i == 0 && j == 0)) {
        best.distance = r.distance;
        best.point_a = r.point_a;
        best.point_b = r.point_b;
        best.normal = r.normal;
        best.method = r.method;
        best.fcl_rejected = r.fcl_rejected;
        best.error_bound = r.error_bound;
        best.part_a = a.shape().is_compound() ? static_cast<int>(i) : -1;
        best.part_b = b.shape().is_compound() ? static_cast<int>(j) : -1;
      }
    }
  }
  detail::fill_gradients(pose_a, pose_b, &best);
  return best;
}

DistanceResult signed_distance(const ShapePtr& a, const Eigen::Isometry3d& pose_a, const ShapePtr& b,
                               const Eigen::Isometry3d& pose_b, const DistanceOptions& options) {
  return signed_distance(DistanceShape(a), pose_a, DistanceShape(b), pose_b, options);
}

}  // namespace dvr::geometry
