// Collision world: FCL dynamic AABB tree over inflated world bounds + distance narrow phase.
#include "geometry/collision_world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include "geometry/distance_impl.h"

namespace dvr::geometry {
namespace {

// A broadphase entry whose world AABB we set ourselves (the shape's tight bounds grown by half
// the cut-off), so that overlapping boxes are exactly the pairs that may be within the cut-off.
class BroadphaseObject : public fcl::CollisionObjectd {
 public:
  BroadphaseObject(const std::shared_ptr<fcl::CollisionGeometryd>& geometry, int id)
      : fcl::CollisionObjectd(geometry) {
    setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(id)));
  }
  void set_bounds(const Aabb& box, double margin) {
    aabb.min_ = box.lo - Eigen::Vector3d::Constant(margin);
    aabb.max_ = box.hi + Eigen::Vector3d::Constant(margin);
  }
  int id() const { return static_cast<int>(reinterpret_cast<std::intptr_t>(getUserData())); }
};

}  // namespace

struct CollisionWorld::Impl {
  struct Object {
    std::string name;
    DistanceShape shape;
    Eigen::Isometry3d pose;
    Aabb bounds;  // tight world bounds at pose
    std::unique_ptr<BroadphaseObject> broad;
  };
  std::vector<Object> objects;
  std::unordered_map<std::string, int> by_name;
  std::vector<std::vector<char>> excluded;  // symmetric
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::shared_ptr<fcl::CollisionGeometryd> placeholder = std::make_shared<fcl::Sphered>(1.0);
  double margin = -1.0;  // inflation of the registered bounds
  bool dirty = true;

  void refresh(double cutoff) {
    const double m = std::max(0.0, 0.5 * cutoff);
    if (!dirty && m == margin) return;
    margin = m;
    for (auto& o : objects) o.broad->set_bounds(o.bounds, margin);
    manager.update();
    manager.setup();
    dirty = false;
  }

  void distance(int a, int b, const DistanceOptions& options, PairDistance* out) const {
    out->a = a;
    out->b = b;
    out->result = signed_distance(objects[a].shape, objects[a].pose, objects[b].shape, objects[b].pose, options);
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;

CollisionWorld::ObjectId CollisionWorld::add(const std::string& name, ShapePtr shape, const Eigen::Isometry3d& pose) {
  return add(name, DistanceShape(std::move(shape)), pose);
}

CollisionWorld::ObjectId CollisionWorld::add(const std::string& name, const DistanceShape& shape,
                                             const Eigen::Isometry3d& pose) {
  DVR_DEMAND(impl_->by_name.count(name) == 0, "collision object '" << name << "' added twice");
  const int id = size();
  Impl::Object o{name, shape, pose, shape.shape().aabb(pose), nullptr};
  o.broad = std::make_unique<BroadphaseObject>(impl_->placeholder, id);
  o.broad->set_bounds(o.bounds, std::max(0.0, impl_->margin));
  impl_->manager.registerObject(o.broad.get());
  impl_->objects.push_back(std::move(o));
  impl_->by_name[name] = id;
  for (auto& row : impl_->excluded) row.push_back(0);
  impl_->excluded.emplace_back(impl_->objects.size(), 0);
  impl_->dirty = true;
  return id;
}

void CollisionWorld::set_pose(ObjectId id, const Eigen::Isometry3d& pose) {
  DVR_DEMAND(id >= 0 && id < size(), "object id " << id << " out of range");
  auto& o = impl_->objects[id];
  o.pose = pose;
  o.bounds = o.shape.shape().aabb(pose);
  impl_->dirty = true;
}

const Eigen::Isometry3d& CollisionWorld::pose(ObjectId id) const { return impl_->objects.at(id).pose; }
const std::string& CollisionWorld::name(ObjectId id) const { return impl_->objects.at(id).name; }
const DistanceShape& CollisionWorld::shape(ObjectId id) const { return impl_->objects.at(id).shape; }
int CollisionWorld::size() const { return static_cast<int>(impl_->objects.size()); }

CollisionWorld::ObjectId CollisionWorld::find(const std::string& name) const {
  auto it = impl_->by_name.find(name);
  return it == impl_->by_name.end() ? -1 : it->second;
}

void CollisionWorld::exclude_pair(ObjectId a, ObjectId b) {
  DVR_DEMAND(a >= 0 && b >= 0 && a < size() && b < size(), "object ids " << a << ", " << b << " out of range");
  impl_->excluded[a][b] = impl_->excluded[b][a] = 1;
}

void CollisionWorld::include_pair(ObjectId a, ObjectId b) {
  DVR_DEMAND(a >= 0 && b >= 0 && a < size() && b < size(), "object ids " << a << ", " << b << " out of range");
  impl_->excluded[a][b] = impl_->excluded[b][a] = 0;
}

bool CollisionWorld::is_excluded(ObjectId a, ObjectId b) const { return impl_->excluded.at(a).at(b) != 0; }

void CollisionWorld::candidates(double cutoff, std::vector<std::pair<ObjectId, ObjectId>>* out) {
  out->clear();
  if (!std::isfinite(cutoff)) {
    for (int a = 0; a < size(); ++a) {
      for (int b = a + 1; b < size(); ++b) {
        if (!impl_->excluded[a][b]) out->emplace_back(a, b);
      }
    }
    return;
  }
  impl_->refresh(cutoff);
  struct Data {
    const std::vector<std::vector<char>>* excluded;
    std::vector<std::pair<int, int>>* candidates;
  } data{&impl_->excluded, out};
  impl_->manager.collide(&data, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* raw) {
    auto* d = static_cast<Data*>(raw);
    int a = static_cast<BroadphaseObject*>(o1)->id(), b = static_cast<BroadphaseObject*>(o2)->id();
    if (a > b) std::swap(a, b);
    if (a != b && !(*d->excluded)[a][b]) d->candidates->emplace_back(a, b);
    return false;  // keep going: we want every overlapping pair
  });
  std::sort(out->begin(), out->end());
}

void CollisionWorld::query(double cutoff, std::vector<PairDistance>* out, const DistanceOptions& options) {
  out->clear();
  thread_local std::vector<std::pair<int, int>> pairs;
  candidates(cutoff, &pairs);
  last_narrow_ = static_cast<int>(pairs.size());
  PairDistance pd;
  for (const auto& [a, b] : pairs) {
    impl_->distance(a, b, options, &pd);
    if (pd.result.distance < cutoff) out->push_back(pd);
  }
}

void CollisionWorld::query_brute_force(double cutoff, std::vector<PairDistance>* out, const DistanceOptions& options) {
  out->clear();
  PairDistance pd;
  for (int a = 0; a < size(); ++a) {
    for (int b = a + 1; b < size(); ++b) {
      if (impl_->excluded[a][b]) continue;
      impl_->distance(a, b, options, &pd);
      if (pd.result.distance < cutoff) out->push_back(pd);
    }
  }
}

CollisionWorld::PairDistance CollisionWorld::closest_pair(const DistanceOptions& options) {
  PairDistance best, pd;
  best.result.distance = std::numeric_limits<double>::infinity();
  for (int a = 0; a < size(); ++a) {
    for (int b = a + 1; b < size(); ++b) {
      if (impl_->excluded[a][b]) continue;
      impl_->distance(a, b, options, &pd);
      if (pd.result.distance < best.result.distance) best = pd;
    }
  }
  DVR_DEMAND(best.a >= 0, "closest_pair needs at least one included pair");
  return best;
}

}  // namespace dvr::geometry
