// Command-line tests of `dvr plan`: the plan on stdout, exit codes (0 solved, 3 no feasible
// sequence, 4 time budget, 2 bad input), the result and trajectory JSON and the contact sheet.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/png.h"
#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

std::string scene(const std::string& name) { return quoted(source_dir() + "/domains/pick_place/scenes/" + name + ".yaml"); }

TEST(PlanCli, DirectSceneIsPlannedWithResultTrajectoryAndPicture) {
  const DvrRun r = run_dvr("plan " + scene("direct") + " --json result.json --trajectory traj.json --render plan.png");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("plan (2 actions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(place right b1 goal)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NLPs: pose "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path solved by ipopt\n"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(r.dir + "/result.json"));
  EXPECT_TRUE(j.at("solved").get<bool>());
  EXPECT_EQ(j.at("status").get<std::string>(), "solved");
  EXPECT_EQ(j.at("length").get<int>(), 2);
  ASSERT_EQ(j.at("sequence").size(), 2u);
  EXPECT_EQ(j.at("sequence")[1].get<std::string>(), "(place right b1 goal)");
  EXPECT_GE(j.at("nlps").at("path").get<int>(), 1);
  EXPECT_GT(j.at("seconds").get<double>(), 0.0);
  const nlohmann::json t = nlohmann::json::parse(slurp(r.dir + "/traj.json"));
  EXPECT_TRUE(t.at("feasible").get<bool>());
  EXPECT_EQ(t.at("slices").size(), 2u * 10u + 1u);  // 10 steps per phase plus the start
  const auto& end = t.at("slices").back().at("objects").at("b1").at("xyz");
  EXPECT_NEAR(end[0].get<double>(), 0.45, 0.06 + 1e-3);
  EXPECT_NEAR(end[1].get<double>(), 0.3, 0.06 + 1e-3);
  EXPECT_FALSE(slurp(r.dir + "/plan.png").empty());
}

// A pushing plan's contact sheet is fitted to the scene: the one arm, the hook and the pentagon
// (pixels above the background's 40) span at least 40 % of a tile's width and keep off its border
// columns (over half of it here; a fixed 2.4 m view of the table showed them in 22 %).
TEST(PlanCli, PushingContactSheetIsFittedToTheScene) {
  const std::string pushing = quoted(source_dir() + "/domains/pushing/scenes/pentagon_one_push.yaml");
  const DvrRun r = run_dvr("plan " + pushing + " --max-length 3 --render sheet.png --tile 64 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  int w = 0, h = 0;
  const std::vector<std::uint8_t> px = geometry::decode_png_gray8(slurp(r.dir + "/sheet.png"), &w, &h);
  ASSERT_GT(w, 64);  // several tiles
  int first = 64, last = -1;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < 64; ++col) {
      if (px[static_cast<std::size_t>(row) * w + col] > 40) {
        first = std::min(first, col);
        last = std::max(last, col);
      }
    }
  }
  EXPECT_GT(first, 0);
  EXPECT_LT(last, 63);
  EXPECT_GE(last - first, 64 * 4 / 10) << "the scene spans columns " << first << "-" << last;
}

TEST(PlanCli, UngraspableObjectExitsThree) {
  const DvrRun r = run_dvr("plan " + scene("too_wide") + " --json result.json");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("no feasible action sequence of length <= 6"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(r.dir + "/result.json"));
  EXPECT_FALSE(j.at("solved").get<bool>());
  EXPECT_EQ(j.at("status").get<std::string>(), "infeasible");
  EXPECT_TRUE(j.at("length").is_null());
}

TEST(PlanCli, SpentTimeBudgetExitsFour) {
  const DvrRun r = run_dvr("plan " + scene("occupied") + " --time-budget 1e-6 --json result.json");
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(r.dir + "/result.json"));
  EXPECT_EQ(j.at("status").get<std::string>(), "budget");
}

// --solver puts one backend at every bound level (the config's `backends:` plans for it).
TEST(PlanCli, SolverOptionPicksTheBackendOfEveryLevel) {
  const DvrRun r = run_dvr("plan " + scene("direct") + " --solver nlopt/slsqp --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("plan (2 actions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path solved by nlopt/slsqp\n"), std::string::npos) << r.out;
  const DvrRun bad = run_dvr("plan " + scene("direct") + " --solver knitro");
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
  EXPECT_EQ(bad.err.rfind("dvr: error: --solver: unknown solver backend 'knitro' (known: ", 0), 0u) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST(PlanCli, BadInputIsOneLineWithExitTwo) {
  const std::string dir = scratch_dir();
  std::ofstream(dir + "/bad.yaml") << "name: x\ndomain: pick_place\nworld: {frames: []\n";
  for (const std::string& args :
       {"plan " + quoted(dir + "/bad.yaml"), "plan " + scene("direct") + " --strategy dfs",
        "plan " + scene("direct") + " --max-length 0", "plan " + quoted(dir + "/missing.yaml"),
        "plan " + scene("direct") + " --json " + quoted(dir + "/no/such/dir/r.json")}) {
    SCOPED_TRACE(args);
    const DvrRun r = run_dvr(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("dvr: error: ", 0), 0u) << r.err;
  }
  const DvrRun r = run_dvr("plan " + quoted(dir + "/bad.yaml"));
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dvr::testing
