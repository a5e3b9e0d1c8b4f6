// `dvr solvers list` and `dvr solvers compare` run as a user would: the built dvr binary
// (DVR_BINARY, from CMake) with its output captured in files; tables, JSON records, exit codes
// and one-line errors are checked.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "solvers/problem_file.h"
#include "solvers/solver.h"
#include "tests/apps/dvr_cli.h"
#include "tests/testing/test_paths.h"

namespace dvr {
namespace {

using testing::count_lines;
using testing::expect_one_line_error;
using testing::quoted;
using testing::run_dvr;
using testing::DvrRun;
using testing::slurp;

std::string shipped(const std::string& name) { return testing::source_dir() + "/data/nlp/" + name; }

// Up to two backends of this build, available ones first (so that solves really run).
std::vector<std::string> two_solvers() {
  std::vector<std::string> ids;
  for (const auto& id : solvers::solver_registry().names()) {
    if (solvers::solver_available(id) && ids.size() < 2) ids.push_back(id);
  }
  for (const auto& id : solvers::solver_registry().names()) {
    if (ids.size() < 2 && (ids.empty() || ids[0] != id)) ids.push_back(id);
  }
  return ids;
}

TEST(SolversCli, ListPrintsEveryBackendWithCapabilitiesOrUnavailability) {
  const DvrRun r = run_dvr("solvers list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header;
  ASSERT_TRUE(std::getline(lines, header));
  // Fixed-width columns: read the yes/no of "eq" and "ineq" at the header's positions.
  const std::size_t eq_col = header.find("  eq  ") + 2, ineq_col = header.find("  ineq  ") + 2;
  ASSERT_NE(header.find("sum-of-squares"), std::string::npos) << header;
  std::string line;
  std::set<std::string> seen;
  while (std::getline(lines, line)) {
    const std::string id = line.substr(0, line.find(' '));
    ASSERT_TRUE(solvers::solver_registry().contains(id)) << line;
    seen.insert(id);
    const bool marked_unavailable = line.find("not available in this build") != std::string::npos;
    EXPECT_EQ(marked_unavailable, !solvers::solver_available(id)) << line;
    if (marked_unavailable) continue;
    const auto caps = solvers::make_solver(id)->capabilities();
    auto word_at = [&](std::size_t col) { return line.substr(col, line.find(' ', col) - col); };
    EXPECT_EQ(word_at(eq_col), caps.equalities ? "yes" : "no") << line;
    EXPECT_EQ(word_at(ineq_col), caps.inequalities ? "yes" : "no") << line;
    EXPECT_NE(line.find(caps.notes), std::string::npos) << line;
  }
  EXPECT_EQ(seen.size(), solvers::solver_registry().names().size()) << r.out;
}

TEST(SolversCli, CompareWritesTableAndJsonRecordsForEveryPair) {
  const auto ids = two_solvers();
  ASSERT_EQ(ids.size(), 2u);
  const std::string json_path = testing::scratch_dir() + "/records.json";
  const DvrRun r = run_dvr("solvers compare --problems " + quoted(shipped("extra_problems.json")) + " --solvers " + ids[0] +
                        "," + ids[1] + " --json " + quoted(json_path) + " --max-iterations 20000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto problems = solvers::load_problem_file(shipped("extra_problems.json"));

  // Table: a header and one row per (problem, solver) naming both and a valid status.
  EXPECT_NE(r.out.find("|f - f*|"), std::string::npos) << r.out;
  const std::set<std::string> statuses = {"success", "infeasible", "iteration_limit", "time_limit", "solver_error",
                                          "unsupported", "not_stationary"};
  int rows = 0;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string problem, solver, status;
    fields >> problem >> solver >> status;
    if (solver != ids[0] && solver != ids[1]) continue;
    ++rows;
    EXPECT_EQ(statuses.count(status), 1u) << line;
  }
  EXPECT_EQ(rows, static_cast<int>(problems.size() * 2)) << r.out;

  // JSON: the same runs as records with exactly the documented fields, consistent numbers.
  const nlohmann::json records = nlohmann::json::parse(slurp(json_path));
  ASSERT_TRUE(records.is_array());
  ASSERT_EQ(records.size(), problems.size() * 2);
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& rec = records[k];
    SCOPED_TRACE(rec.dump());
    const auto& problem = problems[k / 2];
    EXPECT_EQ(rec.at("problem"), problem.name);
    EXPECT_EQ(rec.at("solver"), ids[k % 2]);
    for (const char* key : {"status", "f", "f_star", "abs_error", "max_violation", "iterations", "evaluations", "ms"}) {
      EXPECT_TRUE(rec.contains(key)) << key;
    }
    const std::string status = rec.at("status");
    EXPECT_EQ(statuses.count(status), 1u);
    if (problem.f_star) {
      EXPECT_DOUBLE_EQ(rec.at("f_star").get<double>(), *problem.f_star);
    } else {
      EXPECT_TRUE(rec.at("f_star").is_null());
      EXPECT_TRUE(rec.at("abs_error").is_null());
    }
    if (status == "unsupported") {
      EXPECT_TRUE(rec.at("f").is_null());
      continue;
    }
    EXPECT_GE(rec.at("ms").get<double>(), 0.0);
    EXPECT_GT(rec.at("evaluations").get<int>(), 0);
    if (problem.f_star) {
      EXPECT_NEAR(rec.at("abs_error").get<double>(), std::fabs(rec.at("f").get<double>() - *problem.f_star), 1e-15);
    }
    if (solvers::solver_available(ids[k % 2]) && !problem.feasible) {
      EXPECT_EQ(status, "infeasible");
    }
  }
}

// Feasible problems with published optima, run through the CLI on every available backend:
// a program the backend's capabilities cover must come back "success" at f* (within 1e-4
// relative, the loosest entry of the conformance table in
// tests/solvers/problem_file_conformance_test.cc); one they exclude must be "unsupported".
TEST(SolversCli, CompareSolvesFeasibleProblemsToTheirOptimum) {
  const auto problems = solvers::load_problem_file(shipped("reference_problems.json"));
  std::string ids;
  for (const auto& id : solvers::solver_registry().names()) {
    if (solvers::solver_available(id)) ids += (ids.empty() ? "" : ",") + id;
  }
  if (ids.empty()) GTEST_SKIP() << "no backend available in this build";
  const std::string json_path = testing::scratch_dir() + "/optima.json";
  const DvrRun r = run_dvr("solvers compare --problems " + quoted(shipped("reference_problems.json")) + " --solvers " +
                           ids + " --json " + quoted(json_path) + " --max-iterations 50000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json records = nlohmann::json::parse(slurp(json_path));
  int checked = 0;
  for (const auto& rec : records) {
    SCOPED_TRACE(rec.dump());
    const std::string name = rec.at("problem"), id = rec.at("solver"), status = rec.at("status");
    const solvers::TestProblem* problem = nullptr;
    for (const auto& p : problems) {
      if (p.name == name) problem = &p;
    }
    ASSERT_NE(problem, nullptr);
    if (!problem->feasible || !problem->f_star) continue;
    const std::string gaps = solvers::capability_gaps(solvers::make_solver(id)->capabilities(), problem->program);
    if (!gaps.empty()) {
      EXPECT_EQ(status, "unsupported") << gaps;
      continue;
    }
    ++checked;
    ASSERT_EQ(status, "success");
    EXPECT_NEAR(rec.at("f").get<double>(), *problem->f_star, 1e-4 * std::max(1.0, std::fabs(*problem->f_star)));
    EXPECT_LE(rec.at("abs_error").get<double>(), 1e-4 * std::max(1.0, std::fabs(*problem->f_star)));
  }
  EXPECT_GT(checked, 0) << r.out;
}

TEST(SolversCli, CommonOptionsReachTheBackends) {
  // One iteration cannot solve Rosenbrock from (-1.2, 1): every available backend stops at its
  // iteration limit, so --max-iterations and --option max_iterations really arrive.
  std::string id;
  for (const auto& s : solvers::solver_registry().names()) {
    if (solvers::solver_available(s) && id.empty()) id = s;
  }
  if (id.empty()) GTEST_SKIP() << "no backend available in this build";
  const std::string file = testing::scratch_dir() + "/rosenbrock.json";
  core::write_file_atomically(file, R"({"problems": [{"name": "R", "n": 2, "x0": [-1.2, 1],
      "objective": "100*(x[1]-x[0]**2)**2 + (1-x[0])**2", "f_star": 0}]})");
  const std::vector<std::string> flags = {"--max-iterations 1", "--option max_iterations=1", "--option " + id + ":max_iterations=1"};
  for (const std::string& flag : flags) {
    const std::string json_path = testing::scratch_dir() + "/r.json";
    const DvrRun r = run_dvr("solvers compare --problems " + quoted(file) + " --solvers " + id + " " + flag + " --json " +
                          quoted(json_path));
    ASSERT_EQ(r.exit_code, 0) << flag << ": " << r.err;
    const auto records = nlohmann::json::parse(slurp(json_path));
    ASSERT_EQ(records.size(), 1u);
    EXPECT_EQ(records[0].at("status"), "iteration_limit") << flag << ": " << records[0].dump();
  }
}

TEST(SolversCli, BadSolverIdIsAOneLineErrorWithExitCode2) {
  expect_one_line_error(run_dvr("solvers compare --solvers nope"), "unknown solver backend 'nope'");
  expect_one_line_error(run_dvr("solvers compare --option nope:tol=1"), "unknown solver backend 'nope'");
}

TEST(SolversCli, BadOptionIsAOneLineErrorWithExitCode2) {
  expect_one_line_error(run_dvr("solvers compare --option max_iterations=many"), "expected an integer, got \"many\"");
  expect_one_line_error(run_dvr("solvers compare --option no_equals_sign"), "expected [solver:]key=value");
  std::string id;
  for (const auto& s : solvers::solver_registry().names()) {
    if (solvers::solver_available(s) && id.empty()) id = s;
  }
  if (id.empty()) GTEST_SKIP() << "no backend available in this build to reject a backend option";
  const std::string json_path = testing::scratch_dir() + "/never.json";
  const DvrRun r = run_dvr("solvers compare --solvers " + id + " --option surely_not_an_option=1 --json " + quoted(json_path));
  expect_one_line_error(r, "surely_not_an_option");
  EXPECT_FALSE(std::ifstream(json_path).good()) << "no JSON file is left behind";
}

TEST(SolversCli, UnwritableJsonIsReportedBeforeSolving) {
  const DvrRun r = run_dvr("solvers compare --json no_such_folder/out.json");
  expect_one_line_error(r, "no_such_folder/out.json: cannot create output file");  // no table printed
}

TEST(SolversCli, MissingOrMalformedProblemFileIsAOneLineErrorWithExitCode2) {
  expect_one_line_error(run_dvr("solvers compare --problems does/not/exist.json"), "does/not/exist.json");

  const std::string dir = testing::scratch_dir();
  const std::string bad_expr = dir + "/bad_expr.json";
  core::write_file_atomically(bad_expr, R"({"problems": [{"name": "Q", "n": 2, "x0": [0, 0], "objective": "x[0] +* x[1]"}]})");
  expect_one_line_error(run_dvr("solvers compare --problems " + quoted(bad_expr)),
                        "bad_expr.json: problem Q: objective: column 7: expected a number");

  const std::string bad_json = dir + "/bad_json.json";
  core::write_file_atomically(bad_json, "{\"problems\": [\n  {\"name\": \"Q\" \"n\": 2}\n]}\n");
  expect_one_line_error(run_dvr("solvers compare --problems " + quoted(bad_json)), "bad_json.json:2:18: invalid JSON");

  const std::string bad_field = dir + "/bad_field.json";
  core::write_file_atomically(bad_field, R"({"problems": [{"name": "Q", "n": 2, "x0": [0, "zero"], "objective": "x[0]"}]})");
  expect_one_line_error(run_dvr("solvers compare --problems " + quoted(bad_field)),
                        "bad_field.json: problems[0].x0[1]: expected a number, got the string \"zero\" (problem Q)");
}

}  // namespace
}  // namespace dvr
