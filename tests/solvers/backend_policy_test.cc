// Policies every backend shares, checked on each backend of the build: what an evaluator's
// exception does to a solve, that a result carries the solver's id, that a backend stopped early
// is never reported as success (the shared first-order check), and that variables with equal
// bounds are constants, and that a zero, negative or infinite time limit is no limit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "solvers/solver.h"
#include "tests/solvers/backend_test_problems.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::solvers {
namespace {

// One residual row (x - 1) that throws `kind` on its third evaluation.
class FailingRow : public Evaluator {
 public:
  enum class Kind { kRuntime, kInternal };
  explicit FailingRow(Kind kind) : Evaluator("failing", RowType::kSumOfSquares, 1, {0}), kind_(kind) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    if (++calls_ >= 3) {
      if (kind_ == Kind::kRuntime) throw std::runtime_error("model file vanished");
      DVR_DEMAND(false, "broken invariant");
    }
    rows[0] = x[0] - 1.0;
    if (jac) jac[0] = 1.0;
  }

 private:
  Kind kind_;
  mutable int calls_ = 0;
};

class BackendPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(BackendPolicy, EvaluatorRuntimeErrorEndsTheSolveAsSolverError) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  Program p("failing");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kRuntime);
  Result r = make_solver(GetParam())->solve(p, {5.0}, Options{});
  EXPECT_EQ(r.status, Status::kSolverError) << r.message;
  EXPECT_NE(r.message.find("model file vanished"), std::string::npos) << r.message;
}

TEST_P(BackendPolicy, EvaluatorInternalErrorPropagates) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  Program p("broken");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kInternal);
  EXPECT_THROW(make_solver(GetParam())->solve(p, {5.0}, Options{}), core::InternalError);
}

TEST_P(BackendPolicy, ResultNamesTheSolver) {
  Program p("one");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kRuntime);  // throws only from the third call on
  Result r = make_solver(GetParam())->solve(p, {1.0}, Options{});
  EXPECT_EQ(r.solver_id, GetParam());
}

namespace tp = test_problems;

// Options that make each backend stop at (or right after) its start and call that converged:
// NLopt's stopval is reached by the first evaluation; Ipopt and Ceres accept any gradient.
const std::map<std::string, Options>& early_stops() {
  static const std::map<std::string, Options> recipes = [] {
    std::map<std::string, Options> r;
    Options nlopt;
    nlopt.backend = {{"stopval", "1e30"}};
    for (const char* id : {"nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"}) r[id] = nlopt;
    Options ipopt;
    ipopt.tolerance = 1e10;
    ipopt.backend = {{"dual_inf_tol", "1e10"}, {"compl_inf_tol", "1e10"}, {"acceptable_tol", "1e10"}};
    r["ipopt"] = ipopt;
    Options ceres;
    ceres.backend = {{"gradient_tolerance", "1e10"}, {"function_tolerance", "0.999"}, {"parameter_tolerance", "1e10"}};
    r["ceres/auglag"] = ceres;
    return r;
  }();
  return recipes;
}

// Feasible starts that are not stationary, one program of each objective kind (a backend skips
// the kinds it refuses): HS037 (scalar cost, two inequalities, bounds) from (10, 10, 10), whose
// gradient there is -(100, 100, 100), and the box-constrained target from (0.5, 0.5), whose
// gradient there is (-3, 3).
std::vector<tp::TestProgram> non_stationary_starts() {
  std::vector<tp::TestProgram> out;
  out.push_back(tp::hs037());
  out.push_back(tp::bound_active());
  return out;
}

TEST_P(BackendPolicy, EarlyStopIsReportedNotStationaryNeverSuccess) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  const auto recipe = early_stops().find(GetParam());
  ASSERT_NE(recipe, early_stops().end()) << GetParam() << ": give the backend an early-stop recipe above";
  auto solver = make_solver(GetParam());
  int solved = 0;
  for (const tp::TestProgram& t : non_stationary_starts()) {
    SCOPED_TRACE(t.program.name());
    ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0));
    const Result r = solver->solve(t.program, t.x0, recipe->second);
    if (r.status == Status::kUnsupported) continue;
    ++solved;
    EXPECT_EQ(r.status, Status::kNotStationary) << to_string(r.status) << ": " << r.message << " (f = " << r.cost << ")";
    EXPECT_GT(r.stationarity, recipe->second.stationarity_tolerance) << r.message;
    EXPECT_NE(r.message.find("first-order check"), std::string::npos) << r.message;
    EXPECT_LE(r.max_violation, recipe->second.feasibility_tolerance);
  }
  EXPECT_GT(solved, 0) << "the backend accepted none of the programs";
}

TEST_P(BackendPolicy, ConvergedResultPassesTheFirstOrderCheck) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  auto solver = make_solver(GetParam());
  Options options;
  options.max_iterations = 20000;
  for (const tp::TestProgram& t : non_stationary_starts()) {
    SCOPED_TRACE(t.program.name());
    const Result r = solver->solve(t.program, t.x0, options);
    if (r.status == Status::kUnsupported) continue;
    // The default options either solve it (and the check agrees) or say what happened instead.
    if (r.status == Status::kSuccess) {
      EXPECT_LE(r.stationarity, options.stationarity_tolerance);
      EXPECT_NEAR(r.cost, t.f_star, 1e-4 * std::max(1.0, std::fabs(t.f_star))) << r.message;
    } else {
      EXPECT_NE(r.status, Status::kSolverError) << r.message;
    }
  }
}

// min (x0 - 2)^2 + (x1 - 1)^2 + (x2 - 3)^2 s.t. x0 + x1 - 2 x2 <= 0 with x2 fixed at 1 by equal
// bounds: x* = (1.5, 0.5, 1), f* = 4.5 (the projection of (2, 1), where x0 + x1 = 3, onto the
// active row x0 + x1 = 2). The residual x2 - 3 reads only the constant. An inequality, so that
// MMA and CCSAQ take it too.
tp::TestProgram fixed_variable_program() {
  tp::TestProgram t{Program("fixed_variable"), {0, 0, 0}, 4.5, {1.5, 0.5, 1.0}};
  t.program.add_variables("x", 3);
  t.program.set_bounds(2, 1.0, 1.0);
  tp::add_target_rows(t.program, "target", {0, 1}, {2, 1});
  tp::add_target_rows(t.program, "x2-3", {2}, {3});
  t.program.emplace<tp::FunctionEvaluator>("x0+x1<=2x2", RowType::kInequality, 1, std::vector<int>{0, 1, 2},
                                           [](const double* x, double* r, double* j) {
                                             r[0] = x[0] + x[1] - 2 * x[2];
                                             if (j) {
                                               j[0] = 1;
                                               j[1] = 1;
                                               j[2] = -2;
                                             }
                                           });
  return t;
}

TEST_P(BackendPolicy, VariablesWithEqualBoundsAreConstants) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  auto solver = make_solver(GetParam());
  tp::TestProgram t = fixed_variable_program();
  ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x_star));
  Options options;
  options.max_iterations = 20000;
  // The start leaves the constant at 0, off its value: the backend starts from the bound.
  const Result r = solver->solve(t.program, t.x0, options);
  ASSERT_EQ(r.status, Status::kSuccess) << to_string(r.status) << ": " << r.message;
  ASSERT_EQ(r.x.size(), 3u);
  EXPECT_EQ(r.x[2], 1.0) << "a constant moved";
  EXPECT_NEAR(r.x[0], 1.5, 1e-3);
  EXPECT_NEAR(r.x[1], 0.5, 1e-3);
  EXPECT_NEAR(r.cost, 4.5, 1e-4);

  // Every variable fixed: nothing to move, the point is the bounds.
  Program all("all_fixed");
  all.add_variable("a", 2.0, 2.0);
  all.add_variable("b", -1.0, -1.0);
  all.emplace<tp::FunctionEvaluator>("target", RowType::kSumOfSquares, 1, std::vector<int>{0, 1},
                                     [](const double* x, double* r, double* j) {
                                       r[0] = x[0] + x[1] - 3;
                                       if (j) {
                                         j[0] = 1;
                                         j[1] = 1;
                                       }
                                     });
  const Result a = solver->solve(all, {0.0, 0.0}, options);
  ASSERT_EQ(a.status, Status::kSuccess) << to_string(a.status) << ": " << a.message;
  EXPECT_EQ(a.x, (std::vector<double>{2.0, -1.0}));
  EXPECT_DOUBLE_EQ(a.cost, 4.0);
}

// Options::time_limit_seconds <= 0 means no limit (solvers/solver.h), and so does +infinity: a
// sum-of-squares program with an active inequality and an active bound (f* = 6, every backend
// accepts it) converges to its optimum with 0, -1 and inf alike.
TEST_P(BackendPolicy, ZeroNegativeOrInfiniteTimeLimitIsNoLimit) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  auto solver = make_solver(GetParam());
  for (const double limit : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    tp::TestProgram t = tp::active_inequality();
    Options options;
    options.max_iterations = 20000;
    options.time_limit_seconds = limit;
    const Result r = solver->solve(t.program, t.x0, options);
    EXPECT_EQ(r.status, Status::kSuccess) << "limit " << limit << ": " << to_string(r.status) << ": " << r.message;
    EXPECT_NEAR(r.cost, t.f_star, 1e-4) << "limit " << limit;
  }
}

std::string name_of(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n) {
    if (c == '/') c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, BackendPolicy, ::testing::ValuesIn(solver_registry().names()), name_of);

}  // namespace
}  // namespace dvr::solvers
