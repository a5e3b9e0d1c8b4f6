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
