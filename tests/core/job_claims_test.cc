#include "core/job_claims.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/test_paths.h"

namespace dvr::core {
namespace {

TEST(JobClaims, AJobIsClaimedOnceUntilTheFolderIsReset) {
  const std::string folder = testing::scratch_dir() + "/claims";
  JobClaims::reset(folder);
  const JobClaims a(folder), b(folder);
  EXPECT_TRUE(a.claim("s1000_000001.guided"));
  EXPECT_FALSE(a.claim("s1000_000001.guided"));
  EXPECT_FALSE(b.claim("s1000_000001.guided"));  // another claimant of the same folder
  EXPECT_TRUE(b.claim("s1000_000001.multibound"));
  JobClaims::reset(folder);  // a new run: the old claims are gone
  EXPECT_TRUE(b.claim("s1000_000001.guided"));
  JobClaims::remove(folder);
  EXPECT_FALSE(std::filesystem::exists(folder));
  JobClaims::remove(folder);  // removing a missing folder is no error
}

TEST(JobClaims, AClaimInAMissingFolderIsAnErrorNamingTheFile) {
  const std::string folder = testing::scratch_dir() + "/not_created";
  try {
    JobClaims(folder).claim("job");
    FAIL() << "expected core::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(folder + "/job"), std::string::npos) << e.what();
  }
}

// Worker processes racing over the same job list: every job is run by exactly one of them.
TEST(JobClaims, RacingProcessesEachGetDisjointJobsThatCoverTheList) {
  const std::string dir = testing::scratch_dir();
  const std::string folder = dir + "/claims";
  JobClaims::reset(folder);
  constexpr int kWorkers = 3, kJobs = 400;
  std::vector<pid_t> children;
  for (int w = 0; w < kWorkers; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::ofstream out(dir + "/worker" + std::to_string(w) + ".txt");
      const JobClaims claims(folder);
      for (int j = 0; j < kJobs; ++j) {
        if (claims.claim("job" + std::to_string(j))) out << j << '\n';
      }
      out.close();
      _exit(out ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  std::map<int, int> runs;  // job -> how many workers ran it
  for (int w = 0; w < kWorkers; ++w) {
    std::ifstream in(dir + "/worker" + std::to_string(w) + ".txt");
    for (int j; in >> j;) ++runs[j];
  }
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kJobs));
  for (const auto& [job, count] : runs) EXPECT_EQ(count, 1) << "job " << job;
}

}  // namespace
}  // namespace dvr::core
