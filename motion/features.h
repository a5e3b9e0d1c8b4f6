// The feature library: joint state, frame position, position difference, relative position,
// axis alignment, point inside a box's extent, object above a surface region, pose equality,
// signed distance between two shapes, pairwise collision margins, constants, and the k-order
// finite difference of any feature (velocities and accelerations). Frames are indices of the
// world tree (stable across kinematic switches); points and axes are given in frame coordinates.
// Every feature's Jacobian is checked against finite differences in tests/motion/features_test.cc.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/distance.h"
#include "motion/feature.h"

namespace dvr::motion {

// The per-slice robot joint positions (the state's active coordinates), n rows.
FeaturePtr joint_state(int num_active);
// World position of `point` (in `frame` coordinates), 3 rows.
FeaturePtr frame_position(std::string name, int frame, const Eigen::Vector3d& point = Eigen::Vector3d::Zero());
// p_a - p_b (world), 3 rows.
FeaturePtr position_difference(std::string name, int frame_a, int frame_b,
                               const Eigen::Vector3d& point_a = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& point_b = Eigen::Vector3d::Zero());
// Position of `point` on `frame` expressed in `reference`'s coordinates: R_ref^T (p - p_ref), 3 rows.
FeaturePtr relative_position(std::string name, int frame, int reference,
                             const Eigen::Vector3d& point = Eigen::Vector3d::Zero());
// Scalar product of two world axes (axis_a of frame_a, axis_b of frame_b), 1 row.
FeaturePtr axis_alignment(std::string name, int frame_a, const Eigen::Vector3d& axis_a, int frame_b,
                          const Eigen::Vector3d& axis_b);
// Inequality rows (<= 0) keeping `point` on `frame` inside a box of half extents `half` centred
// at `center` of `box_frame`, `margin` away from its faces, along the listed box axes (0, 1, 2):
// two rows per axis, +(c - center - half + margin) and -(c - center) - half + margin.
FeaturePtr inside_box(std::string name, int frame, const Eigen::Vector3d& point, int box_frame,
                      const Eigen::Vector3d& center, const Eigen::Vector3d& half, double margin,
                      std::vector<int> axes = {0, 1, 2});
// The origin of `object` above the rectangle `center` +- `half` (x-y of `surface`), with margin:
// inside_box on axes x, y. 4 inequality rows.
FeaturePtr above_region(std::string name, int object, int surface, const Eigen::Vector2d& center,
                        const Eigen::Vector2d& half, double margin);
// Pose equality of frame_a in state state_a and frame_b in state state_b (states 0 or 1):
// rows 0-2 p_a - p_b, rows 3-5 the rotation error 2 q_vec of the world rotation R_a R_b^T as a
// unit quaternion with q_w >= 0: 2 sin(angle / 2) axis, the rotation vector to first order, zero
// only when the rotations agree (it jumps sign at a half turn, where it is largest).
FeaturePtr pose_equality(std::string name, int frame_a, int frame_b, int state_a = 0, int state_b = 0);
// trace(R_a^T R_b) = 1 + 2 cos(angle from frame_a's rotation to frame_b's), 1 row: an orientation
// agreement measure (e.g. an inequality trace >= 1 keeps two frames within 90 deg).
FeaturePtr rotation_trace(std::string name, int frame_a, int frame_b, int state_a = 0, int state_b = 0);
// Negative signed distance -d(A, B) between two shapes on two frames (1 row). Collision
// avoidance: inequality with target -margin (margin - d <= 0); touch: equality with target 0.
FeaturePtr negative_distance(std::string name, int frame_a, geometry::DistanceShape shape_a,
                             const Eigen::Isometry3d& pose_a, int frame_b, geometry::DistanceShape shape_b,
                             const Eigen::Isometry3d& pose_b);
// A constant row (no dependencies): used for structurally impossible requests (a grasp wider
// than the gripper opens), so that they appear in violation reports by name.
FeaturePtr constant(std::string name, double value);
// Rows `rows` (indices into base's rows) of a feature, e.g. the z row of a 3-vector.
FeaturePtr select_rows(FeaturePtr base, std::vector<int> rows);
// Element-wise squares of base's rows (e.g. a separation |d| >= s as the smooth inequality
// s^2 - d^2 <= 0, whichever side d takes).
FeaturePtr squared(FeaturePtr base);
// k-order backward difference of `base` over states t-k .. t, divided by tau^k (k = 1: velocity,
// k = 2: acceleration). num_states() = base->num_states() + k; base must read one state.
FeaturePtr difference(FeaturePtr base, int order, double tau);

// One shape of a collision pair: a frame, its prepared shape and the shape's pose in the frame.
struct CollisionShape {
  std::string name;
  int frame = -1;
  geometry::DistanceShape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// One inequality row per pair: margin - min(d, cutoff) <= 0. The broadphase skips the exact
// distance when the world AABBs are more than `cutoff` apart (the row is then the constant
// margin - cutoff with zero gradient); min(d, cutoff) keeps the row continuous at the cut-off.
// Requires cutoff > margin.
class CollisionFeature final : public Feature {
 public:
  CollisionFeature(std::string name, std::vector<CollisionShape> shapes, std::vector<std::pair<int, int>> pairs,
                   double margin, double cutoff);
  std::string name() const override { return name_; }
  int dim() const override { return static_cast<int>(pairs_.size()); }
  std::string row_name(int row) const override;
  std::vector<int> frames(int s, int row) const override;
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override;

  double margin() const { return margin_; }
  // Number of exact distance queries in the last evaluate() (the rest were culled).
  int last_exact_queries() const { return last_exact_; }

 private:
  std::string name_;
  std::vector<CollisionShape> shapes_;
  std::vector<std::pair<int, int>> pairs_;
  double margin_, cutoff_;
  int last_exact_ = 0;
};

// Distance between two world AABBs (0 when they overlap).
double aabb_distance(const geometry::Aabb& a, const geometry::Aabb& b);

}  // namespace dvr::motion
