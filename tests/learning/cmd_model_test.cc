// `dvr model info` as a user runs it: text and JSON for a saved model, one-line errors (exit 2)
// for a truncated file, and the one-line "not available" without libtorch.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "learning/model_file.h"
#include "tests/apps/dvr_cli.h"

namespace dvr::learning {
namespace {

using dvr::testing::expect_one_line_error;
using dvr::testing::quoted;
using dvr::testing::run_dvr;

std::string saved_model(const std::string& dir) {
  ModelConfig c;
  c.num_operator_keys = 10;
  c.image.resolution = 16;
  c.hidden_size = 24;
  Network net(c, 3);
  const std::string path = dir + "/m.dvrm";
  save_model(path, net, {{"domain", "pick_place"}});
  return path;
}

TEST(LearningModelInfoCli, PrintsTextAndJson) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  const std::string path = saved_model(dvr::testing::scratch_dir());
  const auto text = run_dvr("model info " + quoted(path));
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("variant feasibility"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("GRU 24"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("domain: pick_place"), std::string::npos) << text.out;
  const auto json = run_dvr("model info --json " + quoted(path));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto info = nlohmann::json::parse(json.out);
  EXPECT_EQ(info["config"]["hidden_size"], 24);
  EXPECT_EQ(info["config"]["operator_keys"], 10);
  EXPECT_EQ(info["image"]["channels"], 3);
  EXPECT_EQ(info["metadata"]["domain"], "pick_place");
}

TEST(LearningModelInfoCli, RejectsATruncatedFileInOneLine) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  const std::string dir = dvr::testing::scratch_dir();
  const std::string bytes = core::read_file(saved_model(dir));
  core::write_file_atomically(dir + "/cut.dvrm", bytes.substr(0, bytes.size() / 3), true);
  expect_one_line_error(run_dvr("model info " + quoted(dir + "/cut.dvrm")), "truncated");
  expect_one_line_error(run_dvr("model info " + quoted(dir + "/none.dvrm")), "cannot open");
}

TEST(LearningModelInfoCli, SaysSoWithoutLibtorch) {
  if (torch_available()) GTEST_SKIP() << "this build has libtorch";
  expect_one_line_error(run_dvr("model info whatever.dvrm"), "not available in this build");
}

}  // namespace
}  // namespace dvr::learning
