// `dvr render` run as a user would: the shipped demo scene renders to a depth PNG, one mask per
// shape and raw float arrays whose sizes follow from the resolution; a bad scene gives one line
// on stderr, exit code 2 and no output files.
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

std::string demo_scene() { return testing::source_dir() + "/data/scenes/five_objects.yaml"; }

TEST(RenderCli, WritesDepthMasksAndRawArraysOfTheRequestedSize) {
  auto r = run_dvr("render " + quoted(demo_scene()) + " -o top.png --resolution 32");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> names = {"box_a", "box_b", "can", "triangle", "pentagon", "hook"};
  EXPECT_TRUE(std::filesystem::exists(r.dir + "/top.png"));
  for (const auto& n : names) EXPECT_TRUE(std::filesystem::exists(r.dir + "/top_mask_" + n + ".png")) << n;
  // float32 arrays: 32 x 32 depth, 6 masks of 32 x 32.
  EXPECT_EQ(std::filesystem::file_size(r.dir + "/top.depth.f32"), 32u * 32u * 4u);
  EXPECT_EQ(std::filesystem::file_size(r.dir + "/top.masks.f32"), 6u * 32u * 32u * 4u);
  auto meta = nlohmann::json::parse(testing::slurp(r.dir + "/top.json"));
  EXPECT_EQ(meta["width"], 32);
  EXPECT_EQ(meta["shapes"].size(), names.size());
  // No temporary files are left next to the outputs.
  for (const auto& entry : std::filesystem::directory_iterator(r.dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST(RenderCli, RawDepthMaximumIsTheTallestTopFace) {
  // The tallest shapes of the demo scene, box_b and the can, are 0.12 m high and stand on the
  // table (table_z = 0): the raw depth maximum is their top face, 0.12 m.
  auto r = run_dvr("render " + quoted(demo_scene()) + " -o d.png --resolution 64 --samples 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(r.dir + "/d.depth.f32", std::ios::binary);
  std::vector<float> depth(64 * 64);
  in.read(reinterpret_cast<char*>(depth.data()), static_cast<std::streamsize>(depth.size() * sizeof(float)));
  ASSERT_TRUE(in.good());
  float highest = 0;
  for (float v : depth) highest = std::max(highest, v);
  EXPECT_NEAR(highest, 0.12f, 1e-5f);
}

TEST(RenderCli, BadSceneIsAOneLineErrorAndWritesNothing) {
  const std::string dir = testing::scratch_dir();
  const std::string bad = dir + "/bad_scene.yaml";
  {
    std::ofstream out(bad);
    out << "shapes:\n  - name: a\n    shape: {type: box, size: [0.1, -0.1, 0.1]}\n";
  }
  auto r = run_dvr("render " + quoted(bad) + " -o out.png");
  expect_one_line_error(r, "bad_scene.yaml:3");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(r.dir)) ++entries;
  EXPECT_EQ(entries, 2) << "only the captured stdout and stderr";
  expect_one_line_error(run_dvr("render " + quoted(dir + "/missing.yaml") + " -o out.png"), "missing.yaml");
  expect_one_line_error(run_dvr("render " + quoted(demo_scene()) + " -o no_such_folder/out.png"),
                        "no_such_folder/out.png: cannot create output file");
  {
    std::ofstream out(bad);
    out << "shapes:\n  - name: a\n    shape: {type: teapot}\n";
  }
  expect_one_line_error(run_dvr("render " + quoted(bad) + " -o out.png"), "teapot");
}

}  // namespace
}  // namespace dvr
