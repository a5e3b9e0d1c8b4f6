// ceres/auglag (solvers/ceres_solver.cc): residual pass-through, the augmented-Lagrangian loop on
// constrained programs with known optima, infeasibility, refusals and option plumbing.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "solvers/solver.h"
#include "tests/solvers/backend_test_problems.h"
#include "tests/testing/jacobian_check.h"

namespace dvr::solvers {
namespace {

namespace tp = test_problems;
constexpr const char* kId = "ceres/auglag";

class CeresAuglag : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!solver_available(kId)) GTEST_SKIP() << kId << ": Ceres not available in this build";
    solver_ = make_solver(kId);
  }
  std::unique_ptr<Solver> solver_;
};

void expect_optimum(const Result& r, const tp::TestProgram& t, double f_tol, double x_tol) {
  ASSERT_EQ(r.status, Status::kSuccess) << to_string(r.status) << ": " << r.message;
  EXPECT_NEAR(r.cost, t.f_star, f_tol);
  ASSERT_EQ(r.x.size(), t.x_star.size());
  for (std::size_t i = 0; i < r.x.size(); ++i) EXPECT_NEAR(r.x[i], t.x_star[i], x_tol) << "x" << i;
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_TRUE(r.violations.empty());
}

// Fits y = a + b t to (0, 1), (1, 3), (2, 4), (3, 8): a = 0.7, b = 2.2, f = 1.8 (normal equations).
tp::TestProgram line_fit() {
  tp::TestProgram t{Program("line_fit"), {0.0, 0.0}, 1.8, {0.7, 2.2}};
  t.program.add_variable("a");
  t.program.add_variable("b");
  t.program.emplace<tp::FunctionEvaluator>("fit", RowType::kSumOfSquares, 4, std::vector<int>{0, 1},
                                           [](const double* x, double* r, double* j) {
                                             const double ts[4] = {0, 1, 2, 3}, ys[4] = {1, 3, 4, 8};
                                             for (int i = 0; i < 4; ++i) {
                                               r[i] = x[0] + x[1] * ts[i] - ys[i];
                                               if (j) {
                                                 j[2 * i] = 1.0;
                                                 j[2 * i + 1] = ts[i];
                                               }
                                             }
                                           });
  return t;
}

TEST_F(CeresAuglag, DeclaresItsCapabilities) {
  EXPECT_EQ(solver_->id(), kId);
  EXPECT_EQ(solver_->version().rfind("Ceres 2.", 0), 0u) << solver_->version();
  const Capabilities c = solver_->capabilities();
  EXPECT_TRUE(c.equalities && c.inequalities && c.bounds && c.needs_gradients && c.exploits_sum_of_squares);
  EXPECT_NE(c.notes.find("sum-of-squares"), std::string::npos);
}

TEST_F(CeresAuglag, LinearResidualsPassStraightThroughToGaussNewton) {
  tp::TestProgram t = line_fit();
  ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0));
  Result r = solver_->solve(t.program, t.x0, Options{});
  expect_optimum(r, t, 1e-10, 1e-6);
  // Residuals linear in x: a Levenberg-Marquardt step is the least-squares solution up to the
  // (tiny, initial) damping, so a couple of steps suffice; a generic treatment would need more.
  EXPECT_LE(r.iterations, 3);
}

TEST_F(CeresAuglag, SolvesRosenbrock) {
  for (int n : {2, 10}) {
    tp::TestProgram t = tp::chained_rosenbrock(n);
    expect_optimum(solver_->solve(t.program, t.x0, Options{}), t, 1e-10, 1e-6);
  }
}

TEST_F(CeresAuglag, SolvesHs071ConstraintsWithASumOfSquaresObjective) {
  tp::TestProgram t = tp::hs071_sum_of_squares();
  ASSERT_TRUE(testing::derivatives_match_finite_differences(t.program, t.x0));
  Result r = solver_->solve(t.program, t.x0, Options{});
  expect_optimum(r, t, 1e-6, 1e-5);
  EXPECT_NEAR(r.x[0] * r.x[0] + r.x[1] * r.x[1] + r.x[2] * r.x[2] + r.x[3] * r.x[3], 40.0, 1e-6);
}

TEST_F(CeresAuglag, SolvesActiveInequalityAndActiveBound) {
  tp::TestProgram t = tp::active_inequality();
  expect_optimum(solver_->solve(t.program, t.x0, Options{}), t, 1e-6, 1e-6);
  tp::TestProgram b = tp::bound_active();
  Result rb = solver_->solve(b.program, b.x0, Options{});
  expect_optimum(rb, b, 1e-12, 1e-12);
}

TEST_F(CeresAuglag, RefusesScalarCostRowsWithAReason) {
  tp::TestProgram t = tp::hs071();
  Result r = solver_->solve(t.program, t.x0, Options{});
  EXPECT_EQ(r.status, Status::kUnsupported);
  EXPECT_NE(r.message.find("scalar cost rows"), std::string::npos) << r.message;
  EXPECT_EQ(r.evaluations, 0);
}

TEST_F(CeresAuglag, ReportsInfeasibleProgramsAsInfeasible) {
  for (bool equalities : {false, true}) {
    tp::TestProgram t = tp::infeasible(equalities);
    Result r = solver_->solve(t.program, t.x0, Options{});
    EXPECT_EQ(r.status, Status::kInfeasible) << to_string(r.status) << ": " << r.message;
    EXPECT_GT(r.max_violation, 0.1);
    EXPECT_FALSE(r.violations.empty());
  }
}

TEST_F(CeresAuglag, RepeatedVariablesInOneEvaluatorAreMerged) {
  // Local variables (x0, x0, x1): rows x0 + x0 - 3 and x1 - 1; optimum x = (1.5, 1), f = 0.
  tp::TestProgram t{Program("repeated"), {0.0, 0.0}, 0.0, {1.5, 1.0}};
  t.program.add_variables("x", 2);
  t.program.emplace<tp::FunctionEvaluator>("rows", RowType::kSumOfSquares, 2, std::vector<int>{0, 0, 1},
                                           [](const double* x, double* r, double* j) {
                                             r[0] = x[0] + x[1] - 3.0;
                                             r[1] = x[2] - 1.0;
                                             if (j) {
                                               const double d[6] = {1, 1, 0, 0, 0, 1};
                                               for (int k = 0; k < 6; ++k) j[k] = d[k];
                                             }
                                           });
  expect_optimum(solver_->solve(t.program, t.x0, Options{}), t, 1e-12, 1e-8);
}

TEST_F(CeresAuglag, EvaluatorExceptionIsASolverError) {
  Program p("throws");
  p.add_variable("x");
  p.emplace<tp::FunctionEvaluator>("bad", RowType::kSumOfSquares, 1, std::vector<int>{0},
                                   [](const double*, double*, double*) { throw std::runtime_error("boom"); });
  Result r = solver_->solve(p, {0.0}, Options{});
  EXPECT_EQ(r.status, Status::kSolverError);
  EXPECT_NE(r.message.find("boom"), std::string::npos) << r.message;
}

TEST_F(CeresAuglag, UnknownOptionIsAnInputErrorListingKnownOptions) {
  tp::TestProgram t = line_fit();
  Options o;
  o.backend["max_outer"] = "3";
  try {
    solver_->solve(t.program, t.x0, o);
    FAIL();
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown option 'max_outer' for solver ceres/auglag"), std::string::npos) << what;
    EXPECT_NE(what.find("max_outer_iterations"), std::string::npos) << what;
  }
  Options bad;
  bad.backend["linear_solver"] = "magic";
  EXPECT_THROW(solver_->solve(t.program, t.x0, bad), core::InputError);
  Options neg;
  neg.backend["penalty_growth"] = "0.5";
  EXPECT_THROW(solver_->solve(t.program, t.x0, neg), core::InputError);
}

TEST_F(CeresAuglag, MaxIterationsCapsInnerIterations) {
  tp::TestProgram t = tp::chained_rosenbrock(2);
  Options o;
  o.max_iterations = 3;
  Result r = solver_->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kIterationLimit) << r.message;
  EXPECT_EQ(r.iterations, 3);
}

// max_inner_iterations caps each outer round's trust-region steps: a round that hits it is an
// inexact inner solution, and the outer loop goes on from it (multipliers, penalty) to the known
// optimum instead of stopping at the cap.
TEST_F(CeresAuglag, InnerIterationCapPerRoundStillReachesTheOptimum) {
  tp::TestProgram t = tp::hs071_sum_of_squares();
  Options plain;
  const Result whole = solver_->solve(t.program, t.x0, plain);
  ASSERT_EQ(whole.status, Status::kSuccess) << whole.message;
  Options capped;
  capped.backend["max_inner_iterations"] = "2";
  capped.backend["max_outer_iterations"] = "500";
  const Result r = solver_->solve(t.program, t.x0, capped);
  expect_optimum(r, t, 1e-6, 1e-5);
  EXPECT_GT(r.iterations, 2);
  EXPECT_NE(r.message, whole.message);  // more outer rounds than without the cap
  capped.backend["max_inner_iterations"] = "-1";
  EXPECT_THROW(solver_->solve(t.program, t.x0, capped), core::InputError);
}

TEST_F(CeresAuglag, OuterIterationCapIsAnIterationLimit) {
  tp::TestProgram t = tp::active_inequality();
  Options o;
  o.backend["max_outer_iterations"] = "1";
  Result r = solver_->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kIterationLimit) << r.message;
  EXPECT_NE(r.message.find("max_outer_iterations = 1"), std::string::npos) << r.message;
  // One outer iteration at mu = 10 leaves x0 + x1 - 2 = 2 / (1 + mu) (hand-derived), not zero.
  EXPECT_NEAR(r.x[0] + r.x[1] - 2.0, 2.0 / 11.0, 1e-6);
}

// One outer round minimizes s f + mu / 2 max(0, x0 + x1 - 2)^2 (s: objective_scale, mu: the
// initial penalty); by symmetry x0 = x1 = y with 4 s (y - 2) + 2 mu (2 y - 2) = 0, so the
// violation 2 y - 2 is 2 s / (s + mu) (hand-derived): both options must reach the outer loop.
TEST_F(CeresAuglag, PenaltyAndObjectiveScaleReachTheOuterLoop) {
  tp::TestProgram t = tp::active_inequality();
  for (const auto& [key, value, expected] : {std::tuple<std::string, std::string, double>{"initial_penalty", "1000", 2.0 / 1001.0},
                                             {"objective_scale", "0.1", 0.2 / 10.1}}) {
    Options o;
    o.backend["max_outer_iterations"] = "1";
    o.backend[key] = value;
    const Result r = solver_->solve(t.program, t.x0, o);
    EXPECT_NEAR(r.x[0] + r.x[1] - 2.0, expected, 1e-6) << key;
  }
  // With a scaled objective the optimum and its reported cost are those of the unscaled program.
  Options full;
  full.backend["objective_scale"] = "1e-3";
  expect_optimum(solver_->solve(t.program, t.x0, full), t, 1e-6, 1e-5);
  full.backend["objective_scale"] = "0";
  EXPECT_THROW(solver_->solve(t.program, t.x0, full), core::InputError);
}

// Two separable rows: min w0 (x0 - 2)^2 + w1 (x1 - 2)^2 s.t. c0 x0 <= c0, c1 x1 <= c1.
Program two_bounded_targets(double w0, double w1, double c0, double c1) {
  Program p("two_bounded_targets");
  p.add_variables("x", 2);
  const double r0 = std::sqrt(w0), r1 = std::sqrt(w1);
  p.emplace<tp::FunctionEvaluator>("target", RowType::kSumOfSquares, 2, std::vector<int>{0, 1},
                               [=](const double* x, double* r, double* j) {
                                 r[0] = r0 * (x[0] - 2.0);
                                 r[1] = r1 * (x[1] - 2.0);
                                 if (j) {
                                   j[0] = r0, j[1] = 0.0, j[2] = 0.0, j[3] = r1;
                                 }
                               });
  p.emplace<tp::FunctionEvaluator>("x0<=1", RowType::kInequality, 1, std::vector<int>{0},
                               [=](const double* x, double* r, double* j) {
                                 r[0] = c0 * (x[0] - 1.0);
                                 if (j) j[0] = c0;
                               });
  p.emplace<tp::FunctionEvaluator>("x1<=1", RowType::kInequality, 1, std::vector<int>{1},
                               [=](const double* x, double* r, double* j) {
                                 r[0] = c1 * (x[0] - 1.0);  // x: the evaluator's local variables
                                 if (j) j[0] = c1;
                               });
  return p;
}

// penalty_update per_row: each row's penalty grows only when its own violation did not fall to a
// quarter. Each round minimizes w (x - 2)^2 + mu / 2 (x - 1 + lambda / mu)^2 per row, so
// x - 1 = e / (2 w + mu) with e = 2 w - lambda, and the update leaves e' = e 2 w / (2 w + mu)
// (hand-derived). w0 = 100, w1 = 1, mu = 10: row 0 stalls (factor 200 / 210), row 1 falls to a
// sixth. The scalar penalty grows for both after round 2, the per-row penalty for row 0 only:
// after round 3, x1 - 1 = (1/18) / 102 with the scalar one, (1/18) / 12 per row; x0 - 1 =
// (2/3) (200/210)^2 with either.
TEST_F(CeresAuglag, PerRowPenaltiesGrowOnlyForTheRowsThatStall) {
  const Program p = two_bounded_targets(100.0, 1.0, 1.0, 1.0);
  const double x0_expected = 1.0 + (2.0 / 3.0) * (200.0 / 210.0) * (200.0 / 210.0);
  for (const auto& [mode, x1_expected] : {std::pair<std::string, double>{"scalar", 1.0 + 1.0 / 1836.0},
                                          {"per_row", 1.0 + 1.0 / 216.0}}) {
    Options o;
    o.backend["max_outer_iterations"] = "3";
    o.backend["penalty_update"] = mode;
    const Result r = solver_->solve(p, {0.0, 0.0}, o);
    EXPECT_EQ(r.status, Status::kIterationLimit) << mode << ": " << r.message;
    EXPECT_NEAR(r.x[0], x0_expected, 1e-6) << mode;
    EXPECT_NEAR(r.x[1], x1_expected, 1e-6) << mode;
  }
  // Both reach the optimum x = (1, 1), f = 101, when allowed to finish, and an infeasible program
  // is infeasible with per-row penalties too.
  for (const std::string mode : {"scalar", "per_row"}) {
    Options o;
    o.backend["penalty_update"] = mode;
    tp::TestProgram t{two_bounded_targets(100.0, 1.0, 1.0, 1.0), {0.0, 0.0}, 101.0, {1.0, 1.0}};
    expect_optimum(solver_->solve(t.program, t.x0, o), t, 1e-3, 1e-6);  // f' = 200 at x0 = 1
    tp::TestProgram h = tp::hs071_sum_of_squares();
    expect_optimum(solver_->solve(h.program, h.x0, o), h, 1e-6, 1e-5);
    for (bool equalities : {false, true}) {
      tp::TestProgram inf = tp::infeasible(equalities);
      const Result ri = solver_->solve(inf.program, inf.x0, o);
      EXPECT_EQ(ri.status, Status::kInfeasible) << mode << ": " << ri.message;
    }
  }
  Options bad;
  bad.backend["penalty_update"] = "adaptive";
  EXPECT_THROW(solver_->solve(p, {0.0, 0.0}, bad), core::InputError);
}

// row_scaling gradient weighs each constraint row by 1 / (its largest gradient entry at the start).
// One round at mu = 10 on min (x0 - 2)^2 + (x1 - 2)^2 s.t. c (x0 - 1) <= 0, c (x1 - 1) <= 0 leaves
// x - 1 = 2 / (2 + mu c^2) per row (hand-derived); with the scaling c counts as 1. c = 10: 2 / 1002
// unscaled, 2 / 12 scaled; the reported violation is in the row's own units, c (x - 1).
TEST_F(CeresAuglag, GradientRowScalingWeighsRowsByTheirGradient) {
  const Program p = two_bounded_targets(1.0, 1.0, 10.0, 10.0);
  for (const auto& [mode, expected] : {std::pair<std::string, double>{"none", 2.0 / 1002.0}, {"gradient", 2.0 / 12.0}}) {
    Options o;
    o.backend["max_outer_iterations"] = "1";
    o.backend["row_scaling"] = mode;
    const Result r = solver_->solve(p, {0.0, 0.0}, o);
    EXPECT_NEAR(r.x[0] - 1.0, expected, 1e-6) << mode;
    EXPECT_NEAR(r.x[1] - 1.0, expected, 1e-6) << mode;
    EXPECT_NEAR(r.max_violation, 10.0 * expected, 1e-5) << mode;
    Options full;
    full.backend["row_scaling"] = mode;
    tp::TestProgram t{two_bounded_targets(1.0, 1.0, 10.0, 10.0), {0.0, 0.0}, 2.0, {1.0, 1.0}};
    expect_optimum(solver_->solve(t.program, t.x0, full), t, 1e-6, 1e-6);
  }
  // Scales are clamped to [1e-3, 1e3]: c = 1e5 counts as 100 (2 / (2 + 10 1e4)).
  Options o;
  o.backend["max_outer_iterations"] = "1";
  o.backend["row_scaling"] = "gradient";
  const Result r = solver_->solve(two_bounded_targets(1.0, 1.0, 1e5, 1e5), {0.0, 0.0}, o);
  EXPECT_NEAR(r.x[0] - 1.0, 2.0 / (2.0 + 1e5), 1e-7);
}

TEST_F(CeresAuglag, ToleranceOptionChangesTheWorkDone) {
  tp::TestProgram t = tp::chained_rosenbrock(10);
  Options tight;
  Options loose;
  loose.backend["function_tolerance"] = "1e-2";
  loose.backend["parameter_tolerance"] = "1e-2";
  loose.backend["gradient_tolerance"] = "1e-2";
  Result rt = solver_->solve(t.program, t.x0, tight);
  Result rl = solver_->solve(t.program, t.x0, loose);
  EXPECT_LT(rl.evaluations, rt.evaluations);
  EXPECT_LT(rt.cost, rl.cost);
}

TEST_F(CeresAuglag, LinearSolverChoicesAgree) {
  tp::TestProgram t = tp::hs071_sum_of_squares();
  for (const char* ls : {"dense_qr", "dense_normal_cholesky", "sparse_normal_cholesky", "cgnr"}) {
    Options o;
    o.backend["linear_solver"] = ls;
    Result r = solver_->solve(t.program, t.x0, o);
    EXPECT_EQ(r.status, Status::kSuccess) << ls << ": " << r.message;
    EXPECT_NEAR(r.cost, t.f_star, 1e-5) << ls;
  }
}

TEST_F(CeresAuglag, TinyTimeLimitIsReportedAsTimeLimit) {
  // About 2000 trust-region iterations are needed from this start; 20 ms are far too few.
  tp::TestProgram t = tp::chained_rosenbrock(2000);
  Options o;
  o.max_iterations = 100000;
  o.time_limit_seconds = 0.02;
  Result r = solver_->solve(t.program, t.x0, o);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
  EXPECT_EQ(r.x.size(), 2000u);
}

}  // namespace
}  // namespace dvr::solvers
