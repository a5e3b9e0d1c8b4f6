// Checks of a plan_scene result from its trajectory, independent of the NLP that produced it;
// shared by the planning tests and the learned planner's tests.
#pragma once

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "domains/pick_place/domain.h"
#include "motion/trajectory.h"
#include "planning/planner.h"

namespace dvr::testing {

// The target's final pose from the trajectory: inside the goal square (table coordinates, the
// table frame is at z = 0.6 with identity rotation in every shipped scene), its bottom on the
// table top and its z axis vertical.
inline void expect_on_goal(const planning::PlanningScene& s, const planning::PlanResult& r) {
  ASSERT_TRUE(r.solved);
  ASSERT_NE(r.path, nullptr);
  ASSERT_TRUE(r.path->feasible);
  const auto& goal = s.domain_data<domains::pick_place::Goal>();
  const motion::Region& region = s.regions.at(goal.region);
  const motion::Trajectory t = motion::make_trajectory(*r.path, s.world, s.name);
  std::size_t k = 0;
  while (k < t.objects.size() && t.objects[k] != goal.object) ++k;
  ASSERT_LT(k, t.objects.size());
  const Eigen::Isometry3d& start = t.object_poses.front()[k];
  const Eigen::Isometry3d& end = t.object_poses.back()[k];
  const Eigen::Vector3d p = end.translation() - Eigen::Vector3d(0, 0, 0.6);
  EXPECT_LE(std::abs(p.x() - region.center.x()), region.half.x() + 1e-3) << p.transpose();
  EXPECT_LE(std::abs(p.y() - region.center.y()), region.half.y() + 1e-3) << p.transpose();
  // Resting: the same height above the table as at the start (every object starts on the table).
  EXPECT_NEAR(end.translation().z(), start.translation().z(), 1e-3);
  EXPECT_GT(end.linear()(2, 2), std::cos(0.01));
}

}  // namespace dvr::testing
