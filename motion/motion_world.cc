#include "motion/motion_world.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace dvr::motion {

namespace {
core::InputLocation key(const std::string& k) { return {"", 0, 0, k}; }
}  // namespace

const RobotInfo& MotionWorld::robot(const std::string& name) const {
  for (const RobotInfo& r : robots) {
    if (r.name == name) return r;
  }
  throw core::InputError(key("robot"), "unknown robot '" + name + "'");
}

Eigen::Vector3d MotionWorld::object_size(const std::string& object) const {
  const geometry::Frame& f = world.tree.frame(world.tree.frame_index(object));
  if (f.shapes.empty()) throw core::InputError(key("object"), "object '" + object + "' has no shape");
  const geometry::Aabb box = f.shapes.front().shape->local_aabb();
  return box.hi - box.lo;
}

double MotionWorld::object_bottom(const std::string& object) const {
  const geometry::Frame& f = world.tree.frame(world.tree.frame_index(object));
  if (f.shapes.empty()) throw core::InputError(key("object"), "object '" + object + "' has no shape");
  double lo = std::numeric_limits<double>::infinity();
  for (const geometry::AttachedShape& s : f.shapes) lo = std::min(lo, s.shape->aabb(s.pose).lo.z());
  return lo;
}

MotionWorld make_motion_world(geometry::World world) {
  MotionWorld mw;
  for (const geometry::UrdfRobot& r : world.robots) {
    RobotInfo info;
    info.name = r.prefix;
    if (!info.name.empty() && info.name.back() == '_') info.name.pop_back();
    info.base = r.prefix + "link0";
    info.hand = r.prefix + "hand";
    info.tcp = r.prefix + "tcp";
    for (int j = 1; j <= 7; ++j) info.joints.push_back(r.prefix + "joint" + std::to_string(j));
    for (const std::string& f : {info.base, info.hand, info.tcp}) world.tree.frame_index(f);
    mw.robots.push_back(std::move(info));
  }
  for (int o : world.objects) mw.objects.push_back(world.tree.frame(o).name);
  mw.world = std::move(world);
  return mw;
}

ArmReach arm_reach(const MotionWorld& world, const std::string& robot) {
  const RobotInfo& r = world.robot(robot);
  const std::string prefix = r.base.substr(0, r.base.size() - std::string("link0").size());
  geometry::KinematicTree tree = world.world.tree;
  tree.forward(world.world.home);
  auto p = [&](const std::string& link) { return tree.pose(tree.frame_index(prefix + link)).translation(); };
  ArmReach b;
  b.shoulder = p("link2");
  b.link7 = (p("link4") - p("link2")).norm() + (p("link5") - p("link4")).norm() + (p("link7") - p("link5")).norm();
  b.behind_tcp = (tree.pose(tree.frame_index(r.tcp)).translation() - p("link7")).norm();
  return b;
}

Region table_region(const motion::MotionWorld& world, double margin) {
  const geometry::Frame& table = world.world.tree.frame(world.world.tree.frame_index(world.table));
  geometry::Aabb box;
  box.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  box.hi = -box.lo;
  for (const geometry::AttachedShape& s : table.shapes) {
    const geometry::Aabb b = s.shape->aabb(s.pose);
    box.lo = box.lo.cwiseMin(b.lo);
    box.hi = box.hi.cwiseMax(b.hi);
  }
  if (table.shapes.empty()) throw core::InputError(core::InputLocation{world.world.source, 0, 0, "frames.table"}, "the table frame has no shape");
  Region r;
  r.surface = world.table;
  r.center = 0.5 * (box.lo + box.hi).head<2>();
  r.half = (0.5 * (box.hi - box.lo).head<2>().array() - margin).max(0.01).matrix();
  return r;
}

geometry::RasterConfig table_raster_config(const MotionWorld& world, int resolution) {
  geometry::KinematicTree tree = world.world.tree;
  tree.forward(world.world.home);
  const Region table = table_region(world, 0.0);
  const Eigen::Isometry3d pose = tree.pose(tree.frame_index(table.surface));
  geometry::RasterConfig rc;
  rc.x_min = pose.translation().x() + table.center.x() - table.half.x();
  rc.x_max = pose.translation().x() + table.center.x() + table.half.x();
  rc.y_min = pose.translation().y() + table.center.y() - table.half.y();
  rc.y_max = pose.translation().y() + table.center.y() + table.half.y();
  rc.width = rc.height = resolution;
  rc.table_z = pose.translation().z();
  return rc;
}

PathSpec base_spec(const MotionWorld& world, bool collisions) {
  PathSpec spec;
  spec.tree = world.world.tree;
  spec.start = world.world.home;
  for (const RobotInfo& r : world.robots) {
    spec.active.insert(spec.active.end(), r.joints.begin(), r.joints.end());
    spec.collisions.robot_roots.push_back(r.base);
    spec.collisions.grippers.push_back(r.hand);
  }
  spec.collisions.objects = world.objects;
  spec.collisions.enabled = collisions;
  return spec;
}

}  // namespace dvr::motion
