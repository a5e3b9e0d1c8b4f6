// A set of posed shapes answering "all pairs closer than a cut-off" with signed distances. The
// FCL objects live as long as the world; set_pose() updates transforms in place; an FCL dynamic
// AABB tree over cut-off-inflated bounds skips far-apart pairs before any narrow-phase work.
// Pairs can be excluded (a gripper and the object it holds, neighbouring links of one chain).
// Units: meters. Object ids are dense indices in insertion order. Not thread-safe.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "geometry/distance.h"

namespace dvr::geometry {

class CollisionWorld {
 public:
  using ObjectId = int;

  struct PairDistance {
    ObjectId a = -1, b = -1;  // a < b
    DistanceResult result;    // gradients with respect to the poses of a and b
  };

  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Adds an object; names must be unique (programming error otherwise).
  ObjectId add(const std::string& name, ShapePtr shape, const Eigen::Isometry3d& pose);
  ObjectId add(const std::string& name, const DistanceShape& shape, const Eigen::Isometry3d& pose);
  void set_pose(ObjectId id, const Eigen::Isometry3d& pose);
  const Eigen::Isometry3d& pose(ObjectId id) const;
  const std::string& name(ObjectId id) const;
  const DistanceShape& shape(ObjectId id) const;
  ObjectId find(const std::string& name) const;  // -1 when absent
  int size() const;

  // Pair filtering: excluded pairs are never reported (default: every pair is included).
  void exclude_pair(ObjectId a, ObjectId b);
  void include_pair(ObjectId a, ObjectId b);
  bool is_excluded(ObjectId a, ObjectId b) const;

  // Every included pair whose signed distance is below `cutoff` (m), sorted by (a, b). `out` is
  // cleared and refilled (its capacity is reused). Uses the broadphase.
  void query(double cutoff, std::vector<PairDistance>* out, const DistanceOptions& options = {});
  // The broadphase alone: every included pair whose world bounds, each grown by cutoff / 2,
  // overlap (a superset of the pairs closer than `cutoff`; every included pair when `cutoff` is
  // infinite), sorted. No exact distance is computed.
  void candidates(double cutoff, std::vector<std::pair<ObjectId, ObjectId>>* out);
  // Same answer as query() by computing every included pair's distance (for tests and benchmarks).
  void query_brute_force(double cutoff, std::vector<PairDistance>* out, const DistanceOptions& options = {});
  // The pair of least signed distance among included pairs (every included pair is computed).
  // Requires at least one included pair.
  PairDistance closest_pair(const DistanceOptions& options = {});
  // Narrow-phase calls made by the last query() (the rest was culled by the broadphase).
  int last_narrow_phase_calls() const { return last_narrow_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int last_narrow_ = 0;
};

}  // namespace dvr::geometry
