// Command-line tests of `dvr motion solve` and `dvr motion render` on the shipped scenes: exit
// codes (0 feasible, 3 infeasible, 2 bad input), the trajectory JSON and the contact sheet PNG.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

std::string scene(const std::string& name) { return quoted(source_dir() + "/domains/pick_place/motion_scenes/" + name + ".yaml"); }

// Width and height from a PNG's IHDR chunk (bytes 16-23, big-endian), 0 x 0 if not a PNG.
std::pair<int, int> png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  if (!in || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
  auto be = [&](int i) { return (h[i] << 24) | (h[i + 1] << 16) | (h[i + 2] << 8) | h[i + 3]; };
  return {be(16), be(20)};
}

TEST(MotionCli, PickPlaceSolvesAndWritesTrajectoryAndContactSheet) {
  const DvrRun r = run_dvr("motion solve " + scene("pick_place") + " --steps 5 --json traj.json --render sheet.png");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("path bound (2 actions): feasible"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(r.dir + "/traj.json"));
  EXPECT_TRUE(j.at("feasible").get<bool>());
  EXPECT_EQ(j.at("steps_per_phase").get<int>(), 5);
  // 2 phases x 5 slices plus the start slice; a grasp and a placement switch.
  ASSERT_EQ(j.at("slices").size(), 11u);
  ASSERT_EQ(j.at("switches").size(), 2u);
  EXPECT_EQ(j.at("switches")[0].at("parent").get<std::string>(), "right_tcp");
  EXPECT_EQ(j.at("switches")[1].at("parent").get<std::string>(), "table");
  // The box starts where the scene puts it and ends on the goal square (table at z = 0.6).
  const auto& first = j.at("slices").front().at("objects").at("box").at("xyz");
  const auto& last = j.at("slices").back().at("objects").at("box").at("xyz");
  EXPECT_NEAR(first[0].get<double>(), 0.7, 1e-9);
  EXPECT_NEAR(last[0].get<double>(), 0.35, 0.06 + 1e-3);
  EXPECT_NEAR(last[1].get<double>(), 0.3, 0.06 + 1e-3);
  EXPECT_NEAR(last[2].get<double>(), 0.63, 1e-3);
  const auto [w, h] = png_size(r.dir + "/sheet.png");
  EXPECT_GT(w, h);  // a row of tiles
  EXPECT_GT(h, 0);
}

TEST(MotionCli, HandoverRendersAContactSheet) {
  const DvrRun r = run_dvr("motion render " + scene("handover") + " --steps 5 --tile 64 -o sheet.png");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("path bound (4 actions): feasible"), std::string::npos) << r.out;
  const auto [w, h] = png_size(r.dir + "/sheet.png");
  // One 64 px wide tile (the table's aspect, wider than tall) per key slice: start, the three
  // switches, the end.
  EXPECT_GT(h, 0);
  EXPECT_LT(h, 64);
  EXPECT_GE(w, 5 * 64);
  EXPECT_LT(w, 6 * 64);
}

TEST(MotionCli, OutOfReachSceneIsInfeasibleWithExitCode3) {
  const DvrRun r = run_dvr("motion solve " + scene("infeasible") + " --steps 5");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("path bound (2 actions): infeasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("decided by the sequence bound"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("violated: "), std::string::npos) << r.out;
  // Every level says infeasible; the pose bound too.
  const DvrRun pose = run_dvr("motion solve " + scene("infeasible") + " --level pose");
  EXPECT_EQ(pose.exit_code, 3) << pose.out;
  EXPECT_NE(pose.out.find("pose bound (2 actions): infeasible"), std::string::npos) << pose.out;
  // Forced, the path is solved and still infeasible (a short iteration limit keeps it quick).
  const DvrRun forced =
      run_dvr("motion solve " + scene("infeasible") + " --steps 5 --max-iterations 30 --solve-infeasible-path");
  EXPECT_EQ(forced.exit_code, 3) << forced.out;
  EXPECT_EQ(forced.out.find("decided by the sequence bound"), std::string::npos) << forced.out;
}

TEST(MotionCli, BadInputIsAOneLineError) {
  const DvrRun level = run_dvr("motion solve " + scene("pick_place") + " --level fast");
  expect_one_line_error(level, "--level");
  const DvrRun actions = run_dvr("motion solve " + scene("pick_place") + " --actions 3");
  expect_one_line_error(actions, "--actions");
  const DvrRun option = run_dvr("motion solve " + scene("pick_place") + " --backend-option max_iter");
  expect_one_line_error(option, "key=value");
  // An output that cannot be written is reported before solving: nothing on stdout.
  const DvrRun json = run_dvr("motion solve " + scene("pick_place") + " --json no_such_folder/t.json");
  expect_one_line_error(json, "no_such_folder/t.json: cannot create output file");
  const DvrRun png = run_dvr("motion render " + scene("pick_place") + " -o no_such_folder/s.png");
  expect_one_line_error(png, "no_such_folder/s.png: cannot create output file");
}

TEST(MotionCli, MalformedSceneNamesFileAndKey) {
  const std::string dir = scratch_dir();
  {
    std::ofstream out(dir + "/scene.yaml");
    out << "name: broken\nworld: {name: w, frames: []}\nactions:\n  - {skill: fly, robot: right}\n";
  }
  const DvrRun r = run_dvr("motion solve " + quoted(dir + "/scene.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("scene.yaml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("skill"), std::string::npos) << r.err;
}

// --config FILE: bound options and solver attempts per level from a file (on top of the built-in
// defaults). The first pose attempt is made to fail, the second decides; both are reported.
TEST(MotionCli, ConfigFileSetsTheSolverAttemptsPerLevel) {
  const std::string dir = scratch_dir();
  {
    std::ofstream out(dir + "/bounds.yaml");
    out << "levels:\n  pose:\n    - {solver: ipopt, max_iterations: 1}\n    - nlopt/slsqp\n";
  }
  const DvrRun r = run_dvr("motion solve " + scene("pick_place") + " --level pose --config " + quoted(dir + "/bounds.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("pose bound (2 actions): feasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[nlopt/slsqp: success"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1. ipopt: iteration_limit, 1 iterations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2. nlopt/slsqp: success, feasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(decided)"), std::string::npos) << r.out;
  // The levels the file does not name keep the built-in defaults (Ipopt).
  const DvrRun seq = run_dvr("motion solve " + scene("pick_place") + " --level sequence --config " + quoted(dir + "/bounds.yaml"));
  ASSERT_EQ(seq.exit_code, 0) << seq.out << seq.err;
  EXPECT_NE(seq.out.find("[ipopt: success"), std::string::npos) << seq.out;
}

// --solver ID: every level with that backend's attempts from the (built-in) config.
TEST(MotionCli, SolverFlagPicksOneBackendForEveryLevel) {
  const DvrRun r = run_dvr("motion solve " + scene("pick_place") + " --level pose --solver nlopt/slsqp");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[nlopt/slsqp: success"), std::string::npos) << r.out;
  expect_one_line_error(run_dvr("motion solve " + scene("pick_place") + " --solver snopt"), "--solver");
}

TEST(MotionCli, BadConfigFileIsAOneLineErrorNamingFileLineAndKey) {
  const std::string dir = scratch_dir();
  {
    std::ofstream out(dir + "/bounds.yaml");
    out << "steps_per_phase: 10\nlevels:\n  pose: [ipopt, fast_solver]\n";
  }
  const DvrRun r = run_dvr("motion solve " + scene("pick_place") + " --config " + quoted(dir + "/bounds.yaml"));
  expect_one_line_error(r, "bounds.yaml:3");
  EXPECT_NE(r.err.find("levels.pose[1]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown solver backend 'fast_solver'"), std::string::npos) << r.err;
  {
    std::ofstream out(dir + "/steps.yaml");
    out << "steps_per_phase: -2\n";
  }
  const DvrRun steps = run_dvr("motion solve " + scene("pick_place") + " --config " + quoted(dir + "/steps.yaml"));
  expect_one_line_error(steps, "steps.yaml:1");
  EXPECT_NE(steps.err.find("steps_per_phase"), std::string::npos) << steps.err;
}

}  // namespace
}  // namespace dvr::testing
