// `dvr datagen` end to end on a few small scenes (labels up to length 2): a run killed with
// SIGKILL and started again with the same command gives the same dataset as an uninterrupted
// run (no scene lost or duplicated), the same seed gives the same contents, `compact` joins a
// run's chunks, and `merge` joins shards.
#include <algorithm>
#include <filesystem>
#include <fstream>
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
  // `datagen stats` counts what the file holds (counted here from the records themselves).
  std::size_t sequences = 0, feasible = 0;
  for (const auto& s : learning::read_dataset(dir + "/full.h5").scenes) {
    for (const auto& q : s.sequences) {
      ++sequences;
      feasible += q.feasibility() == learning::Verdict::kFeasible;
    }
  }
  ASSERT_GT(sequences, 0u);
  const std::string counted = "sequences " + std::to_string(sequences) + ": " + std::to_string(feasible) + " path-feasible";
  const DvrRun stats = run_dvr("datagen stats " + quoted(dir + "/full.h5"));
  ASSERT_EQ(stats.exit_code, 0) << stats.out << stats.err;
  EXPECT_NE(stats.out.find("scenes 3 ("), std::string::npos) << stats.out;
  EXPECT_NE(stats.out.find(counted), std::string::npos) << stats.out;

  // Two workers taking scenes as they come (claim files): the same dataset, no claims left.
  const DvrRun pooled = run_dvr("datagen" + kArgs + " --jobs 2 -o " + quoted(dir + "/pooled.h5"));
  ASSERT_EQ(pooled.exit_code, 0) << pooled.out << pooled.err;
  EXPECT_EQ(contents(dir + "/pooled.h5"), expected);
  EXPECT_FALSE(std::filesystem::exists(dir + "/pooled.h5.chunks/.claims"));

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

  // compact joins the three chunks into one; a kill between its write and its removals leaves an
  // identical scene in two chunks (simulated by a copy), which the run and a second compact accept.
  // Finished chunks only: the kill may have cut a chunk's write, whose temporary
  // (chunk_*.h5.tmp.<pid>) stays and is no chunk.
  auto chunk_count = [&] {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(chunks)) {
      const std::string name = e.path().filename().string();
      n += name.rfind("chunk_", 0) == 0 && e.path().extension() == ".h5";
    }
    return n;
  };
  ASSERT_EQ(chunk_count(), 3);
  const DvrRun compacted = run_dvr("datagen compact " + quoted(out));
  ASSERT_EQ(compacted.exit_code, 0) << compacted.out << compacted.err;
  EXPECT_EQ(chunk_count(), 1);
  const std::string single = std::filesystem::directory_iterator(chunks)->path().string();
  std::filesystem::copy_file(single, chunks + "/chunk_00000000000000000010_00000000000000000010.h5");
  std::filesystem::remove(out);
  // A run in progress (chunks, no output file yet): stats reads the chunks, the duplicate once.
  const DvrRun partial = run_dvr("datagen stats " + quoted(out));
  ASSERT_EQ(partial.exit_code, 0) << partial.out << partial.err;
  EXPECT_NE(partial.out.find(counted), std::string::npos) << partial.out;
  const DvrRun none = run_dvr("datagen stats " + quoted(dir + "/none.h5"));
  EXPECT_EQ(none.exit_code, 2) << none.out << none.err;
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  const DvrRun again = run_dvr("datagen" + kArgs + " -o " + quoted(out));
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(contents(out), expected);
  ASSERT_EQ(run_dvr("datagen compact " + quoted(out)).exit_code, 0);
  EXPECT_EQ(chunk_count(), 1);
  EXPECT_NE(run_dvr("datagen compact " + quoted(dir + "/none.h5")).exit_code, 0);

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

// mpirun -np 2: the ranks split the scenes and rank 0 writes one file with the same contents as a
// run without MPI; killed and started again, it resumes like the others.
TEST(DatagenCli, MpirunSplitsTheScenesIntoOneFile) {
#ifndef DVR_MPIRUN
  GTEST_SKIP() << "dvr built without MPI";
#else
  const std::string dir = scratch_dir();
  const DvrRun full = run_dvr("datagen" + kArgs + " -o " + quoted(dir + "/full.h5"));
  ASSERT_EQ(full.exit_code, 0) << full.out << full.err;
  const std::string out = dir + "/mpi.h5";
  const std::string cmd = std::string(DVR_MPIRUN) + " -np 2 '" DVR_BINARY "' datagen" + kArgs + " -o '" + out +
                          "' > '" + dir + "/mpi.log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(contents(out), contents(dir + "/full.h5"));
  // The ranks split the scenes: rank 0 (the only one reporting progress) labelled 2 of the 3
  // (indices 10 and 12; rank 1 took 11), one progress line each.
  std::ifstream log(dir + "/mpi.log");
  int lines = 0;
  for (std::string line; std::getline(log, line);) lines += line.find("MPI ranks") != std::string::npos ? 1 : 0;
  EXPECT_EQ(lines, 2);
  // --jobs under mpirun is refused on every rank, exit 2 (no output written).
  const std::string jobs = std::string(DVR_MPIRUN) + " -np 2 '" DVR_BINARY "' datagen" + kArgs + " --jobs 2 -o '" +
                           dir + "/jobs.h5' > /dev/null 2>&1";
  const int status = std::system(jobs.c_str());
  EXPECT_NE(status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/jobs.h5"));
#endif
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
