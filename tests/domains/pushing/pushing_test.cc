// The pushing domain end to end on the shipped scenes (domains/pushing/scenes): bfs finds the
// hand-derived shortest length or reports that none exists; a solved push is checked from its
// solution, independently of the NLP's rows: the PoA on the chosen face at every contact slice,
// the force normal to it (its tangential part below 1e-6 of the normal force), the quasi-static
// equation recomputed from the object's poses and the contact wrench with mass and inertia from
// the scene file's sizes, the object at rest while no force acts, the final pose at the goal. Also: the sampler (determinism, parameter round trip,
// ranges), the scene-file errors, and the images.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/config.h"
#include "core/error.h"
#include "geometry/shape.h"
#include "motion/path_problem.h"
#include "planning/evaluator.h"
#include "planning/planner.h"
#include "planning/scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::planning {
namespace {

std::string scene_path(const std::string& name) {
  return dvr::testing::source_dir() + "/domains/pushing/scenes/" + name + ".yaml";
}

PlannerConfig config(const PlanningScene& s, int max_length) {
  PlannerConfig c = default_planner_config(*s.domain);
  c.search.strategy = "bfs";
  c.search.max_length = max_length;
  c.search.time_budget = 0;  // the verdicts must not depend on the machine's speed
  return c;
}

// The target, its goal, and its shape's side faces, mass and vertical moment of inertia, read
// from the scene file itself (density 500 kg/m^3, the model's default): a box (size) or a regular
// prism (sides, circumradius R, height h: area n R^2 sin(2 pi / n) / 2, moment
// m R^2 (1 + 2 cos^2(pi / n)) / 6 about its axis).
struct FileGoal {
  std::string object;
  Eigen::Vector3d pose;
  double height = 0.0, mass = 0.0, iz = 0.0;
  std::vector<geometry::SideFace> faces;
};

FileGoal read_goal(const std::string& path) {
  const core::ConfigNode root = core::ConfigNode::load_file(path);
  FileGoal g;
  g.object = root["goal"].get<std::string>("object");
  const std::vector<double> p = root["goal"]["pose"].as_vector<double>(3);
  g.pose = Eigen::Vector3d(p[0], p[1], p[2]);
  constexpr double kDensity = 500.0;
  for (const core::ConfigNode& o : root["world"]["objects"].items()) {
    if (o.get<std::string>("name") != g.object) continue;
    const core::ConfigNode shape = o["shapes"].items().front()["shape"];
    if (shape.get<std::string>("type") == "box") {
      const std::vector<double> v = shape["size"].as_vector<double>(3);
      const Eigen::Vector3d size(v[0], v[1], v[2]);
      g.height = size.z();
      g.mass = kDensity * size.prod();
      g.iz = g.mass * (size.x() * size.x() + size.y() * size.y()) / 12.0;
      g.faces = geometry::make_box(size)->side_faces();
    } else {
      const int n = shape.get<int>("sides");
      const double r = shape.get<double>("radius");
      g.height = shape.get<double>("height");
      g.mass = kDensity * 0.5 * n * r * r * std::sin(2.0 * M_PI / n) * g.height;
      g.iz = g.mass * r * r * (1.0 + 2.0 * std::pow(std::cos(M_PI / n), 2)) / 6.0;
      g.faces = geometry::make_regular_prism(n, r, g.height)->side_faces();
    }
  }
  return g;
}

double yaw_of(const Eigen::Isometry3d& pose) { return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)); }

// Checks a solved push (box or regular prism) from the solution vector and the problem's declared
// contacts. The forces must be normal to the face exactly (the tangential part below 1e-6 of the
// normal force) and push: the skills' force is lambda >= 0 along the face's inward normal
// (PushSettings::force_along_normal).
void expect_physical_push(const PlanningScene& s, const PlanResult& r, const FileGoal& goal, double tau) {
  ASSERT_TRUE(r.solved);
  ASSERT_NE(r.path, nullptr);
  const motion::PathProblem& p = *r.path->problem;
  const std::vector<double>& x = r.path->solver.x;
  const int object = p.spec().frame(goal.object);
  const double mass = goal.mass, iz = goal.iz;
  geometry::KinematicTree tree;
  Eigen::VectorXd q;
  std::vector<Eigen::Isometry3d> poses;
  for (int t = 0; t < p.num_slices(); ++t) {
    p.slice_kinematics(x, t, tree, q);
    poses.push_back(tree.pose(object));
  }
  const std::vector<geometry::SideFace>& faces = goal.faces;
  ASSERT_GE(p.num_contacts(), 1);
  std::vector<Eigen::Vector3d> force(static_cast<std::size_t>(p.num_slices()), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> torque = force;
  for (int c = 0; c < p.num_contacts(); ++c) {
    // The face from the contact's name: "push(<part>,<object>,f<k>)@<phase>".
    const std::string& name = p.spec().contacts[static_cast<std::size_t>(c)].name;
    const std::size_t k = name.find(",f");
    ASSERT_NE(k, std::string::npos) << name;
    const geometry::SideFace& face = faces.at(static_cast<std::size_t>(std::stoi(name.substr(k + 2)) - 1));
    for (int t = p.contact_first_slice(c); t <= p.contact_last_slice(c); ++t) {
      SCOPED_TRACE(name + " slice " + std::to_string(t));
      const Eigen::Matrix<double, 6, 1> v = p.contact_values(x, c, t);
      const Eigen::Vector3d poa = v.head<3>(), f = v.tail<3>();
      const Eigen::Vector3d local = poses[static_cast<std::size_t>(t)].inverse() * poa;
      const Eigen::Vector2d n(face.normal), e = (face.b - face.a).normalized();
      EXPECT_LE(std::abs(n.dot(local.head<2>() - face.a)), 1e-3) << "PoA off the face plane";
      const double along = e.dot(local.head<2>() - face.a);
      EXPECT_GE(along, -1e-3);
      EXPECT_LE(along, (face.b - face.a).norm() + 1e-3);
      EXPECT_LE(std::abs(local.z()), 0.5 * goal.height + 1e-3);
      // Normal force into the face: f = -|f_n| n_world, tangential part negligible.
      const Eigen::Vector3d nw = poses[static_cast<std::size_t>(t)].linear() * Eigen::Vector3d(n.x(), n.y(), 0.0);
      const double fn = -f.dot(nw);
      EXPECT_GE(fn, -1e-12) << "pulls instead of pushing";
      // Frictionless: the tangential part below 1e-6 of the normal force.
      EXPECT_LE((f + fn * nw).norm(), 1e-6 * std::abs(fn) + 1e-15) << "tangential force, normal " << fn;
      force[static_cast<std::size_t>(t)] += f;
      torque[static_cast<std::size_t>(t)] += (poa - poses[static_cast<std::size_t>(t)].translation()).cross(f);
    }
  }
  // Quasi-static: mu v = k F / m, mu w = k T_z / I_z (mu = k = 1) at every slice after the slide
  // starts (the object frame is the box centre); at rest while no force acts.
  const int first = p.contact_first_slice(0);
  double drift = 0.0;
  for (int t = first + 1; t < p.num_slices(); ++t) {
    SCOPED_TRACE("slice " + std::to_string(t));
    const Eigen::Isometry3d& a = poses[static_cast<std::size_t>(t - 1)];
    const Eigen::Isometry3d& b = poses[static_cast<std::size_t>(t)];
    const Eigen::Vector3d v = (b.translation() - a.translation()) / tau;
    const double w = std::remainder(yaw_of(b) - yaw_of(a), 2 * M_PI) / tau;
    const Eigen::Vector3d F = force[static_cast<std::size_t>(t)];
    EXPECT_NEAR(v.x(), F.x() / mass, 2e-3);
    EXPECT_NEAR(v.y(), F.y() / mass, 2e-3);
    EXPECT_NEAR(w, torque[static_cast<std::size_t>(t)].z() / iz, 2e-3);
    if (F.norm() == 0.0) drift += (b.translation() - a.translation()).norm();
    // Slow enough for the quasi-static model and for the slices to describe the push: the
    // documented speed limits (PushSettings: 0.5 m/s along each table axis, 3 rad/s).
    EXPECT_LE(std::abs(v.x()), 0.5 + 1e-3);
    EXPECT_LE(std::abs(v.y()), 0.5 + 1e-3);
    EXPECT_LE(std::abs(w), 3.0 + 1e-3);
  }
  EXPECT_LE(drift, 1e-3) << "the object moved without a force";
  // The final pose at the goal (table frame at z = 0.6, identity rotation).
  const Eigen::Isometry3d& end = poses.back();
  EXPECT_NEAR(end.translation().x(), goal.pose.x(), 1e-3);
  EXPECT_NEAR(end.translation().y(), goal.pose.y(), 1e-3);
  EXPECT_LE(std::abs(std::remainder(yaw_of(end) - goal.pose.z(), 2 * M_PI)), 1e-3);
  EXPECT_NEAR(end.translation().z(), 0.6 + 0.5 * goal.height, 1e-6);
  // The motion between the slices (the planner config's collision_between_substeps and
  // collision_contact_substeps, 8 and 32), checked at twice the finest grid the solve saw: no body
  // passes more than 2 mm into another, and the blade comes to each face and leaves it no more
  // than 2 mm deeper than the touch allows (ContactSpec::penetration, 2 mm). The solve holds the
  // depth within 1 mm at its own points; between them the blade can dip further, hence 2 mm here.
  // Without the check (both 0) the shaft passed 4.4 cm into the box and the blade 4.0 cm into the
  // pentagon.
  ASSERT_EQ(p.spec().contacts.front().penetration, 2e-3);
  for (const auto& v : p.between_slice_collisions(x, 64, -2e-3)) {
    ADD_FAILURE() << v.pair << " at slice " << v.slice + v.fraction << ": " << v.distance << " m";
  }
}

// Solves one sequence (action names) at the path level with a fresh evaluator, as a plan result
// whose path expect_physical_push can check; solved is false when the path is infeasible.
PlanResult solve_sequence(const PlanningScene& s, const PlannerConfig& c, const std::vector<std::string>& names) {
  PlanResult r;
  r.task = std::make_shared<logic::Task>(s.domain->make_task(s));
  SceneEvaluator evaluator(s, *r.task, c.bounds);
  std::vector<logic::ActionId> sequence;
  for (const std::string& n : names) sequence.push_back(r.task->find_action(n));
  r.solved = evaluator.evaluate(*r.task, sequence, core::BoundLevel::kPath, core::Deadline()).feasible;
  if (r.solved) r.path = evaluator.solved_path(sequence);
  return r;
}

TEST(PushingPlan, OnePushBringsTheBoxToTheGoalPhysically) {
  const PlanningScene s = load_planning_scene(scene_path("box_one_push"));
  const PlannerConfig c = config(s, 3);
  const PlanResult r = plan_scene(s, c);
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_EQ(r.length(), 3);
  EXPECT_EQ(r.sequence.front(), "(grasp hook)");
  EXPECT_EQ(r.sequence.back(), "(final box)");
  expect_physical_push(s, r, read_goal(scene_path("box_one_push")),
                       c.bounds.phase_duration / c.bounds.steps_per_phase);
}

// The issue asks that Ipopt and ceres/auglag agree on the verdicts of the shipped scenes. With
// ceres/auglag at every level (the planner config's `backends:` plans: per-row penalties and a
// path restart from a second sequence bound, BoundOptions::use_backend), each push Ipopt finds
// on the shipped scenes is found by ceres/auglag too, and both paths are physical by the checks
// above. On every other one-push sequence of the shipped scenes both say infeasible: tested here
// on box_one_push and the goal out of reach (16 sequences), measured on all 40 in
// docs/benchmarks.md ("ceres/auglag with per-row penalties and a restart").
void expect_both_backends_find(const std::string& name, const std::vector<std::string>& sequence) {
  SCOPED_TRACE(name + ": " + sequence[1]);
  const PlanningScene s = load_planning_scene(scene_path(name));
  const int length = static_cast<int>(sequence.size());
  const PlannerConfig ipopt = config(s, length);
  PlannerConfig auglag = config(s, length);
  auglag.bounds.use_backend("ceres/auglag");
  const FileGoal goal = read_goal(scene_path(name));
  const double dt = ipopt.bounds.phase_duration / ipopt.bounds.steps_per_phase;
  for (const PlannerConfig* c : std::vector<const PlannerConfig*>{&ipopt, &auglag}) {
    const PlanResult r = solve_sequence(s, *c, sequence);
    ASSERT_TRUE(r.solved) << c->bounds.levels.path.describe();
    ASSERT_NE(r.path, nullptr);
    EXPECT_EQ(r.path->solver.solver_id, c == &ipopt ? "ipopt" : "ceres/auglag");
    expect_physical_push(s, r, goal, dt);
  }
}

TEST(PushingBackends, BothFindTheBoxPushesPhysically) {
  if (!solvers::solver_available("ceres/auglag")) GTEST_SKIP() << "ceres/auglag not in this build";
  expect_both_backends_find("box_one_push", {"(grasp hook)", "(push hook_blade box box_f4)", "(final box)"});
  expect_both_backends_find("box_one_push", {"(grasp hook)", "(push hook_shaft box box_f4)", "(final box)"});
  expect_both_backends_find("box_two_push",
                            {"(grasp hook)", "(push hook_blade box box_f4)", "(push hook_blade box box_f4)", "(final box)"});
}

TEST(PushingBackends, BothFindThePrismPushesPhysically) {
  if (!solvers::solver_available("ceres/auglag")) GTEST_SKIP() << "ceres/auglag not in this build";
  expect_both_backends_find("prism_one_push", {"(grasp hook)", "(push hook_blade prism prism_f1)", "(final prism)"});
  expect_both_backends_find("pentagon_one_push",
                            {"(grasp hook)", "(push hook_blade pentagon pentagon_f1)", "(final pentagon)"});
  expect_both_backends_find("pentagon_one_push",
                            {"(grasp hook)", "(push hook_shaft pentagon pentagon_f1)", "(final pentagon)"});
}

// Every one-push sequence of box_one_push and of the goal out of reach: the same verdict from
// both backends, a physical path whenever one is found, exactly the two face-4 pushes feasible
// on box_one_push (face 4 looks at the arm: the scene file's derivation), none out of reach.
TEST(PushingBackends, AgreeOnEveryOnePushSequenceOfTheBoxAndTheGoalOutOfReach) {
  if (!solvers::solver_available("ceres/auglag")) GTEST_SKIP() << "ceres/auglag not in this build";
  for (const std::string name : {"box_one_push", "out_of_reach"}) {
    SCOPED_TRACE(name);
    const PlanningScene s = load_planning_scene(scene_path(name));
    const PlannerConfig ipopt = config(s, 3);
    PlannerConfig auglag = config(s, 3);
    auglag.bounds.use_backend("ceres/auglag");
    const FileGoal goal = read_goal(scene_path(name));
    const double dt = ipopt.bounds.phase_duration / ipopt.bounds.steps_per_phase;
    for (const std::string part : {"hook_shaft", "hook_blade"}) {
      for (int face = 1; face <= 4; ++face) {
        const std::vector<std::string> sequence = {
            "(grasp hook)", "(push " + part + " box box_f" + std::to_string(face) + ")", "(final box)"};
        SCOPED_TRACE(sequence[1]);
        const PlanResult a = solve_sequence(s, ipopt, sequence);
        const PlanResult b = solve_sequence(s, auglag, sequence);
        if (a.solved) expect_physical_push(s, a, goal, dt);
        if (b.solved) expect_physical_push(s, b, goal, dt);
        EXPECT_EQ(a.solved, b.solved) << "Ipopt " << a.solved << ", ceres/auglag " << b.solved;
        EXPECT_EQ(a.solved, name == "box_one_push" && face == 4);
      }
    }
  }
}

// box_two_push: the goal is 35 cm ahead and one push moves the box by at most 30 cm (6 contact
// slices of 0.1 s at 0.5 m/s, the scene file's derivation), so no one-push path exists, and
// two pushes on the near face reach it, physically.
TEST(PushingPlan, TheFarGoalNeedsTwoPushesAndTwoReachItPhysically) {
  const PlanningScene s = load_planning_scene(scene_path("box_two_push"));
  const PlannerConfig c = config(s, 4);
  EXPECT_FALSE(solve_sequence(s, c, {"(grasp hook)", "(push hook_blade box box_f4)", "(final box)"}).solved);
  const PlanResult r =
      solve_sequence(s, c, {"(grasp hook)", "(push hook_blade box box_f4)", "(push hook_blade box box_f4)", "(final box)"});
  ASSERT_TRUE(r.solved);
  expect_physical_push(s, r, read_goal(scene_path("box_two_push")), c.bounds.phase_duration / c.bounds.steps_per_phase);
}

// The prism scenes: no goal-reaching sequence is shorter than 3 actions (final needs a push, a
// push needs the hook), and one push of a face looking at the arm brings each prism to its goal,
// physically. The sequences are those bfs finds (docs/benchmarks.md, "Pushing").
TEST(PushingPlan, OnePushBringsEachPrismToItsGoalPhysically) {
  for (const auto& [name, push] : {std::pair<std::string, std::string>{"prism_one_push", "(push hook_blade prism prism_f1)"},
                                   {"pentagon_one_push", "(push hook_blade pentagon pentagon_f1)"}}) {
    SCOPED_TRACE(name);
    const PlanningScene s = load_planning_scene(scene_path(name));
    const FileGoal goal = read_goal(scene_path(name));
    EXPECT_EQ(plan_scene(s, config(s, 2)).status, "infeasible");  // no sequence of 2 actions
    const PlannerConfig c = config(s, 3);
    const PlanResult r = solve_sequence(s, c, {"(grasp hook)", push, "(final " + goal.object + ")"});
    ASSERT_TRUE(r.solved);
    // The force is lambda along the face's inward normal (PushSettings::force_along_normal), so
    // it is normal exactly on prisms too. (With three force components and tangential rows the
    // prism's small moment of inertia let the solver turn it with the 2e-4 N of tangential force
    // the rows allow, and the projection onto the normal failed the re-check.)
    expect_physical_push(s, r, goal, c.bounds.phase_duration / c.bounds.steps_per_phase);
  }
}

TEST(PushingPlan, AGoalOutOfReachHasNoSolutionWithoutAPathNlp) {
  const PlanningScene s = load_planning_scene(scene_path("out_of_reach"));
  const PlanResult r = plan_scene(s, config(s, 4));
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, "infeasible");
  EXPECT_EQ(r.nlps.solves[2], 72);  // every sequence of a box, each infeasible
  EXPECT_EQ(r.nlps.infeasible[2], 72);
  // Decided by the reach row, a constant: the path problem of every sequence violates it.
  const logic::Task task = s.domain->make_task(s);
  std::vector<logic::ActionId> sequence;
  for (const char* a : {"(grasp hook)", "(push hook_shaft box box_f4)", "(final box)"}) {
    for (logic::ActionId id = 0; id < static_cast<logic::ActionId>(task.num_actions()); ++id) {
      if (task.action_name(id) == a) sequence.push_back(id);
    }
  }
  ASSERT_EQ(sequence.size(), 3u);
  const motion::PathProblem p(s.domain->spec(s, task, sequence, 3), motion::Timing{3, 10, 1.0, 2});
  int within = -1;
  const std::vector<solvers::Violation> v = p.constant_violations(1e-3, &within);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(within, 3);  // the reach row is the third action's, (final box)
  EXPECT_NE(v[0].label.find("final(box).reach"), std::string::npos) << v[0].label;
  EXPECT_NEAR(v[0].value, 1.73 - 1.50, 0.01);  // the margin derived in the scene file
}

std::string load_error(const std::string& text) {
  try {
    planning_scene_from_string(text, "bad.yaml", dvr::testing::source_dir() + "/domains/pushing/scenes");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string shipped(const std::string& name) {
  std::ifstream in(scene_path(name));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PushingScene, BadKeysNameTheFileAndKey) {
  const std::string good = shipped("box_one_push");
  ASSERT_EQ(load_error(good), "");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t i = t.find(from);
    EXPECT_NE(i, std::string::npos) << from;
    return t.replace(i, from.size(), to);
  };
  std::string e = load_error(replaced("pose: [-0.1, 0.4, 0]", "pose: [-0.1, 0.4]"));
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("pose"), std::string::npos) << e;
  e = load_error(replaced("goal: {object: box", "goal: {object: crate"));
  EXPECT_NE(e.find("crate"), std::string::npos) << e;
  e = load_error(replaced("tool: hook", "tool: stick"));
  EXPECT_NE(e.find("stick"), std::string::npos) << e;
  e = load_error(replaced("name: hook_blade", "name: hook_tip"));
  EXPECT_NE(e.find("hook_blade"), std::string::npos) << e;
  e = load_error(replaced("tool: hook", "physics: {mu: -1}\ntool: hook"));
  EXPECT_NE(e.find("mu"), std::string::npos) << e;
  e = load_error(replaced("tool: hook", "physics: {friction: 1}\ntool: hook"));
  EXPECT_NE(e.find("friction"), std::string::npos) << e;
}

TEST(PushingSampler, IsDeterministicAndRoundTripsItsParameters) {
  const std::shared_ptr<const Domain> d = find_domain("pushing");
  SampleOptions o;
  o.objects = 2;
  o.shapes = {"box", "triangle", "pentagon"};
  for (std::uint64_t i = 0; i < 20; ++i) {
    const SampledScene a = d->sample_scene(o, 5, i, "s"), b = d->sample_scene(o, 5, i, "s");
    EXPECT_EQ(a.yaml, b.yaml);
    EXPECT_EQ(d->scene_from_parameters(d->sample_parameters(o, 5, i), "s"), a.yaml);
    // Every sampled scene loads, and its goal lies 5 .. 20 cm from the target's start.
    const PlanningScene s = planning_scene_from_string(a.yaml, "sampled", ".");
    const std::vector<double> p = d->sample_parameters(o, 5, i);
    const double dist = std::hypot(p[p.size() - 3] - p[4], p[p.size() - 2] - p[5]);
    EXPECT_GE(dist, 0.05 - 1e-4);
    EXPECT_LE(dist, 0.20 + 1e-4);
    EXPECT_EQ(s.world.objects.size(), 5u);  // hook, its two parts, o1, o2
  }
  EXPECT_NE(d->sample_scene(o, 5, 0, "s").yaml, d->sample_scene(o, 6, 0, "s").yaml);
  o.objects = 6;
  EXPECT_THROW(d->sample_scene(o, 5, 0, "s"), core::InputError);
  o.objects = 1;
  o.shapes = {"sphere"};
  EXPECT_THROW(d->sample_scene(o, 5, 0, "s"), core::InputError);
}

}  // namespace
}  // namespace dvr::planning
