#include "geometry/kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace dvr::geometry {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Axis code of a revolute/prismatic axis: 0/1/2 for +-x/y/z (sign separately), 3 for general.
int axis_code(const Eigen::Vector3d& axis, double* sign) {
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3;
    const int j = (k + 2) % 3;
    if (axis[i] == 0.0 && axis[j] == 0.0 && std::abs(axis[k]) == 1.0) {
      *sign = axis[k];
      return k;
    }
  }
  *sign = 1.0;
  return 3;
}

// rotation <- rotation * Rot(e_k, angle): only two columns change.
inline void rotate_about_unit_axis(Eigen::Matrix3d& rotation, int k, double angle) {
  const int i = (k + 1) % 3;
  const int j = (k + 2) % 3;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Eigen::Vector3d ci = rotation.col(i);
  const Eigen::Vector3d cj = rotation.col(j);
  rotation.col(i) = c * ci + s * cj;
  rotation.col(j) = c * cj - s * ci;
}

std::string joined_frame_names(const std::vector<Frame>& frames) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(frames.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + frames[i].name;
  if (frames.size() > shown) out += ", ... (" + std::to_string(frames.size()) + " frames)";
  return out;
}

}  // namespace

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kPlanar: return "planar";
    case JointType::kFree: return "free";
  }
  return "?";
}

std::optional<JointType> joint_type_from_name(const std::string& name) {
  for (JointType t : {JointType::kFixed, JointType::kRevolute, JointType::kPrismatic,
                      JointType::kPlanar, JointType::kFree}) {
    if (name == joint_type_name(t)) return t;
  }
  return std::nullopt;
}

int joint_dof(JointType type) {
  switch (type) {
    case JointType::kFixed: return 0;
    case JointType::kRevolute: return 1;
    case JointType::kPrismatic: return 1;
    case JointType::kPlanar: return 3;
    case JointType::kFree: return 6;
  }
  return 0;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d k = skew(w);
  double a, b;  // R = I + a [w] + b [w]^2
  if (theta2 < 1e-16) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d k = skew(w);
  double a, b;  // Jl = I + a [w] + b [w]^2
  if (theta2 < 1e-12) {
    a = 0.5 - theta2 / 24.0;
    b = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

KinematicTree::KinematicTree(const std::string& root_name) {
  Frame root;
  root.name = root_name;
  root.joint_name = root_name;
  frames_.push_back(root);
  rebuild_order();
  resize_buffers();
}

const Frame& KinematicTree::frame(int index) const {
  DVR_DEMAND(index >= 0 && index < num_frames(), "frame index " << index << " of " << num_frames());
  return frames_[index];
}

const Coordinate& KinematicTree::coordinate(int index) const {
  DVR_DEMAND(index >= 0 && index < num_coordinates(),
             "coordinate index " << index << " of " << num_coordinates());
  return coordinates_[index];
}

std::optional<int> KinematicTree::find_frame(const std::string& name) const {
  for (int i = 0; i < num_frames(); ++i) {
    if (frames_[i].name == name) return i;
  }
  return std::nullopt;
}

int KinematicTree::frame_index(const std::string& name) const {
  auto found = find_frame(name);
  if (!found) {
    throw core::InputError({}, "unknown frame '" + name + "' (known: " + joined_frame_names(frames_) + ")");
  }
  return *found;
}

std::optional<int> KinematicTree::find_coordinate(const std::string& name) const {
  for (int i = 0; i < num_coordinates(); ++i) {
    if (coordinates_[i].name == name) return i;
  }
  return std::nullopt;
}

bool KinematicTree::is_ancestor(int ancestor, int frame) const {
  for (int a = frame; a >= 0; a = frames_[a].parent) {
    if (a == ancestor) return true;
  }
  return false;
}

void KinematicTree::check_unique_joint_name(const std::string& name) const {
  for (const Frame& f : frames_) {
    if (f.joint_name == name && f.type != JointType::kFixed) {
      throw core::InputError({}, "duplicate joint name '" + name + "'");
    }
  }
}

int KinematicTree::add_frame(const std::string& name, const std::string& parent,
                             const Eigen::Isometry3d& origin, const JointSpec& joint) {
  return add_frame(name, frame_index(parent), origin, joint);
}

int KinematicTree::add_frame(const std::string& name, int parent, const Eigen::Isometry3d& origin,
                             const JointSpec& joint) {
  if (name.empty()) throw core::InputError({}, "empty frame name");
  if (find_frame(name)) throw core::InputError({}, "duplicate frame name '" + name + "'");
  DVR_DEMAND(parent >= 0 && parent < num_frames(), "parent index " << parent);
  const int dof = joint_dof(joint.type);
  Frame f;
  f.name = name;
  f.parent = parent;
  f.origin = origin;
  f.type = joint.type;
  f.joint_name = joint.name.empty() ? name : joint.name;
  f.reference_rotation = joint.reference_rotation;
  if (joint.type != JointType::kFixed) check_unique_joint_name(f.joint_name);
  if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
    const double norm = joint.axis.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      throw core::InputError({}, "joint '" + f.joint_name + "': axis must be a non-zero vector");
    }
    f.axis = joint.axis / norm;
  }
  auto check_size = [&](const std::vector<double>& v, const char* what) {
    if (!v.empty() && static_cast<int>(v.size()) != dof) {
      throw core::InputError({}, "joint '" + f.joint_name + "': " + what + " " +
                                     core::expected_got(std::to_string(dof) + " values",
                                                        std::to_string(v.size())));
    }
  };
  if (!joint.mimic_joint.empty()) {
    if (joint.type != JointType::kRevolute && joint.type != JointType::kPrismatic) {
      throw core::InputError({}, "joint '" + f.joint_name + "': only revolute and prismatic joints can mimic");
    }
    int source = -1;
    for (const Frame& other : frames_) {
      if (other.joint_name == joint.mimic_joint && other.dof == 1) source = other.q_index;
    }
    if (source < 0) {
      throw core::InputError({}, "joint '" + f.joint_name + "' mimics unknown or non-1-dof joint '" +
                                     joint.mimic_joint + "'");
    }
    f.mimic_source = source;
    f.mimic_multiplier = joint.mimic_multiplier;
    f.mimic_offset = joint.mimic_offset;
    frames_.push_back(f);
  } else {
    check_size(joint.lower, "lower limits");
    check_size(joint.upper, "upper limits");
    check_size(joint.max_velocity, "velocity limits");
    frames_.push_back(f);
    append_coordinates(num_frames() - 1, joint);
  }
  order_.push_back(num_frames() - 1);
  resize_buffers();
  return num_frames() - 1;
}

void KinematicTree::append_coordinates(int index, const JointSpec& joint) {
  Frame& f = frames_[index];
  f.dof = joint_dof(f.type);
  f.q_index = f.dof > 0 ? num_coordinates() : -1;
  static const char* const kPlanarNames[] = {"x", "y", "yaw"};
  static const char* const kFreeNames[] = {"tx", "ty", "tz", "wx", "wy", "wz"};
  for (int k = 0; k < f.dof; ++k) {
    Coordinate c;
    c.frame = index;
    if (f.dof == 1) {
      c.name = f.joint_name;
    } else {
      c.name = f.joint_name + "/" + (f.type == JointType::kPlanar ? kPlanarNames[k] : kFreeNames[k]);
    }
    if (!joint.lower.empty()) c.lower = joint.lower[k];
    if (!joint.upper.empty()) c.upper = joint.upper[k];
    if (!joint.max_velocity.empty()) c.max_velocity = joint.max_velocity[k];
    if (c.lower > c.upper) {
      throw core::InputError({}, "coordinate '" + c.name + "': lower limit " + std::to_string(c.lower) +
                                     " above upper limit " + std::to_string(c.upper));
    }
    coordinates_.push_back(c);
  }
}

void KinematicTree::add_shape(int frame, AttachedShape shape) {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(shape.shape != nullptr, "null shape '" << shape.name << "' on frame " << frames_[frame].name);
  frames_[frame].shapes.push_back(std::move(shape));
}

Eigen::VectorXd KinematicTree::lower_limits() const {
  Eigen::VectorXd v(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) v[i] = coordinates_[i].lower;
  return v;
}

Eigen::VectorXd KinematicTree::upper_limits() const {
  Eigen::VectorXd v(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) v[i] = coordinates_[i].upper;
  return v;
}

Eigen::VectorXd KinematicTree::velocity_limits() const {
  Eigen::VectorXd v(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) v[i] = coordinates_[i].max_velocity;
  return v;
}

void KinematicTree::set_limits(int coordinate, double lower, double upper) {
  DVR_DEMAND(coordinate >= 0 && coordinate < num_coordinates(), "coordinate " << coordinate);
  DVR_DEMAND(lower <= upper, "lower " << lower << " > upper " << upper);
  coordinates_[coordinate].lower = lower;
  coordinates_[coordinate].upper = upper;
}

Eigen::VectorXd KinematicTree::neutral_configuration() const {
  Eigen::VectorXd q(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) {
    q[i] = std::clamp(0.0, coordinates_[i].lower, coordinates_[i].upper);
  }
  return q;
}

std::optional<std::string> KinematicTree::limit_violation(const Eigen::VectorXd& q, double tolerance) const {
  DVR_DEMAND(q.size() == num_coordinates(), "q has " << q.size() << " entries, tree " << num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) {
    const Coordinate& c = coordinates_[i];
    if (!(q[i] >= c.lower - tolerance && q[i] <= c.upper + tolerance)) {
      std::ostringstream s;
      s.precision(10);
      s << c.name << " = " << q[i] << " is outside [" << c.lower << ", " << c.upper << "]";
      return s.str();
    }
  }
  return std::nullopt;
}

void KinematicTree::rebuild_order() {
  std::vector<std::vector<int>> children(frames_.size());
  for (int i = 1; i < num_frames(); ++i) children[frames_[i].parent].push_back(i);
  order_.clear();
  order_.push_back(kRoot);
  for (std::size_t k = 0; k < order_.size(); ++k) {  // breadth-first
    for (int c : children[order_[k]]) order_.push_back(c);
  }
  DVR_DEMAND(static_cast<int>(order_.size()) == num_frames(), "frames unreachable from the root");
}

void KinematicTree::resize_buffers() {
  world_.resize(frames_.size(), Eigen::Isometry3d::Identity());
  joint_rotation_.resize(frames_.size(), Eigen::Matrix3d::Identity());
  free_omega_.resize(frames_.size(), Eigen::Matrix3d::Identity());
  steps_.clear();
  for (std::size_t k = 1; k < order_.size(); ++k) {
    const Frame& f = frames_[order_[k]];
    FkStep step;
    step.origin_rotation = f.origin.linear();
    step.origin_translation = f.origin.translation();
    step.axis = f.axis;
    step.reference_rotation = f.reference_rotation;
    step.index = order_[k];
    step.parent = f.parent;
    step.q_index = f.q_index;
    step.mimic_source = f.mimic_source;
    step.mimic_multiplier = f.mimic_multiplier;
    step.mimic_offset = f.mimic_offset;
    step.dof = f.q_index >= 0 ? f.dof : 0;
    step.type = f.type;
    step.axis_code = axis_code(f.axis, &step.axis_sign);
    step.rotation_identity = step.origin_rotation == Eigen::Matrix3d::Identity();
    step.translation_zero = step.origin_translation == Eigen::Vector3d::Zero();
    steps_.push_back(step);
  }
  fk_q_.setZero(num_coordinates());
  fk_dirty_.assign(frames_.size(), 0);
  fk_valid_ = false;
}

void KinematicTree::forward(const Eigen::Ref<const Eigen::VectorXd>& q) {
  DVR_DEMAND(q.size() == num_coordinates(),
             "q has " << q.size() << " entries, the tree has " << num_coordinates() << " coordinates");
  const bool incremental = fk_valid_;
  if (incremental && q == fk_q_) return;  // (a NaN entry never compares equal: a full sweep)
  world_[kRoot].setIdentity();
  for (const FkStep& f : steps_) {
    if (incremental) {
      bool dirty = fk_dirty_[f.parent] != 0;
      for (int d = 0; d < f.dof && !dirty; ++d) dirty = q[f.q_index + d] != fk_q_[f.q_index + d];
      if (!dirty && f.mimic_source >= 0) dirty = q[f.mimic_source] != fk_q_[f.mimic_source];
      fk_dirty_[f.index] = dirty ? 1 : 0;
      if (!dirty) continue;
    }
    const Eigen::Isometry3d& parent = world_[f.parent];
    Eigen::Isometry3d& out = world_[f.index];
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation = parent.translation();
    if (!f.translation_zero) translation.noalias() += parent.linear() * f.origin_translation;
    if (f.rotation_identity) {
      rotation = parent.linear();
    } else {
      rotation.noalias() = parent.linear() * f.origin_rotation;
    }
    switch (f.type) {
      case JointType::kFixed:
        break;
      case JointType::kRevolute: {
        const double value = f.q_index >= 0 ? q[f.q_index]
                                            : f.mimic_multiplier * q[f.mimic_source] + f.mimic_offset;
        if (f.axis_code < 3) {
          rotate_about_unit_axis(rotation, f.axis_code, f.axis_sign * value);
        } else {
          rotation = rotation * Eigen::AngleAxisd(value, f.axis).toRotationMatrix();
        }
        break;
      }
      case JointType::kPrismatic: {
        const double value = f.q_index >= 0 ? q[f.q_index]
                                            : f.mimic_multiplier * q[f.mimic_source] + f.mimic_offset;
        translation.noalias() += rotation * (f.axis * value);
        break;
      }
      case JointType::kPlanar: {
        const int i = f.q_index;
        joint_rotation_[f.index] = rotation;
        translation += rotation.col(0) * q[i] + rotation.col(1) * q[i + 1];
        rotate_about_unit_axis(rotation, 2, q[i + 2]);
        rotation = rotation * f.reference_rotation;
        break;
      }
      case JointType::kFree: {
        const int i = f.q_index;
        joint_rotation_[f.index] = rotation;
        translation.noalias() += rotation * q.segment<3>(i);
        const Eigen::Vector3d w = q.segment<3>(i + 3);
        rotation = rotation * f.reference_rotation;
        free_omega_[f.index].noalias() = rotation * so3_left_jacobian(w);
        rotation = rotation * so3_exp(w);
        break;
      }
    }
    out.linear() = rotation;
    out.translation() = translation;
  }
  fk_q_ = q;  // same size: no allocation
  fk_valid_ = true;
}

namespace {

// Calls fn(column, scale, omega, linear, center) for every coordinate column affecting `frame`,
// where the velocity of a point p is linear + omega x (p - center) per unit coordinate rate.
template <typename Fn>
void for_each_column(const std::vector<Frame>& frames, const std::vector<Eigen::Isometry3d>& world,
                     const std::vector<Eigen::Matrix3d>& joint_rotation,
                     const std::vector<Eigen::Matrix3d>& free_omega, int frame, Fn&& fn) {
  static const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();
  for (int a = frame; a > 0; a = frames[a].parent) {
    const Frame& f = frames[a];
    const Eigen::Vector3d& center = world[a].translation();
    switch (f.type) {
      case JointType::kFixed:
        break;
      case JointType::kRevolute:
      case JointType::kPrismatic: {
        const int column = f.q_index >= 0 ? f.q_index : f.mimic_source;
        const double scale = f.q_index >= 0 ? 1.0 : f.mimic_multiplier;
        const Eigen::Vector3d axis = world[a].linear() * f.axis;
        if (f.type == JointType::kRevolute) {
          fn(column, scale, axis, kZero, center);
        } else {
          fn(column, scale, kZero, axis, center);
        }
        break;
      }
      case JointType::kPlanar: {
        const Eigen::Matrix3d& r = joint_rotation[a];
        fn(f.q_index, 1.0, kZero, r.col(0), center);
        fn(f.q_index + 1, 1.0, kZero, r.col(1), center);
        fn(f.q_index + 2, 1.0, r.col(2), kZero, center);
        break;
      }
      case JointType::kFree: {
        const Eigen::Matrix3d& r = joint_rotation[a];
        const Eigen::Matrix3d& omega = free_omega[a];
        for (int k = 0; k < 3; ++k) fn(f.q_index + k, 1.0, kZero, r.col(k), center);
        for (int k = 0; k < 3; ++k) fn(f.q_index + 3 + k, 1.0, omega.col(k), kZero, center);
        break;
      }
    }
  }
}

}  // namespace

void KinematicTree::position_jacobian(int frame, const Eigen::Vector3d& point,
                                      Eigen::Ref<Eigen::MatrixXd> out) const {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(out.rows() == 3 && out.cols() == num_coordinates(),
             "jacobian is " << out.rows() << " x " << out.cols() << ", expected 3 x " << num_coordinates());
  out.setZero();
  const Eigen::Vector3d p = world_[frame] * point;
  for_each_column(frames_, world_, joint_rotation_, free_omega_, frame,
                  [&](int column, double scale, const Eigen::Vector3d& omega, const Eigen::Vector3d& linear,
                      const Eigen::Vector3d& center) {
                    out.col(column) += scale * (linear + omega.cross(p - center));
                  });
}

void KinematicTree::rotation_jacobian(int frame, Eigen::Ref<Eigen::MatrixXd> out) const {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(out.rows() == 3 && out.cols() == num_coordinates(),
             "jacobian is " << out.rows() << " x " << out.cols() << ", expected 3 x " << num_coordinates());
  out.setZero();
  for_each_column(frames_, world_, joint_rotation_, free_omega_, frame,
                  [&](int column, double scale, const Eigen::Vector3d& omega, const Eigen::Vector3d&,
                      const Eigen::Vector3d&) { out.col(column) += scale * omega; });
}

void KinematicTree::axis_jacobian(int frame, const Eigen::Vector3d& axis, Eigen::Ref<Eigen::MatrixXd> out) const {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(out.rows() == 3 && out.cols() == num_coordinates(),
             "jacobian is " << out.rows() << " x " << out.cols() << ", expected 3 x " << num_coordinates());
  out.setZero();
  const Eigen::Vector3d a = world_[frame].linear() * axis;
  for_each_column(frames_, world_, joint_rotation_, free_omega_, frame,
                  [&](int column, double scale, const Eigen::Vector3d& omega, const Eigen::Vector3d&,
                      const Eigen::Vector3d&) { out.col(column) += scale * omega.cross(a); });
}

void KinematicTree::frame_jacobian(int frame, const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> out) const {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(out.rows() == 6 && out.cols() == num_coordinates(),
             "jacobian is " << out.rows() << " x " << out.cols() << ", expected 6 x " << num_coordinates());
  out.setZero();
  const Eigen::Vector3d p = world_[frame] * point;
  for_each_column(frames_, world_, joint_rotation_, free_omega_, frame,
                  [&](int column, double scale, const Eigen::Vector3d& omega, const Eigen::Vector3d& linear,
                      const Eigen::Vector3d& center) {
                    out.col(column).head<3>() += scale * (linear + omega.cross(p - center));
                    out.col(column).tail<3>() += scale * omega;
                  });
}

void KinematicTree::add_projected_position_jacobian(int frame, const Eigen::Vector3d& point,
                                                    const Eigen::Vector3d& direction, double weight,
                                                    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) const {
  DVR_DEMAND(frame >= 0 && frame < num_frames(), "frame index " << frame);
  DVR_DEMAND(row.size() == num_coordinates(), "row has " << row.size() << " entries, expected " << num_coordinates());
  const Eigen::Vector3d p = world_[frame] * point;
  const Eigen::Vector3d d = weight * direction;
  // d . (linear + omega x r) = d . linear + omega . (r x d)
  for_each_column(frames_, world_, joint_rotation_, free_omega_, frame,
                  [&](int column, double scale, const Eigen::Vector3d& omega, const Eigen::Vector3d& linear,
                      const Eigen::Vector3d& center) {
                    row[column] += scale * (d.dot(linear) + omega.dot((p - center).cross(d)));
                  });
}

SwitchResult KinematicTree::switch_frame(int frame, int new_parent, JointType type, Eigen::VectorXd& q,
                                         const std::string& joint_name) {
  DVR_DEMAND(frame > 0 && frame < num_frames(), "cannot switch frame index " << frame);
  DVR_DEMAND(new_parent >= 0 && new_parent < num_frames(), "parent index " << new_parent);
  DVR_DEMAND(!is_ancestor(frame, new_parent), "cannot attach '" << frames_[frame].name << "' below '"
                                                                << frames_[new_parent].name
                                                                << "', which is in its own subtree");
  DVR_DEMAND(type == JointType::kFixed || type == JointType::kPlanar || type == JointType::kFree,
             "switches create fixed, planar or free joints, not " << joint_type_name(type));
  DVR_DEMAND(q.size() == num_coordinates(), "q has " << q.size() << " entries, tree " << num_coordinates());
  forward(q);
  const Eigen::Isometry3d relative = world_[new_parent].inverse(Eigen::Isometry) * world_[frame];

  SwitchResult result;
  Frame& f = frames_[frame];
  Eigen::VectorXd kept = q;
  if (f.q_index >= 0 && f.dof > 0) {
    const int first = f.q_index;
    const int count = f.dof;
    for (const Frame& other : frames_) {
      DVR_DEMAND(!(other.mimic_source >= first && other.mimic_source < first + count),
                 "joint '" << other.joint_name << "' mimics a coordinate of '" << f.joint_name
                           << "', which a switch would remove");
    }
    const int n = num_coordinates();
    kept.resize(n - count);
    kept.head(first) = q.head(first);
    kept.tail(n - first - count) = q.tail(n - first - count);
    coordinates_.erase(coordinates_.begin() + first, coordinates_.begin() + first + count);
    for (Frame& other : frames_) {
      if (other.q_index > first) other.q_index -= count;
      if (other.mimic_source > first) other.mimic_source -= count;
    }
    result.removed_first = first;
    result.removed_dof = count;
  }
  f.q_index = -1;
  f.dof = 0;
  f.mimic_source = -1;
  f.parent = new_parent;
  f.type = type;
  f.axis = Eigen::Vector3d::UnitZ();
  const std::string name =
      joint_name.empty() ? f.name + "_" + joint_type_name(type) : joint_name;
  f.joint_name = "";
  if (type != JointType::kFixed) check_unique_joint_name(name);
  f.joint_name = name;

  Eigen::VectorXd values(joint_dof(type));
  switch (type) {
    case JointType::kFixed:
      f.origin = relative;
      f.reference_rotation.setIdentity();
      break;
    case JointType::kPlanar:
      f.origin = Eigen::Translation3d(0.0, 0.0, relative.translation().z());
      f.reference_rotation = relative.linear();
      values << relative.translation().x(), relative.translation().y(), 0.0;
      break;
    case JointType::kFree:
      f.origin.setIdentity();
      f.reference_rotation = relative.linear();
      values << relative.translation(), Eigen::Vector3d::Zero();
      break;
    default:
      break;
  }
  append_coordinates(frame, JointSpec{});
  if (f.q_index >= 0) {
    result.first_coordinate = f.q_index;
    result.dof = f.dof;
  }
  q.resize(kept.size() + values.size());
  q << kept, values;
  // Coordinates keep pointing at their frame; frame indices do not change in a switch.
  rebuild_order();
  resize_buffers();
  forward(q);
  return result;
}

void KinematicTree::recentre_free_joint(int frame, Eigen::VectorXd& q) {
  DVR_DEMAND(frame > 0 && frame < num_frames() && frames_[frame].type == JointType::kFree,
             "frame " << frame << " has no free joint");
  DVR_DEMAND(q.size() == num_coordinates(), "q has " << q.size() << " entries");
  Frame& f = frames_[frame];
  const Eigen::Vector3d w = q.segment<3>(f.q_index + 3);
  f.reference_rotation = f.reference_rotation * so3_exp(w);
  q.segment<3>(f.q_index + 3).setZero();
  resize_buffers();
}

void KinematicTree::set_planar_support(int frame, double height, const Eigen::Matrix3d& reference_rotation) {
  DVR_DEMAND(frame > 0 && frame < num_frames() && frames_[frame].type == JointType::kPlanar,
             "frame " << frame << " has no planar joint");
  Frame& f = frames_[frame];
  f.origin = Eigen::Translation3d(0.0, 0.0, height);
  f.reference_rotation = reference_rotation;
  resize_buffers();
}

}  // namespace dvr::geometry
