// The NLopt backends (solvers/nlopt_solver.cc) on programs with known optima, infeasible programs,
// capability refusals and option plumbing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "solvers/solver.h"
#include "tests/solvers/backend_test_problems.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::solvers {
namespace {

namespace tp = test_problems;

const std::vector<std::string> kAll = {"nlopt/slsqp", "nlopt/auglag", "nlopt/mma", "nlopt/ccsaq", "nlopt/cobyla"};
const std::vector<std::string> kWithEqualities = {"nlopt/slsqp", "nlopt/auglag", "nlopt/cobyla"};

// Documented per-backend accuracy on the small test programs (|f - f*| and max |x - x*|).
double tolerance_for(const std::string& id) {
  if (id == "nlopt/slsqp") return 1e-6;
  if (id == "nlopt/cobyla") return 1e-4;
  return 1e-4;  // auglag, mma, ccsaq
}

std::unique_ptr<Solver> solver_or_skip(const std::string& id) {
  if (!solver_available(id)) return nullptr;
  return make_solver(id);
}

#define SKIP_IF_UNAVAILABLE(solver, id) \
  if (!(solver)) GTEST_SKIP() << (id) << ": NLopt not available in this build"

Options default_options() {
  Options o;
  o.max_iterations = 20000;  // NLopt: evaluations
  return o;
}

void expect_optimum(const Result& r, const tp::TestProgram& t, double tol) {
  ASSERT_EQ(r.status, Status::kSuccess) << r.solver_id << ": " << r.message;
  EXPECT_NEAR(r.cost, t.f_star, tol * std::max(1.0, std::abs(t.f_star))) << r.solver_id;
  ASSERT_EQ(r.x.size(), t.x_star.size());
  for (std::size_t i = 0; i < r.x.size(); ++i) EXPECT_NEAR(r.x[i], t.x_star[i], std::sqrt(tol) * 10) << r.solver_id << " x" << i;
  EXPECT_LE(r.max_violation, 1e-6) << r.solver_id;
  EXPECT_TRUE(r.violations.empty());
}

TEST(NloptTestProblems, DerivativesMatchFiniteDifferences) {
  for (auto make : {tp::hs071, tp::hs071_sum_of_squares, tp::bound_active, tp::active_inequality, tp::hs035}) {
    tp::TestProgram t = make();
    EXPECT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0)) << t.program.name();
    EXPECT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x_star)) << t.program.name();
  }
  tp::TestProgram r = tp::chained_rosenbrock(5);
  EXPECT_TRUE(testing::derivatives_match_finite_differences(r.program, r.x0));
  for (bool eq : {false, true}) {
    tp::TestProgram t = tp::infeasible(eq);
    EXPECT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0));
  }
}

TEST(NloptSolver, RegistersEveryBackendWithItsCapabilities) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    EXPECT_EQ(s->id(), id);
    EXPECT_EQ(s->version().rfind("NLopt 2.", 0), 0u) << s->version();
    const Capabilities c = s->capabilities();
    EXPECT_TRUE(c.inequalities && c.bounds) << id;
    EXPECT_EQ(c.equalities, id != "nlopt/mma" && id != "nlopt/ccsaq") << id;
    EXPECT_EQ(c.needs_gradients, id != "nlopt/cobyla") << id;
    EXPECT_FALSE(c.notes.empty());
  }
}

TEST(NloptSolver, SolvesHs071ToKnownOptimum) {
  for (const auto& id : kWithEqualities) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::hs071();
    Result r = s->solve(t.program, t.x0, default_options());
    expect_optimum(r, t, tolerance_for(id));
    EXPECT_EQ(r.solver_id, id);
    EXPECT_GT(r.evaluations, 0);
  }
}

TEST(NloptSolver, MmaAndCcsaqRefuseEqualitiesWithAReason) {
  for (const std::string id : {"nlopt/mma", "nlopt/ccsaq"}) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::hs071();
    Result r = s->solve(t.program, t.x0, default_options());
    EXPECT_EQ(r.status, Status::kUnsupported);
    EXPECT_NE(r.message.find("MMA/CCSAQ handle only inequality constraints; use nlopt/slsqp or nlopt/auglag"),
              std::string::npos)
        << r.message;
    EXPECT_EQ(r.evaluations, 0);
  }
}

TEST(NloptSolver, SolvesInequalityProgramHs035) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::hs035();
    expect_optimum(s->solve(t.program, t.x0, default_options()), t, tolerance_for(id));
  }
}

TEST(NloptSolver, SolvesRosenbrock) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::chained_rosenbrock(2);
    Options o = default_options();
    if (id == "nlopt/cobyla") o.backend["initial_step"] = "0.5";
    expect_optimum(s->solve(t.program, t.x0, o), t, tolerance_for(id));
  }
}

TEST(NloptSolver, StopsAtActiveBounds) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::bound_active();
    expect_optimum(s->solve(t.program, t.x0, default_options()), t, tolerance_for(id));
    tp::TestProgram a = tp::active_inequality();
    expect_optimum(s->solve(a.program, a.x0, default_options()), a, tolerance_for(id));
  }
}

TEST(NloptSolver, ReportsInfeasibleInequalitiesAsInfeasible) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::infeasible(false);
    Options o = default_options();
    o.max_iterations = 3000;
    Result r = s->solve(t.program, t.x0, o);
    EXPECT_EQ(r.status, Status::kInfeasible) << id << ": " << to_string(r.status) << ": " << r.message;
    // The disc and the half-plane are 3/sqrt(2) - 1 apart: some row must stay violated.
    EXPECT_GT(r.max_violation, 0.1) << id;
    EXPECT_FALSE(r.violations.empty()) << id;
  }
}

TEST(NloptSolver, StallTestEndsCyclingAtAnInfeasiblePoint) {
  // SLSQP cycles on the disjoint circle and line; without the stall test it runs to the cap.
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  tp::TestProgram t = tp::infeasible(true);
  Options o;
  o.max_iterations = 3000;
  o.backend["stall_evaluations"] = "0";
  EXPECT_EQ(s->solve(t.program, t.x0, o).status, Status::kIterationLimit);
  o.backend["stall_evaluations"] = "100";
  Result r = s->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
  EXPECT_LT(r.evaluations, 3000);
  EXPECT_NE(r.message.find("without reducing the constraint violation"), std::string::npos) << r.message;
}

TEST(NloptSolver, ReportsInfeasibleEqualitiesAsInfeasible) {
  for (const auto& id : kWithEqualities) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::infeasible(true);
    Options o = default_options();
    o.max_iterations = 3000;
    Result r = s->solve(t.program, t.x0, o);
    EXPECT_EQ(r.status, Status::kInfeasible) << id << ": " << to_string(r.status) << ": " << r.message;
    EXPECT_GT(r.max_violation, 0.1) << id;
  }
}

TEST(NloptSolver, UnknownOptionIsAnInputErrorListingKnownOptions) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::bound_active();
    Options o;
    o.backend["ftol_rell"] = "1e-6";
    try {
      s->solve(t.program, t.x0, o);
      FAIL() << id << " accepted an unknown option";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("unknown option 'ftol_rell'"), std::string::npos) << what;
      EXPECT_NE(what.find("ftol_rel"), std::string::npos) << what;
      EXPECT_NE(what.find(id), std::string::npos) << what;
    }
  }
}

TEST(NloptSolver, MalformedOptionValueIsAnInputError) {
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  tp::TestProgram t = tp::bound_active();
  Options o;
  o.backend["ftol_rel"] = "abc";
  try {
    s->solve(t.program, t.x0, o);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "ftol_rel: expected a number, got \"abc\"");
  }
  // An AUGLAG-only option is not silently accepted by SLSQP.
  Options local;
  local.backend["local_ftol_rel"] = "1e-6";
  EXPECT_THROW(s->solve(t.program, t.x0, local), core::InputError);
}

TEST(NloptSolver, MaxIterationsCapsEvaluations) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::chained_rosenbrock(4);
    Options o;
    o.max_iterations = 7;
    Result r = s->solve(t.program, t.x0, o);
    EXPECT_EQ(r.status, Status::kIterationLimit) << id << ": " << r.message;
    // AUGLAG evaluates the objective once per outer iteration outside its inner solver (documented).
    const int slack = id == "nlopt/auglag" ? 2 : 0;
    EXPECT_GE(r.evaluations, 7) << id;
    EXPECT_LE(r.evaluations, 7 + slack) << id;
    EXPECT_EQ(r.iterations, r.evaluations);
    // The backend option overrides the common one.
    o.backend["max_evaluations"] = "12";
    Result r12 = s->solve(t.program, t.x0, o);
    EXPECT_EQ(r12.status, Status::kIterationLimit) << id;
    EXPECT_GE(r12.evaluations, 12) << id;
    EXPECT_LE(r12.evaluations, 12 + slack) << id;
  }
}

TEST(NloptSolver, ToleranceOptionReachesTheBackend) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    tp::TestProgram t = tp::chained_rosenbrock(2);
    Options tight = default_options();
    Options loose = tight;
    loose.backend["ftol_rel"] = "1e-2";
    loose.backend["xtol_rel"] = "1e-2";
    if (id == "nlopt/auglag") {
      loose.backend["local_ftol_rel"] = "1e-2";
      loose.backend["local_xtol_rel"] = "1e-2";
    }
    Result rt = s->solve(t.program, t.x0, tight);
    Result rl = s->solve(t.program, t.x0, loose);
    EXPECT_LT(rl.evaluations, rt.evaluations) << id;
    EXPECT_LT(std::abs(rt.cost - t.f_star), std::max(std::abs(rl.cost - t.f_star), 1e-12)) << id;
  }
}

TEST(NloptSolver, TinyTimeLimitIsReportedAsTimeLimit) {
  auto s = solver_or_skip("nlopt/cobyla");
  SKIP_IF_UNAVAILABLE(s, "nlopt/cobyla");
  // Derivative-free in 1000 variables: the first simplex alone takes 1001 evaluations and each
  // iteration works on dense n x n matrices; it cannot finish within 20 ms.
  tp::TestProgram t = tp::chained_rosenbrock(1000);
  Options o;
  o.max_iterations = 1000000000;
  o.time_limit_seconds = 0.02;
  Result r = s->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
  EXPECT_EQ(r.x.size(), 1000u);
}

TEST(NloptSolver, RefusesProgramsTooLargeForDenseStorage) {
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  tp::TestProgram t = tp::chained_rosenbrock(50);
  Options o;
  o.backend["max_dense_entries"] = "1000";  // SLSQP keeps n (n + 1) / 2 = 1275 entries here
  Result r = s->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kUnsupported);
  EXPECT_NE(r.message.find("max_dense_entries"), std::string::npos) << r.message;
}

TEST(NloptSolver, EvaluatorExceptionIsASolverError) {
  for (const auto& id : kAll) {
    auto s = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(s, id);
    Program p("throws");
    p.add_variables("x", 2);
    p.emplace<tp::FunctionEvaluator>("bad", RowType::kSumOfSquares, 1, std::vector<int>{0, 1},
                                     [](const double*, double*, double*) { throw std::runtime_error("boom"); });
    Result r = s->solve(p, {0.0, 0.0}, Options{});
    EXPECT_EQ(r.status, Status::kSolverError) << id;
    EXPECT_NE(r.message.find("boom"), std::string::npos) << id << ": " << r.message;
  }
}

TEST(NloptSolver, StartOutsideBoundsIsMovedInside) {
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  tp::TestProgram t = tp::bound_active();
  expect_optimum(s->solve(t.program, {-3.0, 7.0}, default_options()), t, tolerance_for("nlopt/slsqp"));
}

// A stiff chain: rows c (x_{i+1} - x_i) as sum of squares, x_0 = 0 and x_{n-1} = 1 as
// equalities. The optimum is the ramp x_i = i / (n - 1) with f* = c^2 / (n - 1).
class StiffChainRows final : public Evaluator {
 public:
  StiffChainRows(int n, double c) : Evaluator("chain", RowType::kSumOfSquares, n - 1, all(n)), c_(c) {}
  std::vector<SparsityEntry> jacobian_sparsity() const override {
    std::vector<SparsityEntry> s;
    for (int i = 0; i < num_rows(); ++i) {
      s.push_back({i, i});
      s.push_back({i, i + 1});
    }
    return s;
  }
  void evaluate(const double* x, double* rows, double* jac) const override {
    for (int i = 0; i < num_rows(); ++i) {
      rows[i] = c_ * (x[i + 1] - x[i]);
      if (jac) {
        jac[2 * i] = -c_;
        jac[2 * i + 1] = c_;
      }
    }
  }
  static std::vector<int> all(int n) {
    std::vector<int> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
    return v;
  }

 private:
  double c_;
};

TEST(NloptSolver, ObjectiveScaleKeepsTheOptimumAndAutoHelpsStiffObjectives) {
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  constexpr int kN = 30;
  constexpr double kC = 300.0;  // Gauss-Newton curvature ~ 4 c^2 = 3.6e5 per variable
  Program p("stiff_chain");
  p.add_variables("x", kN);
  p.emplace<StiffChainRows>(kN, kC);
  p.emplace<tp::FunctionEvaluator>("ends", RowType::kEquality, 2, std::vector<int>{0, kN - 1},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = x[0];
                                     r[1] = x[1] - 1.0;
                                     if (j) std::copy_n(std::array<double, 4>{1, 0, 0, 1}.data(), 4, j);
                                   });
  const std::vector<double> x0(kN, 0.0);
  std::map<std::string, int> evaluations;
  for (const std::string scale : {"1", "1e-4", "auto"}) {
    Options o = default_options();
    o.tolerance = 1e-10;
    o.backend["objective_scale"] = scale;
    const Result r = s->solve(p, x0, o);
    ASSERT_EQ(r.status, Status::kSuccess) << scale << ": " << r.message;
    // The reported cost is the program's, not the scaled one NLopt saw.
    EXPECT_NEAR(r.cost, kC * kC / (kN - 1), 1e-6 * kC * kC) << scale;
    for (int i = 0; i < kN; ++i) EXPECT_NEAR(r.x[static_cast<std::size_t>(i)], i / (kN - 1.0), 1e-5) << scale << " x" << i;
    evaluations[scale] = r.evaluations;
  }
  EXPECT_LT(evaluations["auto"], evaluations["1"]) << "auto " << evaluations["auto"] << ", unscaled " << evaluations["1"];
}

// HS037 from its feasible start (10, 10, 10), where AUGLAG's first penalty is 10 against an
// objective gradient of 100. Unscaled, NLopt's AUGLAG returns the start with FTOL_REACHED after 19
// evaluations (third_party_notes/nlopt.md); the shared first-order check reports that as
// not_stationary. The default "gradient" scale (1/100 here) solves it.
TEST(NloptSolver, AuglagScalesASteepObjectiveAgainstItsPenaltyAndNeverCallsItsStartASuccess) {
  auto s = solver_or_skip("nlopt/auglag");
  SKIP_IF_UNAVAILABLE(s, "nlopt/auglag");
  tp::TestProgram t = tp::hs037();
  ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0));
  ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x_star));
  expect_optimum(s->solve(t.program, t.x0, default_options()), t, tolerance_for("nlopt/auglag"));

  Options unscaled = default_options();
  unscaled.backend["objective_scale"] = "1";
  const Result r = s->solve(t.program, t.x0, unscaled);
  EXPECT_EQ(r.status, Status::kNotStationary) << to_string(r.status) << ": " << r.message;
  EXPECT_NE(r.message.find("NLopt: FTOL_REACHED"), std::string::npos) << r.message;
  EXPECT_EQ(r.x, t.x0);
  EXPECT_DOUBLE_EQ(r.cost, -1000.0);
  EXPECT_NEAR(r.stationarity, 1.0, 1e-12);  // |-(100, 100, 100)|_inf / 100
  EXPECT_EQ(r.max_violation, 0.0);

  // The other backends solve it with their defaults (COBYLA within its own accuracy).
  for (const auto& id : kAll) {
    if (id == "nlopt/auglag") continue;
    auto other = solver_or_skip(id);
    SKIP_IF_UNAVAILABLE(other, id);
    expect_optimum(other->solve(t.program, t.x0, default_options()), t, tolerance_for(id));
  }
}

TEST(NloptSolver, ObjectiveScaleIsValidated) {
  auto s = solver_or_skip("nlopt/slsqp");
  SKIP_IF_UNAVAILABLE(s, "nlopt/slsqp");
  tp::TestProgram t = tp::bound_active();
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"objective_scale", "big"}, {"objective_scale", "0"}, {"objective_scale", "-1"}}) {
    Options o;
    o.backend[key] = value;
    EXPECT_THROW(s->solve(t.program, t.x0, o), core::InputError) << key << "=" << value;
  }
}

}  // namespace
}  // namespace dvr::solvers
