// Solver attempts as data (solvers/attempts.h): the runner's order and stopping rule, option
// resolution, the YAML form and its errors, and each backend's own defaults.
#include "solvers/attempts.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "tests/solvers/backend_test_problems.h"

namespace dvr::solvers {
namespace {

using test_problems::TestProgram;

std::vector<std::string> available_backends() {
  std::vector<std::string> out;
  for (const std::string& id : solver_registry().names()) {
    if (solver_available(id)) out.push_back(id);
  }
  return out;
}

// min (x0 - 2)^2 + (x1 - 2)^2 + (x2 - 3)^2 s.t. x0 + x1 <= 2, x2 <= 1: no backend solves it in one
// iteration from the origin, all of them within their defaults.
TestProgram tiny() { return test_problems::active_inequality(); }

// The caller's verdict for the runner: the backend's own status.
AttemptFunction solving(const TestProgram& t, std::vector<Result>* results) {
  return [&t, results](const SolverAttempt& attempt, const Options& options) {
    const Result r = make_solver(attempt.solver)->solve(t.program, t.x0, options);
    results->push_back(r);
    AttemptReport report;
    report.status = r.status;
    report.feasible = r.success();
    report.iterations = r.iterations;
    report.seconds = r.wall_seconds;
    return report;
  };
}

SolverAttempt attempt(const std::string& id, std::optional<int> max_iterations = std::nullopt) {
  SolverAttempt a;
  a.solver = id;
  a.max_iterations = max_iterations;
  return a;
}

class EveryAvailableBackend : public ::testing::TestWithParam<std::string> {};

// Attempt 1 cannot succeed (one iteration), attempt 2 (the backend's defaults) does, attempt 3
// is never run: every attempt run is reported, in order, and the last one decided.
TEST_P(EveryAvailableBackend, AttemptsRunInOrderAndStopAtTheFirstFeasible) {
  const std::string id = GetParam();
  const TestProgram t = tiny();
  SolverPlan plan;
  plan.attempts = {attempt(id, 1), attempt(id), attempt(id, 7)};
  std::vector<Result> results;
  Options base;
  base.max_iterations = 0;  // the backend's default where the attempt sets none
  const std::vector<AttemptReport> reports = run_plan(plan, base, solving(t, &results));
  ASSERT_EQ(reports.size(), 2u);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(reports[0].solver, id);
  EXPECT_EQ(reports[0].status, Status::kIterationLimit) << results[0].message;
  EXPECT_FALSE(reports[0].feasible);
  EXPECT_LT(reports[0].iterations, reports[1].iterations);  // NLopt's AUGLAG overshoots a cap of 1
  EXPECT_EQ(reports[1].status, Status::kSuccess) << results[1].message;
  EXPECT_TRUE(reports[1].feasible);
  EXPECT_EQ(reports[1].iterations, results[1].iterations);
  EXPECT_NEAR(results[1].cost, t.f_star, 1e-4);
}

// From scratch: the second attempt's result does not depend on the failed first one.
TEST_P(EveryAvailableBackend, AFallbackSolvesFromTheSameStart) {
  const std::string id = GetParam();
  const TestProgram t = tiny();
  std::vector<Result> alone, after_failure;
  SolverPlan one = SolverPlan::single(id);
  SolverPlan two;
  two.attempts = {attempt(id, 1), attempt(id)};
  Options base;
  base.max_iterations = 0;
  run_plan(one, base, solving(t, &alone));
  run_plan(two, base, solving(t, &after_failure));
  ASSERT_EQ(alone.size(), 1u);
  ASSERT_EQ(after_failure.size(), 2u);
  EXPECT_EQ(after_failure[1].iterations, alone[0].iterations);
  EXPECT_EQ(after_failure[1].x, alone[0].x);
}

TEST_P(EveryAvailableBackend, MaxIterationsZeroMeansTheBackendsOwnLimit) {
  const std::string id = GetParam();
  const auto solver = make_solver(id);
  EXPECT_GT(solver->defaults().max_iterations, 0);
  EXPECT_FALSE(solver->defaults().iteration_unit.empty());
  const TestProgram t = tiny();
  Options o;
  o.max_iterations = 0;
  const Result r = solver->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_GT(r.iterations, 1);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n) {
    if (c == '/') c = '_';
  }
  return n;
}

// COBYLA and the inequality-only methods also solve the tiny program; every available backend runs.
INSTANTIATE_TEST_SUITE_P(Backends, EveryAvailableBackend, ::testing::ValuesIn(available_backends()), name_of);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EveryAvailableBackend);

// The limits the CLI used to pick by name prefix, now each backend's own.
TEST(BackendDefaults, EachBackendDeclaresItsIterationLimit) {
  if (solver_available("ipopt")) {
    EXPECT_EQ(make_solver("ipopt")->defaults().max_iterations, 1000);
  }
  if (solver_available("ceres/auglag")) {
    EXPECT_EQ(make_solver("ceres/auglag")->defaults().max_iterations, 5000);
  }
  for (const std::string id : {"nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"}) {
    if (solver_available(id)) {
      EXPECT_EQ(make_solver(id)->defaults().max_iterations, 3000) << id;
    }
  }
}

TEST(SolverAttempt, ResolveAppliesTheOverridesAndCallerBackendOptionsWin) {
  SolverAttempt a;
  a.solver = "ipopt";
  a.options = {{"mu_strategy", "adaptive"}, {"recalc_y", "yes"}};
  a.max_iterations = 20;
  a.time_limit_seconds = 2.0;
  Options base;
  base.tolerance = 1e-5;
  base.max_iterations = 0;
  base.verbosity = 1;
  base.backend = {{"mu_strategy", "monotone"}};
  const Options o = a.resolve(base);
  EXPECT_EQ(o.max_iterations, 20);
  EXPECT_EQ(o.time_limit_seconds, 2.0);
  EXPECT_EQ(o.tolerance, 1e-5);  // not overridden
  EXPECT_EQ(o.verbosity, 1);
  EXPECT_EQ(o.backend.at("mu_strategy"), "monotone");
  EXPECT_EQ(o.backend.at("recalc_y"), "yes");
  EXPECT_EQ(a.resolve(Options{}).backend.at("mu_strategy"), "adaptive");
}

TEST(SolverAttempt, EmptyPlanIsAProgrammingError) {
  EXPECT_THROW(run_plan(SolverPlan{}, Options{}, [](const SolverAttempt&, const Options&) { return AttemptReport{}; }),
               core::InternalError);
}

core::ConfigNode yaml(const std::string& text) { return core::ConfigNode::load_string(text, "plan.yaml"); }

TEST(ParsePlan, ScalarsMapsAndListsOfAttempts) {
  const SolverPlan one = parse_plan(yaml("ipopt"));
  ASSERT_EQ(one.attempts.size(), 1u);
  EXPECT_EQ(one.attempts[0].solver, "ipopt");
  EXPECT_TRUE(one.attempts[0].options.empty());
  EXPECT_FALSE(one.attempts[0].max_iterations.has_value());

  const SolverPlan two = parse_plan(yaml(
      "- {solver: ipopt, options: {mu_strategy: adaptive, acceptable_tol: 1e3}, max_iterations: 50, tolerance: 1e-7,"
      " time_limit_seconds: 3}\n"
      "- nlopt/slsqp\n"));
  ASSERT_EQ(two.attempts.size(), 2u);
  EXPECT_EQ(two.attempts[0].options.at("mu_strategy"), "adaptive");
  EXPECT_EQ(two.attempts[0].options.at("acceptable_tol"), "1e3");  // the file's text, as written
  EXPECT_EQ(*two.attempts[0].max_iterations, 50);
  EXPECT_EQ(*two.attempts[0].tolerance, 1e-7);
  EXPECT_EQ(*two.attempts[0].time_limit_seconds, 3.0);
  EXPECT_EQ(two.attempts[1].solver, "nlopt/slsqp");
  EXPECT_EQ(two.describe(),
            "ipopt {acceptable_tol: 1e3, mu_strategy: adaptive}, max_iterations 50, tolerance 1e-07, "
            "time_limit_seconds 3 -> nlopt/slsqp");
}

// `what()` of the InputError from parsing `text`, or "" when it parsed.
std::string parse_error(const std::string& text) {
  try {
    parse_plan(yaml(text));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& what, const std::string& part) {
  EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}

TEST(ParsePlan, ErrorsNameFileLineAndKey) {
  std::string e = parse_error("- ipopt\n- {solver: ipop}\n");
  expect_contains(e, "plan.yaml:2");
  expect_contains(e, "[1].solver");
  expect_contains(e, "unknown solver backend 'ipop'");
  expect_contains(e, "nlopt/slsqp");  // the known ids are listed

  e = parse_error("- ipopt\n- {solver: nlopt/slsqp, max_iterations: -3}\n");
  expect_contains(e, "plan.yaml:2");
  expect_contains(e, "[1].max_iterations");
  expect_contains(e, "-3");

  e = parse_error("{solver: ipopt, tolerance: 0}");
  expect_contains(e, "tolerance");

  e = parse_error("{solver: ipopt, max_iter: 5}");
  expect_contains(e, "max_iter");
  expect_contains(e, "unknown key");

  e = parse_error("[]");
  expect_contains(e, "at least one solver attempt");
}

// Found by fuzzing (fuzz/fuzz_solver_plan): a sequence as a map key escaped as a yaml-cpp exception.
TEST(ParsePlan, NonScalarKeyIsAnInputError) {
  EXPECT_EQ(parse_error("[ipopt, ipopt, lsqp]: 1\n"), "plan.yaml:1: expected a plain key, got a sequence as a key");
  EXPECT_EQ(parse_error("- {solver: ipopt, [a]: 1}\n"), "plan.yaml:1: [0]: expected a plain key, got a sequence as a key");
}

// Unknown and malformed backend options are errors at load time, on the option's own line.
TEST(ParsePlan, BackendOptionsAreValidatedAtLoadTime) {
  if (solver_available("ipopt")) {
    std::string e = parse_error("solver: ipopt\noptions:\n  mu_strategy: adaptive\n  mu_stratgy: adaptive\n");
    expect_contains(e, "plan.yaml:4");
    expect_contains(e, "options.mu_stratgy");
    expect_contains(e, "unknown backend option 'mu_stratgy'");
    // Values Ipopt's own option registry rejects (an enumeration, a range), found without solving.
    e = parse_error("solver: ipopt\noptions:\n  mu_strategy: bogus\n");
    expect_contains(e, "plan.yaml:3");
    expect_contains(e, "options.mu_strategy");
    expect_contains(e, "Ipopt rejected the value \"bogus\"");
    e = parse_error("solver: ipopt\noptions: {acceptable_tol: -1}\n");
    expect_contains(e, "options.acceptable_tol");
    e = parse_error("solver: ipopt\noptions: {max_soc: 2.5}\n");
    expect_contains(e, "expected an integer");
  }
  if (solver_available("nlopt/slsqp")) {
    std::string e = parse_error("solver: nlopt/slsqp\noptions:\n  objective_scale: auto\n  ftol: 1e-3\n");
    expect_contains(e, "plan.yaml:4");
    expect_contains(e, "options.ftol");
    expect_contains(e, "unknown option 'ftol' for solver nlopt/slsqp");
    e = parse_error("solver: nlopt/slsqp\noptions: {xtol_rel: fast}\n");
    expect_contains(e, "options.xtol_rel");
    expect_contains(e, "expected a number");
    // AUGLAG's own options are not SLSQP's.
    EXPECT_EQ(parse_error("solver: nlopt/auglag\noptions: {local_ftol_rel: 1e-6}\n"), "");
    expect_contains(parse_error("solver: nlopt/slsqp\noptions: {local_ftol_rel: 1e-6}\n"), "local_ftol_rel");
  }
  if (solver_available("ceres/auglag")) {
    const std::string e = parse_error("solver: ceres/auglag\noptions: {linear_solver: magic}\n");
    expect_contains(e, "options.linear_solver");
    expect_contains(e, "expected one of auto");
  }
}

TEST(ValidateOptions, MatchesWhatSolveRejects) {
  const TestProgram t = tiny();
  for (const std::string& id : available_backends()) {
    const auto solver = make_solver(id);
    Options o;
    o.backend = {{"no_such_option", "1"}};
    EXPECT_THROW(solver->validate_options(o.backend), core::InputError) << id;
    EXPECT_THROW(solver->solve(t.program, t.x0, o), core::InputError) << id;
    try {
      solver->validate_options(o.backend);
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.location().key, "no_such_option") << id;
    }
    EXPECT_NO_THROW(solver->validate_options({})) << id;
  }
}

}  // namespace
}  // namespace dvr::solvers
