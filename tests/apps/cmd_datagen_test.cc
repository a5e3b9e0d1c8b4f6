// `dvr datagen` end to end on a few small scenes (labels up to length 2): a run killed with
// SIGKILL and started again with the same command gives the same dataset as an uninterrupted
// run (no scene lost or duplicated), the same seed gives the same contents, and `merge` joins
// shards.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "learning/dataset.h"
#include "tests/apps/dvr_cli.h"

namespace dvr::testing {
namespace {

const std::string kArgs = " --scenes 3 --seed 11 --start 10 --max-length 2 --scene-budget 0";

// Everything a dataset says about its scenes (ids, parameters, sequences, verdicts, levels),
// without the solve times, which vary from run to run.
std::string contents(const std::string& path) {
  const learning::Dataset d = learning::read_dataset(path);
  std::string out = d.domain + "\n";
  for (const auto& s : d.scenes) {
    out += "scene " + std::to_string(s.id) + ":";
    for (float p : s.parameters) out += " " + std::to_string(p);
    out += "\n";
    for (const auto& q : s.sequences) {
      for (auto a : q.actions) out += std::to_string(a) + " ";
      for (std::size_t k = 0; k < q.verdicts.size(); ++k) {
        out += std::string(learning::verdict_name(q.verdicts[k])) + "@" + std::to_string(q.levels[k]) + " ";
      }
      out += "\n";
    }
  }
  return out;
}

TEST(DatagenCli, KilledRunResumesToTheSameDatasetAndShardsMerge) {
  const std::string dir = scratch_dir();
  const DvrRun full = run_dvr("datagen" + kArgs + " -o " + quoted(dir + "/full.h5"));
  ASSERT_EQ(full.exit_code, 0) << full.out << full.err;
  const std::string expected = contents(dir + "/full.h5");
  EXPECT_EQ(learning::read_dataset(dir + "/full.h5").scenes.size(), 3u);

  // Start again elsewhere, kill -9 as soon as the first scene's chunk is written, run again.
  const std::string out = dir + "/killed.h5";
  const std::string chunks = out + ".chunks";
  const std::string kill = "( '" DVR_BINARY "' datagen" + kArgs + " -o '" + out + "' > /dev/null 2>&1 & pid=$!; " +
                           "while [ -z \"$(ls '" + chunks + "' 2>/dev/null | grep '^chunk_')\" ]; do sleep 0.05; done; " +
                           "kill -9 $pid; wait $pid 2> /dev/null )";
  ASSERT_EQ(std::system(kill.c_str()) == -1, false);
  EXPECT_FALSE(std::filesystem::exists(out));  // killed before the merge
  const DvrRun resumed = run_dvr("datagen" + kArgs + " -o " + quoted(out));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(contents(out), expected);

  // Two shards merged equal the whole.
  for (const char* shard : {"0/2", "1/2"}) {
    const DvrRun r = run_dvr("datagen" + kArgs + " --shard " + shard + " -o " + quoted(dir + "/shard" + shard[0] + ".h5"));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  }
  const DvrRun merged = run_dvr("datagen merge " + quoted(dir + "/shard0.h5") + " " + quoted(dir + "/shard1.h5") +
                                " -o " + quoted(dir + "/merged.h5"));
  ASSERT_EQ(merged.exit_code, 0) << merged.out << merged.err;
  EXPECT_EQ(contents(dir + "/merged.h5"), expected);
}

TEST(DatagenCli, BadOptionsAreOneLineWithExitTwo) {
  const std::string out = quoted(scratch_dir() + "/d.h5");
  for (const std::string& args : {"datagen --domain juggling -o " + out, "datagen --shard 2/2 -o " + out,
                                  "datagen --objects 9 -o " + out, std::string("datagen --scenes 2")}) {
    SCOPED_TRACE(args);
    const DvrRun r = run_dvr(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace dvr::testing
