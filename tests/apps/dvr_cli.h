// Runs the built `dvr` binary as a user would (DVR_BINARY comes from CMake), from a fresh
// scratch directory, capturing stdout, stderr and the exit code. Shared by the CLI tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/testing/test_paths.h"

namespace dvr::testing {

struct DvrRun {
  int exit_code = -1;
  std::string out, err;
  std::string dir;  // the working directory the command ran in
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `args` are passed to the shell as they are: quote paths with quoted(). The command runs in
// `dir` when given, else in a fresh scratch directory.
inline DvrRun run_dvr(const std::string& args, const std::string& dir = "") {
  DvrRun r;
  r.dir = dir.empty() ? scratch_dir() : dir;
  const std::string out = r.dir + "/stdout", err = r.dir + "/stderr";
  const std::string command =
      "cd '" + r.dir + "' && '" DVR_BINARY "' " + args + " > '" + out + "' 2> '" + err + "' < /dev/null";
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Exit code 2, exactly one line "dvr: error: ..." containing `fragment`, nothing on stdout.
inline void expect_one_line_error(const DvrRun& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("dvr: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << r.err;
  EXPECT_EQ(r.out, "") << "no partial output on error";
}

}  // namespace dvr::testing
