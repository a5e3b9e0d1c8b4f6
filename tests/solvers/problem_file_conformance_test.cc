// Conformance of every backend on every shipped problem file problem (data/nlp/*.json), loaded
// through solvers/problem_file: a feasible problem must be solved to its published optimum within
// the backend's tolerance (table below), an infeasible one reported infeasible. A backend whose
// Capabilities exclude a program (capability_gaps: equalities, inequalities, bounds, scalar
// cost rows) must refuse it (kUnsupported) and the case skips with its reason; refusing a
// program its capabilities cover fails. An unavailable backend skips with "not available in
// this build".
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "solvers/problem_file.h"
#include "solvers/solver.h"
#include "tests/testing/test_paths.h"

namespace dvr::solvers {
namespace {

const char* const kFiles[] = {"data/nlp/reference_problems.json", "data/nlp/extra_problems.json"};

// Per-backend accuracy and budget, agreed with the backend notes (solvers/*_solver.cc headers,
// tests/solvers/*_solver_test.cc tables). f_tolerance bounds |f - f*| / max(1, |f*|).
struct BackendTolerance {
  double f_tolerance;
  int max_iterations;
  double tolerance = 1e-8;  // Options::tolerance
  const char* why;
};

const std::map<std::string, BackendTolerance>& tolerance_table() {
  static const std::map<std::string, BackendTolerance> table = {
      {"ipopt", {1e-6, 3000, 1e-8, "interior point, converges to tol = 1e-8 on these problems"}},
      {"nlopt/slsqp", {1e-6, 20000, 1e-8, "SQP; NLopt counts iterations as objective evaluations"}},
      {"nlopt/auglag", {1e-4, 20000, 1e-8, "augmented Lagrangian: multiplier accuracy limits |f - f*|"}},
      {"nlopt/mma", {1e-4, 20000, 1e-8, "MMA converges slowly on Rosenbrock-type valleys"}},
      {"nlopt/ccsaq", {1e-4, 20000, 1e-8, "as MMA"}},
      // Derivative-free: HS038 stops at |f - f*| = 3e-5 and HS046 needs about 29000 evaluations.
      {"nlopt/cobyla", {1e-4, 50000, 1e-7, "derivative-free linear models"}},
      {"ceres/auglag", {1e-5, 1000, 1e-8, "penalty outer loop stops at violation 1e-6, which bounds |f - f*|"}},
  };
  return table;
}

BackendTolerance tolerance_for(const std::string& id) {
  const auto it = tolerance_table().find(id);
  // A backend added later without an entry gets a conservative default and a visible note.
  return it != tolerance_table().end() ? it->second : BackendTolerance{1e-4, 20000, 1e-8, "default (no table entry)"};
}

struct Case {
  std::string solver;
  std::string file;
  std::string problem;
};

// Readable parameter in test listings and ctest names.
void PrintTo(const Case& c, std::ostream* os) { *os << c.solver << " on " << c.problem; }

// All (backend x problem) pairs; a file that fails to load yields one case that reports it.
std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const char* file : kFiles) {
    std::vector<std::string> names;
    try {
      for (const auto& p : load_problem_file(testing::source_dir() + "/" + file)) names.push_back(p.name);
    } catch (const std::exception&) {
      names.push_back("LOAD_ERROR");
    }
    for (const auto& id : solver_registry().names()) {
      for (const auto& name : names) cases.push_back({id, file, name});
    }
  }
  return cases;
}

const TestProblem& find_problem(const Case& c) {
  static std::map<std::string, std::vector<TestProblem>> loaded;
  auto it = loaded.find(c.file);
  if (it == loaded.end()) it = loaded.emplace(c.file, load_problem_file(testing::source_dir() + "/" + c.file)).first;
  for (const auto& p : it->second) {
    if (p.name == c.problem) return p;
  }
  throw std::runtime_error("no problem " + c.problem + " in " + c.file);
}

class ProblemFileConformance : public ::testing::TestWithParam<Case> {};

TEST_P(ProblemFileConformance, SolvesToPublishedOptimumOrReportsInfeasible) {
  const Case& c = GetParam();
  ASSERT_NE(c.problem, "LOAD_ERROR") << c.file << " does not load (see ProblemFileTest)";
  if (!solver_available(c.solver)) {
    GTEST_SKIP() << c.solver << ": not available in this build";
  }
  const TestProblem& problem = find_problem(c);
  const BackendTolerance tol = tolerance_for(c.solver);
  auto solver = make_solver(c.solver);
  Options options;
  options.max_iterations = tol.max_iterations;
  options.tolerance = tol.tolerance;

  const Capabilities caps = solver->capabilities();
  const std::string gaps = capability_gaps(caps, problem.program);
  const bool must_refuse = !gaps.empty();
  const Result r = solver->solve(problem.program, problem.x0, options);
  if (must_refuse) {
    EXPECT_EQ(r.status, Status::kUnsupported) << "capabilities exclude the program's " << gaps;
    EXPECT_FALSE(r.message.empty()) << "unsupported without a reason";
    GTEST_SKIP() << c.solver << " does not accept " << c.problem << " (capabilities): " << r.message;
  }
  // A refusal of a program that the declared capabilities cover is a failure, not a skip.
  ASSERT_NE(r.status, Status::kUnsupported) << c.solver << " refused " << c.problem
                                            << " although its capabilities cover it: " << r.message;
  EXPECT_EQ(r.solver_id, c.solver);
  EXPECT_EQ(r.x.size(), problem.x0.size());

  if (!problem.feasible) {
    EXPECT_EQ(r.status, Status::kInfeasible) << to_string(r.status) << ": " << r.message;
    EXPECT_GT(r.max_violation, options.feasibility_tolerance);
    EXPECT_FALSE(r.violations.empty()) << "an infeasible result names its violated constraints";
    return;
  }
  ASSERT_EQ(r.status, Status::kSuccess) << to_string(r.status) << ": " << r.message << " (f = " << r.cost << ")";
  ASSERT_TRUE(problem.f_star.has_value()) << "a feasible shipped problem publishes f_star";
  // Only f is compared: some problems have several minimizers (HS040: (x1, x2, -x3, -x4)).
  EXPECT_NEAR(r.cost, *problem.f_star, tol.f_tolerance * std::max(1.0, std::fabs(*problem.f_star)))
      << "tolerance " << tol.f_tolerance << " (" << tol.why << ")";
  EXPECT_LE(r.max_violation, options.feasibility_tolerance);
  EXPECT_TRUE(r.violations.empty());
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.solver + "__" + info.param.problem;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ProblemFileConformance, ::testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace dvr::solvers
