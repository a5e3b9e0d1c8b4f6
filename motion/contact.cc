#include "motion/contact.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "geometry/distance.h"

namespace dvr::motion {
namespace {

// Radius of the probe sphere standing for the PoA in point-to-shape distances: the distance
// of a point is that of the sphere plus its radius (exact, the sphere being a Minkowski ball).
constexpr double kProbeRadius = 1e-3;
// Components of a unit normal closer than this count as equal when choosing tangents.
constexpr double kTieTolerance = 1e-6;

void ensure_scratch(Eigen::MatrixXd& m, int rows, int max_coordinates) {
  if (m.rows() != rows || m.cols() < max_coordinates) m.setZero(rows, std::max(max_coordinates, 1));
}

inline auto tree_cols(Eigen::MatrixXd& m, const SliceState& s) { return m.leftCols(s.num_coordinates()); }

// Signed distance from world point p to `shape` (on a frame at `frame_pose`) through `probe`, a
// sphere of radius kProbeRadius: the result's distance is the probe's, point_a the witness on the
// shape, normal from the shape towards p.
geometry::DistanceResult probe_distance(const CollisionShape& shape, const Eigen::Isometry3d& frame_pose,
                                        const geometry::DistanceShape& probe, const Eigen::Vector3d& p) {
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = p;
  return geometry::signed_distance(shape.shape, frame_pose * shape.pose, probe, at);
}

// A feature of one contact's variables in one state; `reads_point` / `reads_force` give the
// contact columns every row may depend on.
class ContactFeatureBase : public Feature {
 public:
  ContactFeatureBase(std::string name, int contact, bool reads_point, bool reads_force)
      : name_(std::move(name)), contact_(contact), point_(reads_point), force_(reads_force) {
    DVR_DEMAND(contact >= 0, name_ << ": contact index " << contact);
  }
  std::string name() const override { return name_; }
  void contact_dependencies(const SliceState& state, int, int, std::vector<int>& vars) const override {
    for (int d = point_ ? 0 : 3; d < (force_ ? 6 : 3); ++d) vars.push_back(contact_index(contact_, d));
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    evaluate_contacts(states, y, J, nullptr);
  }

 protected:
  Eigen::Vector3d point(const SliceState& s) const { return values(s, 0); }
  Eigen::Vector3d force(const SliceState& s) const { return values(s, 3); }
  Eigen::Vector3d values(const SliceState& s, int offset) const {
    DVR_DEMAND(contact_index(contact_, 5) < s.num_contact_variables(),
               name_ << ": contact " << contact_ << " not declared (" << s.num_contact_variables() / 6 << " contacts)");
    DVR_DEMAND(offset < 3 || s.forces_valid, name_ << ": forces read before ensure_forward()");
    return s.contact.segment<3>(contact_index(contact_, offset));
  }

  std::string name_;
  int contact_;
  bool point_, force_;
};

// p or f itself (offset 0 or 3 into the contact's variables).
class ContactVectorFeature final : public ContactFeatureBase {
 public:
  ContactVectorFeature(std::string name, int contact, bool force)
      : ContactFeatureBase(std::move(name), contact, !force, force), offset_(force ? 3 : 0) {}
  int dim() const override { return 3; }
  void dependencies(const SliceState&, int, int, std::vector<int>&) const override {}
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    if (offset_ != 0) states[0]->ensure_forward();  // a force along a normal follows B's pose
    const Eigen::Vector3d v = offset_ == 0 ? point(*states[0]) : force(*states[0]);
    for (int i = 0; i < 3; ++i) {
      y[i] = v[i];
      if (Jc) (*Jc[0])(i, contact_index(contact_, offset_ + i)) = 1.0;
    }
  }

 private:
  int offset_;
};

// Rows A p_local + b, p_local = R^T (p - o) the PoA in `frame`'s coordinates. Jacobian:
// d p_local = R^T (dp - J_body dq), J_body the position Jacobian of the frame's body point at p.
class PointInFrameFeature final : public ContactFeatureBase {
 public:
  PointInFrameFeature(std::string name, int contact, int frame, Eigen::MatrixXd A, Eigen::VectorXd b,
                      std::vector<std::string> row_names)
      : ContactFeatureBase(std::move(name), contact, true, false),
        frame_(frame), A_(std::move(A)), b_(std::move(b)), row_names_(std::move(row_names)) {}
  int dim() const override { return static_cast<int>(A_.rows()); }
  std::string row_name(int row) const override {
    return row_names_.empty() ? Feature::row_name(row) : name_ + "[" + row_names_[static_cast<std::size_t>(row)] + "]";
  }
  std::vector<int> frames(int, int) const override { return {frame_}; }
  void reserve(int n) override { ensure_scratch(jb_, 3, n); }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    const Eigen::Isometry3d& pose = s.tree.pose(frame_);
    const Eigen::Vector3d p = point(s);
    const Eigen::Vector3d local = pose.inverse(Eigen::Isometry) * p;
    Eigen::Map<Eigen::VectorXd>(y, dim()).noalias() = A_ * local + b_;
    if (!J) return;
    const Eigen::Matrix<double, Eigen::Dynamic, 3> AR = A_ * pose.linear().transpose();
    auto jb = tree_cols(jb_, s);
    s.tree.position_jacobian(frame_, local, jb);
    J[0]->noalias() = -AR * jb;
    if (Jc) Jc[0]->middleCols<3>(contact_index(contact_, 0)) = AR;
  }

 private:
  int frame_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  std::vector<std::string> row_names_;
  Eigen::MatrixXd jb_;
};

// Signed distance from the PoA to a shape, through a probe sphere: d = d(shape, probe) + r.
// Gradient: n . (dp - J_body(witness) dq), n the outward normal (from the shape to the PoA).
class SurfaceDistanceFeature final : public ContactFeatureBase {
 public:
  SurfaceDistanceFeature(std::string name, int contact, const CollisionShape& shape)
      : ContactFeatureBase(std::move(name), contact, true, false),
        shape_(shape), probe_(geometry::make_sphere(kProbeRadius)) {}
  int dim() const override { return 1; }
  std::vector<int> frames(int, int) const override { return {shape_.frame}; }
  void reserve(int n) override { ensure_scratch(jb_, 3, n); }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    const Eigen::Isometry3d& pose = s.tree.pose(shape_.frame);
    const geometry::DistanceResult r = probe_distance(shape_, pose, probe_, point(s));
    y[0] = r.distance + kProbeRadius;
    if (!J) return;
    auto jb = tree_cols(jb_, s);
    s.tree.position_jacobian(shape_.frame, pose.inverse(Eigen::Isometry) * r.point_a, jb);
    J[0]->row(0).noalias() = -r.normal.transpose() * jb;
    if (Jc) Jc[0]->block<1, 3>(0, contact_index(contact_, 0)) = r.normal.transpose();
  }

 private:
  CollisionShape shape_;
  geometry::DistanceShape probe_;
  Eigen::MatrixXd jb_;
};

// Rows a_k . f with axes a_k fixed in the frame of B (a_w = R a_k): the outward normal (push,
// negated normal component into B) or two tangents. Jacobian: a_w . df + (a_w x f) . w, w = J_rot dq.
// Without a face the axes follow the face nearest to p, with zero derivative in p (the path
// problem loads every variable of a state, declared dependencies or not).
class ForceAxesFeature final : public ContactFeatureBase {
 public:
  ForceAxesFeature(std::string name, int contact, const CollisionShape& shape, const std::optional<ContactFace>& face,
                   bool tangential)
      : ContactFeatureBase(std::move(name), contact, false, true),
        shape_(shape), face_(face), tangential_(tangential), probe_(geometry::make_sphere(kProbeRadius)) {}
  int dim() const override { return tangential_ ? 2 : 1; }
  std::vector<int> frames(int, int) const override { return {shape_.frame}; }
  void reserve(int n) override { ensure_scratch(jw_, 3, n); }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    const Eigen::Isometry3d& pose = s.tree.pose(shape_.frame);
    Eigen::Vector3d n, t1, t2;  // frame coordinates
    if (face_) {
      n = face_->normal;
      t1 = face_->u;
      t2 = face_->v();
    } else {
      n = pose.linear().transpose() * probe_distance(shape_, pose, probe_, point(s)).normal;
      // The first axis least aligned with n, ties (within the normal's accuracy) to the lower
      // index, so that a face normal keeps its tangents under tiny perturbations.
      const Eigen::Vector3d m = n.cwiseAbs();
      const double least = m.minCoeff();
      int e = 0;
      while (m[e] > least + kTieTolerance) ++e;
      t1 = n.cross(Eigen::Vector3d::Unit(e)).normalized();
      t2 = n.cross(t1);
    }
    const Eigen::Vector3d f = force(s);
    const Eigen::Vector3d axes[2] = {tangential_ ? t1 : n, t2};
    auto jw = tree_cols(jw_, s);
    if (J) s.tree.rotation_jacobian(shape_.frame, jw);
    for (int k = 0; k < dim(); ++k) {
      const Eigen::Vector3d a = pose.linear() * axes[k];
      y[k] = a.dot(f);
      if (!J) continue;
      J[0]->row(k).noalias() = a.cross(f).transpose() * jw;
      if (Jc) Jc[0]->block<1, 3>(k, contact_index(contact_, 3)) = a.transpose();
    }
  }

 private:
  CollisionShape shape_;
  std::optional<ContactFace> face_;
  bool tangential_;
  geometry::DistanceShape probe_;
  Eigen::MatrixXd jw_;
};

}  // namespace

ContactFace side_face(const geometry::Shape& shape, int index, const Eigen::Isometry3d& shape_pose) {
  const std::vector<geometry::SideFace> faces = shape.side_faces();
  if (faces.empty()) {
    throw core::InputError({"", 0, 0, "face"}, "a " + shape.type() + " has no side faces");
  }
  if (index < 0 || index >= static_cast<int>(faces.size())) {
    throw core::InputError({"", 0, 0, "face"}, "side face " + std::to_string(index) + " of a " + shape.type() +
                                                   " with " + std::to_string(faces.size()) + " faces");
  }
  const geometry::SideFace& sf = faces[static_cast<std::size_t>(index)];
  const Eigen::Vector2d edge = sf.b - sf.a;
  ContactFace face;
  const Eigen::Vector2d mid = 0.5 * (sf.a + sf.b);
  face.center = shape_pose * Eigen::Vector3d(mid.x(), mid.y(), 0.0);
  face.normal = shape_pose.linear() * Eigen::Vector3d(sf.normal.x(), sf.normal.y(), 0.0);
  face.u = shape_pose.linear() * Eigen::Vector3d(edge.x(), edge.y(), 0.0).normalized();
  face.half = Eigen::Vector2d(0.5 * edge.norm(), 0.5 * shape.height());
  return face;
}

CollisionShape frame_shape(const geometry::KinematicTree& tree, int frame) {
  const geometry::Frame& f = tree.frame(frame);
  if (f.shapes.empty()) throw core::InputError({"", 0, 0, "contacts"}, "frame '" + f.name + "' has no shape");
  const geometry::AttachedShape& s = f.shapes.front();
  return CollisionShape{f.name + "/" + s.name, frame, geometry::DistanceShape(s.shape), s.pose};
}

FeaturePtr contact_point(std::string name, int contact) {
  return std::make_shared<ContactVectorFeature>(std::move(name), contact, false);
}

FeaturePtr contact_force(std::string name, int contact) {
  return std::make_shared<ContactVectorFeature>(std::move(name), contact, true);
}

FeaturePtr contact_point_relative(std::string name, int contact, int frame) {
  return std::make_shared<PointInFrameFeature>(std::move(name), contact, frame, Eigen::MatrixXd::Identity(3, 3),
                                               Eigen::VectorXd::Zero(3), std::vector<std::string>{});
}

FeaturePtr contact_surface_distance(std::string name, int contact, const CollisionShape& shape) {
  return std::make_shared<SurfaceDistanceFeature>(std::move(name), contact, shape);
}

FeaturePtr contact_face(std::string name, int contact, int frame, const ContactFace& face, double margin) {
  DVR_DEMAND(std::abs(face.normal.norm() - 1.0) < 1e-9 && std::abs(face.u.norm() - 1.0) < 1e-9 &&
                 std::abs(face.normal.dot(face.u)) < 1e-9,
             name << ": face normal and u must be orthonormal");
  const Eigen::Vector3d n = face.normal, u = face.u, v = face.v();
  Eigen::MatrixXd A(5, 3);
  A.row(0) = n.transpose();
  A.row(1) = u.transpose();
  A.row(2) = -u.transpose();
  A.row(3) = v.transpose();
  A.row(4) = -v.transpose();
  Eigen::VectorXd b = -A * face.center;
  b[1] += -face.half.x() + margin;
  b[2] += -face.half.x() + margin;
  b[3] += -face.half.y() + margin;
  b[4] += -face.half.y() + margin;
  return std::make_shared<PointInFrameFeature>(std::move(name), contact, frame, std::move(A), std::move(b),
                                               std::vector<std::string>{"plane", "+u", "-u", "+v", "-v"});
}

FeaturePtr contact_push(std::string name, int contact, const CollisionShape& shape,
                        const std::optional<ContactFace>& face) {
  return std::make_shared<ForceAxesFeature>(std::move(name), contact, shape, face, false);
}

FeaturePtr contact_tangential(std::string name, int contact, const CollisionShape& shape,
                              const std::optional<ContactFace>& face) {
  return std::make_shared<ForceAxesFeature>(std::move(name), contact, shape, face, true);
}

}  // namespace dvr::motion
