// `dvr model info` as a user runs it: text and JSON for a saved model, one-line errors (exit 2)
// for a truncated file, and the one-line "not available" without libtorch.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "learning/model_file.h"
#include "tests/apps/dvr_cli.h"

namespace dvr::learning {
namespace {

using dvr::testing::expect_one_line_error;
using dvr::testing::quoted;
using dvr::testing::run_dvr;

std::string saved_model(const std::string& dir, const std::string& name = "m.dvrm",
                        Variant variant = Variant::kFeasibility) {
  ModelConfig c;
  c.variant = variant;
  c.num_operator_keys = 10;
  c.image.resolution = 16;
  c.hidden_size = 24;
  Network net(c, 3);
  const std::string path = dir + "/" + name;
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

// Without --model the learned strategies take the domain's shipped model, models/<domain>.dvrm
// (here in the working directory, which is searched first); without one they refuse in one line.
TEST(LearningShippedModelCli, LearnedStrategiesDefaultToModelsDomainDvrm) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  const std::string scene = quoted(dvr::testing::source_dir() + "/domains/pick_place/scenes/direct.yaml");
  const std::string empty = dvr::testing::scratch_dir();
  const auto none = run_dvr("plan " + scene + " --strategy guided", empty);
  if (!std::filesystem::exists(dvr::testing::source_dir() + "/models/pick_place.dvrm")) {
    expect_one_line_error(none, "--model");
  }
  const std::string dir = dvr::testing::scratch_dir();
  std::filesystem::create_directories(dir + "/models");
  saved_model(dir + "/models", "pick_place.dvrm");
  const auto r = run_dvr("plan " + scene + " --strategy guided --time-budget 0", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("strategy guided, max length"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", model models/pick_place.dvrm\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("predictor steps"), std::string::npos) << r.out;
}

// Each learned strategy takes the model of its own kind: the shipped models/<domain>.dvrm
// (feasibility) for guided, models/<domain>_classifier.dvrm for the classifier baseline, or the
// --model files by their variant; a model of another kind is refused in one line, never used.
TEST(LearningShippedModelCli, EachLearnedStrategyTakesTheModelOfItsVariant) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  const std::string scene = quoted(dvr::testing::source_dir() + "/domains/pick_place/scenes/direct.yaml");
  const std::string dir = dvr::testing::scratch_dir();
  std::filesystem::create_directories(dir + "/models");
  const std::string feasibility = saved_model(dir + "/models", "pick_place.dvrm");
  const std::string classifier = saved_model(dir + "/models", "pick_place_classifier.dvrm", Variant::kClassifier);
  const std::string cost = saved_model(dir, "cost.dvrm", Variant::kCost);

  const auto c = run_dvr("plan " + scene + " --strategy classifier --time-budget 0", dir);
  ASSERT_TRUE(c.exit_code == 0 || c.exit_code == 3) << c.out << c.err;  // the baseline is not complete
  EXPECT_NE(c.out.find(", model models/pick_place_classifier.dvrm\n"), std::string::npos) << c.out;
  const auto g = run_dvr("plan " + scene + " --strategy guided --time-budget 0", dir);
  ASSERT_EQ(g.exit_code, 0) << g.out << g.err;
  EXPECT_NE(g.out.find(", model models/pick_place.dvrm\n"), std::string::npos) << g.out;

  // A model of the wrong kind, or no model of the strategy's kind: one line, exit 2.
  expect_one_line_error(run_dvr("plan " + scene + " --strategy guided --model " + quoted(classifier), dir),
                        "is a classifier model");
  expect_one_line_error(run_dvr("plan " + scene + " --strategy classifier --model " + quoted(feasibility), dir),
                        "is a feasibility model");
  expect_one_line_error(run_dvr("plan " + scene + " --strategy cost", dir), "needs a cost model");
  const std::string out = quoted(dir + "/eval");
  expect_one_line_error(run_dvr("eval --strategies guided --model " + quoted(feasibility) + "," + quoted(feasibility) +
                                    " -o " + out, dir),
                        "two feasibility models");
  expect_one_line_error(run_dvr("eval --strategies guided,multibound --model " + quoted(cost) + " -o " + out, dir),
                        "is a cost model");

  // dvr eval: guided and classifier side by side, each run recording its own model.
  const auto e = run_dvr("eval --scenes 1 --objects 1 --strategies guided,classifier --time-budget 0 --no-plots -o " + out, dir);
  ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
  int runs = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir + "/eval/runs")) {
    const auto j = nlohmann::json::parse(core::read_file(f.path().string()));
    const std::string strategy = j.at("strategy");
    EXPECT_EQ(j.at("model"), strategy == "classifier" ? "models/pick_place_classifier.dvrm" : "models/pick_place.dvrm")
        << f.path();
    ++runs;
  }
  EXPECT_EQ(runs, 2);
}

// The shipped pushing model (models/pushing.dvrm, interim: docs/datasets.md) guides the search on
// the shipped box_one_push to a path-feasible plan of 3 actions whose push is one of the two the
// scene admits: on face 4, the one looking at the arm (PushingBackends.AgreeOnEveryOnePush...).
// At most the 8 one-push sequences are solved at the path level (2 parts x 4 faces).
TEST(LearningShippedModelCli, TheShippedPushingModelGuidesTheBoxPush) {
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build";
  ASSERT_TRUE(std::filesystem::exists(dvr::testing::source_dir() + "/models/pushing.dvrm"));
  const std::string scene = quoted(dvr::testing::source_dir() + "/domains/pushing/scenes/box_one_push.yaml");
  const std::string dir = dvr::testing::scratch_dir();
  const auto r =
      run_dvr("plan " + scene + " --strategy guided --max-length 3 --time-budget 0 --json r.json --trajectory t.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("models/pushing.dvrm\n"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(core::read_file(dir + "/r.json"));
  ASSERT_EQ(j.at("length"), 3);
  const std::string push = j.at("sequence")[1];
  EXPECT_TRUE(push == "(push hook_blade box box_f4)" || push == "(push hook_shaft box box_f4)") << push;
  EXPECT_GE(j.at("nlps").at("path").get<int>(), 1);
  EXPECT_LE(j.at("nlps").at("path").get<int>(), 8);
  EXPECT_TRUE(nlohmann::json::parse(core::read_file(dir + "/t.json")).at("feasible").get<bool>());
}

}  // namespace
}  // namespace dvr::learning
