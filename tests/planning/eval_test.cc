// dvr eval's book-keeping: quartiles, the summary table on hand-made records, job lists of
// shards, and records read back as written.
#include "planning/eval.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/testing/test_paths.h"

namespace dvr::planning {
namespace {

TEST(Eval, QuartilesInterpolateBetweenOrderStatistics) {
  // 1..5: median 3, q1 at position 1 (= 2), q3 at position 3 (= 4).
  Quartiles q = quartiles({5, 1, 4, 2, 3});
  EXPECT_DOUBLE_EQ(q.median, 3);
  EXPECT_DOUBLE_EQ(q.q1, 2);
  EXPECT_DOUBLE_EQ(q.q3, 4);
  // 1, 2, 3, 10: positions 0.75, 1.5, 2.25 -> 1.75, 2.5, 4.75.
  q = quartiles({10, 3, 2, 1});
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 4.75);
  EXPECT_DOUBLE_EQ(quartiles({7}).median, 7);
}

RunRecord record(const std::string& scene, const std::string& strategy, int length, double seconds, long path_nlps) {
  RunRecord r;
  r.scene = scene;
  r.strategy = strategy;
  r.solved = length > 0;
  r.status = length > 0 ? "solved" : "budget";
  r.length = length;
  r.seconds = seconds;
  r.nlps[2] = path_nlps;
  r.nlp_seconds[2] = 0.5 * seconds;
  return r;
}

TEST(Eval, SummaryCountsLengthsAndSpeedups) {
  const std::vector<RunRecord> records = {
      record("a", "multibound", 2, 10, 3), record("b", "multibound", 2, 30, 5), record("c", "multibound", 0, 60, 9),
      record("a", "guided", 2, 1, 1),      record("b", "guided", 2, 2, 1),      record("c", "guided", 4, 3, 2)};
  const std::string s = summarize_runs(records, "multibound");
  EXPECT_NE(s.find("multibound: 3 scenes, solved 2 (66.7 %), no solution 0, time budget spent 1"), std::string::npos) << s;
  EXPECT_NE(s.find("guided: 3 scenes, solved 3 (100 %)"), std::string::npos) << s;
  // multibound, length 2: path NLPs 3 and 5 -> median 4 [3.5, 4.5]; times 10, 30 -> 20 [15, 25].
  EXPECT_NE(s.find("  2 | 2 | 100 % | 0 [0, 0] | 0 [0, 0] | 4 [3.5, 4.5] | 20 [15, 25]"), std::string::npos) << s;
  // Speedups at length 2 on a and b: 10 / 1 and 30 / 2 -> median 12.5; c is not solved by both.
  EXPECT_NE(s.find("length 2: 2 scenes, median 12.5 [11.2, 13.8]"), std::string::npos) << s;
  EXPECT_EQ(s.find("length 4:"), std::string::npos) << s;
}

TEST(Eval, ShardsSplitTheScenesAndRecordsRoundTrip) {
  EvalOptions o;
  o.scenes = 5;
  o.first = 10;
  o.seed = 3;
  o.strategies = {"bfs", "multibound"};
  o.out_dir = dvr::testing::scratch_dir();
  o.shards = 2;
  o.shard = 1;
  validate_eval_options(o);
  const auto jobs = eval_jobs(o);
  ASSERT_EQ(jobs.size(), 4u);  // scenes 11 and 13, two strategies each
  EXPECT_EQ(jobs[0].index, 11u);
  EXPECT_EQ(jobs[0].strategy, "bfs");
  EXPECT_EQ(jobs[3].index, 13u);
  EXPECT_EQ(jobs[3].strategy, "multibound");
  EXPECT_EQ(run_record_path(o, jobs[0]), o.out_dir + "/runs/s3_000011.bfs.json");
  EXPECT_FALSE(job_done(o, jobs[0]));
  o.shard = 2;
  EXPECT_THROW(validate_eval_options(o), core::InputError);
  o.shard = 0;
  o.strategies = {"bfs", "bfs"};
  EXPECT_THROW(validate_eval_options(o), core::InputError);
  o.strategies = {"dfs"};
  EXPECT_THROW(validate_eval_options(o), core::InputError);

  // A malformed record names its file.
  std::filesystem::create_directories(o.out_dir + "/runs");
  std::ofstream(o.out_dir + "/runs/s3_000011.bfs.json") << "{\"scene\": 1}";
  try {
    read_run_records(o.out_dir);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s3_000011.bfs.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvr::planning
