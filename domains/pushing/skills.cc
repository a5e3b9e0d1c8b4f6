#include "domains/pushing/skills.h"

#include <cmath>

#include "core/error.h"
#include "motion/contact.h"
#include "motion/features.h"

namespace dvr::domains::pushing {

using motion::PathSpec;
using solvers::RowType;

namespace {

void require_in(double value, double lo, double hi, const std::string& key) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    throw core::InputError({"", 0, 0, "pushing." + key},
                           core::expected_got("a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                                              std::to_string(value)));
  }
}

Eigen::Vector3d unit(int axis) { return Eigen::Vector3d::Unit(axis); }


}  // namespace

void PushSettings::validate() const {
  physics.validate();
  require_in(contact_start, 0.0, 0.95, "contact_start");
  require_in(poa_tolerance, 0.0, 0.05, "poa_tolerance");
  require_in(face_margin, 0.0, 0.05, "face_margin");
  require_in(force_weight, 0.0, 1e6, "force_weight");
  require_in(force_acc_weight, 0.0, 1e6, "force_acc_weight");
  require_in(poa_acc_weight, 0.0, 1e6, "poa_acc_weight");
  require_in(sliding_weight, 0.0, 1e6, "sliding_weight");
  require_in(tangential_scale, 1e-3, 1e6, "tangential_scale");
  require_in(max_speed, 1e-3, 100.0, "max_speed");
  require_in(max_turn_rate, 1e-3, 1000.0, "max_turn_rate");
}

void grasp_tool(PathSpec& spec, const motion::MotionWorld& world, const ToolFrames& tool, double time) {
  DVR_DEMAND(world.robots.size() == 1, "pushing has one arm, the world has " << world.robots.size());
  const motion::RobotInfo& r = world.robots.front();
  const int tcp = spec.frame(r.tcp), t = spec.frame(tool.tool);
  // TCP in the tool frame: at the grip point, x along the shaft (tool y), y across it (tool x),
  // z down (-tool z).
  Eigen::Isometry3d tcp_in_tool = Eigen::Isometry3d::Identity();
  tcp_in_tool.linear().col(0) = unit(1);
  tcp_in_tool.linear().col(1) = unit(0);
  tcp_in_tool.linear().col(2) = -unit(2);
  tcp_in_tool.translation() = Eigen::Vector3d(0.0, kGrip, 0.0);
  motion::Switch sw;
  sw.name = "grasp_" + tool.tool;
  sw.time = time;
  sw.frame = tool.tool;
  sw.parent = r.tcp;
  sw.type = geometry::JointType::kFree;
  sw.initial = tcp_in_tool.inverse();
  spec.switches.push_back(sw);
  const std::string tag = "grasp(" + tool.tool + ")";
  spec.add(tag + ".grip", motion::relative_position(tag + ".grip", tcp, t), time, time, RowType::kEquality, 1.0,
           tcp_in_tool.translation());
  // Rotation: TCP z orthogonal to tool x and y, TCP y orthogonal to tool y (equalities); the
  // signs by inequalities (TCP z against tool z, TCP y along tool x).
  spec.add(tag + ".zx", motion::axis_alignment(tag + ".zx", tcp, unit(2), t, unit(0)), time, time, RowType::kEquality);
  spec.add(tag + ".zy", motion::axis_alignment(tag + ".zy", tcp, unit(2), t, unit(1)), time, time, RowType::kEquality);
  spec.add(tag + ".yy", motion::axis_alignment(tag + ".yy", tcp, unit(1), t, unit(1)), time, time, RowType::kEquality);
  Eigen::VectorXd half(1);
  half << -0.5;
  spec.add(tag + ".down", motion::axis_alignment(tag + ".down", tcp, unit(2), t, unit(2)), time, time,
           RowType::kInequality, 1.0, half);
  spec.add(tag + ".across", motion::axis_alignment(tag + ".across", tcp, unit(1), t, unit(0)), time, time,
           RowType::kInequality, -1.0, -half);
}

void push(PathSpec& spec, const motion::MotionWorld& world, const std::string& part, const std::string& object,
          int face, double time, const PushSettings& s, PushLog& log) {
  const int a = spec.frame(part), b = spec.frame(object);
  const motion::CollisionShape part_shape = motion::frame_shape(spec.tree, a);
  const motion::CollisionShape object_shape = motion::frame_shape(spec.tree, b);
  const geometry::AttachedShape& attached = spec.tree.frame(b).shapes.front();
  const motion::ContactFace f = motion::side_face(*attached.shape, face, attached.pose);
  const double from = time - 1.0 + s.contact_start;
  const int c = static_cast<int>(spec.contacts.size());
  const std::string tag = "push(" + part + "," + object + ",f" + std::to_string(face + 1) + ")@" +
                          std::to_string(static_cast<int>(time));
  motion::ContactSpec contact;
  contact.name = tag;
  contact.a = part;
  contact.b = object;
  contact.from = from;
  contact.to = time;
  contact.face = f;
  // Normal forces: lambda along the face's inward normal, or three components with the
  // tangential rows below and the solution projected (PushSettings::force_along_normal).
  contact.force_along_normal = s.force_along_normal;
  contact.normal_force_only = !s.force_along_normal;
  // The touch row's allowance below: the motion into and out of the push between slices may
  // reach it and no deeper (BoundOptions::collision_contact_substeps).
  contact.penetration = s.touch_equality ? 0.0 : s.penetration;
  spec.contacts.push_back(contact);
  log.contacts[object].push_back(c);
  if (!log.first_push.count(object)) {
    // The object slides from the start of its first push's phase (the previous action's key
    // slice), so that at one slice per phase the contact's slice can move it; until the contact
    // starts the quasi-static rows hold it at rest.
    const double slide = s.slide_from_phase_start ? time - 1.0 : from;
    log.first_push[object] = slide;
    motion::Switch sw;
    sw.name = "slide_" + object;
    sw.time = slide;
    sw.frame = object;
    sw.parent = world.table;
    sw.type = geometry::JointType::kPlanar;
    sw.planar_height = -world.object_bottom(object);
    sw.moving = true;
    spec.switches.push_back(sw);
  }
  // Touch. As an equality d = 0 (touch_equality) the row sits where the box-box distance is
  // non-smooth. By default the PoA rows make the touch instead: the PoA within poa_tolerance of
  // the part's surface (both sides) and on the object's face; the distance row only bounds the
  // penetration (d >= -penetration), inactive at a proper contact.
  Eigen::VectorXd allowance(1);
  allowance << (s.touch_equality ? 0.0 : s.penetration);
  spec.add(tag + ".touch",
           motion::negative_distance(tag + ".touch", a, part_shape.shape, part_shape.pose, b, object_shape.shape,
                                     object_shape.pose),
           from, time, s.touch_equality ? RowType::kEquality : RowType::kInequality, 1.0, allowance)
      .curvature = s.contact_curvature;
  Eigen::VectorXd tol(1);
  tol << s.poa_tolerance;
  const motion::FeaturePtr on_part = motion::contact_surface_distance(tag + ".on_part", c, part_shape);
  spec.add(tag + ".on_part", on_part, from, time, RowType::kInequality, 1.0, tol).curvature = s.contact_curvature;
  if (!s.touch_equality) {
    spec.add(tag + ".on_part_out", on_part, from, time, RowType::kInequality, -1.0, -tol).curvature =
        s.contact_curvature;
  }
  const motion::FeaturePtr on_face = motion::contact_face(tag + ".on_face", c, b, f, s.face_margin);
  spec.add(tag + ".plane", motion::select_rows(on_face, {0}), from, time, RowType::kEquality);
  spec.add(tag + ".edges", motion::select_rows(on_face, {1, 2, 3, 4}), from, time, RowType::kInequality);
  if (!s.force_along_normal) {
    spec.add(tag + ".push", motion::contact_push(tag + ".push", c, object_shape, f), from, time, RowType::kInequality);
    spec.add(tag + ".normal", motion::contact_tangential(tag + ".normal", c, object_shape, f), from, time,
             RowType::kEquality, s.tangential_scale);
  }
  if (s.force_weight > 0) {
    spec.add(tag + ".force", motion::contact_force(tag + ".force", c), from, time, RowType::kSumOfSquares,
             s.force_weight);
  }
  // Differences of contact variables (over the problem's tau), from where all their states lie
  // inside the interval (outside it the variables are zero constants).
  auto add_difference = [&](const std::string& name, motion::FeaturePtr base, int order, double weight) {
    if (weight <= 0) return;
    motion::Objective& o = spec.add(name, nullptr, from, time, RowType::kSumOfSquares, weight);
    o.skip_slices = order;
    o.timed_feature = [base, order](const motion::Timing& t) { return motion::difference(base, order, t.tau()); };
  };
  add_difference(tag + ".force_acc", motion::contact_force(tag + ".f", c), 2, s.force_acc_weight);
  add_difference(tag + ".poa_acc", motion::contact_point(tag + ".p", c), 2, s.poa_acc_weight);
  add_difference(tag + ".sliding", motion::contact_point_relative(tag + ".p_rel", c, b), 1, s.sliding_weight);
}

void add_quasi_static(PathSpec& spec, const PushSettings& s, const PushLog& log) {
  for (const auto& [object, from] : log.first_push) {
    const int b = spec.frame(object);
    const geometry::AttachedShape& attached = spec.tree.frame(b).shapes.front();
    const motion::QuasiStaticBody body = motion::quasi_static_body(*attached.shape, s.physics.density, attached.pose);
    const std::vector<int> contacts = log.contacts.at(object);
    const std::string name = "qs(" + object + ")";
    const motion::QuasiStaticConstants physics = s.physics;
    for (const bool planar : {true, false}) {
      motion::Objective& o = spec.add(name + (planar ? ".planar" : ".support"), nullptr, from, -1.0,
                                      planar ? RowType::kEquality : RowType::kSumOfSquares);
      o.timed_feature = [=](const motion::Timing& t) {
        return motion::select_rows(motion::quasi_static(name, b, contacts, body, physics, t.tau()),
                                   planar ? motion::planar_rows() : motion::support_rows());
      };
    }
    // Speed limits (PushSettings::max_speed, max_turn_rate): the object's planar twist
    // (vx, vy, wz) within +-limit, two inequality rows per component.
    Eigen::VectorXd limit(3);
    limit << s.max_speed, s.max_speed, s.max_turn_rate;
    for (const double side : {1.0, -1.0}) {
      motion::Objective& o = spec.add(name + (side > 0 ? ".speed_max" : ".speed_min"), nullptr, from, -1.0,
                                      RowType::kInequality, side, side * limit);
      o.timed_feature = [=](const motion::Timing& t) {
        return motion::select_rows(motion::planar_twist(name + ".twist", b, body, t.tau()), motion::planar_rows());
      };
    }
  }
}

void at_goal(PathSpec& spec, const motion::MotionWorld& world, const std::string& object, const Eigen::Vector3d& goal,
             double time) {
  const int o = spec.frame(object), table = spec.frame(world.table);
  const std::string tag = "final(" + object + ")";
  spec.add(tag + ".xy", motion::select_rows(motion::relative_position(tag + ".xy", o, table), {0, 1}), time, time,
           RowType::kEquality, 1.0, goal.head<2>());
  const Eigen::Vector3d gx(std::cos(goal.z()), std::sin(goal.z()), 0.0), gy(-std::sin(goal.z()), std::cos(goal.z()), 0.0);
  spec.add(tag + ".yaw", motion::axis_alignment(tag + ".yaw", o, unit(0), table, gy), time, time, RowType::kEquality);
  Eigen::VectorXd zero(1);
  zero << 0.0;
  spec.add(tag + ".heading", motion::axis_alignment(tag + ".heading", o, unit(0), table, gx), time, time,
           RowType::kInequality, -1.0, zero);
}

double goal_reach_shortfall(const motion::MotionWorld& world, const ToolFrames& tool, const std::string& object,
                            const Eigen::Vector3d& goal) {
  const geometry::KinematicTree& tree0 = world.world.tree;
  geometry::KinematicTree tree = tree0;
  tree.forward(world.world.home);
  const Eigen::Isometry3d table = tree.pose(tree.frame_index(world.table));
  const Eigen::Isometry3d obj = tree.pose(tree.frame_index(object));
  const Eigen::Vector3d start = table.inverse(Eigen::Isometry) * obj.translation();
  const Eigen::Matrix3d rel = table.linear().transpose() * obj.linear();
  const double yaw = std::atan2(rel(1, 0), rel(0, 0));
  const double dyaw = std::abs(std::remainder(goal.z() - yaw, 2.0 * M_PI));
  if ((start.head<2>() - goal.head<2>()).norm() < 1e-3 && dyaw < 1e-3) return 0.0;  // need not move
  // The tool's extent from the grip point (its parts' bounding spheres around it).
  const Eigen::Isometry3d tool_pose = tree.pose(tree.frame_index(tool.tool));
  const Eigen::Vector3d grip = tool_pose * Eigen::Vector3d(0.0, kGrip, 0.0);
  double extent = 0.0;
  for (const std::string& part : {tool.shaft, tool.blade}) {
    const geometry::Frame& f = tree.frame(tree.frame_index(part));
    for (const geometry::AttachedShape& s : f.shapes) {
      const Eigen::Vector3d centre = tree.pose(tree.frame_index(part)) * s.pose.translation();
      extent = std::max(extent, (centre - grip).norm() + s.shape->bounding_radius());
    }
  }
  double radius = 0.0;
  for (const geometry::AttachedShape& s : tree.frame(tree.frame_index(object)).shapes) {
    radius = std::max(radius, s.pose.translation().norm() + s.shape->bounding_radius());
  }
  const motion::ArmReach reach = motion::arm_reach(world, world.robots.front().name);
  const Eigen::Vector3d goal_world = table * Eigen::Vector3d(goal.x(), goal.y(), start.z());
  return (goal_world - reach.shoulder).norm() - (reach.tcp() + extent + radius);
}

}  // namespace dvr::domains::pushing
