#include "motion/collisions.h"

#include <vector>

#include "core/error.h"

namespace dvr::motion {
namespace {

enum class Owner { kStatic, kRobot, kObject };

struct ShapeInfo {
  Owner owner = Owner::kStatic;
  int index = -1;        // robot or object index
  bool gripper = false;  // inside the robot's gripper subtree
  int moving_joints = 0;
};

}  // namespace

CollisionCandidates collision_candidates(const geometry::KinematicTree& tree, const CollisionSpec& spec,
                                         CollisionShapeCache& cache) {
  std::vector<int> robots, grippers, objects;
  for (const std::string& n : spec.robot_roots) robots.push_back(tree.frame_index(n));
  for (const std::string& n : spec.grippers) grippers.push_back(tree.frame_index(n));
  for (const std::string& n : spec.objects) objects.push_back(tree.frame_index(n));
  DVR_DEMAND(grippers.empty() || grippers.size() == robots.size(),
             "collisions: " << grippers.size() << " grippers for " << robots.size() << " robots");

  CollisionCandidates out;
  std::vector<ShapeInfo> info;
  std::vector<int> deps;
  for (int f = 0; f < tree.num_frames(); ++f) {
    const geometry::Frame& frame = tree.frame(f);
    if (frame.shapes.empty()) continue;
    ShapeInfo si;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (tree.is_ancestor(objects[o], f)) {
        si.owner = Owner::kObject;
        si.index = static_cast<int>(o);
      }
    }
    if (si.owner == Owner::kStatic) {
      for (std::size_t r = 0; r < robots.size(); ++r) {
        if (tree.is_ancestor(robots[r], f)) {
          si.owner = Owner::kRobot;
          si.index = static_cast<int>(r);
          si.gripper = !grippers.empty() && tree.is_ancestor(grippers[r], f);
        }
      }
    }
    deps.clear();
    frame_dependencies(tree, f, deps);
    si.moving_joints = static_cast<int>(deps.size());
    for (const geometry::AttachedShape& s : frame.shapes) {
      auto it = cache.find(s.shape.get());
      if (it == cache.end()) it = cache.emplace(s.shape.get(), geometry::DistanceShape(s.shape)).first;
      out.shapes.push_back(CollisionShape{frame.name + "/" + s.name, f, it->second, s.pose});
      info.push_back(si);
    }
  }
  const int n = static_cast<int>(out.shapes.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      ShapeInfo a = info[i], b = info[j];
      CollisionCandidates::Pair p;
      p.a = i;
      p.b = j;
      if (static_cast<int>(a.owner) > static_cast<int>(b.owner)) std::swap(a, b);
      bool keep = false;
      if (a.owner == Owner::kStatic && b.owner == Owner::kRobot) {
        keep = b.moving_joints >= 3;
        p.kind = PairKind::kRobotStatic;
      } else if (a.owner == Owner::kRobot && b.owner == Owner::kRobot) {
        keep = spec.robot_robot && a.index != b.index && a.moving_joints >= 3 && b.moving_joints >= 3;
        p.kind = PairKind::kRobotRobot;
      } else if (a.owner == Owner::kRobot && b.owner == Owner::kObject) {
        keep = spec.robot_object && a.moving_joints >= 3;
        p.kind = a.gripper ? PairKind::kGripperObject : PairKind::kRobotObject;
        p.robot = a.index;
        p.object = b.index;
      } else if (a.owner == Owner::kObject && b.owner == Owner::kObject) {
        keep = spec.object_object && a.index != b.index;
        p.kind = PairKind::kObjectObject;
      } else if (a.owner == Owner::kStatic && b.owner == Owner::kObject) {
        keep = true;
        p.kind = PairKind::kObjectStatic;
        p.object = b.index;
      }
      if (keep) out.pairs.push_back(p);
    }
  }
  return out;
}

std::shared_ptr<CollisionFeature> make_collision_feature(const geometry::KinematicTree& tree, const CollisionSpec& spec,
                                                         CollisionShapeCache& cache) {
  CollisionCandidates c = collision_candidates(tree, spec, cache);
  std::vector<std::pair<int, int>> pairs;
  for (const CollisionCandidates::Pair& p : c.pairs) {
    if (p.kind != PairKind::kGripperObject && p.kind != PairKind::kObjectStatic) pairs.emplace_back(p.a, p.b);
  }
  return std::make_shared<CollisionFeature>("collision", std::move(c.shapes), std::move(pairs), spec.margin,
                                            spec.cutoff);
}

}  // namespace dvr::motion
