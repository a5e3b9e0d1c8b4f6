// `dvr eval` end to end on three sampled scenes: each record of the report equals a separate
// `dvr plan` of the saved scene (same plan, same NLP counts: the solves are deterministic), the
// figures show the records' numbers, a second run resumes without solving again, --objects
// ranges cycle the scene sizes, and bad options are one line with exit 2.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

TEST(EvalCli, ReportMatchesSeparatePlansAndResumes) {
  const std::string out = scratch_dir() + "/report";
  const std::string eval = "eval --scenes 3 --seed 7 --strategies bfs --time-budget 0 -o " + quoted(out);
  const DvrRun r = run_dvr(eval);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("bfs: 3 scenes, solved 3 (100 %)"), std::string::npos) << r.out;
  const nlohmann::json report = nlohmann::json::parse(slurp(out + "/report.json"));
  ASSERT_EQ(report.at("runs").size(), 3u);
  std::map<std::string, std::vector<long>> path_nlps_per_length;  // what the NLP figure must show
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& run = report.at("runs")[static_cast<std::size_t>(i)];
    const std::string scene = "s7_00000" + std::to_string(i);
    SCOPED_TRACE(scene);
    EXPECT_EQ(run.at("scene").get<std::string>(), scene);
    EXPECT_EQ(run.at("tags").at("objects"), "2");
    const DvrRun plan = run_dvr("plan " + quoted(out + "/scenes/" + scene + ".yaml") + " --strategy bfs --json plan.json");
    ASSERT_EQ(plan.exit_code, 0) << plan.out << plan.err;
    const nlohmann::json p = nlohmann::json::parse(slurp(plan.dir + "/plan.json"));
    EXPECT_EQ(p.at("sequence"), run.at("sequence"));
    EXPECT_EQ(p.at("length"), run.at("length"));
    EXPECT_EQ(p.at("nlps"), run.at("nlps"));
    path_nlps_per_length[std::to_string(p.at("length").get<int>())].push_back(p.at("nlps").at("path").get<long>());
  }
  // The figures (python3 + matplotlib, installed by scripts/setup.sh) show the records' numbers.
  const nlohmann::json plotted = nlohmann::json::parse(slurp(out + "/plots/plots.json"));
  using PerLength = std::map<std::string, std::vector<long>>;
  EXPECT_EQ(plotted.at("nlps_per_length").at("path").at("bfs").get<PerLength>(), path_nlps_per_length);
  EXPECT_EQ(plotted.at("failures").at("bfs").at("scenes"), 3);
  for (const char* figure : {"nlps_per_length.png", "time_per_length.png", "failures.png"}) {
    EXPECT_EQ(slurp(out + "/plots/" + figure).substr(0, 8), "\x89PNG\r\n\x1a\n") << figure;
  }

  EXPECT_FALSE(std::filesystem::exists(out + "/.claims"));  // the pool's claims go with the run

  // Two workers taking jobs as they come (claim files): every job runs once, with the same result.
  const std::string two = scratch_dir() + "/two_workers";
  const DvrRun pooled = run_dvr("eval --scenes 3 --seed 7 --strategies bfs --time-budget 0 --jobs 2 -o " + quoted(two));
  ASSERT_EQ(pooled.exit_code, 0) << pooled.out << pooled.err;
  const nlohmann::json pooled_runs = nlohmann::json::parse(slurp(two + "/report.json")).at("runs");
  ASSERT_EQ(pooled_runs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(pooled_runs[i].at("scene"), report.at("runs")[i].at("scene"));
    EXPECT_EQ(pooled_runs[i].at("sequence"), report.at("runs")[i].at("sequence"));
    EXPECT_EQ(pooled_runs[i].at("nlps"), report.at("runs")[i].at("nlps"));
  }
  EXPECT_FALSE(std::filesystem::exists(two + "/.claims"));

  // Resuming: the records are kept as they are (no job runs again).
  const auto record = out + "/runs/s7_000000.bfs.json";
  const auto stamp = std::filesystem::last_write_time(record);
  const DvrRun again = run_dvr(eval);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(record), stamp);
  EXPECT_EQ(nlohmann::json::parse(slurp(out + "/report.json")).at("runs"), report.at("runs"));
}

// --objects LOW..HIGH: scene i has LOW + i % (HIGH - LOW + 1) objects, in its file and its tags.
TEST(EvalCli, ObjectRangeCyclesTheSceneSizes) {
  const std::string out = scratch_dir() + "/sizes";
  const DvrRun r = run_dvr("eval --scenes 4 --seed 3 --objects 1..3 --strategies multibound --time-budget 1e-6 "
                           "--no-plots -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(out + "/report.json"));
  EXPECT_EQ(report.at("objects"), nlohmann::json::array({1, 3}));
  ASSERT_EQ(report.at("runs").size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const nlohmann::json& run = report.at("runs")[static_cast<std::size_t>(i)];
    const int objects = 1 + i % 3;
    EXPECT_EQ(run.at("tags").at("objects"), std::to_string(objects)) << i;
    const std::string scene = slurp(out + "/scenes/s3_00000" + std::to_string(i) + ".yaml");
    for (int b = 1; b <= 4; ++b) {
      EXPECT_EQ(scene.find("{name: b" + std::to_string(b) + ",") != std::string::npos, b <= objects) << i << " b" << b;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/plots"));
}

// --occupied and --handover reach the sampler (every scene's tags say so), the report records
// them, and a folder made with other sampling options is refused before anything runs.
TEST(EvalCli, SamplerFractionsReachTheScenesAndOneFolderHoldsOneSceneSet) {
  const std::string out = scratch_dir() + "/handover";
  const std::string eval = "eval --scenes 3 --seed 11 --strategies multibound --time-budget 1e-6 --no-plots -o " + quoted(out);
  const DvrRun r = run_dvr(eval + " --occupied 1 --handover 1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(out + "/report.json"));
  EXPECT_EQ(report.at("occupied"), 1.0);
  EXPECT_EQ(report.at("handover"), 1.0);
  ASSERT_EQ(report.at("runs").size(), 3u);
  for (const nlohmann::json& run : report.at("runs")) {
    EXPECT_EQ(run.at("tags").at("goal"), "occupied") << run.at("scene");
    EXPECT_EQ(run.at("tags").at("b1 to the goal (reach model)"), "handover") << run.at("scene");
  }
  const std::string scene0 = slurp(out + "/scenes/s11_000000.yaml");
  // The same folder with the default fractions: other scenes, so a one-line error naming a scene
  // file, and nothing is rewritten.
  const DvrRun other = run_dvr(eval);
  EXPECT_EQ(other.exit_code, 2) << other.out << other.err;
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1) << other.err;
  EXPECT_NE(other.err.find("s11_000000.yaml"), std::string::npos) << other.err;
  EXPECT_EQ(slurp(out + "/scenes/s11_000000.yaml"), scene0);
  // The same options again: resumes (all records there).
  EXPECT_EQ(run_dvr(eval + " --occupied 1 --handover 1").exit_code, 0);
}

// mpirun -np 2: the ranks split the jobs, rank 0 writes the report once; the records are those
// of a run without MPI (times aside).
TEST(EvalCli, MpirunSplitsTheJobsIntoOneReport) {
#ifndef DVR_MPIRUN
  GTEST_SKIP() << "dvr built without MPI";
#else
  const std::string dir = scratch_dir();
  const std::string args = " eval --scenes 3 --seed 5 --strategies multibound --time-budget 1e-6 --no-plots -o ";
  const DvrRun plain = run_dvr(args + quoted(dir + "/plain"));
  ASSERT_EQ(plain.exit_code, 0) << plain.out << plain.err;
  const std::string cmd = std::string(DVR_MPIRUN) + " -np 2 '" DVR_BINARY "'" + args + quoted(dir + "/mpi") + " > " +
                          quoted(dir + "/mpi.log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir + "/mpi.log");
  const nlohmann::json a = nlohmann::json::parse(slurp(dir + "/plain/report.json")).at("runs");
  const nlohmann::json b = nlohmann::json::parse(slurp(dir + "/mpi/report.json")).at("runs");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    for (const char* key : {"scene", "status", "solved", "tags"}) EXPECT_EQ(a[i].at(key), b[i].at(key)) << i << key;
  }
  // The report is written once, by rank 0: one summary on the log.
  const std::string log = slurp(dir + "/mpi.log");
  std::size_t reports = 0;
  for (std::size_t at = log.find("report: "); at != std::string::npos; at = log.find("report: ", at + 1)) ++reports;
  EXPECT_EQ(reports, 1u) << log;
#endif
}

TEST(EvalCli, BadOptionsAreOneLineWithExitTwo) {
  const std::string out = quoted(scratch_dir() + "/r");
  for (const std::string& args : {"eval --strategies dfs -o " + out, "eval --domain juggling -o " + out,
                                  "eval --shard 3/2 -o " + out, "eval --objects 0 -o " + out, "eval --objects 3..2 -o " + out,
                                  "eval --objects 2..9 -o " + out, "eval --objects two -o " + out, std::string("eval --scenes 3"),
                                  "eval --strategies cost -o " + out,  // no pick_place cost model is shipped
                                  "eval --handover 1.5 -o " + out, "eval --occupied -0.1 -o " + out, "eval --handover -1 -o " + out,
                                  "eval --domain pushing --handover 0.5 -o " + out, "eval --shapes teapot -o " + out,
                                  "eval --strategies guided --model " + quoted(scratch_dir() + "/none.dvrm") + " -o " + out}) {
    SCOPED_TRACE(args);
    const DvrRun r = run_dvr(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace dvr::testing
