#include "motion/features.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace dvr::motion {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Columns of a scratch matrix matching a tree (Ref-compatible block).
inline auto cols(Eigen::MatrixXd& m, const SliceState& s) {
  return m.leftCols(s.num_coordinates());
}

inline Eigen::Map<Eigen::Vector3d> vec3(double* y) { return Eigen::Map<Eigen::Vector3d>(y); }

void ensure_cols(Eigen::MatrixXd& m, int rows, int max_coordinates) {
  if (m.rows() != rows || m.cols() < max_coordinates) m.setZero(rows, std::max(max_coordinates, 1));
}

class JointStateFeature final : public Feature {
 public:
  explicit JointStateFeature(int n) : n_(n) {}
  std::string name() const override { return "q"; }
  int dim() const override { return n_; }
  void dependencies(const SliceState& state, int, int row, std::vector<int>& coords) const override {
    coords.push_back(state.active[static_cast<std::size_t>(row)]);
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    const SliceState& s = *states[0];
    DVR_DEMAND(static_cast<int>(s.active.size()) == n_, "joint state of " << n_ << " joints, slice has " << s.active.size());
    for (int j = 0; j < n_; ++j) {
      y[j] = s.q[s.active[j]];
      if (J) (*J[0])(j, s.active[j]) = 1.0;
    }
  }

 private:
  int n_;
};

class FramePositionFeature final : public Feature {
 public:
  FramePositionFeature(std::string name, int frame, const Eigen::Vector3d& point)
      : name_(std::move(name)), frame_(frame), point_(point) {}
  std::string name() const override { return name_; }
  int dim() const override { return 3; }
  std::vector<int> frames(int, int) const override { return {frame_}; }
  void reserve(int n) override { ensure_cols(jp_, 3, n); }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    vec3(y) = s.tree.pose(frame_) * point_;
    if (J) s.tree.position_jacobian(frame_, point_, *J[0]);
  }

 private:
  std::string name_;
  int frame_;
  Eigen::Vector3d point_;
  Eigen::MatrixXd jp_;
};

class PositionDifferenceFeature final : public Feature {
 public:
  PositionDifferenceFeature(std::string name, int a, int b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb)
      : name_(std::move(name)), a_(a), b_(b), pa_(pa), pb_(pb) {}
  std::string name() const override { return name_; }
  int dim() const override { return 3; }
  std::vector<int> frames(int, int) const override { return {a_, b_}; }
  void reserve(int n) override { ensure_cols(jb_, 3, n); }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    vec3(y) = s.tree.pose(a_) * pa_ - s.tree.pose(b_) * pb_;
    if (J) {
      s.tree.position_jacobian(a_, pa_, *J[0]);
      s.tree.position_jacobian(b_, pb_, cols(jb_, s));
      *J[0] -= cols(jb_, s);
    }
  }

 private:
  std::string name_;
  int a_, b_;
  Eigen::Vector3d pa_, pb_;
  Eigen::MatrixXd jb_;
};

// R_ref^T (p - p_ref) and its Jacobian R^T (J_p - J_ref + [d]x J_rot_ref).
class RelativePositionFeature : public Feature {
 public:
  RelativePositionFeature(std::string name, int frame, int reference, const Eigen::Vector3d& point)
      : name_(std::move(name)), frame_(frame), ref_(reference), point_(point) {}
  std::string name() const override { return name_; }
  int dim() const override { return 3; }
  std::vector<int> frames(int, int) const override { return {frame_, ref_}; }
  void reserve(int n) override {
    ensure_cols(jp_, 3, n);
    ensure_cols(jr_, 3, n);
    ensure_cols(jw_, 3, n);
  }
  // Writes the relative position to rel and (when J) its Jacobian to jp_.
  void relative(SliceState& s, Eigen::Vector3d& rel, bool with_jacobian) {
    s.ensure_forward();
    const Eigen::Isometry3d& ref = s.tree.pose(ref_);
    const Eigen::Vector3d d = s.tree.pose(frame_) * point_ - ref.translation();
    rel = ref.linear().transpose() * d;
    if (!with_jacobian) return;
    auto jp = cols(jp_, s);
    auto jr = cols(jr_, s);
    auto jw = cols(jw_, s);
    s.tree.position_jacobian(frame_, point_, jp);
    s.tree.position_jacobian(ref_, Eigen::Vector3d::Zero(), jr);
    s.tree.rotation_jacobian(ref_, jw);
    jp -= jr;
    jp.noalias() += skew(d) * jw;
    jr.noalias() = ref.linear().transpose() * jp;
    jp = jr;
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    Eigen::Vector3d rel;
    relative(*states[0], rel, J != nullptr);
    vec3(y) = rel;
    if (J) *J[0] = cols(jp_, *states[0]);
  }

 protected:
  std::string name_;
  int frame_, ref_;
  Eigen::Vector3d point_;
  Eigen::MatrixXd jp_, jr_, jw_;
};

class InsideBoxFeature final : public RelativePositionFeature {
 public:
  InsideBoxFeature(std::string name, int frame, const Eigen::Vector3d& point, int box_frame,
                   const Eigen::Vector3d& center, const Eigen::Vector3d& half, double margin, std::vector<int> axes)
      : RelativePositionFeature(std::move(name), frame, box_frame, point),
        center_(center), half_(half), margin_(margin), axes_(std::move(axes)) {
    for (int a : axes_) DVR_DEMAND(a >= 0 && a < 3, "inside_box axis " << a);
  }
  int dim() const override { return 2 * static_cast<int>(axes_.size()); }
  std::string row_name(int row) const override {
    static const char* kAxis[] = {"x", "y", "z"};
    return name_ + "[" + (row % 2 == 0 ? "+" : "-") + kAxis[axes_[row / 2]] + "]";
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& s = *states[0];
    Eigen::Vector3d rel;
    relative(s, rel, J != nullptr);
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      const int a = axes_[i];
      const double c = rel[a] - center_[a];
      y[2 * i] = c - half_[a] + margin_;
      y[2 * i + 1] = -c - half_[a] + margin_;
      if (J) {
        J[0]->row(2 * i) = cols(jp_, s).row(a);
        J[0]->row(2 * i + 1) = -cols(jp_, s).row(a);
      }
    }
  }

 private:
  Eigen::Vector3d center_, half_;
  double margin_;
  std::vector<int> axes_;
};

class AxisAlignmentFeature final : public Feature {
 public:
  AxisAlignmentFeature(std::string name, int a, const Eigen::Vector3d& axis_a, int b, const Eigen::Vector3d& axis_b)
      : name_(std::move(name)), a_(a), b_(b), axis_a_(axis_a), axis_b_(axis_b) {}
  std::string name() const override { return name_; }
  int dim() const override { return 1; }
  std::vector<int> frames(int, int) const override { return {a_, b_}; }
  void reserve(int n) override {
    ensure_cols(ja_, 3, n);
    ensure_cols(jb_, 3, n);
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    const Eigen::Vector3d u = s.tree.pose(a_).linear() * axis_a_;
    const Eigen::Vector3d v = s.tree.pose(b_).linear() * axis_b_;
    y[0] = u.dot(v);
    if (J) {
      auto ja = cols(ja_, s);
      auto jb = cols(jb_, s);
      s.tree.axis_jacobian(a_, axis_a_, ja);
      s.tree.axis_jacobian(b_, axis_b_, jb);
      J[0]->row(0).noalias() = v.transpose() * ja + u.transpose() * jb;
    }
  }

 private:
  std::string name_;
  int a_, b_;
  Eigen::Vector3d axis_a_, axis_b_;
  Eigen::MatrixXd ja_, jb_;
};

// A feature comparing frame a (read in slice state sa) with frame b (state sb), states 0 or 1:
// the bookkeeping shared by the pose-equality and rotation-trace features.
class FramePairFeature : public Feature {
 public:
  FramePairFeature(std::string name, int a, int b, int sa, int sb)
      : name_(std::move(name)), a_(a), b_(b), sa_(sa), sb_(sb) {
    DVR_DEMAND(sa >= 0 && sb >= 0 && sa <= 1 && sb <= 1, name_ << ": states " << sa << ", " << sb);
  }
  std::string name() const override { return name_; }
  int num_states() const override { return std::max(sa_, sb_) + 1; }
  std::vector<int> frames(int s, int) const override {
    std::vector<int> out;
    if (s == sa_) out.push_back(a_);
    if (s == sb_) out.push_back(b_);
    return out;
  }

 protected:
  std::string name_;
  int a_, b_, sa_, sb_;
};

class PoseEqualityFeature final : public FramePairFeature {
 public:
  using FramePairFeature::FramePairFeature;
  int dim() const override { return 6; }
  std::string row_name(int row) const override {
    static const char* kRow[] = {"x", "y", "z", "rx", "ry", "rz"};
    return name_ + "[" + kRow[row] + "]";
  }
  void reserve(int n) override {
    ensure_cols(jp_, 3, n);
    ensure_cols(jw_, 3, n);
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& A = *states[sa_];
    SliceState& B = *states[sb_];
    A.ensure_forward();
    B.ensure_forward();
    const Eigen::Isometry3d& pa = A.tree.pose(a_);
    const Eigen::Isometry3d& pb = B.tree.pose(b_);
    vec3(y) = pa.translation() - pb.translation();
    // World rotation from b to a as a unit quaternion with w >= 0: 2 q_vec = 2 sin(angle / 2)
    // axis vanishes only when the rotations agree (0.5 sum a_i x b_i = sin(angle) axis would
    // also vanish at a half turn, a spurious solution optimizers do find).
    const Eigen::Matrix3d r = pa.linear() * pb.linear().transpose();
    Eigen::Quaterniond q(r);
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    vec3(y + 3) = 2.0 * q.vec();
    if (!J) return;
    // R turns with the world angular velocity omega_a - R omega_b, and a left increment omega
    // changes 2 q_vec by (w I - [v]x) omega.
    const Eigen::Matrix3d m = q.w() * Eigen::Matrix3d::Identity() - skew(q.vec());
    add_block(A, a_, 1.0, m, *J[sa_]);
    add_block(B, b_, -1.0, -m * r, *J[sb_]);
  }

 private:
  void add_block(SliceState& s, int frame, double sign, const Eigen::Matrix3d& m, Eigen::MatrixXd& out) {
    auto jp = cols(jp_, s);
    auto jw = cols(jw_, s);
    s.tree.position_jacobian(frame, Eigen::Vector3d::Zero(), jp);
    s.tree.rotation_jacobian(frame, jw);
    out.topRows<3>() += sign * jp;
    out.bottomRows<3>().noalias() += m * jw;
  }
  Eigen::MatrixXd jp_, jw_;
};

// trace(R_a^T R_b) = sum_i a_i . b_i = 1 + 2 cos(angle between the rotations). Its gradient is
// 2 e^T (w_a - w_b) with e = 0.5 sum_i a_i x b_i (a rotation error that also vanishes at a half
// turn, which is why pose equality uses the quaternion form instead).
class RotationTraceFeature final : public FramePairFeature {
 public:
  using FramePairFeature::FramePairFeature;
  int dim() const override { return 1; }
  void reserve(int n) override { ensure_cols(jw_, 3, n); }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& A = *states[sa_];
    SliceState& B = *states[sb_];
    A.ensure_forward();
    B.ensure_forward();
    const Eigen::Matrix3d& ra = A.tree.pose(a_).linear();
    const Eigen::Matrix3d& rb = B.tree.pose(b_).linear();
    y[0] = (ra.transpose() * rb).trace();
    if (!J) return;
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) e += ra.col(i).cross(rb.col(i));
    auto jw = cols(jw_, A);
    A.tree.rotation_jacobian(a_, jw);
    J[sa_]->row(0).noalias() += e.transpose() * jw;
    auto jwb = cols(jw_, B);
    B.tree.rotation_jacobian(b_, jwb);
    J[sb_]->row(0).noalias() -= e.transpose() * jwb;
  }

 private:
  Eigen::MatrixXd jw_;
};

class NegativeDistanceFeature final : public Feature {
 public:
  NegativeDistanceFeature(std::string name, int fa, geometry::DistanceShape sa, const Eigen::Isometry3d& pa, int fb,
                          geometry::DistanceShape sb, const Eigen::Isometry3d& pb)
      : name_(std::move(name)), fa_(fa), fb_(fb), sa_(std::move(sa)), sb_(std::move(sb)), pa_(pa), pb_(pb) {}
  std::string name() const override { return name_; }
  int dim() const override { return 1; }
  std::vector<int> frames(int, int) const override { return {fa_, fb_}; }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    SliceState& s = *states[0];
    s.ensure_forward();
    const Eigen::Isometry3d& wa = s.tree.pose(fa_);
    const Eigen::Isometry3d& wb = s.tree.pose(fb_);
    const geometry::DistanceResult r = geometry::signed_distance(sa_, wa * pa_, sb_, wb * pb_);
    y[0] = -r.distance;
    if (!J) return;
    // -n^T (J_b - J_a), written along the two kinematic chains only.
    auto row = J[0]->row(0);
    row.setZero();
    s.tree.add_projected_position_jacobian(fa_, wa.inverse(Eigen::Isometry) * r.point_a, r.normal, 1.0, row);
    s.tree.add_projected_position_jacobian(fb_, wb.inverse(Eigen::Isometry) * r.point_b, r.normal, -1.0, row);
  }

 private:
  std::string name_;
  int fa_, fb_;
  geometry::DistanceShape sa_, sb_;
  Eigen::Isometry3d pa_, pb_;
};

class ConstantFeature final : public Feature {
 public:
  ConstantFeature(std::string name, double value) : name_(std::move(name)), value_(value) {}
  std::string name() const override { return name_; }
  int dim() const override { return 1; }
  void dependencies(const SliceState&, int, int, std::vector<int>&) const override {}
  void evaluate(SliceState* const*, double* y, Eigen::MatrixXd* const*) override { y[0] = value_; }

 private:
  std::string name_;
  double value_;
};

class DifferenceFeature final : public Feature {
 public:
  DifferenceFeature(FeaturePtr base, int order, double tau) : base_(std::move(base)), order_(order) {
    DVR_DEMAND(order == 1 || order == 2, "difference order " << order);
    DVR_DEMAND(base_->num_states() == 1, "difference of a multi-state feature " << base_->name());
    DVR_DEMAND(tau > 0.0, "tau " << tau);
    // Backward differences, oldest state first.
    if (order == 1) coefficients_ = {-1.0 / tau, 1.0 / tau};
    else coefficients_ = {1.0 / (tau * tau), -2.0 / (tau * tau), 1.0 / (tau * tau)};
    y_.resize(base_->dim());
  }
  std::string name() const override { return base_->name() + (order_ == 1 ? "_vel" : "_acc"); }
  int dim() const override { return base_->dim(); }
  int num_states() const override { return order_ + 1; }
  std::string row_name(int row) const override {
    const std::string b = base_->row_name(row);
    return b + (order_ == 1 ? "_vel" : "_acc");
  }
  void dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const override {
    base_->dependencies(state, 0, row, coords);
  }
  void contact_dependencies(const SliceState& state, int s, int row, std::vector<int>& vars) const override {
    base_->contact_dependencies(state, 0, row, vars);
  }
  void reserve(int n) override { base_->reserve(n); }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    evaluate_contacts(states, y, J, nullptr);
  }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    const int d = dim();
    std::fill(y, y + d, 0.0);
    for (int i = 0; i <= order_; ++i) {
      Eigen::MatrixXd* jac[1] = {J ? J[i] : nullptr};
      Eigen::MatrixXd* jac_c[1] = {Jc ? Jc[i] : nullptr};
      base_->evaluate_contacts(states + i, y_.data(), J ? jac : nullptr, J && Jc ? jac_c : nullptr);
      const double c = coefficients_[static_cast<std::size_t>(i)];
      for (int r = 0; r < d; ++r) y[r] += c * y_[r];
      if (J) *J[i] *= c;
      if (J && Jc) *Jc[i] *= c;
    }
  }

 private:
  FeaturePtr base_;
  int order_;
  std::vector<double> coefficients_;
  Eigen::VectorXd y_;
};

}  // namespace

std::string Feature::row_name(int row) const {
  if (dim() == 1) return name();
  return name() + "[" + std::to_string(row) + "]";
}

void Feature::dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const {
  for (int f : frames(s, row)) frame_dependencies(state.tree, f, coords);
}

void frame_dependencies(const geometry::KinematicTree& tree, int frame, std::vector<int>& coords) {
  const std::size_t begin = coords.size();
  auto add = [&](int c) {
    if (std::find(coords.begin() + static_cast<long>(begin), coords.end(), c) == coords.end()) coords.push_back(c);
  };
  for (int f = frame; f >= 0; f = tree.frame(f).parent) {
    const geometry::Frame& fr = tree.frame(f);
    for (int k = 0; k < fr.dof; ++k) add(fr.q_index + k);
    if (fr.mimic_source >= 0) add(fr.mimic_source);
    if (fr.parent < 0) break;
  }
}

FeaturePtr joint_state(int num_active) { return std::make_shared<JointStateFeature>(num_active); }
FeaturePtr frame_position(std::string name, int frame, const Eigen::Vector3d& point) {
  return std::make_shared<FramePositionFeature>(std::move(name), frame, point);
}
FeaturePtr position_difference(std::string name, int a, int b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
  return std::make_shared<PositionDifferenceFeature>(std::move(name), a, b, pa, pb);
}
FeaturePtr relative_position(std::string name, int frame, int reference, const Eigen::Vector3d& point) {
  return std::make_shared<RelativePositionFeature>(std::move(name), frame, reference, point);
}
FeaturePtr axis_alignment(std::string name, int a, const Eigen::Vector3d& axis_a, int b, const Eigen::Vector3d& axis_b) {
  return std::make_shared<AxisAlignmentFeature>(std::move(name), a, axis_a, b, axis_b);
}
FeaturePtr inside_box(std::string name, int frame, const Eigen::Vector3d& point, int box_frame,
                      const Eigen::Vector3d& center, const Eigen::Vector3d& half, double margin, std::vector<int> axes) {
  return std::make_shared<InsideBoxFeature>(std::move(name), frame, point, box_frame, center, half, margin,
                                            std::move(axes));
}
FeaturePtr above_region(std::string name, int object, int surface, const Eigen::Vector2d& center,
                        const Eigen::Vector2d& half, double margin) {
  return inside_box(std::move(name), object, Eigen::Vector3d::Zero(), surface, Eigen::Vector3d(center.x(), center.y(), 0.0),
                    Eigen::Vector3d(half.x(), half.y(), 0.0), margin, {0, 1});
}
FeaturePtr pose_equality(std::string name, int a, int b, int sa, int sb) {
  return std::make_shared<PoseEqualityFeature>(std::move(name), a, b, sa, sb);
}
FeaturePtr rotation_trace(std::string name, int a, int b, int sa, int sb) {
  return std::make_shared<RotationTraceFeature>(std::move(name), a, b, sa, sb);
}
FeaturePtr negative_distance(std::string name, int fa, geometry::DistanceShape sa, const Eigen::Isometry3d& pa, int fb,
                             geometry::DistanceShape sb, const Eigen::Isometry3d& pb) {
  return std::make_shared<NegativeDistanceFeature>(std::move(name), fa, std::move(sa), pa, fb, std::move(sb), pb);
}
FeaturePtr constant(std::string name, double value) { return std::make_shared<ConstantFeature>(std::move(name), value); }
FeaturePtr difference(FeaturePtr base, int order, double tau) {
  return std::make_shared<DifferenceFeature>(std::move(base), order, tau);
}

double aabb_distance(const geometry::Aabb& a, const geometry::Aabb& b) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, a.lo[i] - b.hi[i], b.lo[i] - a.hi[i]});
    s += gap * gap;
  }
  return std::sqrt(s);
}

CollisionFeature::CollisionFeature(std::string name, std::vector<CollisionShape> shapes,
                                   std::vector<std::pair<int, int>> pairs, double margin, double cutoff)
    : name_(std::move(name)), shapes_(std::move(shapes)), pairs_(std::move(pairs)), margin_(margin), cutoff_(cutoff) {
  DVR_DEMAND(cutoff > margin, "collision cut-off " << cutoff << " must exceed the margin " << margin);
  for (const auto& [i, j] : pairs_) {
    DVR_DEMAND(i >= 0 && j >= 0 && i < static_cast<int>(shapes_.size()) && j < static_cast<int>(shapes_.size()),
               "collision pair (" << i << ", " << j << ")");
  }
}

std::string CollisionFeature::row_name(int row) const {
  const auto& [i, j] = pairs_[static_cast<std::size_t>(row)];
  return name_ + "(" + shapes_[i].name + "," + shapes_[j].name + ")";
}

std::vector<int> CollisionFeature::frames(int, int row) const {
  const auto& [i, j] = pairs_[static_cast<std::size_t>(row)];
  return {shapes_[i].frame, shapes_[j].frame};
}

void CollisionFeature::evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) {
  SliceState& s = *states[0];
  s.ensure_forward();
  last_exact_ = 0;
  for (std::size_t r = 0; r < pairs_.size(); ++r) {
    const CollisionShape& a = shapes_[pairs_[r].first];
    const CollisionShape& b = shapes_[pairs_[r].second];
    const Eigen::Isometry3d& wa = s.tree.pose(a.frame);
    const Eigen::Isometry3d& wb = s.tree.pose(b.frame);
    const Eigen::Isometry3d pa = wa * a.pose, pb = wb * b.pose;
    if (aabb_distance(a.shape.shape().aabb(pa), b.shape.shape().aabb(pb)) > cutoff_) {
      y[r] = margin_ - cutoff_;
      continue;
    }
    ++last_exact_;
    const geometry::DistanceResult d = geometry::signed_distance(a.shape, pa, b.shape, pb);
    if (d.distance >= cutoff_) {
      y[r] = margin_ - cutoff_;
      continue;
    }
    y[r] = margin_ - d.distance;
    if (!J) continue;
    // -n^T (J_b - J_a), written along the two kinematic chains only.
    auto row = J[0]->row(static_cast<long>(r));
    row.setZero();
    s.tree.add_projected_position_jacobian(a.frame, wa.inverse(Eigen::Isometry) * d.point_a, d.normal, 1.0, row);
    s.tree.add_projected_position_jacobian(b.frame, wb.inverse(Eigen::Isometry) * d.point_b, d.normal, -1.0, row);
  }
}

namespace {

// Selects some rows of a feature (a z-row equality out of a 3-vector, for example).
class SelectFeature final : public Feature {
 public:
  SelectFeature(FeaturePtr base, std::vector<int> rows) : base_(std::move(base)), rows_(std::move(rows)) {
    y_.resize(base_->dim());
  }
  std::string name() const override { return base_->name(); }
  int dim() const override { return static_cast<int>(rows_.size()); }
  int num_states() const override { return base_->num_states(); }
  std::string row_name(int row) const override { return base_->row_name(rows_[static_cast<std::size_t>(row)]); }
  void dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const override {
    base_->dependencies(state, s, rows_[static_cast<std::size_t>(row)], coords);
  }
  void contact_dependencies(const SliceState& state, int s, int row, std::vector<int>& vars) const override {
    base_->contact_dependencies(state, s, rows_[static_cast<std::size_t>(row)], vars);
  }
  void reserve(int n) override {
    base_->reserve(n);
    for (int i = 0; i < base_->num_states(); ++i) full_.emplace_back();
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    evaluate_contacts(states, y, J, nullptr);
  }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    const int ns = base_->num_states();
    const bool with_c = J && Jc;
    if (J) {
      prepare(states, full_, ptrs_, false);
      if (with_c) prepare(states, full_c_, ptrs_c_, true);
    }
    base_->evaluate_contacts(states, y_.data(), J ? ptrs_.data() : nullptr, with_c ? ptrs_c_.data() : nullptr);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      y[r] = y_[rows_[r]];
      if (J) {
        for (int i = 0; i < ns; ++i) J[i]->row(static_cast<long>(r)) = full_[static_cast<std::size_t>(i)].row(rows_[r]);
      }
      if (with_c) {
        for (int i = 0; i < ns; ++i) Jc[i]->row(static_cast<long>(r)) = full_c_[static_cast<std::size_t>(i)].row(rows_[r]);
      }
    }
  }

 private:
  // Zeroed full-height scratch Jacobians (tree or contact columns), resized only when a state's
  // width changes.
  void prepare(SliceState* const* states, std::vector<Eigen::MatrixXd>& full, std::vector<Eigen::MatrixXd*>& ptrs,
               bool contact) {
    const int ns = base_->num_states();
    ptrs.resize(static_cast<std::size_t>(ns));  // no-op after the first call
    full.resize(static_cast<std::size_t>(ns));
    for (int i = 0; i < ns; ++i) {
      Eigen::MatrixXd& f = full[static_cast<std::size_t>(i)];
      const int cols = contact ? states[i]->num_contact_variables() : states[i]->num_coordinates();
      if (f.rows() != base_->dim() || f.cols() != cols) f.resize(base_->dim(), cols);
      f.setZero();
      ptrs[static_cast<std::size_t>(i)] = &f;
    }
  }

  FeaturePtr base_;
  std::vector<int> rows_;
  Eigen::VectorXd y_;
  std::vector<Eigen::MatrixXd> full_, full_c_;
  std::vector<Eigen::MatrixXd*> ptrs_, ptrs_c_;
};

}  // namespace

FeaturePtr select_rows(FeaturePtr base, std::vector<int> rows) {
  return std::make_shared<SelectFeature>(std::move(base), std::move(rows));
}

namespace {

// Element-wise squares of a feature's rows: y_i^2, Jacobian 2 y_i J_i.
class SquaredFeature final : public Feature {
 public:
  explicit SquaredFeature(FeaturePtr base) : base_(std::move(base)) { y_.resize(base_->dim()); }
  std::string name() const override { return base_->name(); }
  int dim() const override { return base_->dim(); }
  int num_states() const override { return base_->num_states(); }
  std::string row_name(int row) const override { return base_->row_name(row); }
  void dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const override {
    base_->dependencies(state, s, row, coords);
  }
  void contact_dependencies(const SliceState& state, int s, int row, std::vector<int>& vars) const override {
    base_->contact_dependencies(state, s, row, vars);
  }
  void reserve(int n) override { base_->reserve(n); }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    evaluate_contacts(states, y, J, nullptr);
  }
  void evaluate_contacts(SliceState* const* states, double* y, Eigen::MatrixXd* const* J,
                         Eigen::MatrixXd* const* Jc) override {
    base_->evaluate_contacts(states, y_.data(), J, J ? Jc : nullptr);
    for (int r = 0; r < dim(); ++r) {
      y[r] = y_[r] * y_[r];
      if (J) {
        for (int i = 0; i < base_->num_states(); ++i) J[i]->row(r) *= 2.0 * y_[r];
      }
      if (J && Jc) {
        for (int i = 0; i < base_->num_states(); ++i) Jc[i]->row(r) *= 2.0 * y_[r];
      }
    }
  }

 private:
  FeaturePtr base_;
  Eigen::VectorXd y_;
};

}  // namespace

FeaturePtr squared(FeaturePtr base) { return std::make_shared<SquaredFeature>(std::move(base)); }

}  // namespace dvr::motion
