// Kinematic trees: frames connected by joints (fixed, revolute, prismatic, planar, free), shapes
// attached to frames, forward kinematics of all frames in one sweep, position / rotation / axis
// Jacobians with respect to the joint vector, and kinematic switches (re-parenting a frame).
// Units: meters, radians. Poses are world poses (Eigen::Isometry3d). Programming errors (bad
// indices, wrong vector sizes) throw core::InternalError via DVR_DEMAND; unknown frame names
// looked up by name throw core::InputError.
//
// Frame model: X_world(child) = X_world(parent) * origin * J(q), where `origin` is the fixed
// parent-to-joint transform and J(q) is the joint motion:
//   fixed      J = I                                   (0 coordinates)
//   revolute   J = Rot(axis, q)                        (1; axis unit, in the joint frame)
//   prismatic  J = Trans(axis * q)                     (1)
//   planar     J = Trans(x, y, 0) * RotZ(yaw) * R0      (3: x, y, yaw; in the joint frame, whose
//                                                        z is the parent's z when origin is a
//                                                        pure translation, as switches set it)
//   free       J = Trans(t) * R0 * exp([w]x)           (6: tx, ty, tz, wx, wy, wz)
// The free joint uses the exponential map around a reference rotation R0 stored in the joint:
// smooth and singularity-free near w = 0, the three coordinates are independent (no unit-norm
// constraint), and recentre_free_joint() folds exp(w) into R0 when |w| grows (the world pose is
// unchanged). The translation t is expressed in the joint frame (the parent frame for switches),
// so it reads as "the child's position relative to its parent". Planar joints carry R0 too, so
// that an object resting on a tilted face can be placed without a pose jump.
//
// Joint vector: one flat Eigen::VectorXd q. Each joint with coordinates owns the contiguous range
// [q_index, q_index + dof) (Frame::q_index, coordinate(i).name = "<joint>" for 1-dof joints,
// "<joint>/x", "/y", "/yaw" for planar, "<joint>/tx" ... "/wz" for free). Coordinates are numbered
// in the order joints are added; a switch removes the re-attached frame's old coordinates (those
// after it shift down by their count) and appends the new joint's coordinates at the end. The
// motion layer therefore builds its decision-variable -> coordinate map once per kinematic mode
// from the SwitchResult (or coordinate_index(name)), and it is a plain index copy afterwards.
// Mimic joints (URDF fingers) have no coordinate of their own: value = m * q[source] + offset.
//
// Hot path: forward() and the *_jacobian() calls allocate nothing; buffers are sized when the
// tree changes. Jacobians read the poses of the last forward() call (precondition: forward() was
// called with the q of interest after the last structural change). One tree is not thread-safe
// for concurrent forward() calls: copy it (shapes are shared, copying is cheap) per thread/slice.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/shape.h"

namespace dvr::geometry {

enum class JointType { kFixed, kRevolute, kPrismatic, kPlanar, kFree };

// "fixed", "revolute", "prismatic", "planar", "free".
const char* joint_type_name(JointType type);
// Inverse of joint_type_name; nullopt for unknown names.
std::optional<JointType> joint_type_from_name(const std::string& name);
// Number of coordinates: 0, 1, 1, 3, 6.
int joint_dof(JointType type);

// Everything needed to create a joint when adding a frame.
struct JointSpec {
  JointType type = JointType::kFixed;
  std::string name;                                       // defaults to the frame's name
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();        // revolute / prismatic (normalized)
  Eigen::Matrix3d reference_rotation = Eigen::Matrix3d::Identity();  // R0 of planar / free
  // Per-coordinate limits (size dof, or empty for unbounded). Velocity limits are m/s or rad/s.
  std::vector<double> lower, upper, max_velocity;
  // Mimic (revolute / prismatic only): value = multiplier * q[coordinate of mimic_joint] + offset.
  std::string mimic_joint;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

// A named shape rigidly attached to a frame at `pose` (in the frame).
struct AttachedShape {
  std::string name;
  ShapePtr shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

struct Frame {
  std::string name;
  int parent = -1;  // -1 only for the root
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  JointType type = JointType::kFixed;
  std::string joint_name;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d reference_rotation = Eigen::Matrix3d::Identity();
  int q_index = -1;  // first own coordinate, -1 when none (fixed or mimic)
  int dof = 0;       // own coordinates
  int mimic_source = -1;  // coordinate index followed by a mimic joint, else -1
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
  std::vector<AttachedShape> shapes;
};

struct Coordinate {
  std::string name;
  int frame = -1;  // the frame whose joint owns it
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double max_velocity = std::numeric_limits<double>::infinity();
};

// Outcome of a switch: the new joint's coordinate range in the new q.
struct SwitchResult {
  int first_coordinate = -1;  // -1 for a fixed joint
  int dof = 0;
  int removed_first = -1;  // old coordinates removed from q (those after shift down by removed_dof)
  int removed_dof = 0;
};

class KinematicTree {
 public:
  static constexpr int kRoot = 0;
  // A tree holding only the root frame, named `root_name`.
  explicit KinematicTree(const std::string& root_name = "world");

  // Adds a frame below `parent`; returns its index. Throws InputError for a duplicate frame or
  // joint name, an unknown parent or mimic joint, a zero axis or limits of the wrong size.
  int add_frame(const std::string& name, int parent, const Eigen::Isometry3d& origin,
                const JointSpec& joint = {});
  int add_frame(const std::string& name, const std::string& parent, const Eigen::Isometry3d& origin,
                const JointSpec& joint = {});
  void add_shape(int frame, AttachedShape shape);

  int num_frames() const { return static_cast<int>(frames_.size()); }
  int num_coordinates() const { return static_cast<int>(coordinates_.size()); }
  const Frame& frame(int index) const;
  const std::vector<Frame>& frames() const { return frames_; }
  std::optional<int> find_frame(const std::string& name) const;
  int frame_index(const std::string& name) const;  // throws InputError listing a few names
  const Coordinate& coordinate(int index) const;
  const std::vector<Coordinate>& coordinates() const { return coordinates_; }
  std::optional<int> find_coordinate(const std::string& name) const;
  // Frames in the order forward() visits them (every parent before its children).
  const std::vector<int>& topological_order() const { return order_; }
  // True when `ancestor` is `frame` or lies on its path to the root.
  bool is_ancestor(int ancestor, int frame) const;

  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd velocity_limits() const;
  void set_limits(int coordinate, double lower, double upper);
  // q = 0 clipped into the limits.
  Eigen::VectorXd neutral_configuration() const;
  // A description of the first coordinate outside its limits by more than `tolerance`
  // ("joint4 = 0.5 is outside [-3.0718, -0.0698]"), or nullopt when all are inside.
  std::optional<std::string> limit_violation(const Eigen::VectorXd& q, double tolerance = 0.0) const;

  // Forward kinematics of every frame. q.size() == num_coordinates(). Allocation-free. Only the
  // frames below coordinates that changed since the last call are recomputed.
  void forward(const Eigen::Ref<const Eigen::VectorXd>& q);
  // World pose of a frame from the last forward().
  const Eigen::Isometry3d& pose(int frame) const { return world_[frame]; }
  const std::vector<Eigen::Isometry3d>& poses() const { return world_; }

  // Jacobians from the last forward(); `out` must be 3 x num_coordinates() (or 6 x n for
  // frame_jacobian) and is overwritten. Allocation-free.
  // d(world position of `point` given in `frame`'s coordinates) / dq.
  void position_jacobian(int frame, const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> out) const;
  // Angular velocity (world) of `frame` per unit joint velocity: omega = out * dq.
  void rotation_jacobian(int frame, Eigen::Ref<Eigen::MatrixXd> out) const;
  // d(world direction of `axis` given in `frame`'s coordinates) / dq.
  void axis_jacobian(int frame, const Eigen::Vector3d& axis, Eigen::Ref<Eigen::MatrixXd> out) const;
  // Rows 0-2: position Jacobian of `point`; rows 3-5: rotation Jacobian.
  void frame_jacobian(int frame, const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> out) const;
  // Adds weight * direction^T (d world position of `point` given in `frame`'s coordinates / dq)
  // to `row` (length num_coordinates()), touching only the coordinates on the frame's path to the
  // root: one row of a projected Jacobian (a distance along a normal) without a zeroed 3 x n
  // block. Allocation-free.
  void add_projected_position_jacobian(int frame, const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                       double weight,
                                       Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) const;

  // Kinematic switch: re-attaches `frame` (and its subtree) to `new_parent` with a new joint of
  // type fixed, planar or free whose initial coordinates keep every world pose unchanged. `q` is
  // the current configuration on input and the configuration of the changed tree on output
  // (old coordinates of `frame` removed, new ones appended). Coordinate limits of the new joint
  // are unbounded (set_limits() to bound them). Runs forward(q). Throws InternalError when
  // new_parent is in the subtree of frame, frame is the root, or frame's coordinate is mimicked.
  SwitchResult switch_frame(int frame, int new_parent, JointType type, Eigen::VectorXd& q,
                            const std::string& joint_name = "");
  // Folds exp(w) of a free joint into its reference rotation and sets w = 0 in q (no pose change).
  void recentre_free_joint(int frame, Eigen::VectorXd& q);
  // Moves a planar joint's plane: the joint frame sits `height` above its parent's x-y plane and
  // the child's rotation at yaw 0 is `reference_rotation` (relative to the parent). World poses
  // change (a placement at a given height, not a continuity-preserving switch).
  void set_planar_support(int frame, double height, const Eigen::Matrix3d& reference_rotation);

 private:
  void rebuild_order();
  void resize_buffers();
  // Adds the coordinates of frames_[index]'s joint at the end of coordinates_.
  void append_coordinates(int index, const JointSpec& joint);
  void check_unique_joint_name(const std::string& name) const;

  std::vector<Frame> frames_;
  std::vector<Coordinate> coordinates_;
  std::vector<int> order_;
  // Forward-kinematics buffers.
  std::vector<Eigen::Isometry3d> world_;
  std::vector<Eigen::Matrix3d> joint_rotation_;  // world rotation of the joint frame (planar/free)
  std::vector<Eigen::Matrix3d> free_omega_;      // d(omega_world)/dw of free joints
  // The forward sweep as a compact array in topological order (rebuilt on structural change),
  // so the hot loop reads contiguous memory and skips identity parts of origins.
  struct FkStep {
    Eigen::Matrix3d origin_rotation;
    Eigen::Vector3d origin_translation;
    Eigen::Vector3d axis;
    Eigen::Matrix3d reference_rotation;
    int index, parent, q_index, mimic_source;
    int dof;  // coordinates of the frame's own joint (0: fixed or mimic)
    double mimic_multiplier, mimic_offset, axis_sign;
    JointType type;
    int axis_code;  // 0/1/2: revolute axis is +-x/y/z (fast path), 3: general
    bool rotation_identity, translation_zero;
  };
  std::vector<FkStep> steps_;
  // Incremental sweeps: the configuration of the last forward() (its poses are in world_) and,
  // per frame, whether the current sweep changed its pose. A sweep recomputes only the frames
  // below a coordinate that differs from fk_q_ (bit for bit the poses a full sweep gives, since
  // every frame's pose is a function of its parent's pose and its own coordinates).
  Eigen::VectorXd fk_q_;
  std::vector<char> fk_dirty_;
  bool fk_valid_ = false;
};

// SO(3) helpers (exposed for tests and for the motion layer).
// exp([w]x) by Rodrigues' formula; accurate for small |w|.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
// Left Jacobian: d/dt exp(w) = [Jl(w) w_dot]x exp(w).
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& w);
// Log map, inverse of so3_exp for rotation angles in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation);

}  // namespace dvr::geometry
