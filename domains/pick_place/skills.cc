#include "domains/pick_place/skills.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace dvr::domains::pick_place {

using namespace motion;

using solvers::RowType;

namespace {

core::InputLocation key(const std::string& k) { return {"", 0, 0, k}; }

Eigen::Vector3d unit(int axis, double sign) { return sign * Eigen::Vector3d::Unit(axis); }

// A free-joint switch of `object` to the gripper's `tcp` at `time`, initialized with the TCP at
// `tcp_position` in object coordinates, its z and y axes along `tcp_z` and `tcp_y` (object axes).
void add_gripper_switch(PathSpec& spec, const std::string& name, double time, const std::string& object,
                        const std::string& tcp, const Eigen::Vector3d& tcp_z, const Eigen::Vector3d& tcp_y,
                        const Eigen::Vector3d& tcp_position) {
  Switch sw;
  sw.name = name;
  sw.time = time;
  sw.frame = object;
  sw.parent = tcp;
  sw.type = geometry::JointType::kFree;
  Eigen::Isometry3d tcp_pose = Eigen::Isometry3d::Identity();
  tcp_pose.linear().col(2) = tcp_z;
  tcp_pose.linear().col(1) = tcp_y;
  tcp_pose.linear().col(0) = tcp_y.cross(tcp_z);
  tcp_pose.translation() = tcp_position;
  sw.initial = tcp_pose.inverse(Eigen::Isometry);
  spec.switches.push_back(sw);
}

}  // namespace

void top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
               int mode, double time) {
  if (mode < 1 || mode > 4) throw core::InputError(key("mode"), core::expected_got("a grasp mode 1..4", std::to_string(mode)));
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const int a = mode <= 2 ? 0 : 1;  // closing axis of the object
  const int b = 1 - a;
  const double sign = (mode % 2 == 1) ? 1.0 : -1.0;
  const std::string tag = "grasp(" + robot + "," + object + "," + std::to_string(mode) + ")";

  // Initial guess: the object below the TCP as the grasp asks (TCP axes in object coordinates).
  add_gripper_switch(spec, "grasp_" + robot + "_" + object, time, object, r.tcp, -Eigen::Vector3d::UnitZ(),
                     unit(a, sign), Eigen::Vector3d(0.0, 0.0, 0.5 * size.z() - kGraspDepth));

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".down_x", axis_alignment(tag + ".down_x", tcp, Eigen::Vector3d::UnitX(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down_y", axis_alignment(tag + ".down_y", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down", axis_alignment(tag + ".down", tcp, z, obj, z), time, time, RowType::kInequality, 1.0,
           Eigen::VectorXd::Constant(1, -0.5));
  spec.add(tag + ".axis", axis_alignment(tag + ".axis", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(b)),
           time, time, RowType::kEquality);
  // sign * dot >= 0.5  <=>  -(sign * dot - 0.5) <= 0.
  spec.add(tag + ".side", axis_alignment(tag + ".side", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(a)),
           time, time, RowType::kInequality, -sign, Eigen::VectorXd::Constant(1, 0.5 * sign));
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  half[a] = 0.005;
  half[b] = std::max(0.0, 0.5 * size[b] - kGraspFaceMargin);
  spec.add(tag + ".on_top", inside_box(tag + ".on_top", tcp, Eigen::Vector3d::Zero(), obj, Eigen::Vector3d::Zero(), half,
                                      0.0, {0, 1}),
           time, time, RowType::kInequality);
  spec.add(tag + ".depth",
           select_rows(relative_position(tag + ".depth", tcp, obj), {2}), time,
           time, RowType::kEquality, 1.0, Eigen::VectorXd::Constant(1, 0.5 * size.z() - kGraspDepth));
  if (size[a] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[a] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
}

void place_on(PathSpec& spec, const MotionWorld& world, const std::string& object, const Region& region, double time,
              double margin) {
  const int obj = spec.frame(object), surface = spec.frame(region.surface);
  Switch sw;
  sw.name = "place_" + object;
  sw.time = time;
  sw.frame = object;
  sw.parent = region.surface;
  sw.type = geometry::JointType::kPlanar;
  sw.planar_height = -world.object_bottom(object);  // bottom on the surface plane, upright
  spec.switches.push_back(sw);
  const std::string tag = "place(" + object + "," + region.surface + ")";
  spec.add(tag, above_region(tag, obj, surface, region.center, region.half, margin), time, time, RowType::kInequality);
}

void handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object, int mode,
              double time) {
  if (mode < 1 || mode > 4) throw core::InputError(key("mode"), core::expected_got("a grasp mode 1..4", std::to_string(mode)));
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const int a = mode <= 2 ? 0 : 1;  // approach axis
  const int b = 1 - a;              // closing axis
  const double sign = (mode % 2 == 1) ? 1.0 : -1.0;
  const std::string tag = "handover(" + robot + "," + object + "," + std::to_string(mode) + ")";

  add_gripper_switch(spec, "handover_" + robot + "_" + object, time, object, r.tcp, unit(a, sign),
                     Eigen::Vector3d::Unit(b), Eigen::Vector3d(0.0, 0.0, -0.25 * size.z()));

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".level", axis_alignment(tag + ".level", tcp, z, obj, z), time, time, RowType::kEquality);
  spec.add(tag + ".approach_b", axis_alignment(tag + ".approach_b", tcp, z, obj, Eigen::Vector3d::Unit(b)), time, time,
           RowType::kEquality);
  spec.add(tag + ".approach", axis_alignment(tag + ".approach", tcp, z, obj, Eigen::Vector3d::Unit(a)), time, time,
           RowType::kInequality, -sign, Eigen::VectorXd::Constant(1, 0.5 * sign));
  spec.add(tag + ".closing", axis_alignment(tag + ".closing", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half(0.005, 0.005, 0.0);
  // Lower part of the object: from kGraspFaceMargin above the bottom to 0.07 m below the top.
  const double lo = -0.5 * size.z() + kGraspFaceMargin, hi = 0.5 * size.z() - 0.07;
  center.z() = 0.5 * (lo + hi);
  half.z() = std::max(0.0, 0.5 * (hi - lo));
  spec.add(tag + ".where", inside_box(tag + ".where", tcp, Eigen::Vector3d::Zero(), obj, center, half, 0.0), time, time,
           RowType::kInequality);
  if (size[b] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[b] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
}

void reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const Eigen::Vector3d& position,
           double time) {
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp);
  const std::string tag = "reach(" + robot + ")";
  spec.add(tag + ".pos", frame_position(tag + ".pos", tcp), time, time, RowType::kEquality, 1.0, position);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".down_x", axis_alignment(tag + ".down_x", tcp, Eigen::Vector3d::UnitX(), 0, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down_y", axis_alignment(tag + ".down_y", tcp, Eigen::Vector3d::UnitY(), 0, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down", axis_alignment(tag + ".down", tcp, z, 0, z), time, time, RowType::kInequality, 1.0,
           Eigen::VectorXd::Constant(1, -0.5));
}

}  // namespace dvr::domains::pick_place
