// Bound options as configuration (motion/bounds.h, motion/configs/bounds.yaml): the shipped
// default file, per-backend sections, the YAML parser and its errors, solver attempts at the
// bound levels, the pose-bound verdicts of nlopt/slsqp against Ipopt on the shipped scenes, and
// that no caller tests backend names.
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "motion/bounds.h"
#include "domains/pick_place/motion_scene.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::motion {
namespace {

domains::pick_place::MotionScene scene(const std::string& name) { return domains::pick_place::load_motion_scene(dvr::testing::source_dir() + "/domains/pick_place/motion_scenes/" + name + ".yaml"); }

#define REQUIRE_SOLVER(id)                                  \
  if (!solvers::solver_available(id)) {                     \
    GTEST_SKIP() << id << ": not available in this build";  \
  }

core::ConfigNode yaml(const std::string& text) { return core::ConfigNode::load_string(text, "bounds.yaml"); }

// The Ipopt options the path level used before they were data (docs/architecture.md).
const std::map<std::string, std::string> kTunedIpopt = {
    {"nlp_scaling_method", "none"},      {"mu_strategy", "adaptive"},        {"recalc_y", "yes"},
    {"acceptable_tol", "1e3"},           {"acceptable_iter", "10"},          {"acceptable_obj_change_tol", "1e-4"},
    {"acceptable_constr_viol_tol", "1e-4"}};

void expect_single(const solvers::SolverPlan& plan, const std::string& id) {
  ASSERT_EQ(plan.attempts.size(), 1u) << plan.describe();
  EXPECT_EQ(plan.attempts[0].solver, id);
  EXPECT_TRUE(plan.attempts[0].options.empty()) << plan.describe();
  EXPECT_FALSE(plan.attempts[0].max_iterations.has_value());
  EXPECT_FALSE(plan.attempts[0].tolerance.has_value());
}

TEST(BoundOptionsTest, DefaultFileIsTunedIpoptAtThePathWithIpoptsDefaultsAsFallback) {
  const BoundOptions o;  // the shipped defaults
  expect_single(o.levels.pose, "ipopt");
  expect_single(o.levels.sequence, "ipopt");
  ASSERT_EQ(o.levels.path.attempts.size(), 2u) << o.levels.path.describe();
  EXPECT_EQ(o.levels.path.attempts[0].solver, "ipopt");
  EXPECT_EQ(o.levels.path.attempts[0].options, kTunedIpopt);
  EXPECT_EQ(o.levels.path.attempts[1].solver, "ipopt");
  EXPECT_TRUE(o.levels.path.attempts[1].options.empty());
  // The scalar defaults of before.
  EXPECT_EQ(o.feasibility_tolerance, 1e-3);
  EXPECT_EQ(o.solver_options.tolerance, 1e-6);
  EXPECT_LE(o.solver_options.max_iterations, 0);  // each backend's own limit
  EXPECT_EQ(o.steps_per_phase, 10);
  EXPECT_EQ(o.phase_duration, 1.0);
  EXPECT_EQ(o.order, 2);
  EXPECT_TRUE(o.collisions);
  EXPECT_FALSE(o.key_collisions);
  EXPECT_FALSE(o.solve_infeasible_paths);
}

TEST(BoundOptionsTest, UseBackendTakesTheBackendsSectionOrItsDefaults) {
  BoundOptions o;
  o.use_backend("ipopt");
  EXPECT_EQ(o.levels.path.attempts.size(), 2u);
  expect_single(o.levels.pose, "ipopt");
  for (const std::string id : {"nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"}) {
    o.use_backend(id);
    expect_single(o.levels.pose, id);
    expect_single(o.levels.sequence, id);
    ASSERT_EQ(o.levels.path.attempts.size(), 1u);
    EXPECT_EQ(o.levels.path.attempts[0].solver, id);
    EXPECT_EQ(o.levels.path.attempts[0].options, (std::map<std::string, std::string>{{"objective_scale", "auto"}}));
  }
  o.use_backend("ceres/auglag");  // no section: its defaults at every level
  expect_single(o.levels.pose, "ceres/auglag");
  expect_single(o.levels.path, "ceres/auglag");
  try {
    o.use_backend("snopt");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.location().key, "solver");
    EXPECT_NE(std::string(e.what()).find("unknown solver backend 'snopt'"), std::string::npos) << e.what();
  }
}

TEST(BoundOptionsTest, AFileChangesOnlyWhatItSays) {
  const BoundOptions o = parse_bound_options(yaml(
      "steps_per_phase: 20\n"
      "sequence_steps_per_phase: 4\n"
      "key_collisions: true\n"
      "max_iterations: 300\n"
      "levels:\n"
      "  pose: nlopt/slsqp\n"
      "  sequence: [{solver: ipopt, max_iterations: 50}, ipopt]\n"
      "backends:\n"
      "  ceres/auglag:\n"
      "    path: {solver: ceres/auglag, options: {penalty_growth: 5}}\n"
      "    path_restarts: [{sequence: {solver: ceres/auglag, options: {objective_scale: 1.0e-4}}, path: [ceres/auglag, ipopt]}]\n"));
  EXPECT_EQ(o.steps_per_phase, 20);
  EXPECT_EQ(o.sequence_steps_per_phase, 4);
  EXPECT_EQ(default_bound_options().sequence_steps_per_phase, 1);
  EXPECT_TRUE(o.key_collisions);
  EXPECT_EQ(o.solver_options.max_iterations, 300);
  EXPECT_EQ(o.phase_duration, 1.0);  // not in the file: the default
  EXPECT_EQ(o.collision_curvature_slack, default_bound_options().collision_curvature_slack);
  expect_single(o.levels.pose, "nlopt/slsqp");
  ASSERT_EQ(o.levels.sequence.attempts.size(), 2u);
  EXPECT_EQ(*o.levels.sequence.attempts[0].max_iterations, 50);
  EXPECT_EQ(o.levels.path.attempts.size(), 2u);  // the default's tuned Ipopt and its fallback
  BoundOptions c = o;
  c.use_backend("ceres/auglag");
  EXPECT_EQ(c.levels.path.attempts.at(0).options.at("penalty_growth"), "5");
  expect_single(c.levels.pose, "ceres/auglag");
  EXPECT_TRUE(o.levels.path_restarts.empty());  // a backend's restarts are its own
  ASSERT_EQ(c.levels.path_restarts.size(), 1u);
  EXPECT_EQ(c.levels.path_restarts[0].sequence.attempts.at(0).options.at("objective_scale"), "1.0e-4");
  ASSERT_EQ(c.levels.path_restarts[0].path.attempts.size(), 2u);
  EXPECT_EQ(c.levels.path_restarts[0].path.attempts[1].solver, "ipopt");
  c.use_backend("nlopt/slsqp");  // the default file's section is still there
  EXPECT_TRUE(c.levels.path_restarts.empty());  // and no restarts of another backend
  EXPECT_EQ(c.levels.path.attempts.at(0).options.at("objective_scale"), "auto");
  // Nothing at all: the defaults.
  EXPECT_EQ(parse_bound_options(yaml("")).levels.path.describe(), default_bound_options().levels.path.describe());
}

std::string parse_error(const std::string& text) {
  try {
    parse_bound_options(yaml(text));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  const std::string e = parse_error(text);
  ASSERT_FALSE(e.empty()) << "no error for:\n" << text;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  for (const std::string& p : parts) EXPECT_NE(e.find(p), std::string::npos) << "'" << p << "' not in: " << e;
}

TEST(BoundOptionsTest, CollisionCurvatureSlackIsADistanceOrInf) {
  EXPECT_EQ(parse_bound_options(yaml("collision_curvature_slack: 0.02\n")).collision_curvature_slack, 0.02);
  EXPECT_EQ(parse_bound_options(yaml("collision_curvature_slack: 0\n")).collision_curvature_slack, 0.0);
  EXPECT_EQ(parse_bound_options(yaml("collision_curvature_slack: inf\n")).collision_curvature_slack,
            std::numeric_limits<double>::infinity());
}

TEST(BoundOptionsTest, CollisionBetweenSubstepsIsOffOrAtLeastTwo) {
  EXPECT_EQ(default_bound_options().collision_between_substeps, 0);
  EXPECT_EQ(parse_bound_options(yaml("collision_between_substeps: 8\n")).collision_between_substeps, 8);
  EXPECT_EQ(parse_bound_options(yaml("collision_between_substeps: 0\n")).collision_between_substeps, 0);
  expect_error("collision_between_substeps: 1\n", {"bounds.yaml:1", "collision_between_substeps", "2-100", "1"});
  expect_error("collision_between_substeps: 101\n", {"bounds.yaml:1", "collision_between_substeps", "101"});
  expect_error("collision_between_substeps: often\n", {"bounds.yaml:1", "collision_between_substeps"});
  EXPECT_EQ(default_bound_options().collision_contact_substeps, 0);
  EXPECT_EQ(parse_bound_options(yaml("collision_contact_substeps: 32\n")).collision_contact_substeps, 32);
  expect_error("collision_contact_substeps: 1\n", {"bounds.yaml:1", "collision_contact_substeps", "2-100", "1"});
  expect_error("collision_contact_substeps: -2\n", {"bounds.yaml:1", "collision_contact_substeps"});
}

TEST(BoundOptionsTest, CollisionRoundsAreZeroToTen) {
  EXPECT_EQ(default_bound_options().collision_rounds, 3);
  EXPECT_EQ(parse_bound_options(yaml("collision_rounds: 0\n")).collision_rounds, 0);
  EXPECT_EQ(parse_bound_options(yaml("collision_rounds: 10\n")).collision_rounds, 10);
  expect_error("collision_rounds: 11\n", {"bounds.yaml:1", "collision_rounds", "11"});
  expect_error("collision_rounds: -1\n", {"bounds.yaml:1", "collision_rounds", "-1"});
  EXPECT_FALSE(default_bound_options().collision_round_duals);
  EXPECT_TRUE(parse_bound_options(yaml("collision_round_duals: true\n")).collision_round_duals);
  expect_error("collision_round_duals: sometimes\n", {"bounds.yaml:1", "collision_round_duals"});
}

TEST(BoundOptionsTest, BadFilesNameFileLineAndKey) {
  expect_error("steps_per_phase: -3\n", {"bounds.yaml:1", "steps_per_phase", "-3"});
  expect_error("order: 3\n", {"bounds.yaml:1", "order", "[1, 2]"});
  expect_error("steps_per_phase: 10\nsequence_steps_per_phase: 3\n", {"bounds.yaml:2", "sequence_steps_per_phase", "divide"});
  expect_error("phase_duration: 0\n", {"phase_duration", "positive"});
  expect_error("feasibility_tolerance: abc\n", {"feasibility_tolerance", "a number"});
  expect_error("collisions: maybe\n", {"collisions", "boolean"});
  expect_error("collision_curvature_slack: -0.01\n", {"bounds.yaml:1", "collision_curvature_slack", "m >= 0", "-0.01"});
  expect_error("collision_curvature_slack: far\n", {"bounds.yaml:1", "collision_curvature_slack"});
  expect_error("steps: 10\n", {"bounds.yaml:1", "steps", "unknown key"});
  expect_error("levels:\n  pose: [ipopt]\n  paht: [ipopt]\n", {"bounds.yaml:3", "levels.paht", "unknown key"});
  expect_error("levels:\n  pose:\n    - solver: fast_solver\n", {"bounds.yaml:3", "levels.pose[0].solver",
                                                                  "unknown solver backend 'fast_solver'"});
  expect_error("levels:\n  pose: []\n", {"bounds.yaml:2", "levels.pose", "at least one solver attempt"});
  expect_error("backends:\n  knitro: {path: ipopt}\n", {"bounds.yaml:2", "backends.knitro", "unknown solver backend"});
  expect_error("backends:\n  ipopt: {pose: nlopt/slsqp, paths: ipopt}\n", {"backends.ipopt.paths", "unknown key"});
  expect_error("levels:\n  path_restarts: ipopt\n", {"bounds.yaml:2", "levels.path_restarts", "a list of"});
  expect_error("levels:\n  path_restarts:\n    - {sequence: ipopt}\n", {"bounds.yaml:3", "levels.path_restarts[0]", "missing key 'path'"});
  expect_error("levels:\n  path_restarts:\n    - {sequence: ipopt, path: ipopt, start: keys}\n",
               {"bounds.yaml:3", "levels.path_restarts[0].start", "unknown key"});
  expect_error("levels:\n  path_restarts: [{sequence: ipopt, path: [warp]}]\n",
               {"bounds.yaml:2", "levels.path_restarts[0].path[0]", "unknown solver backend 'warp'"});
  if (solvers::solver_available("ipopt")) {
    expect_error(
        "levels:\n"
        "  path:\n"
        "    - solver: ipopt\n"
        "      options:\n"
        "        mu_strategy: adaptive\n"
        "        acceptable_tol: lots\n",
        {"bounds.yaml:6", "levels.path[0].options.acceptable_tol", "expected a number"});
    expect_error("levels: {path: {solver: ipopt, options: {mu_strategy: sometimes}}}\n",
                 {"levels.path.options.mu_strategy", "Ipopt rejected"});
  }
  if (solvers::solver_available("nlopt/slsqp")) {
    expect_error("backends:\n  nlopt/slsqp:\n    path: {solver: nlopt/slsqp, options: {objective_scael: auto}}\n",
                 {"bounds.yaml:3", "backends.nlopt/slsqp.path.options.objective_scael", "unknown option"});
  }
}

TEST(BoundOptionsTest, LoadsAFileAndReportsMissingOnes) {
  const std::string path = dvr::testing::scratch_dir() + "/mine.yaml";
  {
    std::ofstream out(path);
    out << "levels:\n  pose: nlopt/slsqp\n";
  }
  expect_single(load_bound_options(path).levels.pose, "nlopt/slsqp");
  try {
    load_bound_options(path + ".missing");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mine.yaml.missing"), std::string::npos) << e.what();
  }
}

// A plan whose first attempt is made to fail (one iteration), a second that succeeds and a third
// that must never run: the bound reports both attempts run, the second decided, and its verdict,
// iterations and keys are those of the second attempt alone.
TEST(BoundOptionsTest, BoundLevelsRunAttemptsInOrderAndStopAtTheFirstFeasible) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  BoundOptions alone;
  alone.levels.pose = solvers::SolverPlan::single("ipopt");
  alone.levels.sequence = alone.levels.pose;
  BoundOptions o = alone;
  o.levels.pose = solvers::parse_plan(yaml("[{solver: ipopt, max_iterations: 1}, ipopt, nlopt/slsqp]"));
  o.levels.sequence = o.levels.pose;
  for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence}) {
    const BoundResult r = solve_bound(level, s.builder(), 2, o);
    const BoundResult ref = solve_bound(level, s.builder(), 2, alone);
    ASSERT_TRUE(ref.feasible) << ref.summary();
    EXPECT_TRUE(r.feasible) << r.summary();
    ASSERT_EQ(r.attempts.size(), 2u) << r.summary();
    EXPECT_EQ(r.deciding_attempt, 1);
    EXPECT_EQ(r.attempts[0].solver, "ipopt");
    EXPECT_EQ(r.attempts[0].status, solvers::Status::kIterationLimit);
    EXPECT_EQ(r.attempts[0].iterations, 1);
    EXPECT_FALSE(r.attempts[0].feasible);
    EXPECT_EQ(r.attempts[1].status, solvers::Status::kSuccess);
    EXPECT_TRUE(r.attempts[1].feasible);
    EXPECT_EQ(r.attempts[1].iterations, ref.solver.iterations);
    EXPECT_EQ(r.solver.iterations, 1 + ref.solver.iterations);  // summed over the attempts
    ASSERT_EQ(r.keys.size(), ref.keys.size());
    for (std::size_t k = 0; k < r.keys.size(); ++k) EXPECT_EQ(r.keys[k], ref.keys[k]);  // from scratch
    EXPECT_NE(r.summary().find("attempts: 1. ipopt: iteration_limit"), std::string::npos) << r.summary();
    EXPECT_NE(r.summary().find("2. ipopt: success, feasible"), std::string::npos) << r.summary();
  }
}

// The path level: a fallback after a first attempt that fails decides the path as it would alone.
TEST(BoundOptionsTest, PathFallbackDecidesAsItWouldAlone) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  BoundOptions alone;
  alone.steps_per_phase = 5;
  alone.levels.path = solvers::SolverPlan::single("ipopt");
  BoundOptions o = alone;
  o.levels.path = solvers::parse_plan(yaml("[{solver: ipopt, max_iterations: 2}, ipopt]"));
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  const BoundResult ref = solve_path(s.builder(), 2, alone, &seq);
  ASSERT_TRUE(ref.feasible) << ref.summary();
  EXPECT_TRUE(r.feasible) << r.summary();
  ASSERT_EQ(r.attempts.size(), 2u) << r.summary();
  EXPECT_EQ(r.attempts[0].status, solvers::Status::kIterationLimit);
  EXPECT_EQ(r.attempts[1].iterations, ref.solver.iterations);
  EXPECT_EQ(r.solver.x, ref.solver.x);
  EXPECT_EQ(r.cost, ref.cost);
}

// Path restarts (LevelPlans::path_restarts): a first path plan made to fail (two iterations)
// and a restart whose sequence bound is solved again (its own plan) and whose path plan succeeds.
// The path is the one that restart's sequence bound and path plan give alone; every attempt is
// reported in order; a restart that fails as well leaves the first path's verdict and solution.
TEST(BoundOptionsTest, APathRestartSolvesTheSequenceAgainAndDecidesAsItWouldAlone) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  BoundOptions alone;
  alone.steps_per_phase = 5;
  alone.levels.sequence = solvers::parse_plan(yaml("{solver: ipopt, options: {mu_strategy: adaptive}}"));
  alone.levels.path = solvers::SolverPlan::single("ipopt");
  BoundOptions o = alone;
  o.levels.sequence = solvers::SolverPlan::single("ipopt");
  o.levels.path = solvers::parse_plan(yaml("{solver: ipopt, max_iterations: 2}"));
  o.levels.path_restarts = {PathRestart{alone.levels.sequence, alone.levels.path}};
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  ASSERT_TRUE(seq.feasible) << seq.summary();
  const BoundResult restart_seq = solve_sequence_bound(s.builder(), 2, alone);
  ASSERT_TRUE(restart_seq.feasible) << restart_seq.summary();
  ASSERT_NE(restart_seq.solver.iterations, seq.solver.iterations);  // another start indeed
  const BoundResult ref = solve_path(s.builder(), 2, alone, &restart_seq);
  ASSERT_TRUE(ref.feasible) << ref.summary();

  const BoundResult r = solve_path(s.builder(), 2, o, &seq);
  EXPECT_TRUE(r.feasible) << r.summary();
  EXPECT_EQ(r.path_restart, 1);
  EXPECT_EQ(r.solver.x, ref.solver.x);
  EXPECT_EQ(r.cost, ref.cost);
  // The first path (1 attempt), the restart's sequence bound (1) and its path (1).
  ASSERT_EQ(r.attempts.size(), 3u) << r.summary();
  EXPECT_EQ(r.attempts[0].status, solvers::Status::kIterationLimit);
  EXPECT_EQ(r.attempts[0].iterations, 2);
  EXPECT_EQ(r.attempts[1].iterations, restart_seq.solver.iterations);
  EXPECT_EQ(r.attempts[2].iterations, ref.solver.iterations);
  EXPECT_EQ(r.deciding_attempt, 2);
  EXPECT_EQ(r.solver.iterations, 2 + restart_seq.solver.iterations + ref.solver.iterations);

  // The restart's path made to fail too: the first path's verdict and solution stand.
  BoundOptions both_fail = o;
  both_fail.levels.path_restarts[0].path = o.levels.path;
  const BoundResult first = solve_path(s.builder(), 2, [&] {
    BoundOptions no_restart = o;
    no_restart.levels.path_restarts.clear();
    return no_restart;
  }(), &seq);
  ASSERT_FALSE(first.feasible) << first.summary();
  const BoundResult f = solve_path(s.builder(), 2, both_fail, &seq);
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.path_restart, 0);
  EXPECT_EQ(f.solver.x, first.solver.x);
  EXPECT_EQ(f.attempts.size(), 3u);
  EXPECT_EQ(f.deciding_attempt, 0);
  EXPECT_EQ(f.solver.iterations, 2 + restart_seq.solver.iterations + 2);
}

// One attempt only: a verdict of the first attempt, no fallback to report.
TEST(BoundOptionsTest, AFeasibleFirstAttemptIsTheOnlyOneReported) {
  REQUIRE_SOLVER("ipopt");
  const domains::pick_place::MotionScene s = scene("pick_place");
  const BoundResult r = solve_pose_bound(s.builder(), 2, BoundOptions());
  ASSERT_TRUE(r.feasible) << r.summary();
  ASSERT_EQ(r.attempts.size(), 1u);
  EXPECT_EQ(r.deciding_attempt, 0);
  EXPECT_EQ(r.attempts[0].iterations, r.solver.iterations);
  EXPECT_EQ(r.summary().find("attempts:"), std::string::npos);
}

// Pose bounds of every prefix of every shipped scene, plus the single-arm variants of the
// handover scene that no arm can do alone: nlopt/slsqp (the planner's pose backend) reaches the
// same verdict as Ipopt, and both match the verdict known from the geometry.
TEST(BoundOptionsTest, SlsqpPoseBoundVerdictsMatchIpoptOnTheShippedScenes) {
  REQUIRE_SOLVER("ipopt");
  REQUIRE_SOLVER("nlopt/slsqp");
  struct Case {
    std::string name;
    domains::pick_place::MotionScene scene;
    std::vector<bool> expected;  // per prefix 1..n
  };
  std::vector<Case> cases;
  for (const std::string name : {"pick_place", "handover", "cylinder", "obstacle", "shelf"}) {
    const domains::pick_place::MotionScene s = scene(name);
    cases.push_back({name, s, std::vector<bool>(s.actions.size(), true)});
  }
  // The box is out of reach: infeasible from the grasp on.
  cases.push_back({"infeasible", scene("infeasible"), {false, false}});
  const domains::pick_place::MotionScene hand = scene("handover");
  domains::pick_place::MotionScene right_picks = hand;  // the box is out of the right arm's reach
  right_picks.actions = {hand.actions[0]};
  right_picks.actions[0].robot = "right";
  cases.push_back({"handover/right picks", right_picks, {false}});
  domains::pick_place::MotionScene left_places = hand;  // the goal is out of the left arm's reach
  left_places.actions = {hand.actions[0], hand.actions[2]};
  cases.push_back({"handover/left places", left_places, {true, false}});

  // The shipped planner-style file: pose bounds with nlopt/slsqp, everything else the defaults.
  const BoundOptions slsqp = load_bound_options(dvr::testing::source_dir() + "/motion/configs/slsqp_pose.yaml");
  expect_single(slsqp.levels.pose, "nlopt/slsqp");
  EXPECT_EQ(slsqp.levels.path.describe(), default_bound_options().levels.path.describe());
  BoundOptions ipopt;
  ipopt.use_backend("ipopt");
  int compared = 0;
  for (const Case& c : cases) {
    BoundResult parent_i, parent_s;
    for (int n = 1; n <= static_cast<int>(c.expected.size()); ++n) {
      const BoundResult ri = solve_pose_bound(c.scene.builder(), n, ipopt, n > 1 ? &parent_i : nullptr);
      const BoundResult rs = solve_pose_bound(c.scene.builder(), n, slsqp, n > 1 ? &parent_s : nullptr);
      EXPECT_EQ(ri.feasible, c.expected[static_cast<std::size_t>(n - 1)]) << c.name << " " << n << ": " << ri.summary();
      EXPECT_EQ(rs.feasible, ri.feasible) << c.name << " " << n << ":\n" << rs.summary() << "\n" << ri.summary();
      EXPECT_EQ(rs.attempts.at(0).solver, "nlopt/slsqp");
      parent_i = ri;
      parent_s = rs;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2 + 4 + 2 + 2 + 2 + 2 + 1 + 2);
}

// Backend policy lives in solvers/ and in configuration: no caller tests backend names. Scans
// the callers' sources for a string literal that is a backend id or an id prefix.
TEST(BoundOptionsTest, NoCallerTestsBackendNames) {
  namespace fs = std::filesystem;
  const std::regex literal(R"re("(ipopt"|nlopt/|ceres/))re");
  int scanned = 0;
  for (const std::string dir : {"motion", "apps", "planning", "domains", "logic"}) {
    const fs::path root = fs::path(dvr::testing::source_dir()) / dir;
    if (!fs::exists(root)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".cc" && ext != ".h" && ext != ".in") continue;
      std::ifstream in(entry.path());
      std::string line;
      int number = 0;
      while (std::getline(in, line)) {
        ++number;
        EXPECT_FALSE(std::regex_search(line, literal)) << entry.path().string() << ":" << number << ": " << line;
      }
      ++scanned;
    }
  }
  EXPECT_GT(scanned, 10);
}

}  // namespace
}  // namespace dvr::motion
