// `dvr eval` end to end on one sampled scene: the report's record equals a separate `dvr plan`
// of the saved scene (same plan, same NLP counts: the solves are deterministic), a second run
// resumes without solving again, and bad options are one line with exit 2.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

TEST(EvalCli, ReportMatchesASeparatePlanAndResumes) {
  const std::string out = scratch_dir() + "/report";
  const std::string eval = "eval --scenes 1 --seed 7 --strategies bfs --time-budget 0 -o " + quoted(out);
  const DvrRun r = run_dvr(eval);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("bfs: 1 scenes, solved 1 (100 %)"), std::string::npos) << r.out;
  const nlohmann::json report = nlohmann::json::parse(slurp(out + "/report.json"));
  ASSERT_EQ(report.at("runs").size(), 1u);
  const nlohmann::json& run = report.at("runs")[0];
  EXPECT_EQ(run.at("scene").get<std::string>(), "s7_000000");

  const DvrRun plan = run_dvr("plan " + quoted(out + "/scenes/s7_000000.yaml") + " --strategy bfs --json plan.json");
  ASSERT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  const nlohmann::json p = nlohmann::json::parse(slurp(plan.dir + "/plan.json"));
  EXPECT_EQ(p.at("sequence"), run.at("sequence"));
  EXPECT_EQ(p.at("length"), run.at("length"));
  EXPECT_EQ(p.at("nlps"), run.at("nlps"));

  // Resuming: the record is kept as it is (no job runs again).
  const auto record = out + "/runs/s7_000000.bfs.json";
  const auto stamp = std::filesystem::last_write_time(record);
  const DvrRun again = run_dvr(eval);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(record), stamp);
  EXPECT_EQ(nlohmann::json::parse(slurp(out + "/report.json")).at("runs"), report.at("runs"));
}

TEST(EvalCli, BadOptionsAreOneLineWithExitTwo) {
  const std::string out = quoted(scratch_dir() + "/r");
  for (const std::string& args : {"eval --strategies dfs -o " + out, "eval --domain juggling -o " + out,
                                  "eval --shard 3/2 -o " + out, "eval --objects 0 -o " + out, std::string("eval --scenes 3"),
                                  "eval --strategies guided -o " + out,
                                  "eval --strategies guided --model " + quoted(scratch_dir() + "/none.dvrm") + " -o " + out}) {
    SCOPED_TRACE(args);
    const DvrRun r = run_dvr(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace dvr::testing
