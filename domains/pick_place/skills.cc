#include "domains/pick_place/skills.h"

#include <algorithm>
#include <cmath>
#include <functional>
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

namespace {

struct TopGraspAxes {
  int a = 0;          // closing axis of the object
  int b = 1;          // free axis
  double sign = 1.0;  // closing direction
};

TopGraspAxes top_axes(int mode) {
  TopGraspAxes t;
  t.a = mode <= 2 ? 0 : 1;
  t.b = 1 - t.a;
  t.sign = (mode % 2 == 1) ? 1.0 : -1.0;
  return t;
}

void check_mode(int mode) {
  if (mode < 1 || mode > 4) throw core::InputError(key("mode"), core::expected_got("a grasp mode 1..4", std::to_string(mode)));
}

// Heights of the TCP above the object's origin that a top grasp allows: kMinGraspDepth ..
// kMaxGraspDepth below the top, the fingertips `clearance` above the bottom. lo > hi when the
// object is too low (the rows then report the missing height).
std::pair<double, double> top_grasp_heights(const MotionWorld& world, const std::string& object, double clearance) {
  const double bottom = world.object_bottom(object), top = bottom + world.object_size(object).z();
  const double lo = std::max(top - kMaxGraspDepth, bottom + kFingertipBeyondTcp + clearance);
  return {lo, top - kMinGraspDepth};
}

// The rows of a top grasp by `robot` of `object` in `mode` at `time`, named `tag`, and its switch
// (initialized with the TCP `offset_b` along the free axis from the top face's centre line).
void add_top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
                   int mode, double time, const std::string& switch_name, const std::string& tag, double offset_b) {
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const TopGraspAxes ax = top_axes(mode);
  const auto [lo, hi] = top_grasp_heights(world, object, spec.collisions.margin);

  // Initial guess: the object below the TCP as the grasp asks (TCP axes in object coordinates).
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  at[ax.b] = offset_b;
  at.z() = 0.5 * (lo + hi);
  add_gripper_switch(spec, switch_name, time, object, r.tcp, -Eigen::Vector3d::UnitZ(), unit(ax.a, ax.sign), at);

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".down_x", axis_alignment(tag + ".down_x", tcp, Eigen::Vector3d::UnitX(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down_y", axis_alignment(tag + ".down_y", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down", axis_alignment(tag + ".down", tcp, z, obj, z), time, time, RowType::kInequality, 1.0,
           Eigen::VectorXd::Constant(1, -0.5));
  spec.add(tag + ".axis",
           axis_alignment(tag + ".axis", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(ax.b)), time, time,
           RowType::kEquality);
  // sign * dot >= 0.5  <=>  -(sign * dot - 0.5) <= 0.
  spec.add(tag + ".side",
           axis_alignment(tag + ".side", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(ax.a)), time, time,
           RowType::kInequality, -ax.sign, Eigen::VectorXd::Constant(1, 0.5 * ax.sign));
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  half[ax.a] = 0.005;
  half[ax.b] = std::max(0.0, 0.5 * size[ax.b] - kGraspFaceMargin);
  spec.add(tag + ".on_top",
           inside_box(tag + ".on_top", tcp, Eigen::Vector3d::Zero(), obj, Eigen::Vector3d::Zero(), half, 0.0, {0, 1}),
           time, time, RowType::kInequality);
  // The depth range (a negative half width when the object is too low: both rows violated).
  spec.add(tag + ".depth",
           inside_box(tag + ".depth", tcp, Eigen::Vector3d::Zero(), obj, Eigen::Vector3d(0.0, 0.0, 0.5 * (lo + hi)),
                      Eigen::Vector3d(0.0, 0.0, 0.5 * (hi - lo)), 0.0, {2}),
           time, time, RowType::kInequality);
  if (size[ax.a] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[ax.a] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
  if (hi < lo) {  // too low for the fingers' minimal overlap above the fingertip clearance
    spec.add(tag + ".height", constant(tag + ".height", lo - hi), time, time, RowType::kInequality);
  }
}

}  // namespace

Hold top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
               int mode, double time) {
  check_mode(mode);
  const std::string tag = "grasp(" + robot + "," + object + "," + std::to_string(mode) + ")";
  add_top_grasp(spec, world, robot, object, mode, time, "grasp_" + robot + "_" + object, tag, 0.0);
  return Hold{robot, Hold::Kind::kTop, mode};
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

bool side_handover_possible(const MotionWorld& world, const std::string& object, double margin) {
  return world.object_size(object).z() >= kPalmRadius + margin + kSideGraspBelowTop;
}

namespace {

// The side-grasp handover (see handover() in skills.h).
void add_side_handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
                       int mode, double time, const std::string& tag, const Hold& giver) {
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const int a = mode <= 2 ? 0 : 1;  // approach axis
  const int b = 1 - a;              // closing axis
  const double sign = (mode % 2 == 1) ? 1.0 : -1.0;
  const double bottom = world.object_bottom(object), top = bottom + size.z();

  // The TCP kMinGraspDepth .. kMaxGraspDepth behind the approached face (at -sign * size[a] / 2),
  // centred along the closing axis, in the height window below the giver's fingers.
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
  center[a] = sign * (-0.5 * size[a] + 0.5 * (kMinGraspDepth + kMaxGraspDepth));
  half[a] = 0.5 * (kMaxGraspDepth - kMinGraspDepth);
  half[b] = 0.005;
  const double lo = bottom + kPalmRadius + spec.collisions.margin, hi = top - kSideGraspBelowTop;
  center.z() = 0.5 * (lo + hi);
  half.z() = 0.5 * (hi - lo);  // negative when the object is too low: the rows report it
  add_gripper_switch(spec, "handover_" + robot + "_" + object, time, object, r.tcp, unit(a, sign),
                     Eigen::Vector3d::Unit(b), center);

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".level", axis_alignment(tag + ".level", tcp, z, obj, z), time, time, RowType::kEquality);
  spec.add(tag + ".approach_b", axis_alignment(tag + ".approach_b", tcp, z, obj, Eigen::Vector3d::Unit(b)), time, time,
           RowType::kEquality);
  spec.add(tag + ".approach", axis_alignment(tag + ".approach", tcp, z, obj, Eigen::Vector3d::Unit(a)), time, time,
           RowType::kInequality, -sign, Eigen::VectorXd::Constant(1, 0.5 * sign));
  spec.add(tag + ".closing", axis_alignment(tag + ".closing", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".where", inside_box(tag + ".where", tcp, Eigen::Vector3d::Zero(), obj, center, half, 0.0), time, time,
           RowType::kInequality);
  if (size[b] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[b] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
  if (hi < lo) {
    spec.add(tag + ".height", constant(tag + ".height", lo - hi), time, time, RowType::kInequality);
  }
  if (giver.kind == Hold::Kind::kTop && top_axes(giver.mode).a == a) {
    // The giver's finger on the approached face vs the taker's palm, in the plane of the approach
    // axis (u: outward from the face) and the vertical, at the most favourable values: the taker
    // at its shallowest depth (palm farthest out), the giver's TCP 5 mm off centre away from the
    // face (its finger closest to the face), the giver at its shallowest depth (finger bottom
    // highest) and the taker's TCP at the window's bottom. The palm is a cylinder along the
    // closing axis, longer than the finger's offsets along it.
    const double palm_u = kPalmBehindTcp - kMinGraspDepth;
    const double finger_u = kFingerOpening + kFingerThickness - 0.005 - 0.5 * size[a];
    const double finger_bottom = top - kMinGraspDepth - kFingertipBeyondTcp;
    const double clearance = std::hypot(std::max(0.0, palm_u - finger_u), std::max(0.0, finger_bottom - lo)) - kPalmRadius;
    constexpr double kSlack = 2e-3;  // the rows' feasibility tolerance on either side
    if (clearance + kSlack < spec.collisions.margin) {
      spec.add(tag + ".palm_under_fingers", constant(tag + ".palm_under_fingers", spec.collisions.margin - clearance),
               time, time, RowType::kInequality);
    }
  }
}

// Which side of the giver's grasp the taker's starts on: towards the taker's own base along the
// object's free axis b (in the start configuration).
double taker_side(const MotionWorld& world, const std::string& taker, const std::string& giver,
                  const std::string& object, int b) {
  geometry::KinematicTree tree = world.world.tree;
  tree.forward(world.world.home);
  const Eigen::Isometry3d obj = tree.pose(tree.frame_index(object));
  const Eigen::Vector3d d = tree.pose(tree.frame_index(world.robot(taker).base)).translation() -
                            tree.pose(tree.frame_index(world.robot(giver).base)).translation();
  return (obj.linear().transpose() * d)[b] >= 0.0 ? 1.0 : -1.0;
}

}  // namespace

Hold handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object, int mode,
              double time, const Hold& giver) {
  check_mode(mode);
  if (giver.robot == robot) {
    throw core::InputError(key("robot"), "a handover to '" + robot + "' of '" + object + "', which it holds already");
  }
  world.robot(giver.robot);  // throws for an unknown giver
  const std::string tag = "handover(" + robot + "," + object + "," + std::to_string(mode) + ")";
  const double margin = spec.collisions.margin;
  if (side_handover_possible(world, object, margin)) {
    add_side_handover(spec, world, robot, object, mode, time, tag, giver);
    return Hold{robot, Hold::Kind::kSide, mode};
  }
  // Top-top: the taker's top grasp beside the giver's, along the common free axis b.
  const TopGraspAxes ax = top_axes(mode);
  const Eigen::Vector3d size = world.object_size(object);
  const double free_half = std::max(0.0, 0.5 * size[ax.b] - kGraspFaceMargin);
  const double side = taker_side(world, robot, giver.robot, object, ax.b);
  add_top_grasp(spec, world, robot, object, mode, time, "handover_" + robot + "_" + object, tag,
                side * std::min(kTopHandoverSeparation, free_half));
  const int tcp = spec.frame(world.robot(robot).tcp), giver_tcp = spec.frame(world.robot(giver.robot).tcp);
  if (giver.kind == Hold::Kind::kTop && top_axes(giver.mode).a != ax.a) {
    // Crossed closing axes: the palms (0.18 m long along the closing axis) cannot both fit on
    // an object narrow enough to be grasped across either axis (see skills.h).
    spec.add(tag + ".crossed_hands", constant(tag + ".crossed_hands", 1.0), time, time, RowType::kInequality);
  }
  if (2.0 * free_half < kTopHandoverSeparation) {
    // Both TCPs at opposite ends of the free range are still too close: the object is too short.
    spec.add(tag + ".length", constant(tag + ".length", kTopHandoverSeparation - 2.0 * free_half), time, time,
             RowType::kInequality);
  }
  // sep^2 - x^2 <= 0, x = the giver's TCP along the taker's TCP x axis (the free axis b).
  spec.add(tag + ".separation",
           squared(select_rows(relative_position(tag + ".separation", giver_tcp, tcp), {0})), time, time,
           RowType::kInequality, -1.0, Eigen::VectorXd::Constant(1, kTopHandoverSeparation * kTopHandoverSeparation));
  return Hold{robot, Hold::Kind::kTop, mode};
}

void grasp(PathSpec& spec, const MotionWorld& world, Holds& holds, const std::string& robot, const std::string& object,
           int mode, double time) {
  auto it = holds.find(object);
  if (it != holds.end() && it->second.robot != robot) {
    it->second = handover(spec, world, robot, object, mode, time, it->second);
  } else {
    holds[object] = top_grasp(spec, world, robot, object, mode, time);
  }
}


double reach_shortfall(const MotionWorld& world, const std::string& robot, const TcpRegion& region) {
  const motion::ArmReach b = motion::arm_reach(world, robot);
  geometry::KinematicTree tree = world.world.tree;
  tree.forward(world.world.home);
  const Eigen::Vector3d s = tree.pose(tree.frame_index(region.frame)).inverse(Eigen::Isometry) * b.shoulder;
  // Horizontal distance from the shoulder axis to the TCP region, then to link7's positions.
  const Eigen::Vector2d outside =
      ((s.head<2>() - region.center).cwiseAbs() - region.half).cwiseMax(0.0);
  double horizontal = std::max(0.0, outside.norm() - region.radius);
  double lo = region.z_lo, hi = region.z_hi;
  if (region.hand_down) {
    lo += b.behind_tcp;
    hi += b.behind_tcp;
  } else {
    horizontal = std::max(0.0, horizontal - b.behind_tcp);
  }
  const double vertical = s.z() < lo ? lo - s.z() : s.z() > hi ? s.z() - hi : 0.0;
  return std::hypot(horizontal, vertical) - b.link7;
}

TcpRegion grasp_tcp_region(const MotionWorld& world, const std::string& object, const Region& place, Hold::Kind kind,
                           double margin, double bottom_height) {
  const Eigen::Vector3d size = world.object_size(object);
  const double bottom = world.object_bottom(object), top = bottom + size.z();
  TcpRegion r;
  r.frame = place.surface;
  r.center = place.center;
  r.half = place.half;
  r.radius = 0.5 * size.head<2>().norm();  // the TCP lies over (or inside) the object's footprint
  // Heights above the surface of the TCP (the object's bottom on the surface): its grasp window,
  // widened to the whole object (and the palm's reach past it) for simplicity.
  r.z_lo = 0.0;
  r.z_hi = top - bottom;
  r.hand_down = kind == Hold::Kind::kTop;
  if (kind == Hold::Kind::kTop) {
    r.z_lo = std::max(0.0, top - bottom - kMaxGraspDepth);
  } else {
    r.z_lo = kPalmRadius + margin;
  }
  r.z_lo += bottom_height;
  r.z_hi += bottom_height;
  return r;
}

void require_reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const TcpRegion& region,
                   const std::string& tag, double time) {
  constexpr double kSlack = 1e-3;  // m: rounding of the link distances
  const double shortfall = reach_shortfall(world, robot, region);
  if (shortfall > kSlack) {
    spec.add(tag + ".reach", constant(tag + ".reach", shortfall), time, time, solvers::RowType::kInequality);
  }
}

double placement_blocked(const MotionWorld& world, const std::string& object, const Region& region,
                         const std::string& other, double margin) {
  const geometry::KinematicTree& start = world.world.tree;
  geometry::KinematicTree tree = start;
  tree.forward(world.world.home);
  const Eigen::Isometry3d surface = tree.pose(tree.frame_index(region.surface));
  const geometry::Frame& of = tree.frame(tree.frame_index(other));
  const geometry::Frame& pf = tree.frame(tree.frame_index(object));
  if (of.shapes.size() != 1 || pf.shapes.size() != 1) return 0.0;
  // The other object in surface coordinates: upright and resting on the surface plane.
  const Eigen::Isometry3d o = surface.inverse(Eigen::Isometry) * tree.pose(tree.frame_index(other)) * of.shapes[0].pose;
  if (o.linear().col(2).z() < 1.0 - 1e-9) return 0.0;
  const double o_bottom = o.translation().z() - 0.5 * of.shapes[0].shape->height();
  if (std::abs(o_bottom) > 1e-3) return 0.0;
  // Distance from a surface point to the other's footprint.
  std::function<double(const Eigen::Vector2d&)> distance;
  const std::string type = of.shapes[0].shape->type();
  const Eigen::Vector2d c = o.translation().head<2>();
  if (type == "cylinder") {
    const double r = static_cast<const geometry::Cylinder&>(*of.shapes[0].shape).radius();
    distance = [c, r](const Eigen::Vector2d& p) { return std::max(0.0, (p - c).norm() - r); };
  } else if (type == "box") {
    const Eigen::Vector2d half = 0.5 * static_cast<const geometry::Box&>(*of.shapes[0].shape).size().head<2>();
    const Eigen::Matrix2d rot = o.linear().topLeftCorner<2, 2>();
    distance = [c, half, rot](const Eigen::Vector2d& p) {
      const Eigen::Vector2d local = rot.transpose() * (p - c);
      return ((local.cwiseAbs() - half).cwiseMax(0.0)).norm();
    };
  } else {
    return 0.0;
  }
  // The placed object's inscribed radius (its footprint holds that disc around its origin).
  double inscribed = 0.0;
  const std::string ptype = pf.shapes[0].shape->type();
  if (ptype == "cylinder") inscribed = static_cast<const geometry::Cylinder&>(*pf.shapes[0].shape).radius();
  if (ptype == "box") inscribed = 0.5 * static_cast<const geometry::Box&>(*pf.shapes[0].shape).size().head<2>().minCoeff();
  if (!pf.shapes[0].pose.translation().head<2>().isZero(1e-9)) inscribed = 0.0;  // origin off the shape's axis
  double farthest = 0.0;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      farthest = std::max(farthest, distance(region.center + Eigen::Vector2d(sx * region.half.x(), sy * region.half.y())));
    }
  }
  return inscribed + margin - farthest;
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
