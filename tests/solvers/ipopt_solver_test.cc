// The "ipopt" backend on problems written against the Evaluator API: published optima (HS071),
// Gauss-Newton sum-of-squares problems, active bounds, an infeasible program, option plumbing,
// limits, and the shared finite-difference checker on every evaluator used here.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/interrupt.h"
#include "solvers/solver.h"
#include "tests/testing/jacobian_check.h"
#include "tests/testing/scalable_problems.h"

namespace dvr::solvers {
namespace {

// ---- HS071 (Hock & Schittkowski 71): min x0 x3 (x0 + x1 + x2) + x2
//      s.t. x0 x1 x2 x3 >= 25, sum x_i^2 = 40, 1 <= x <= 5; x0 = (1, 5, 5, 1).
class Hs071Objective : public Evaluator {
 public:
  Hs071Objective() : Evaluator("hs071_objective", RowType::kCost, 1, {0, 1, 2, 3}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    if (jac) {
      jac[0] = x[3] * (2 * x[0] + x[1] + x[2]);
      jac[1] = x[0] * x[3];
      jac[2] = x[0] * x[3] + 1;
      jac[3] = x[0] * (x[0] + x[1] + x[2]);
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override {
    return {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}};
  }
  void hessian(const double* x, const double* w, double* v) const override {
    v[0] = w[0] * 2 * x[3];
    v[1] = w[0] * x[3];
    v[2] = w[0] * x[3];
    v[3] = w[0] * (2 * x[0] + x[1] + x[2]);
    v[4] = w[0] * x[0];
    v[5] = w[0] * x[0];
  }
};

// 25 - x0 x1 x2 x3 <= 0
class Hs071Product : public Evaluator {
 public:
  Hs071Product() : Evaluator("hs071_product", RowType::kInequality, 1, {0, 1, 2, 3}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = 25 - x[0] * x[1] * x[2] * x[3];
    if (jac) {
      jac[0] = -x[1] * x[2] * x[3];
      jac[1] = -x[0] * x[2] * x[3];
      jac[2] = -x[0] * x[1] * x[3];
      jac[3] = -x[0] * x[1] * x[2];
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override {
    return {{1, 0}, {2, 0}, {3, 0}, {2, 1}, {3, 1}, {3, 2}};
  }
  void hessian(const double* x, const double* w, double* v) const override {
    v[0] = -w[0] * x[2] * x[3];
    v[1] = -w[0] * x[1] * x[3];
    v[2] = -w[0] * x[1] * x[2];
    v[3] = -w[0] * x[0] * x[3];
    v[4] = -w[0] * x[0] * x[2];
    v[5] = -w[0] * x[0] * x[1];
  }
};

// sum x_i^2 - 40 = 0
class Hs071Sphere : public Evaluator {
 public:
  Hs071Sphere() : Evaluator("hs071_sphere", RowType::kEquality, 1, {0, 1, 2, 3}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40;
    if (jac) {
      for (int i = 0; i < 4; ++i) jac[i] = 2 * x[i];
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override { return {{0, 0}, {1, 1}, {2, 2}, {3, 3}}; }
  void hessian(const double*, const double* w, double* v) const override {
    for (int i = 0; i < 4; ++i) v[i] = 2 * w[0];
  }
};

Program hs071() {
  Program p("hs071");
  p.add_variables("x", 4, 1.0, 5.0);
  p.emplace<Hs071Objective>();
  p.emplace<Hs071Product>();
  p.emplace<Hs071Sphere>();
  return p;
}
const std::vector<double> kHs071Start = {1, 5, 5, 1};

// ---- Bound-active: min (x0 - 2)^2 + (x1 + 1)^2 on [0, 1]^2 -> x* = (1, 0), f* = 2.
class ShiftedSquares : public Evaluator {
 public:
  ShiftedSquares() : Evaluator("shifted", RowType::kSumOfSquares, 2, {0, 1}) {}
  std::vector<SparsityEntry> jacobian_sparsity() const override { return {{0, 0}, {1, 1}}; }
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] - 2;
    rows[1] = x[1] + 1;
    if (jac) jac[0] = jac[1] = 1;
  }
};

Program bound_active() {
  Program p("bound_active");
  p.add_variables("x", 2, 0.0, 1.0);
  p.emplace<ShiftedSquares>();
  return p;
}

// ---- Infeasible: x0^2 + x1^2 <= 1 and x0 + x1 >= 3 (the disc reaches only sqrt(2)).
class UnitDisc : public Evaluator {
 public:
  UnitDisc() : Evaluator("unit_disc", RowType::kInequality, 1, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] * x[0] + x[1] * x[1] - 1;
    if (jac) {
      jac[0] = 2 * x[0];
      jac[1] = 2 * x[1];
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override { return {{0, 0}, {1, 1}}; }
  void hessian(const double*, const double* w, double* v) const override { v[0] = v[1] = 2 * w[0]; }
};

class SumAtLeastThree : public Evaluator {
 public:
  SumAtLeastThree() : Evaluator("sum_at_least_3", RowType::kInequality, 1, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = 3 - x[0] - x[1];
    if (jac) jac[0] = jac[1] = -1;
  }
  bool has_hessian() const override { return true; }
};

// A linear cost x0 + x1, to give the infeasible program an objective.
class SumCost : public Evaluator {
 public:
  SumCost() : Evaluator("sum_cost", RowType::kCost, 1, {0, 1}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] + x[1];
    if (jac) jac[0] = jac[1] = 1;
  }
  bool has_hessian() const override { return true; }
};

Program infeasible() {
  Program p("infeasible");
  p.add_variables("x", 2);
  p.emplace<SumCost>();
  p.emplace<UnitDisc>();
  p.emplace<SumAtLeastThree>();
  return p;
}

// A cost row with a constant value and no variables (zero-variable programs).
class ConstantRow : public Evaluator {
 public:
  ConstantRow(RowType type, double value) : Evaluator("constant", type, 1, {}), value_(value) {}
  void evaluate(const double*, double* rows, double*) const override { rows[0] = value_; }

 private:
  double value_;
};

// 2-D Rosenbrock whose evaluation sleeps, so that a solve surely outlasts a short time budget.
class SlowRosenbrock : public testing::ChainedRosenbrockRows {
 public:
  SlowRosenbrock() : ChainedRosenbrockRows(0, 2) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ChainedRosenbrockRows::evaluate(x, rows, jac);
  }
};

// An evaluator that fails like a programming error.
class Throwing : public Evaluator {
 public:
  Throwing() : Evaluator("throwing", RowType::kCost, 1, {0}) {}
  void evaluate(const double*, double*, double*) const override { DVR_DEMAND(false, "deliberate failure"); }
};

std::unique_ptr<Solver> ipopt_or_skip() {
  if (!solver_available("ipopt")) return nullptr;
  return make_solver("ipopt");
}
#define IPOPT_OR_SKIP(var)                                                         \
  auto var = ipopt_or_skip();                                                      \
  if (!var) GTEST_SKIP() << "ipopt: Ipopt not available in this build"

TEST(IpoptSolver, SolvesHs071ToPublishedOptimum) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  Result r = solver->solve(p, kHs071Start, Options{});
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NEAR(r.cost, 17.0140173, 1e-6);
  const double x_star[4] = {1.0, 4.7429996, 3.8211500, 1.3794083};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], x_star[i], 1e-6) << i;
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.evaluations, r.iterations);
  EXPECT_EQ(r.solver_id, "ipopt");
  EXPECT_EQ(r.solver_version, "3.11.9");
  EXPECT_GE(r.wall_seconds, 0.0);
  EXPECT_NE(r.message.find("Solve_Succeeded"), std::string::npos) << r.message;
}

TEST(IpoptSolver, SolvesHs071WithLimitedMemoryHessian) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  Options o;
  o.backend["hessian_approximation"] = "limited-memory";
  Result r = solver->solve(p, kHs071Start, o);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NEAR(r.cost, 17.0140173, 1e-6);
}

TEST(IpoptSolver, SolvesRosenbrockSumOfSquaresWithGaussNewton) {
  IPOPT_OR_SKIP(solver);
  auto problem = testing::chained_rosenbrock(2, /*gauss_newton_only=*/true);
  Result r = solver->solve(problem.program, problem.x0, Options{});
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.x[1], 1.0, 1e-6);
  EXPECT_LT(r.cost, 1e-12);
}

TEST(IpoptSolver, SolvesChainedRosenbrockAndBandedProblemsToKnownOptima) {
  IPOPT_OR_SKIP(solver);
  std::vector<testing::ScalableProblem> problems;
  problems.push_back(testing::chained_rosenbrock(50));
  problems.push_back(testing::banded_equality(50));
  for (auto& problem : problems) {
    Result r = solver->solve(problem.program, problem.x0, Options{});
    ASSERT_EQ(r.status, Status::kSuccess) << problem.program.name() << ": " << r.message;
    EXPECT_NEAR(r.cost, problem.f_star, 1e-7) << problem.program.name();
    for (std::size_t i = 0; i < r.x.size(); ++i) EXPECT_NEAR(r.x[i], problem.x_star[i], 1e-5) << i;
  }
}

TEST(IpoptSolver, StopsOnActiveBounds) {
  IPOPT_OR_SKIP(solver);
  Program p = bound_active();
  Result r = solver->solve(p, {0.5, 0.5}, Options{});
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-7);
  EXPECT_NEAR(r.x[1], 0.0, 1e-7);
  EXPECT_NEAR(r.cost, 2.0, 1e-6);
  EXPECT_LE(r.x[0], 1.0);  // honour_original_bounds: never outside the box
  EXPECT_GE(r.x[1], 0.0);
}

TEST(IpoptSolver, ReportsInfeasibleProblemWithViolatedConstraintsByName) {
  IPOPT_OR_SKIP(solver);
  Program p = infeasible();
  Result r = solver->solve(p, {0.0, 0.0}, Options{});
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
  // Whatever point Ipopt stops at, the two rows cannot hold together: (x0 + x1)^2 <= 2 (x0^2 + x1^2).
  EXPECT_GT(r.max_violation, 1e-3);
  ASSERT_FALSE(r.violations.empty());
  for (const auto& v : r.violations) {
    EXPECT_TRUE(v.label == "unit_disc" || v.label == "sum_at_least_3") << v.label;
    EXPECT_EQ(v.type, RowType::kInequality);
    EXPECT_GT(v.value, 1e-6);
  }
}

TEST(IpoptSolver, MaxIterationsReachesIpopt) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  Options o;
  o.max_iterations = 2;
  Result r = solver->solve(p, kHs071Start, o);
  EXPECT_EQ(r.status, Status::kIterationLimit) << r.message;
  EXPECT_EQ(r.iterations, 2);
}

// dvr's stall test (stall_iterations / stall_reduction): a run whose best violation no longer
// falls stops as infeasible, with the reason in the message; a converging run is not stopped.
TEST(IpoptSolver, StallStopsARunThatNoLongerApproachesFeasibility) {
  IPOPT_OR_SKIP(solver);
  Program p = infeasible();
  Options o;
  const Result plain = solver->solve(p, {0.0, 0.0}, o);
  o.backend["stall_iterations"] = "2";
  o.backend["stall_reduction"] = "0.9";
  const Result stalled = solver->solve(p, {0.0, 0.0}, o);
  EXPECT_EQ(stalled.status, Status::kInfeasible) << stalled.message;
  EXPECT_NE(stalled.message.find("stalled"), std::string::npos) << stalled.message;
  EXPECT_LT(stalled.iterations, plain.iterations) << plain.message;
  Options mild;
  mild.backend["stall_iterations"] = "5";
  const Result converged = solver->solve(hs071(), kHs071Start, mild);
  EXPECT_EQ(converged.status, Status::kSuccess) << converged.message;
}

// keep_feasible_iterate: a run stopped by its iteration limit after a feasible iterate returns the
// best such iterate, still reported as a limit (a feasible point, not a certified optimum; every
// interior-point iterate of a bound-only program is feasible).
TEST(IpoptSolver, KeepFeasibleIterateReturnsTheBestFeasiblePoint) {
  IPOPT_OR_SKIP(solver);
  Program p = bound_active();
  Options o;
  o.max_iterations = 2;
  const Result limited = solver->solve(p, {0.5, 0.5}, o);
  EXPECT_EQ(limited.status, Status::kIterationLimit) << limited.message;
  o.backend["keep_feasible_iterate"] = "yes";
  const Result kept = solver->solve(p, {0.5, 0.5}, o);
  EXPECT_EQ(kept.status, Status::kIterationLimit) << kept.message;
  EXPECT_LE(kept.cost, limited.cost + 1e-12);  // the best iterate, at most the last one's cost
  EXPECT_NE(kept.message.find("best feasible iterate"), std::string::npos) << kept.message;
  EXPECT_LE(kept.max_violation, o.feasibility_tolerance);
  EXPECT_LT(kept.cost, 4.5);  // better than the start, (0.5 - 2)^2 + (0.5 + 1)^2
  EXPECT_GE(kept.cost, 2.0 - 1e-9);  // not better than the optimum (1, 0)
  // Iterates live inside Ipopt's relaxed bounds (bound_relax_factor, 1e-8 by default; 1e-2 here
  // to make it visible), so near the active bounds of the optimum they lie just outside [0, 1]:
  // the kept point is moved onto the bounds (and so passes the re-check).
  Options relaxed = o;
  relaxed.backend["bound_relax_factor"] = "0.01";
  for (int limit : {3, 4}) {
    relaxed.max_iterations = limit;
    const Result r = solver->solve(p, {0.5, 0.5}, relaxed);
    EXPECT_NE(r.message.find("best feasible iterate"), std::string::npos) << "limit " << limit << ": " << r.message;
    for (double v : r.x) {
      EXPECT_GE(v, 0.0) << "limit " << limit;
      EXPECT_LE(v, 1.0) << "limit " << limit;
    }
  }
  for (const char* bad : {"keep_feasible_iterate=maybe", "stall_iterations=-1", "stall_reduction=1.5",
                          "feasible_stall_iterations=-2"}) {
    const std::string kv = bad;
    Options b;
    b.backend[kv.substr(0, kv.find('='))] = kv.substr(kv.find('=') + 1);
    EXPECT_THROW(solver->solve(p, {0.5, 0.5}, b), core::InputError) << kv;
  }
}

// The multipliers at the optimum. HS071: Ipopt's published ones (its hs071 example: lambda =
// (-0.552294, 0.161469) for x0 x1 x2 x3 >= 25 and sum x^2 = 40, z_L0 = 1.087871); the product
// row here is 25 - x0 x1 x2 x3 <= 0, so its multiplier has the opposite sign. bound_active: the
// gradient (2 (x0 - 2), 2 (x1 + 1)) = (-2, 2) at (1, 0) is balanced by z_U0 = 2 and z_L1 = 2.
TEST(IpoptSolver, ReportsTheMultipliersAtTheOptimum) {
  IPOPT_OR_SKIP(solver);
  EXPECT_TRUE(solver->capabilities().dual_warm_start);
  Options o;
  o.tolerance = 1e-10;
  const Result r = solver->solve(hs071(), kHs071Start, o);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  ASSERT_TRUE(r.duals.fits(4, 2));
  EXPECT_NEAR(r.duals.rows[0], 0.1614686, 1e-5);  // equalities first: the sphere is row 0
  EXPECT_NEAR(r.duals.rows[1], 0.5522937, 1e-5);  // then the product
  EXPECT_NEAR(r.duals.lower[0], 1.0878712, 1e-5);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(r.duals.lower[i], 0.0, 1e-6) << i;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.duals.upper[i], 0.0, 1e-6) << i;

  const Result b = solver->solve(bound_active(), {0.5, 0.5}, o);
  ASSERT_EQ(b.status, Status::kSuccess) << b.message;
  ASSERT_TRUE(b.duals.fits(2, 0));
  EXPECT_NEAR(b.duals.upper[0], 2.0, 1e-6);
  EXPECT_NEAR(b.duals.lower[1], 2.0, 1e-6);
  EXPECT_NEAR(b.duals.lower[0], 0.0, 1e-6);
  EXPECT_NEAR(b.duals.upper[1], 0.0, 1e-6);
}

// Started at the optimum with its multipliers, Ipopt has almost nothing left to do; started at
// the optimum without them (bound multipliers 1, the barrier parameter at its initial value) it
// walks the barrier down again. Multipliers that do not fit the program are ignored.
TEST(IpoptSolver, StartsFromGivenMultipliers) {
  IPOPT_OR_SKIP(solver);
  Options o;
  o.tolerance = 1e-10;
  const Result first = solver->solve(hs071(), kHs071Start, o);
  ASSERT_EQ(first.status, Status::kSuccess) << first.message;
  const Result cold = solver->solve(hs071(), first.x, o);
  Options warm_options = o;
  warm_options.backend["warm_start_bound_push"] = "1e-12";
  warm_options.backend["warm_start_mult_bound_push"] = "1e-12";
  warm_options.backend["mu_init"] = "1e-11";
  const Result cold_small_mu = solver->solve(hs071(), first.x, warm_options);
  warm_options.warm_duals = std::make_shared<Duals>(first.duals);
  const Result warm = solver->solve(hs071(), first.x, warm_options);
  ASSERT_EQ(cold.status, Status::kSuccess) << cold.message;
  ASSERT_EQ(warm.status, Status::kSuccess) << warm.message;
  EXPECT_NEAR(warm.cost, 17.0140173, 1e-6);
  EXPECT_LE(warm.iterations, 2);
  EXPECT_GE(cold.iterations, 5);
  EXPECT_GT(cold_small_mu.iterations, warm.iterations) << "the multipliers, not the options, make the difference";

  Duals misfit = first.duals;
  misfit.rows.push_back(0.0);  // a row the program does not have
  warm_options.warm_duals = std::make_shared<Duals>(misfit);
  const Result ignored = solver->solve(hs071(), first.x, warm_options);
  EXPECT_EQ(ignored.iterations, cold_small_mu.iterations);
}

TEST(IpoptSolver, AcceptableTolReachesIpopt) {
  IPOPT_OR_SKIP(solver);
  auto problem = testing::chained_rosenbrock(20);
  Result strict = solver->solve(problem.program, problem.x0, Options{});
  Options loose;
  loose.backend["acceptable_tol"] = "1e-1";
  loose.backend["acceptable_iter"] = "1";
  Result early = solver->solve(problem.program, problem.x0, loose);
  ASSERT_EQ(strict.status, Status::kSuccess) << strict.message;
  ASSERT_EQ(early.status, Status::kSuccess) << early.message;
  EXPECT_NE(early.message.find("Solved_To_Acceptable_Level"), std::string::npos) << early.message;
  EXPECT_LT(early.iterations, strict.iterations);
}

TEST(IpoptSolver, GaussNewtonNeedsFewerIterationsThanLimitedMemory) {
  IPOPT_OR_SKIP(solver);
  auto problem = testing::chained_rosenbrock(30, /*gauss_newton_only=*/true);
  Result gn = solver->solve(problem.program, problem.x0, Options{});
  Options o;
  o.backend["hessian_approximation"] = "limited-memory";
  Result lm = solver->solve(problem.program, problem.x0, o);
  ASSERT_EQ(gn.status, Status::kSuccess) << gn.message;
  ASSERT_EQ(lm.status, Status::kSuccess) << lm.message;
  EXPECT_LT(gn.iterations, lm.iterations);
}

TEST(IpoptSolver, UnknownBackendOptionIsAnInputErrorNamingIt) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  Options o;
  o.backend["foo"] = "1";
  try {
    solver->solve(p, kHs071Start, o);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ipopt: unknown backend option 'foo' (known: "), std::string::npos) << what;
    EXPECT_NE(what.find("mu_strategy"), std::string::npos) << what;
  }
  o.backend = {{"tol", "1e-3"}};
  try {
    solver->solve(p, kHs071Start, o);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use the common option 'tolerance'"), std::string::npos) << e.what();
  }
}

TEST(IpoptSolver, MalformedBackendOptionValuesAreInputErrors) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"max_soc", "abc"},           // not an integer
      {"max_soc", "2.5"},           // not an integer either
      {"acceptable_tol", "1e-3x"},  // trailing garbage
      {"mu_strategy", "bogus"},     // Ipopt rejects the enumerated value
      {"acceptable_tol", "-1"},     // Ipopt rejects the range (must be > 0)
      {"hessian_approximation", "newton"},
  };
  for (const auto& [key, value] : bad) {
    Options o;
    o.backend[key] = value;
    try {
      solver->solve(p, kHs071Start, o);
      ADD_FAILURE() << key << " = " << value << ": no error";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(IpoptSolver, UnavailableLinearSolverIsAnInputError) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  Options o;
  o.backend["linear_solver"] = "ma27";  // a valid Ipopt value, but HSL is not in the Debian build
  try {
    solver->solve(p, kHs071Start, o);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("linear_solver = ma27"), std::string::npos) << e.what();
  }
  o.backend["linear_solver"] = "mumps";
  EXPECT_EQ(solver->solve(p, kHs071Start, o).status, Status::kSuccess);
}

TEST(IpoptSolver, MumpsOrderingOptionsReachIpopt) {
  IPOPT_OR_SKIP(solver);
  // Every fill-reducing ordering MUMPS offers in the Debian build (AMD, AMF, SCOTCH, PORD, METIS,
  // QAMD, automatic) factors the same KKT systems: the same optimum of the chained Rosenbrock
  // with an active box. An ordering Ipopt does not know (range 0-7) is a one-line InputError.
  auto problem = testing::chained_rosenbrock(30);
  for (int i = 0; i < 30; ++i) problem.program.set_bounds(i, -0.5, 0.9);
  Options plain;
  const Result reference = solver->solve(problem.program, problem.x0, plain);
  ASSERT_EQ(reference.status, Status::kSuccess) << reference.message;
  for (const char* order : {"0", "2", "3", "4", "5", "6", "7"}) {
    Options o;
    o.backend["mumps_pivot_order"] = order;
    o.backend["mumps_scaling"] = "77";
    o.backend["mumps_permuting_scaling"] = "7";
    o.backend["mumps_pivtolmax"] = "0.1";
    const Result r = solver->solve(problem.program, problem.x0, o);
    ASSERT_EQ(r.status, Status::kSuccess) << "mumps_pivot_order " << order << ": " << r.message;
    EXPECT_NEAR(r.cost, reference.cost, 1e-6) << "mumps_pivot_order " << order;
  }
  Options bad;
  bad.backend["mumps_pivot_order"] = "8";
  try {
    solver->solve(problem.program, problem.x0, bad);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'mumps_pivot_order'"), std::string::npos) << e.what();
  }
}

TEST(IpoptSolver, HessianRegularisationOptionsReachIpopt) {
  IPOPT_OR_SKIP(solver);
  // The chained Rosenbrock from its usual start has negative curvature on the way, so Ipopt
  // regularises the Hessian. The inertia-free curvature test (neg_curv_test_tol > 0) and other
  // perturbation factors take other steps to the same optimum; values outside Ipopt's ranges are
  // one-line InputErrors naming the key.
  auto problem = testing::chained_rosenbrock(30);
  for (int i = 0; i < 30; ++i) problem.program.set_bounds(i, -0.5, 0.9);
  const Result reference = solver->solve(problem.program, problem.x0, Options{});
  ASSERT_EQ(reference.status, Status::kSuccess) << reference.message;
  const std::vector<std::map<std::string, std::string>> variants = {
      {{"neg_curv_test_tol", "1e-11"}},
      {{"perturb_dec_fact", "0.6"}, {"perturb_inc_fact", "4"}, {"perturb_inc_fact_first", "50"}},
      {{"first_hessian_perturbation", "1e-2"}, {"min_hessian_perturbation", "1e-12"},
       {"max_hessian_perturbation", "1e10"}, {"perturb_always_cd", "no"}},
  };
  bool some_path_differs = false;
  for (const auto& variant : variants) {
    Options o;
    for (const auto& [key, value] : variant) o.backend[key] = value;
    const Result r = solver->solve(problem.program, problem.x0, o);
    ASSERT_EQ(r.status, Status::kSuccess) << variant.begin()->first << ": " << r.message;
    EXPECT_NEAR(r.cost, reference.cost, 1e-6) << variant.begin()->first;
    some_path_differs = some_path_differs || r.iterations != reference.iterations;
  }
  EXPECT_TRUE(some_path_differs) << "no variant changed Ipopt's iterates: the options did not reach it";
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"perturb_dec_fact", "1.5"}, {"neg_curv_test_tol", "-1"}, {"perturb_always_cd", "maybe"}}) {
    Options bad;
    bad.backend[key] = value;
    try {
      solver->solve(problem.program, problem.x0, bad);
      ADD_FAILURE() << key << " = " << value << ": no error";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(IpoptSolver, MuStrategyReachesIpopt) {
  IPOPT_OR_SKIP(solver);
  // The barrier parameter matters only with bounds: a box that cuts off x* = 1 keeps many active.
  auto problem = testing::chained_rosenbrock(30);
  for (int i = 0; i < 30; ++i) problem.program.set_bounds(i, -0.5, 0.9);
  Options monotone, adaptive;
  monotone.backend["mu_strategy"] = "monotone";
  adaptive.backend["mu_strategy"] = "adaptive";
  Result a = solver->solve(problem.program, problem.x0, monotone);
  Result b = solver->solve(problem.program, problem.x0, adaptive);
  ASSERT_EQ(a.status, Status::kSuccess) << a.message;
  ASSERT_EQ(b.status, Status::kSuccess) << b.message;
  EXPECT_NEAR(a.cost, b.cost, 1e-6);
  EXPECT_NE(a.iterations, b.iterations);
}

TEST(IpoptSolver, TinyTimeLimitOnBigProblemIsTimeLimit) {
  IPOPT_OR_SKIP(solver);
  auto problem = testing::chained_rosenbrock(20000);
  Options o;
  o.time_limit_seconds = 1e-3;
  Result r = solver->solve(problem.program, problem.x0, o);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
  EXPECT_EQ(r.x.size(), 20000u);
}

TEST(IpoptSolver, WallClockLimitStopsBetweenIterations) {
  IPOPT_OR_SKIP(solver);
  Program p("slow");
  p.add_variables("x", 2);
  p.emplace<SlowRosenbrock>();
  Options o;
  // Each evaluation sleeps 5 ms and Rosenbrock needs well over ten of them: the budget surely
  // expires inside Ipopt, whose own max_cpu_time does not see sleeping.
  o.time_limit_seconds = 0.03;
  Result r = solver->solve(p, {-1.2, 1.0}, o);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
  EXPECT_NE(r.message.find("wall-clock"), std::string::npos) << r.message;
}

// core::request_interrupt() stops a solve at its next iteration like a time limit (a stop from
// outside, not a numerical failure): kTimeLimit with "(interrupted)" in the message, the point
// reached returned. After clear_interrupt() the same solve converges.
TEST(IpoptSolver, InterruptStopsTheSolveAsATimeLimit) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  core::request_interrupt();
  const Result r = solver->solve(p, kHs071Start, Options{});
  core::clear_interrupt();
  EXPECT_EQ(r.status, Status::kTimeLimit) << to_string(r.status) << ": " << r.message;
  EXPECT_NE(r.message.find("(interrupted)"), std::string::npos) << r.message;
  EXPECT_LE(r.iterations, 1) << r.message;
  EXPECT_EQ(r.x.size(), 4u);
  const Result again = solver->solve(p, kHs071Start, Options{});
  EXPECT_EQ(again.status, Status::kSuccess) << again.message;
}

TEST(IpoptSolver, VerbosityZeroPrintsNothing) {
  IPOPT_OR_SKIP(solver);
  Program p = hs071();
  ::testing::internal::CaptureStdout();
  Result r = solver->solve(p, kHs071Start, Options{});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(r.status, Status::kSuccess);
  EXPECT_EQ(out, "");
}

TEST(IpoptSolver, ZeroVariableProgramsWork) {
  IPOPT_OR_SKIP(solver);
  Program empty("empty");
  Result r = solver->solve(empty, {}, Options{});
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_EQ(r.cost, 0.0);

  Program constant("constant");
  constant.emplace<ConstantRow>(RowType::kCost, 4.5);
  constant.emplace<ConstantRow>(RowType::kEquality, 0.0);
  r = solver->solve(constant, {}, Options{});
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_EQ(r.cost, 4.5);

  Program violated("violated");
  violated.emplace<ConstantRow>(RowType::kEquality, 1.0);
  r = solver->solve(violated, {}, Options{});
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_EQ(r.violations[0].label, "constant");
}

TEST(IpoptSolver, AllVariablesFixedByBounds) {
  IPOPT_OR_SKIP(solver);
  Program p("fixed");
  p.add_variable("a", 2.0, 2.0);
  p.add_variable("b", -1.0, -1.0);
  p.emplace<ShiftedSquares>();
  Result r = solver->solve(p, {0.0, 0.0}, Options{});
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_NEAR(r.x[0], 2.0, 1e-12);
  EXPECT_NEAR(r.x[1], -1.0, 1e-12);
  EXPECT_NEAR(r.cost, 0.0, 1e-12);
}

TEST(IpoptSolver, EvaluatorExceptionsPropagateAsTheirOwnType) {
  IPOPT_OR_SKIP(solver);
  Program p("throwing");
  p.add_variable("x");
  p.emplace<Throwing>();
  EXPECT_THROW(solver->solve(p, {0.0}, Options{}), core::InternalError);
  // The mutex was released: the next solve works.
  Program q = hs071();
  EXPECT_EQ(solver->solve(q, kHs071Start, Options{}).status, Status::kSuccess);
}

TEST(IpoptSolver, ConcurrentSolvesAreSerializedAndCorrect) {
  IPOPT_OR_SKIP(solver);
  std::vector<Result> results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&results, t] {
      auto local = make_solver("ipopt");
      Program p = hs071();
      results[t] = local->solve(p, kHs071Start, Options{});
    });
  }
  for (auto& th : threads) th.join();
  for (const Result& r : results) {
    EXPECT_EQ(r.status, Status::kSuccess) << r.message;
    EXPECT_NEAR(r.cost, 17.0140173, 1e-6);
  }
}

TEST(IpoptSolver, CapabilitiesDeclareEverything) {
  IPOPT_OR_SKIP(solver);
  const Capabilities c = solver->capabilities();
  EXPECT_TRUE(c.equalities && c.inequalities && c.bounds && c.needs_gradients && c.exploits_sum_of_squares);
  EXPECT_NE(c.notes.find("serialized"), std::string::npos);
}

// The checker on every evaluator of this file, at points away from special values.
TEST(IpoptSolverTestProblems, DerivativesMatchFiniteDifferences) {
  const std::vector<double> x4 = {1.3, 4.1, 3.7, 1.9};
  Program h = hs071();
  EXPECT_TRUE(testing::derivatives_match_finite_differences(h, x4));
  Program b = bound_active();
  EXPECT_TRUE(testing::derivatives_match_finite_differences(b, {0.3, 0.8}));
  Program inf = infeasible();
  EXPECT_TRUE(testing::derivatives_match_finite_differences(inf, {0.4, -0.7}));
  for (int n : {2, 3, 7}) {
    auto rosen = testing::chained_rosenbrock(n);
    auto gn = testing::chained_rosenbrock(n, true);
    std::vector<double> x;
    for (int i = 0; i < n; ++i) x.push_back(0.3 + 0.17 * i);
    EXPECT_TRUE(testing::derivatives_match_finite_differences(rosen.program, x));
    EXPECT_TRUE(testing::derivatives_match_finite_differences(gn.program, x));
    if (n >= 3) {
      auto band = testing::banded_equality(n);
      EXPECT_TRUE(testing::derivatives_match_finite_differences(band.program, x));
    }
  }
}

TEST(IpoptSolverTestProblems, BandedOptimumSatisfiesKkt) {
  // Independent check of the constructed optimum: g(x*) = 0 and f(x*) = f_star.
  auto band = testing::banded_equality(6);
  std::vector<double> rows(4), shift(6);
  band.program.evaluators()[1]->evaluate(band.x_star.data(), rows.data(), nullptr);
  for (double r : rows) EXPECT_DOUBLE_EQ(r, 0.0);
  band.program.evaluators()[0]->evaluate(band.x_star.data(), shift.data(), nullptr);
  double f = 0.0;
  for (double s : shift) f += s * s;
  EXPECT_NEAR(f, band.f_star, 1e-14);
  // (J^T lambda) for n = 6, lambda = 0.1: columns receive 3, 2+3, 1+2+3, 1+2+3, 1+2, 1 tenths.
  EXPECT_NEAR(band.f_star, 0.25 * 0.01 * (9 + 25 + 36 + 36 + 9 + 1), 1e-14);
}

}  // namespace
}  // namespace dvr::solvers
