// `dvr count` and `dvr world` run as a user would. Expectations are independent of the code:
// hand-counted sequence numbers and published Panda flange positions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/apps/dvr_cli.h"
#include "tests/testing/test_paths.h"

namespace dvr {
namespace {

using testing::expect_one_line_error;
using testing::quoted;
using testing::run_dvr;

std::string asset(const std::string& name) { return testing::source_dir() + "/domains/assets/" + name; }

TEST(CountCli, OneBoxCountsAreEightAndThirtyTwo) {
  // Length 2: grasp(arm: 2, mode: 4), then place on goal: 2 * 4 = 8.
  // Length 3: the last action places the held box on the goal, so after two actions an arm holds
  // it; the only way is grasp(arm a, mode), then the handover grasp(other arm, mode'):
  // 2 * 4 * 4 = 32 (placing on the table first needs a re-grasp: length >= 4).
  auto r = run_dvr("count --domain pick_place --objects 1 --max-length 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["domain"], "pick_place");
  EXPECT_EQ(j["counts"]["2"], 8);
  EXPECT_EQ(j["counts"]["3"], 32);
}

TEST(CountCli, PushingCountsAreTwoFPlusTwoFSquared) {
  for (int faces : {3, 4, 5}) {
    auto r = run_dvr("count --domain pushing --faces " + std::to_string(faces) + " --max-length 10 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    long total = 0;
    for (auto& [len, n] : j["counts"].items()) total += n.get<long>();
    EXPECT_EQ(total, 2 * faces + 4 * faces * faces) << "F = " << faces;
  }
}

TEST(CountCli, BadValuesGiveOneLineErrors) {
  expect_one_line_error(run_dvr("count --domain nowhere --objects 1 --max-length 3"), "nowhere");
  expect_one_line_error(run_dvr("count --domain pick_place --objects 0 --max-length 3"), "objects");
}

TEST(WorldCli, FlangeAtZeroConfigurationMatchesPublishedGeometry) {
  // q = 0 (joint4 outside its limits, hence the flag): the arm stands straight up;
  // flange at x = a4 + a5 + a7 = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107,
  // pointing down.
  auto r = run_dvr("world fk " + quoted(asset("panda.urdf")) +
                   " --frame link8 --q 0,0,0,0,0,0,0,0 --allow-outside-limits --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], "link8");
  const auto& pose = j["pose"];
  ASSERT_EQ(pose.size(), 4u);
  EXPECT_NEAR(pose[0][3].get<double>(), 0.088, 1e-12);
  EXPECT_NEAR(pose[1][3].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(pose[2][3].get<double>(), 0.926, 1e-12);
  EXPECT_NEAR(pose[2][2].get<double>(), -1.0, 1e-12);
  EXPECT_NEAR(pose[3][3].get<double>(), 1.0, 0.0);
}

TEST(WorldCli, FlangeAtReadyPoseMatchesTheCommonlyQuotedPosition) {
  auto r = run_dvr("world fk " + quoted(asset("panda.urdf")) +
                   " --frame link8 --q 0,-0.7853981633974483,0,-2.356194490192345,0,1.5707963267948966,"
                   "0.7853981633974483,0.04 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto pose = nlohmann::json::parse(r.out)["pose"];
  EXPECT_NEAR(pose[0][3].get<double>(), 0.30689, 1e-5);
  EXPECT_NEAR(pose[1][3].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(pose[2][3].get<double>(), 0.59028, 1e-5);
}

TEST(WorldCli, RejectsWrongLengthOutOfLimitsAndUnknownFrames) {
  const std::string urdf = quoted(asset("panda.urdf"));
  expect_one_line_error(run_dvr("world fk " + urdf + " --frame link8 --q 0,0,0"), "expected 8 values");
  expect_one_line_error(run_dvr("world fk " + urdf + " --frame link8 --q 0,0,0,0,0,0,0,0"), "outside");
  expect_one_line_error(run_dvr("world fk " + urdf + " --frame nope --q 0,0,0,-1,0,1,0,0"), "unknown frame 'nope'");
  expect_one_line_error(run_dvr("world fk " + urdf + " --frame link8 --q 0,0,x,-1,0,1,0,0"), "--q");
}

TEST(WorldCli, ShowListsBothArmsAndWritesAPng) {
  auto r = run_dvr("world show " + quoted(asset("dual_panda_world.yaml")) + " -o top.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("left_joint1"), std::string::npos);
  EXPECT_NE(r.out.find("right_joint7"), std::string::npos);
  const std::string png = r.dir + "/top.png";
  ASSERT_TRUE(std::filesystem::exists(png));
  const std::string bytes = testing::slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

TEST(WorldCli, MalformedWorldFileIsAOneLineError) {
  const std::string dir = testing::scratch_dir();
  const std::string bad = dir + "/bad.yaml";
  {
    std::ofstream out(bad);
    out << "robots:\n  - urdf: [unclosed\n";
  }
  auto r = run_dvr("world show " + quoted(bad) + " -o out.png");
  expect_one_line_error(r, "bad.yaml:");
  EXPECT_FALSE(std::filesystem::exists(r.dir + "/out.png"));
}

}  // namespace
}  // namespace dvr
