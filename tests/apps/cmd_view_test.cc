// The 3-D plan viewer (`dvr view`, `dvr plan --view`; docs/viewer.md) in headless Chromium: the
// handover plan's page is loaded at key times (plan.html#t=...: the start, the handover, the
// end) and screenshot; b1 must show its documented colour at the pixels where the documented
// default camera sees points of b1 at the pose the trajectory gives, and not where b1 is at the
// other key times; the goal region and an arm's link must show theirs, and the page must name
// the current action and report no script error. The expected pixels come from the trajectory
// file and a pinhole model of the camera written here, not from the page's own projection.
// Also: `dvr view` writes the same page as `dvr plan --view`, and bad input gives one line
// naming the file and the key. Skipped (ctest reports it so) when no Chromium is installed
// (scripts/packages.txt has it).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/png.h"
#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

// docs/viewer.md, "Camera": the default view of every page, and the window size used here.
constexpr int kWidth = 800, kHeight = 500;
const Eigen::Vector3d kCameraPosition(0.0, 2.5, 2.2);
const Eigen::Vector3d kCameraTarget(0.0, -0.05, 0.75);
constexpr double kFovDegrees = 40.0;  // vertical
// docs/viewer.md, "Colours": the first object, the goal (45 % over the table), the robots.
const std::array<int, 3> kFirstObject = {0xd6, 0x27, 0x28};
const std::array<int, 3> kBackground = {0xe8, 0xec, 0xf0};

// The pixel (column, row; from the top left) where a pinhole camera at kCameraPosition looking at
// kCameraTarget with +z up sees world point p.
Eigen::Vector2d project(const Eigen::Vector3d& p) {
  const Eigen::Vector3d forward = (kCameraTarget - kCameraPosition).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const Eigen::Vector3d d = p - kCameraPosition;
  const double t = std::tan(0.5 * kFovDegrees * M_PI / 180.0);
  const double x = d.dot(right) / (d.dot(forward) * t * kWidth / kHeight);
  const double y = d.dot(up) / (d.dot(forward) * t);
  return {(x + 1.0) * 0.5 * kWidth, (1.0 - y) * 0.5 * kHeight};
}

struct Screenshot {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::array<int, 3> at(int col, int row) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(row) * width + col);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  // The fraction of pixels in the (2r+1)^2 window around `pixel` that pass `test`.
  template <typename Test>
  double fraction(const Eigen::Vector2d& pixel, int r, Test test) const {
    const int c0 = static_cast<int>(std::floor(pixel.x())), r0 = static_cast<int>(std::floor(pixel.y()));
    int hits = 0, all = 0;
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const int c = c0 + dc, row = r0 + dr;
        if (c < 0 || row < 0 || c >= width || row >= height) continue;
        ++all;
        hits += test(at(c, row)) ? 1 : 0;
      }
    }
    return all == 0 ? 0.0 : static_cast<double>(hits) / all;
  }
};

bool near_colour(const std::array<int, 3>& got, const std::array<int, 3>& want, int tolerance = 30) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(got[i] - want[i]) > tolerance) return false;
  }
  return true;
}

// Chromium from DVR_CHROMIUM or the PATH ("" when there is none).
std::string find_chromium() {
  if (const char* env = std::getenv("DVR_CHROMIUM")) return env;
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string command = std::string("command -v ") + name + " 2>/dev/null";
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) continue;
    char buffer[4096] = {0};
    const bool found = std::fgets(buffer, sizeof buffer, pipe) != nullptr;
    pclose(pipe);
    if (!found) continue;
    std::string path(buffer);
    while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
    if (!path.empty()) return path;
  }
  return "";
}

// Runs headless Chromium on `url` with `mode` (--screenshot=FILE or --dump-dom) at kWidth x
// kHeight, with a fresh profile and no network; returns its stdout.
std::string run_chromium(const std::string& chromium, const std::string& url, const std::string& mode) {
  const std::string dir = scratch_dir();
  const std::string command =
      quoted(chromium) +
      " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --use-angle=swiftshader --disable-quic"
      " --no-first-run --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --force-device-scale-factor=1 --user-data-dir=" +
      quoted(dir + "/profile") + " --window-size=" + std::to_string(kWidth) + "," + std::to_string(kHeight) +
      " --virtual-time-budget=5000 " + mode + " " + quoted(url) + " > " + quoted(dir + "/out") + " 2> " +
      quoted(dir + "/err") + " < /dev/null";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command << "\n" << slurp(dir + "/err");
  return slurp(dir + "/out");
}

Eigen::Isometry3d pose_of(const nlohmann::json& pose) {
  const auto& p = pose.at("xyz");
  const auto& q = pose.at("quat");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  T.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>())
                   .normalized()
                   .toRotationMatrix();
  return T;
}

class ViewCli : public ::testing::Test {
 protected:
  // One plan for all tests: the README's handover (3 actions; b1 moves from the far left end of
  // the table to the goal square at the far right end).
  static void SetUpTestSuite() {
    plan_ = new DvrRun(run_dvr("plan " + quoted(source_dir() + "/domains/pick_place/scenes/handover.yaml") +
                               " --quiet --trajectory traj.json" + (DVR_VIEWER_AVAILABLE ? " --view plan.html" : "")));
  }
  static void TearDownTestSuite() {
    delete plan_;
    plan_ = nullptr;
  }
  static DvrRun* plan_;
};
DvrRun* ViewCli::plan_ = nullptr;

TEST_F(ViewCli, ViewWritesTheSamePageAsPlanView) {
  ASSERT_EQ(plan_->exit_code, 0) << plan_->out << plan_->err;
  if (!DVR_VIEWER_AVAILABLE) {
    // One line saying how to get the viewer, exit 1, no page.
    const DvrRun r = run_dvr("view " + quoted(plan_->dir + "/traj.json") + " -o page.html");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("dvr view (it needs three.js when dvr is built: npm ci in viewer/web"), std::string::npos) << r.err;
    EXPECT_FALSE(std::ifstream(r.dir + "/page.html").good());
    GTEST_SKIP() << "this build has no viewer script (npm ci in viewer/web, then build again)";
  }
  EXPECT_NE(plan_->out.find("viewer: plan.html"), std::string::npos) << plan_->out;
  const DvrRun r = run_dvr("view " + quoted(plan_->dir + "/traj.json") + " -o page.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = slurp(r.dir + "/page.html");
  EXPECT_EQ(page, slurp(plan_->dir + "/plan.html"));
  // Self-contained: no script or style is loaded from anywhere.
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("import("), std::string::npos);
}

TEST_F(ViewCli, OldOrBrokenTrajectoriesAreOneLineErrors) {
  const std::string dir = scratch_dir();
  ASSERT_EQ(plan_->exit_code, 0) << plan_->out << plan_->err;
  nlohmann::json t = nlohmann::json::parse(slurp(plan_->dir + "/traj.json"));
  t.erase("bodies");  // as written before the viewer existed
  std::ofstream(dir + "/old.json") << t.dump();
  expect_one_line_error(run_dvr("view " + quoted(dir + "/old.json") + " -o x.html"), "old.json: bodies: missing");
  t = nlohmann::json::parse(slurp(plan_->dir + "/traj.json"));
  t["slices"][2]["bodies"].erase(0);
  std::ofstream(dir + "/short.json") << t.dump();
  expect_one_line_error(run_dvr("view " + quoted(dir + "/short.json") + " -o x.html"), "short.json: slices[2].bodies:");
  std::ofstream(dir + "/text.json") << "not json";
  expect_one_line_error(run_dvr("view " + quoted(dir + "/text.json") + " -o x.html"), "text.json: not valid JSON");
  EXPECT_FALSE(std::ifstream(dir + "/x.html").good());
}

TEST_F(ViewCli, ObjectsAppearWhereTheTrajectoryPutsThemInHeadlessChromium) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "no chromium on the PATH (scripts/packages.txt installs it)";
  if (!DVR_VIEWER_AVAILABLE) GTEST_SKIP() << "this build has no viewer script (npm ci in viewer/web, then build again)";
  ASSERT_EQ(plan_->exit_code, 0) << plan_->out << plan_->err;
  const nlohmann::json t = nlohmann::json::parse(slurp(plan_->dir + "/traj.json"));
  const nlohmann::json& slices = t.at("slices");
  ASSERT_GE(slices.size(), 2u);
  const std::string page = "file://" + plan_->dir + "/plan.html";

  struct Key {
    std::size_t slice;
    std::string action;
  };
  // The start, the handover (the switch at slice index 20, t = 2 s: b1 between the grippers,
  // high above the table) and the end (b1 on the goal, the right hand still at it).
  const std::vector<Key> keys = {
      {0, "(grasp left b1 m1)"}, {20, "(grasp right b1 m1)"}, {slices.size() - 1, "(place right b1 goal)"}};
  ASSERT_GT(slices.size(), 20u);
  // b1 (5 x 5 x 20 cm): points inside it in its own frame, on its axis and on the four vertical
  // lines 2 cm from it towards its edges, from 9 cm below to 9 cm above its centre. An arm or
  // the gripper that holds it may hide many of them (the last key time: the hand still at b1);
  // at least two must show b1's colour, and none may where b1 is at another key time.
  std::vector<Eigen::Vector3d> on_axis;
  for (int i = -3; i <= 3; ++i) {
    for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, {0.02, 0.02}, {0.02, -0.02}, {-0.02, 0.02}, {-0.02, -0.02}}) {
      on_axis.emplace_back(dx, dy, 0.03 * i);
    }
  }
  auto red = [](const std::array<int, 3>& c) { return near_colour(c, kFirstObject); };
  std::vector<Eigen::Isometry3d> box(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) box[k] = pose_of(slices[keys[k].slice].at("objects").at("b1"));
  for (std::size_t k = 1; k < keys.size(); ++k) {
    ASSERT_GT((box[k].translation() - box[k - 1].translation()).norm(), 0.5) << "b1 moves between key times";
  }

  for (std::size_t k = 0; k < keys.size(); ++k) {
    const double time = slices[keys[k].slice].at("time").get<double>();
    SCOPED_TRACE("t = " + std::to_string(time));
    const std::string url = page + "#t=" + std::to_string(time);
    const std::string shot = scratch_dir() + "/shot.png";
    run_chromium(chromium, url, "--screenshot=" + quoted(shot));
    Screenshot s;
    s.rgb = geometry::decode_png_rgb8(slurp(shot), &s.width, &s.height, shot);
    ASSERT_EQ(s.width, kWidth);
    ASSERT_EQ(s.height, kHeight);
    int seen = 0;
    std::string colours;
    for (const Eigen::Vector3d& local : on_axis) {
      const Eigen::Vector2d here = project(box[k] * local);
      seen += s.fraction(here, 1, red) >= 0.6 ? 1 : 0;
      const std::array<int, 3> c = s.at(static_cast<int>(here.x()), static_cast<int>(here.y()));
      colours += " (" + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + ")";
      for (std::size_t other = 0; other < keys.size(); ++other) {
        if (other == k) continue;
        const Eigen::Vector2d there = project(box[other] * local);
        EXPECT_LE(s.fraction(there, 1, red), 0.1) << "no b1 at pixel " << there.transpose();
      }
    }
    EXPECT_GE(seen, 2) << "b1's colour at the pixels of its axis, around " << project(box[k].translation()).transpose()
                       << ":" << colours;
    if (k == 0) {
      // The goal square (10 x 10 cm at (0.95, 0.1) on the table): green over the table colour.
      const Eigen::Vector2d goal = project({0.95, 0.1, 0.6});
      EXPECT_GE(s.fraction(goal, 1, [](const std::array<int, 3>& c) { return c[1] > c[0] + 10 && c[1] > c[2] + 10; }), 0.6)
          << "goal at " << goal.transpose();
      // The left arm's link1 (domains/assets/panda.urdf: a capsule of radius 6 cm whose segment
      // runs up the vertical axis through the base at (-0.4, -0.3) on the table, from 0 to 28 cm
      // above it): grey, lit, and not the (grey) background, 25 cm above the base.
      const Eigen::Vector2d base = project({-0.4, -0.3, 0.85});
      const std::array<int, 3> c = s.at(static_cast<int>(base.x()), static_cast<int>(base.y()));
      EXPECT_GE(s.fraction(base, 1, [](const std::array<int, 3>& p) {
                  const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
                  return hi - lo < 30 && lo > 60 && !near_colour(p, kBackground, 8);
                }), 0.6)
          << "left arm's link1 at " << base.transpose() << ", colour " << c[0] << " " << c[1] << " " << c[2];
    }
    const std::string dom = run_chromium(chromium, url, "--dump-dom");
    EXPECT_NE(dom.find("data-dvr-state=\"ready\""), std::string::npos) << dom.substr(0, 2000);
    EXPECT_NE(dom.find("<pre id=\"dvr-errors\" hidden=\"\"></pre>"), std::string::npos) << "no script error";
    EXPECT_NE(dom.find("data-dvr-action=\"" + keys[k].action + "\""), std::string::npos) << keys[k].action;
  }
}

}  // namespace
}  // namespace dvr::testing
