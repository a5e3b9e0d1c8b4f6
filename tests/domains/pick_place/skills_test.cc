// The pick_place grasp model and handover variants on real geometry, checked independently of
// the NLP's rows: finger boxes from forward kinematics (domains/assets/panda.urdf: 0.018 x 0.015
// x 0.045 m boxes, centred 0.0233 m below each finger joint's origin and 0.0075 m outside it)
// against the box faces, hand separations, final poses.
#include "domains/pick_place/skills.h"
#include "domains/pick_place/motion_scene.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "motion/bounds.h"
#include "planning/evaluator.h"
#include "planning/planner.h"
#include "planning/scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::domains::pick_place {
namespace {

#define REQUIRE_IPOPT()                                         \
  if (!solvers::solver_available("ipopt")) {                    \
    GTEST_SKIP() << "ipopt: not available in this build";       \
  }

// A dual-Panda planning scene with one box b1 (size sx, sy, sz, resting on the table at x, y) and
// the goal square at (gx, gy), half size 0.05 (the shipped scenes' layout).
std::string scene_yaml(double sx, double sy, double sz, double x, double y, double gx, double gy) {
  auto n = [](double v) { return std::to_string(v); };
  return "name: test\n"
         "domain: pick_place\n"
         "world:\n"
         "  name: test\n"
         "  frames:\n"
         "    - {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, "
         "-0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]}\n"
         "  robots:\n"
         "    - {urdf: \"dvr:panda.urdf\", prefix: left_, parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, "
         "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n"
         "    - {urdf: \"dvr:panda.urdf\", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, "
         "1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}\n"
         "  objects:\n"
         "    - {name: b1, parent: table, pose: {xyz: [" + n(x) + ", " + n(y) + ", " + n(0.5 * sz) +
         "]}, shapes: [{shape: {type: box, size: [" + n(sx) + ", " + n(sy) + ", " + n(sz) + "]}}]}\n"
         "regions:\n"
         "  goal: {surface: table, center: [" + n(gx) + ", " + n(gy) + "], half: [0.05, 0.05]}\n"
         "goal: {object: b1, region: goal}\n";
}

struct Solved {
  planning::PlanningScene scene;
  std::shared_ptr<logic::Task> task;
  std::vector<logic::ActionId> sequence;
  motion::BoundResult bound[3];
};

motion::BoundOptions shipped_options(const planning::PlanningScene& scene) {
  return planning::default_planner_config(*scene.domain).bounds;
}

// All three levels of `actions` (the path solved even when the sequence bound is infeasible).
Solved solve_all(planning::PlanningScene scene, const std::vector<std::string>& actions, motion::BoundOptions o) {
  Solved s;
  s.scene = std::move(scene);
  s.task = std::make_shared<logic::Task>(s.scene.domain->make_task(s.scene));
  for (const std::string& a : actions) s.sequence.push_back(s.task->find_action(a));
  const planning::PlanningScene& sc = s.scene;
  const logic::Task& task = *s.task;
  const std::vector<logic::ActionId> seq = s.sequence;
  const motion::SpecBuilder build = [&sc, &task, seq](int n) { return sc.domain->spec(sc, task, seq, n); };
  const int n = static_cast<int>(actions.size());
  s.bound[0] = motion::solve_pose_bound(build, n, o);
  s.bound[1] = motion::solve_sequence_bound(build, n, o);
  o.solve_infeasible_paths = true;
  s.bound[2] = motion::solve_path(build, n, o, &s.bound[1]);
  return s;
}

planning::PlanningScene scene_of(const std::string& yaml) { return planning::planning_scene_from_string(yaml, "test.yaml", "."); }

geometry::KinematicTree kinematics_at(const motion::BoundResult& r, int slice) {
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  r.problem->slice_kinematics(r.solver.x, slice, tree, q);
  return tree;
}

// The 8 corners of one finger's collision box in world coordinates (from the URDF's numbers,
// not from the skills' constants).
std::vector<Eigen::Vector3d> finger_corners(const geometry::KinematicTree& tree, const std::string& finger, double side) {
  const Eigen::Isometry3d f = tree.pose(tree.frame_index(finger));
  std::vector<Eigen::Vector3d> out;
  for (double dx : {-0.009, 0.009}) {
    for (double dy : {-0.0075, 0.0075}) {
      for (double dz : {-0.0225, 0.0225}) out.push_back(f * Eigen::Vector3d(dx, side * 0.0075 + dy, 0.0233 + dz));
    }
  }
  return out;
}

// How a top grasp's fingers sit on a box (in box coordinates): both fingers outside the box
// across the closing axis, within the face along the other axis, reaching `overlap` below the
// top, their lowest point `clearance` above the box's bottom.
struct FingerFit {
  double overlap = 1e9, clearance = 1e9;
  bool outside_faces = true, within_face = true;
};

FingerFit finger_fit(const geometry::KinematicTree& tree, const std::string& robot, const std::string& box,
                     const Eigen::Vector3d& size) {
  const Eigen::Isometry3d b = tree.pose(tree.frame_index(box)).inverse(Eigen::Isometry);
  FingerFit fit;
  std::vector<Eigen::Vector3d> both;
  for (const auto& [finger, side] : {std::pair<std::string, double>{robot + "_finger_left", 1.0},
                                     std::pair<std::string, double>{robot + "_finger_right", -1.0}}) {
    double lowest = 1e9;
    std::vector<Eigen::Vector3d> corners;
    for (const Eigen::Vector3d& c : finger_corners(tree, finger, side)) corners.push_back(b * c);
    for (const Eigen::Vector3d& c : corners) lowest = std::min(lowest, c.z());
    fit.overlap = std::min(fit.overlap, 0.5 * size.z() - lowest);
    fit.clearance = std::min(fit.clearance, lowest + 0.5 * size.z());
    // The finger's extent across and along the box (the closing axis is the one the fingers
    // lie outside of; decided by the finger's centre).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : corners) centre += c / 8.0;
    const int across = std::abs(centre.x()) / size.x() > std::abs(centre.y()) / size.y() ? 0 : 1;
    const int along = 1 - across;
    for (const Eigen::Vector3d& c : corners) {
      if (c.z() > 0.5 * size.z()) continue;  // above the top: not beside a face
      fit.outside_faces = fit.outside_faces && std::abs(c[across]) >= 0.5 * size[across] - 1e-3;
      fit.within_face = fit.within_face && std::abs(c[along]) <= 0.5 * size[along] + 1e-3;
    }
  }
  return fit;
}

// Low boxes (3 cm and 3.5 cm: the fingertips 1 cm above the table leave 1-2 cm of finger) and a
// tall one are grasped in every mode and placed on the goal; the fingers overlap the box's side
// faces by at least 1 cm from the grasp to the placement, the hand stays clear of the table.
TEST(PickPlaceSkillsTest, LowBoxesAreGraspedByTheFingersAndPlaced) {
  REQUIRE_IPOPT();
  for (double height : {0.035, 0.03, 0.12}) {
    const Eigen::Vector3d size(0.05, 0.04, height);
    const std::string yaml = scene_yaml(size.x(), size.y(), size.z(), 0.45, 0.15, 0.55, 0.35);
    for (int mode : {1, 3}) {
      const std::string m = "m" + std::to_string(mode);
      const Solved s = solve_all(scene_of(yaml), {"(grasp right b1 " + m + ")", "(place right b1 goal)"},
                                 shipped_options(scene_of(yaml)));
      const motion::BoundResult& path = s.bound[2];
      ASSERT_TRUE(s.bound[1].feasible) << height << " " << m << " " << s.bound[1].summary();
      ASSERT_TRUE(path.feasible) << height << " " << m << " " << path.summary();
      EXPECT_TRUE(path.problem->collision_violations(path.solver.x, 1e-3).empty());
      EXPECT_EQ(s.scene.domain->check_solution(s.scene, *s.task, s.sequence, path), "");
      const int grasp = path.problem->switch_slice(0), place = path.problem->switch_slice(1);
      for (int t : {grasp, (grasp + place) / 2, place}) {
        const FingerFit fit = finger_fit(kinematics_at(path, t), "right", "b1", size);
        EXPECT_GE(fit.overlap, 0.01 - 1e-3) << height << " " << m << " slice " << t;
        EXPECT_GE(fit.clearance, 0.01 - 1e-3) << height << " " << m << " slice " << t;
        EXPECT_TRUE(fit.outside_faces) << height << " " << m << " slice " << t;
        EXPECT_TRUE(fit.within_face) << height << " " << m << " slice " << t;
      }
      // At the placement the box rests on the table: the fingertips are that far above it.
      const geometry::KinematicTree at_place = kinematics_at(path, place);
      double lowest = 1e9;
      for (const std::string f : {"right_finger_left", "right_finger_right"}) {
        for (const Eigen::Vector3d& c : finger_corners(at_place, f, f == "right_finger_left" ? 1.0 : -1.0)) {
          lowest = std::min(lowest, c.z());
        }
      }
      EXPECT_GE(lowest, 0.6 + 0.01 - 1e-3) << height << " " << m;
    }
  }
}

// The TCP's position in the box's frame at configuration (tree, q) after forward kinematics.
Eigen::Vector3d tcp_in_box(geometry::KinematicTree& tree, const Eigen::VectorXd& q, const std::string& robot) {
  tree.forward(q);
  return tree.pose(tree.frame_index("b1")).inverse(Eigen::Isometry) * tree.pose(tree.frame_index(robot + "_tcp")).translation();
}

// Every top grasp mode solved (pose bound, Ipopt) on a box elongated along its free axis: 5 cm
// across the closing axis (x for modes 1, 2; y for 3, 4), 14 cm along the other. Per mode, with
// its sign: the fingers close along +x, -x, +y, -y of the box (the TCP's y axis in box
// coordinates). The centring rows (".on_top") are checked against the model's geometry computed
// here: the TCP within 5 mm of the centre line across the closing axis and within the top face
// less 1.5 cm along the free axis (half 7 - 1.5 = 5.5 cm). With the box moved in the hand so that
// the TCP is centred and 3 cm along the free axis the largest row is -5 mm (satisfied); 1.2 cm
// across the closing axis it is +7 mm (violated).
TEST(PickPlaceSkillsTest, EveryTopGraspModeClosesAlongItsSignedAxisAndCentresAcrossIt) {
  REQUIRE_IPOPT();
  for (int mode = 1; mode <= 4; ++mode) {
    const int a = mode <= 2 ? 0 : 1, b = 1 - a;      // closing and free axes (skills.h)
    const double sign = mode % 2 == 1 ? 1.0 : -1.0;  // +x, -x, +y, -y
    Eigen::Vector3d size(0.05, 0.05, 0.06);
    size[b] = 0.14;
    const std::string yaml = scene_yaml(size.x(), size.y(), size.z(), 0.45, 0.15, 0.55, 0.35);
    const planning::PlanningScene scene = scene_of(yaml);
    const logic::Task task = scene.domain->make_task(scene);
    const std::string m = "m" + std::to_string(mode);
    const std::vector<logic::ActionId> seq = {task.find_action("(grasp right b1 " + m + ")")};
    const motion::SpecBuilder build = [&](int n) { return scene.domain->spec(scene, task, seq, n); };
    const motion::BoundResult r = motion::solve_pose_bound(build, 1, shipped_options(scene));
    ASSERT_TRUE(r.feasible) << m << " " << r.summary();
    const int grasp = r.problem->switch_slice(0);
    geometry::KinematicTree tree;
    Eigen::VectorXd q;
    r.problem->slice_kinematics(r.solver.x, grasp, tree, q);
    const Eigen::Matrix3d tcp_in_box_axes = tree.pose(tree.frame_index("b1")).linear().transpose() *
                                            tree.pose(tree.frame_index("right_tcp")).linear();
    EXPECT_GT(sign * tcp_in_box_axes.col(1)[a], 0.999) << m << ": closing axis\n" << tcp_in_box_axes;
    EXPECT_LT(tcp_in_box_axes.col(2).z(), -0.999) << m << ": pointing down";

    // The centring rows at the solution and with the box moved in the hand (free joint of b1,
    // translation in TCP coordinates: along the TCP's x is along the box's free axis, along its y
    // across).
    motion::FeaturePtr on_top;
    for (const motion::Objective& o : r.problem->spec().objectives) {
      if (o.name == "grasp(right,b1," + std::to_string(mode) + ").on_top") on_top = o.feature;
    }
    ASSERT_TRUE(on_top) << m;
    const int tx = tree.frame(tree.frame_index("b1")).q_index;
    ASSERT_GE(tx, 0);
    Eigen::Vector3d half;
    half[a] = 0.005;
    half[b] = 0.5 * size[b] - 0.015;
    // Moves the box in the hand so that the TCP sits at `target` (box coordinates, x-y; z kept):
    // the box's offset in TCP coordinates changes by s = -R^T (target - p).
    const Eigen::Vector3d at_solution = tcp_in_box(tree, q, "right");
    auto rows_at = [&](Eigen::Vector3d target, double* largest) {
      target.z() = at_solution.z();
      motion::SliceState s;
      s.tree = tree;
      s.q = q;
      s.q.segment<3>(tx) -= tcp_in_box_axes.transpose() * (target - at_solution);
      const Eigen::Vector3d p = tcp_in_box(s.tree, s.q, "right");
      EXPECT_LT((p - target).norm(), 1e-9) << m << ": " << p.transpose() << " vs " << target.transpose();
      on_top->reserve(s.num_coordinates());
      motion::SliceState* states[1] = {&s};
      Eigen::VectorXd y(on_top->dim());
      on_top->evaluate(states, y.data(), nullptr);
      ASSERT_EQ(y.size(), 4);
      const double expected[4] = {p.x() - half.x(), -p.x() - half.x(), p.y() - half.y(), -p.y() - half.y()};
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(y[k], expected[k], 1e-9) << m << " row " << k << " at " << p.transpose();
      *largest = y.maxCoeff();
    };
    double largest = 0;
    rows_at(at_solution, &largest);
    EXPECT_LE(largest, 1e-6) << m;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    target[b] = 0.03;
    rows_at(target, &largest);
    EXPECT_NEAR(largest, -0.005, 1e-9) << m << ": centred, 3 cm along the free axis";
    target[b] = 0.0;
    target[a] = 0.012;
    rows_at(target, &largest);
    EXPECT_NEAR(largest, 0.007, 1e-9) << m << ": 1.2 cm across the closing axis";
  }
}

// An object wider than the gripper opens (14 cm > 7 cm) across the closing axis of modes 3, 4
// (1, 2 for the turned box): the constant row ".width" is violated by exactly 14 - 7 = 7 cm at
// the pose bound, decided without a solve; the other modes have no such row.
// The pose bound of `seq` refuses without a solve (0 iterations), and the row `label` is among
// its violations with the value `excess`.
void expect_refused_by_constant_row(const planning::PlanningScene& scene, const logic::Task& task,
                                    const std::vector<logic::ActionId>& seq, const std::string& label, double excess) {
  const motion::SpecBuilder build = [&](int n) { return scene.domain->spec(scene, task, seq, n); };
  const motion::BoundResult r = motion::solve_pose_bound(build, 2, shipped_options(scene));
  EXPECT_FALSE(r.feasible) << label;
  EXPECT_EQ(r.solver.iterations, 0) << r.summary();
  bool found = false;
  for (const solvers::Violation& v : r.violations) {
    if (v.label.find(label) == std::string::npos) continue;
    found = true;
    EXPECT_NEAR(v.value, excess, 1e-12) << v.label;
  }
  EXPECT_TRUE(found) << r.summary();
}

TEST(PickPlaceSkillsTest, WidthRowOfATooWideObjectIsItsExcessWidth) {
  REQUIRE_IPOPT();
  for (const bool turned : {false, true}) {
    const std::string yaml = turned ? scene_yaml(0.14, 0.05, 0.06, 0.45, 0.15, 0.55, 0.35)
                                    : scene_yaml(0.05, 0.14, 0.06, 0.45, 0.15, 0.55, 0.35);
    const planning::PlanningScene scene = scene_of(yaml);
    const logic::Task task = scene.domain->make_task(scene);
    for (int mode = 1; mode <= 4; ++mode) {
      const bool too_wide = turned ? mode <= 2 : mode >= 3;
      const std::string m = "m" + std::to_string(mode);
      const std::vector<logic::ActionId> seq = {task.find_action("(grasp right b1 " + m + ")"),
                                                task.find_action("(place right b1 goal)")};
      const motion::PathSpec spec = scene.domain->spec(scene, task, seq, 2);
      const std::string label = "grasp(right,b1," + std::to_string(mode) + ").width";
      int rows = 0;
      for (const motion::Objective& o : spec.objectives) rows += o.name == label ? 1 : 0;
      EXPECT_EQ(rows, too_wide ? 1 : 0) << (turned ? "turned " : "") << m;
      if (!too_wide) continue;
      expect_refused_by_constant_row(scene, task, seq, label, 0.07);
    }
  }
}

// A box lower than the minimal overlap plus the fingertips' clearance (1.5 cm) cannot be
// grasped: a constant row says so at every level, without a solve.
TEST(PickPlaceSkillsTest, BoxTooLowForTheFingersIsInfeasibleWithoutASolve) {
  REQUIRE_IPOPT();
  const std::string yaml = scene_yaml(0.05, 0.05, 0.015, 0.45, 0.15, 0.55, 0.35);
  const Solved s = solve_all(scene_of(yaml), {"(grasp right b1 m1)", "(place right b1 goal)"}, shipped_options(scene_of(yaml)));
  for (const motion::BoundResult& r : s.bound) {
    EXPECT_FALSE(r.feasible) << r.summary();
    EXPECT_EQ(r.solver.iterations, 0) << r.summary();
    ASSERT_FALSE(r.violations.empty());
    EXPECT_NE(r.violations.front().label.find("grasp(right,b1,1).height"), std::string::npos) << r.summary();
  }
}

// A box too wide for the gripper in both directions: every grasp mode of both arms, direct or
// handed over, is infeasible at the pose, sequence and path levels.
TEST(PickPlaceSkillsTest, BoxTooWideInBothDirectionsIsInfeasibleAtEveryLevel) {
  REQUIRE_IPOPT();
  const std::string yaml = scene_yaml(0.09, 0.08, 0.06, 0.0, 0.15, 0.3, 0.3);
  for (const std::string arm : {"left", "right"}) {
    for (int mode = 1; mode <= 4; ++mode) {
      const std::string m = "m" + std::to_string(mode);
      const Solved s = solve_all(scene_of(yaml), {"(grasp " + arm + " b1 " + m + ")", "(place " + arm + " b1 goal)"},
                                 shipped_options(scene_of(yaml)));
      for (const motion::BoundResult& r : s.bound) {
        EXPECT_FALSE(r.feasible) << arm << " " << m << " " << r.summary();
        bool width = false;
        for (const solvers::Violation& v : r.violations) width = width || v.label.find(".width") != std::string::npos;
        EXPECT_TRUE(width) << r.summary();
      }
    }
  }
  const Solved h = solve_all(scene_of(yaml), {"(grasp left b1 m1)", "(grasp right b1 m3)", "(place right b1 goal)"},
                             shipped_options(scene_of(yaml)));
  for (const motion::BoundResult& r : h.bound) EXPECT_FALSE(r.feasible) << r.summary();
}

// The shipped flat-box handover scene: a 4 cm high, 24 cm long box handed from the left arm to
// the right one with both hands on top (the top-top variant), then placed on the goal.
TEST(PickPlaceSkillsTest, FlatBoxHandoverWithBothHandsOnTop) {
  REQUIRE_IPOPT();
  const planning::PlanningScene scene =
      planning::load_planning_scene(dvr::testing::source_dir() + "/domains/pick_place/scenes/handover_flat.yaml");
  const MotionWorld& world = scene.world;
  EXPECT_FALSE(side_handover_possible(world, "b1", 0.01));
  const Solved s = solve_all(scene, {"(grasp left b1 m3)", "(grasp right b1 m3)", "(place right b1 goal)"},
                             shipped_options(scene));
  ASSERT_TRUE(s.bound[1].feasible) << s.bound[1].summary();
  const motion::BoundResult& path = s.bound[2];
  ASSERT_TRUE(path.feasible) << path.summary();
  EXPECT_TRUE(path.problem->collision_violations(path.solver.x, 1e-3).empty());
  EXPECT_EQ(s.scene.domain->check_solution(s.scene, *s.task, s.sequence, path), "");
  const Eigen::Vector3d size(0.24, 0.05, 0.04);
  const int handover = path.problem->switch_slice(1);
  const geometry::KinematicTree tree = kinematics_at(path, handover);
  const Eigen::Isometry3d box = tree.pose(tree.frame_index("b1")).inverse(Eigen::Isometry);
  const Eigen::Vector3d left = box * tree.pose(tree.frame_index("left_tcp")).translation();
  const Eigen::Vector3d right = box * tree.pose(tree.frame_index("right_tcp")).translation();
  // Both hands over the top face, pointing down, 8.8 cm or more apart along the box.
  EXPECT_GE(std::abs(left.x() - right.x()), 0.088 - 1e-3);
  for (const std::string robot : {"left", "right"}) {
    const FingerFit fit = finger_fit(tree, robot, "b1", size);
    EXPECT_GE(fit.overlap, 0.01 - 1e-3) << robot;
    EXPECT_TRUE(fit.outside_faces) << robot;
    EXPECT_TRUE(fit.within_face) << robot;
    const Eigen::Matrix3d in_box = box.linear() * tree.pose(tree.frame_index(robot + "_tcp")).linear();
    EXPECT_LT(in_box.col(2).z(), -0.999) << robot;  // pointing down onto the top face
  }
  // The right arm carries it on: the box keeps its pose relative to the right TCP until placed.
  const int place = path.problem->switch_slice(2);
  auto in_right = [&](int t) {
    const geometry::KinematicTree k = kinematics_at(path, t);
    return Eigen::Isometry3d(k.pose(k.frame_index("right_tcp")).inverse(Eigen::Isometry) * k.pose(k.frame_index("b1")));
  };
  EXPECT_LT((in_right(handover).matrix() - in_right(place - 1).matrix()).norm(), 1e-6);
}

// Crossed closing axes (the giver across y, the taker across x) or a box shorter than the hand
// separation leave no top-top handover: constant rows decide at every level.
TEST(PickPlaceSkillsTest, TopTopHandoverNeedsParallelHandsAndLength) {
  REQUIRE_IPOPT();
  const planning::PlanningScene scene =
      planning::load_planning_scene(dvr::testing::source_dir() + "/domains/pick_place/scenes/handover_flat.yaml");
  const Solved crossed = solve_all(scene, {"(grasp left b1 m3)", "(grasp right b1 m1)", "(place right b1 goal)"},
                                   shipped_options(scene));
  for (const motion::BoundResult& r : crossed.bound) {
    EXPECT_FALSE(r.feasible);
    bool named = false;
    for (const solvers::Violation& v : r.violations) named = named || v.label.find("crossed_hands") != std::string::npos;
    EXPECT_TRUE(named) << r.summary();
  }
  const std::string yaml = scene_yaml(0.1, 0.05, 0.04, -0.95, 0.1, 0.95, 0.1);  // free range 7 cm < 8.8 cm
  const Solved short_box = solve_all(scene_of(yaml), {"(grasp left b1 m3)", "(grasp right b1 m3)", "(place right b1 goal)"},
                                     shipped_options(scene_of(yaml)));
  for (const motion::BoundResult& r : short_box.bound) {
    EXPECT_FALSE(r.feasible);
    EXPECT_EQ(r.solver.iterations, 0) << r.summary();
  }
}

// The reach bound (link lengths) never excludes what an arm reaches and excludes what it cannot:
// the sampler's inverse-kinematics measurement puts the top-grasp reach of 4 cm high tops at
// 0.802 m from the base axis.
TEST(PickPlaceSkillsTest, ReachBoundIsARelaxationOfTheKinematics) {
  const planning::PlanningScene scene = scene_of(scene_yaml(0.05, 0.05, 0.04, 0.0, 0.2, 0.3, 0.3));
  auto at_distance = [&](double d) {
    TcpRegion r;
    r.frame = "table";
    r.center = Eigen::Vector2d(0.4, -0.3) + d * Eigen::Vector2d(0.6, 0.8);
    r.z_lo = r.z_hi = 0.02;  // TCP 2 cm above the table, pointing down
    return reach_shortfall(scene.world, "right", r);
  };
  EXPECT_LE(at_distance(0.80), 0.0);
  EXPECT_LE(at_distance(0.3), 0.0);
  EXPECT_GT(at_distance(0.85), 0.0);
  // The planner reports the far box as out of reach at every level, without a solve.
  const std::string far = scene_yaml(0.05, 0.05, 0.04, -0.95, 0.3, 0.3, 0.3);
  const Solved s = solve_all(scene_of(far), {"(grasp right b1 m1)", "(place right b1 goal)"}, shipped_options(scene_of(far)));
  for (const motion::BoundResult& r : s.bound) {
    EXPECT_FALSE(r.feasible);
    EXPECT_EQ(r.solver.iterations, 0) << r.summary();
    ASSERT_FALSE(r.violations.empty());
    EXPECT_NE(r.violations.front().label.find("grasp(right,b1,1).reach"), std::string::npos) << r.summary();
  }
}

// A goal square that another box occupies leaves no room (occupied.yaml: b2, 6.5 cm, on a goal of
// half size 4 cm, b1 5 cm wide): a constant row rejects the placement at every level without a
// solve. With b2 moved to a corner of the square there is room and nothing is rejected.
TEST(PickPlaceSkillsTest, OccupiedGoalIsRejectedWithoutASolve) {
  REQUIRE_IPOPT();
  const std::string path = dvr::testing::source_dir() + "/domains/pick_place/scenes/occupied.yaml";
  const Solved blocked = solve_all(planning::load_planning_scene(path), {"(grasp right b1 m1)", "(place right b1 goal)"},
                                   shipped_options(planning::load_planning_scene(path)));
  for (const motion::BoundResult& r : blocked.bound) {
    EXPECT_FALSE(r.feasible);
    EXPECT_EQ(r.solver.iterations, 0) << r.summary();
    bool named = false;
    for (const solvers::Violation& v : r.violations) named = named || v.label.find("place(right,b1,goal).occupied") != std::string::npos;
    EXPECT_TRUE(named) << r.summary();
  }
  // The same scene with a 12 cm goal square and b2 (3 cm) in its corner: b1 fits beside it.
  std::string text;
  {
    std::FILE* f = std::fopen(path.c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    std::fclose(f);
  }
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("{xyz: [0.0, 0.2, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.065, 0.065, 0.06]}}]}",
          "{xyz: [0.04, 0.24, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.03, 0.03, 0.06]}}]}");
  replace("half: [0.04, 0.04]", "half: [0.06, 0.06]");
  const planning::PlanningScene roomy = scene_of(text);
  const logic::Task task = roomy.domain->make_task(roomy);
  const std::vector<logic::ActionId> seq = {task.find_action("(grasp right b1 m1)"), task.find_action("(place right b1 goal)")};
  const motion::SpecBuilder build = [&](int n) { return roomy.domain->spec(roomy, task, seq, n); };
  const motion::BoundResult room = motion::solve_sequence_bound(build, 2, shipped_options(roomy));
  EXPECT_TRUE(room.feasible) << room.summary();
  EXPECT_TRUE(motion::solve_path(build, 2, shipped_options(roomy), &room).feasible);
  EXPECT_LT(placement_blocked(roomy.world, "b1", roomy.regions.at("goal"), "b2", 0.01), 0.0);
  EXPECT_GT(placement_blocked(blocked.scene.world, "b1", blocked.scene.regions.at("goal"), "b2", 0.01), 0.0);
}

// A side handover whose taker approaches the face the giver's fingers are on needs room under
// them: a 9.4 cm box leaves the palm too close to the giver's finger (constant row), an 11 cm box
// does not.
TEST(PickPlaceSkillsTest, SideHandoverPalmMustPassUnderTheGiversFingers) {
  REQUIRE_IPOPT();
  for (const double height : {0.094, 0.11}) {
    const std::string yaml = scene_yaml(0.052, 0.04, height, -0.1, 0.05, 0.6, 0.1);
    const planning::PlanningScene scene = scene_of(yaml);
    EXPECT_TRUE(side_handover_possible(scene.world, "b1", 0.01));
    const logic::Task task = scene.domain->make_task(scene);
    const std::vector<logic::ActionId> seq = {task.find_action("(grasp left b1 m2)"), task.find_action("(grasp right b1 m2)")};
    motion::PathSpec spec = scene.domain->spec(scene, task, seq, 2);
    bool row = false;
    for (const motion::Objective& o : spec.objectives) row = row || o.name.find(".palm_under_fingers") != std::string::npos;
    EXPECT_EQ(row, height < 0.1) << height;
  }
}

// The side handover closes across the axis it does not approach along: modes 1 and 2 approach
// along x and close along y, modes 3 and 4 the other way round. A 5 x 9 x 12 cm box is 2 cm too
// wide along y (the hand opens 7 cm), so exactly modes 1 and 2 carry a `.width` row of 0.02,
// which refuses the pose bound without a solve.
TEST(PickPlaceSkillsTest, SideHandoverWidthRowIsTheExcessAcrossTheClosingAxis) {
  REQUIRE_IPOPT();
  const std::string yaml = scene_yaml(0.05, 0.09, 0.12, -0.1, 0.05, 0.6, 0.1);
  const planning::PlanningScene scene = scene_of(yaml);
  ASSERT_TRUE(side_handover_possible(scene.world, "b1", 0.01));
  const logic::Task task = scene.domain->make_task(scene);
  for (int mode = 1; mode <= 4; ++mode) {
    const std::string m = "m" + std::to_string(mode);
    // The giver's top grasp m1 closes along x (5 cm): no width row of its own.
    const std::vector<logic::ActionId> seq = {task.find_action("(grasp left b1 m1)"),
                                              task.find_action("(grasp right b1 " + m + ")")};
    const motion::PathSpec spec = scene.domain->spec(scene, task, seq, 2);
    const std::string label = "handover(right,b1," + std::to_string(mode) + ").width";
    int rows = 0, others = 0;
    for (const motion::Objective& o : spec.objectives) {
      rows += o.name == label ? 1 : 0;
      others += o.name != label && o.name.find(".width") != std::string::npos ? 1 : 0;
    }
    const bool too_wide = mode <= 2;
    EXPECT_EQ(rows, too_wide ? 1 : 0) << m;
    EXPECT_EQ(others, 0) << m;
    if (!too_wide) continue;
    expect_refused_by_constant_row(scene, task, seq, label, 0.02);
  }
}

// A motion-scene handover needs a giver; bad fast-verdict settings name their key.
TEST(PickPlaceSkillsTest, BadInputNamesItsKey) {
  const std::string dir = dvr::testing::scratch_dir();
  const std::string planner = dir + "/planner.yaml";
  {
    std::FILE* f = std::fopen(planner.c_str(), "w");
    std::fputs("search: {strategy: bfs, max_length: 4}\nbounds: {path_stall_iterations: -5}\n", f);
    std::fclose(f);
  }
  try {
    planning::load_planner_config(planner);
    FAIL() << "accepted a negative stall window";
  } catch (const core::InputError& e) {
    std::cerr << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find("path_stall_iterations"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planner.yaml"), std::string::npos) << e.what();
  }
  // A motion scene whose handover has no giver (nobody holds the box yet).
  std::string motion = scene_yaml(0.05, 0.05, 0.2, 0.45, 0.15, 0.55, 0.35);
  motion = motion.substr(0, motion.find("goal: {object"));
  motion.replace(motion.find("domain: pick_place\n"), std::string("domain: pick_place\n").size(), "");
  motion += "actions:\n  - {skill: handover, robot: right, object: b1, mode: 1}\n";
  const std::string path = dir + "/handover.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(motion.c_str(), f);
    std::fclose(f);
  }
  const MotionScene scene = load_motion_scene(path);
  try {
    scene.spec(1);
    FAIL() << "a handover without a giver was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actions.object"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("handover.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvr::domains::pick_place
