// `dvr scenes sample` run as a user would: K files named by seed and index, byte-identical for a
// seed across runs and shards, a second run writes nothing, deleted files come back identical, a
// file of other options is refused, and bad options are one line on stderr with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "tests/apps/dvr_cli.h"
#include "tests/testing/test_paths.h"

namespace dvr {
namespace {

namespace fs = std::filesystem;
using testing::expect_one_line_error;
using testing::quoted;
using testing::run_dvr;
using testing::slurp;

std::set<std::string> files_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

testing::DvrRun sample(const std::string& dir, const std::string& extra) {
  return run_dvr("scenes sample --domain pick_place -o " + quoted(dir) + " " + extra);
}

TEST(ScenesCli, WritesCountFilesAndASecondRunWritesNothing) {
  const std::string dir = testing::scratch_dir() + "/scenes";  // created by the command
  auto r = sample(dir, "--objects 2 --count 5 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"s3_000000.yaml", "s3_000001.yaml", "s3_000002.yaml",
                                                  "s3_000003.yaml", "s3_000004.yaml"}));
  EXPECT_NE(r.out.find("wrote 5 scenes, kept 0 existing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goal: "), std::string::npos) << r.out;
  EXPECT_NE(slurp(dir + "/s3_000002.yaml").find("name: s3_000002\n"), std::string::npos);
  std::map<std::string, fs::file_time_type> times;
  std::map<std::string, std::string> contents;
  for (const auto& name : files_in(dir)) {
    times[name] = fs::last_write_time(dir + "/" + name);
    contents[name] = slurp(dir + "/" + name);
  }

  r = sample(dir, "--objects 2 --count 5 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 0 scenes, kept 5 existing"), std::string::npos) << r.out;
  EXPECT_EQ(files_in(dir).size(), 5u) << "no temporaries left behind";
  for (const auto& name : files_in(dir)) {
    EXPECT_EQ(fs::last_write_time(dir + "/" + name), times[name]) << name << " was rewritten";
    EXPECT_EQ(slurp(dir + "/" + name), contents[name]);
  }
}

TEST(ScenesCli, ShardsAndResumedRunsGiveTheSameBytes) {
  const std::string all = testing::scratch_dir(), shard = testing::scratch_dir(), other = testing::scratch_dir();
  ASSERT_EQ(sample(all, "--count 10 --seed 8 --shapes box,cylinder --objects 3").exit_code, 0);
  ASSERT_EQ(sample(shard, "--count 1 --start 5 --seed 8 --shapes box,cylinder --objects 3").exit_code, 0);
  EXPECT_EQ(files_in(shard), std::set<std::string>{"s8_000005.yaml"});
  EXPECT_EQ(slurp(shard + "/s8_000005.yaml"), slurp(all + "/s8_000005.yaml"));

  // An interrupted run resumes: the missing files come back identical, the others are kept.
  const std::string lost = slurp(all + "/s8_000007.yaml");
  fs::remove(all + "/s8_000007.yaml");
  fs::remove(all + "/s8_000009.yaml");
  auto r = sample(all, "--count 10 --seed 8 --shapes box,cylinder --objects 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 2 scenes, kept 8 existing"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(all + "/s8_000007.yaml"), lost);

  // Another seed: other scenes (and other names).
  ASSERT_EQ(sample(other, "--count 10 --seed 9 --shapes box,cylinder --objects 3").exit_code, 0);
  int cylinders = 0;
  for (int i = 0; i < 10; ++i) {
    const std::string index = "00000" + std::to_string(i);
    const std::string a = slurp(all + "/s8_" + index + ".yaml"), b = slurp(other + "/s9_" + index + ".yaml");
    EXPECT_NE(a.substr(a.find("objects:")), b.substr(b.find("objects:"))) << i;
    cylinders += a.find("type: cylinder") != std::string::npos;
  }
  EXPECT_GT(cylinders, 0);
}

TEST(ScenesCli, FileOfOtherOptionsIsRefusedAndKept) {
  const std::string dir = testing::scratch_dir();
  ASSERT_EQ(sample(dir, "--count 2 --seed 1").exit_code, 0);
  const std::string before = slurp(dir + "/s1_000000.yaml");
  auto r = sample(dir, "--count 2 --seed 1 --objects 3");
  expect_one_line_error(r, "s1_000000.yaml: exists with other content");
  EXPECT_EQ(slurp(dir + "/s1_000000.yaml"), before);
}

TEST(ScenesCli, BadOptionsAreOneLineErrors) {
  const std::string dir = testing::scratch_dir() + "/out";
  expect_one_line_error(sample(dir, "--objects 9 --count 2 --seed 1"), "--objects: expected 1..8, got 9");
  expect_one_line_error(sample(dir, "--objects 0 --count 2 --seed 1"), "--objects");
  expect_one_line_error(sample(dir, "--occupied 1.5 --count 2 --seed 1"), "--occupied");
  expect_one_line_error(sample(dir, "--handover -0.5 --count 2 --seed 1"), "--handover: expected a fraction in [0, 1], got '-0.5'");
  // A negative fraction is not "the default".
  expect_one_line_error(sample(dir, "--occupied -0.1 --count 2 --seed 1"), "--occupied: expected a fraction in [0, 1], got '-0.1'");
  expect_one_line_error(sample(dir, "--shapes box,teapot --count 2 --seed 1"), "--shapes");
  expect_one_line_error(sample(dir, "--count 0 --seed 1"), "--count");
  expect_one_line_error(sample(dir, "--count 2 --seed -1"), "--seed: expected an integer in 0 .. 2^64-1, got '-1'");
  expect_one_line_error(run_dvr("scenes sample --domain sorting --count 2 --seed 1 -o " + quoted(dir)),
                        "unknown domain 'sorting' (known: pick_place, pushing)");
  // Pushing has no goal region to occupy.
  expect_one_line_error(run_dvr("scenes sample --domain pushing --occupied 0.5 --count 2 --seed 1 -o " + quoted(dir)),
                        "--occupied");
  expect_one_line_error(run_dvr("scenes sample --domain pushing --handover 0.5 --count 2 --seed 1 -o " + quoted(dir)),
                        "--handover");
  EXPECT_FALSE(fs::exists(dir)) << "nothing is created for bad options";

  // An output directory that cannot exist (below a regular file).
  const std::string file = testing::scratch_dir() + "/plain_file";
  std::ofstream(file) << "x";
  expect_one_line_error(sample(file + "/sub", "--count 2 --seed 1"), "plain_file/sub");
}

}  // namespace
}  // namespace dvr
