// ProgramAssembly against hand-derived values on a small program with every row type.
#include "solvers/assembly.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tests/solvers/backend_test_problems.h"

namespace dvr::solvers {
namespace {

// rows: r0 = x0 * x1 (local vars (x0, x1)), r1 = x1^2. Jacobian sparse: (0,0),(0,1),(1,1).
class ProductRows : public Evaluator {
 public:
  ProductRows(RowType type, std::vector<int> vars) : Evaluator("prod", type, 2, std::move(vars)) {}
  std::vector<SparsityEntry> jacobian_sparsity() const override { return {{0, 0}, {0, 1}, {1, 1}}; }
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = x[0] * x[1];
    rows[1] = x[1] * x[1];
    if (jac) {
      jac[0] = x[1];
      jac[1] = x[0];
      jac[2] = 2 * x[1];
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override { return {{1, 0}, {1, 1}}; }
  void hessian(const double*, const double* w, double* values) const override {
    values[0] = w[0];        // d2(x0 x1)/dx1 dx0 = 1
    values[1] = 2.0 * w[1];  // d2(x1^2)/dx1^2 = 2
  }
};

// One linear cost row: 3 * x.
class LinearCost : public Evaluator {
 public:
  explicit LinearCost(int var) : Evaluator("lin", RowType::kCost, 1, {var}) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = 3 * x[0];
    if (jac) jac[0] = 3;
  }
};

Program make_program() {
  Program p("test");
  p.add_variable("a", -1, 1);
  p.add_variable("b");
  p.add_variable("c", 0, kInf);
  p.emplace<ProductRows>(RowType::kSumOfSquares, std::vector<int>{0, 1});
  p.emplace<ProductRows>(RowType::kInequality, std::vector<int>{2, 0});
  p.emplace<ProductRows>(RowType::kEquality, std::vector<int>{1, 2});
  p.emplace<LinearCost>(2);
  return p;
}

TEST(ProgramAssembly, StacksRowsEqualitiesFirst) {
  Program p = make_program();
  ProgramAssembly a(p);
  EXPECT_EQ(a.num_variables(), 3);
  EXPECT_EQ(a.num_equalities(), 2);
  EXPECT_EQ(a.num_inequalities(), 2);
  EXPECT_EQ(a.num_residuals(), 2);
  const double x[3] = {0.5, 2.0, 3.0};
  a.evaluate(x, true);
  // f = (a b)^2 + (b^2)^2 + 3 c = 1 + 16 + 9
  EXPECT_DOUBLE_EQ(a.objective(), 26.0);
  double g[4];
  a.constraints(g);
  EXPECT_DOUBLE_EQ(g[0], 6.0);   // eq: b * c
  EXPECT_DOUBLE_EQ(g[1], 9.0);   // eq: c^2
  EXPECT_DOUBLE_EQ(g[2], 1.5);   // ineq: c * a
  EXPECT_DOUBLE_EQ(g[3], 0.25);  // ineq: a^2
  double grad[3];
  a.gradient(grad);
  // df/da = 2 ab * b = 4; df/db = 2 ab * a + 2 b^2 * 2b = 1 + 32; df/dc = 3
  EXPECT_DOUBLE_EQ(grad[0], 4.0);
  EXPECT_DOUBLE_EQ(grad[1], 33.0);
  EXPECT_DOUBLE_EQ(grad[2], 3.0);
}

// Three ProductRows blocks of 3 entries each that are not cost rows; the cost row's entry is a
// gradient, not a Jacobian entry.
TEST(ProgramAssembly, ProgramCountsTheJacobianEntriesTheAssemblyStacks) {
  Program p = make_program();
  ProgramAssembly a(p);
  EXPECT_EQ(p.jacobian_nonzeros(), 9);
  EXPECT_EQ(p.jacobian_nonzeros(),
            static_cast<int>(a.constraint_jacobian_rows().size() + a.residual_jacobian_rows().size()));
}

TEST(ProgramAssembly, ConstraintJacobianTripletsMatchHandValues) {
  Program p = make_program();
  ProgramAssembly a(p);
  const double x[3] = {0.5, 2.0, 3.0};
  a.evaluate(x, true);
  std::vector<double> values(a.constraint_jacobian_rows().size());
  a.constraint_jacobian(values.data());
  double dense[4][3] = {};
  for (std::size_t k = 0; k < values.size(); ++k) dense[a.constraint_jacobian_rows()[k]][a.constraint_jacobian_cols()[k]] += values[k];
  const double expected[4][3] = {{0, 3, 2}, {0, 0, 6}, {3, 0, 0.5}, {1, 0, 0}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(dense[r][c], expected[r][c]) << r << "," << c;
}

TEST(ProgramAssembly, HessianIsGaussNewtonPlusSuppliedTerms) {
  Program p = make_program();
  ProgramAssembly a(p);
  const double x[3] = {0.5, 2.0, 3.0};
  a.evaluate(x, true);
  std::vector<double> h(a.hessian_rows().size());
  const double lambda[4] = {1.0, 2.0, 3.0, 4.0};
  a.hessian(0.5, lambda, h.data());
  double dense[3][3] = {};
  for (std::size_t k = 0; k < h.size(); ++k) {
    ASSERT_GE(a.hessian_rows()[k], a.hessian_cols()[k]);
    dense[a.hessian_rows()[k]][a.hessian_cols()[k]] += h[k];
  }
  // Residuals r0 = ab, r1 = b^2: J = [[b, a], [0, 2b]] = [[2, .5], [0, 4]].
  // GN: 2 J^T J = 2 [[4, 1], [1, .25 + 16]]; plus the residual curvature 2 r_i H_ri:
  // 2 * r0 * [[0,1],[1,0]] = [[0, 2],[2, 0]] (r0 = 1), 2 * r1 * [[0,0],[0,2]] = [[0,0],[0,16]] (r1 = 4).
  // Sum, times objective_factor f:
  const double f = 0.5;
  double h_aa = f * (2 * 4), h_ba = f * (2 * 1 + 2), h_bb = f * (2 * 16.25 + 16);
  // Equalities over (b, c): rows bc (lambda 1) and c^2 (lambda 2): H_cb += 1, H_cc += 2*2.
  // Inequalities over (c, a): rows ca (lambda 3) and a^2 (lambda 4): H_ac += 3, H_aa += 2*4.
  h_aa += 8;
  EXPECT_DOUBLE_EQ(dense[0][0], h_aa);
  EXPECT_DOUBLE_EQ(dense[1][0], h_ba);
  EXPECT_DOUBLE_EQ(dense[1][1], h_bb);
  EXPECT_DOUBLE_EQ(dense[2][1], 1.0);
  EXPECT_DOUBLE_EQ(dense[2][2], 4.0);
  EXPECT_DOUBLE_EQ(dense[2][0], 3.0);
  EXPECT_FALSE(a.hessian_complete());  // the linear cost supplies no Hessian
}

TEST(ProgramAssembly, ViolationsNameRowsAndBounds) {
  Program p = make_program();
  ProgramAssembly a(p);
  const double x[3] = {1.5, 0.0, 0.0};  // a outside [-1, 1]; eq rows 0, 0; ineq rows 0, 2.25
  auto v = a.violations(x, 1e-6);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].label, "prod[1]");
  EXPECT_DOUBLE_EQ(v[0].value, 2.25);
  EXPECT_EQ(v[1].label, "bounds(a)");
  EXPECT_DOUBLE_EQ(a.max_violation(x), 2.25);
}

TEST(ProgramAssembly, NegativeEqualityResidualIsAViolationOfItsMagnitude) {
  Program p = make_program();
  ProgramAssembly a(p);
  // a = 0 keeps the inequality rows (c a, a^2) at 0; b = -2, c = 0.5: equality rows
  // b c = -1 and c^2 = 0.25. The worst violation is |-1| = 1, not the positive 0.25.
  const double x[3] = {0.0, -2.0, 0.5};
  EXPECT_DOUBLE_EQ(a.max_violation(x), 1.0);
  auto v = a.violations(x, 1e-6);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].label, "prod[0]");
  EXPECT_DOUBLE_EQ(v[0].value, -1.0);
  Result r;
  r.status = Status::kSuccess;
  Options o;
  finalize_result(a, {0.0, -2.0, 0.5}, o, r);
  EXPECT_EQ(r.status, Status::kInfeasible);
  EXPECT_DOUBLE_EQ(r.max_violation, 1.0);
}

TEST(ProgramAssembly, CachedPointIsNotReevaluated) {
  Program p = make_program();
  ProgramAssembly a(p);
  const double x[3] = {0.1, 0.2, 0.3};
  EXPECT_TRUE(a.evaluate(x, false));
  EXPECT_FALSE(a.evaluate(x, false));
  EXPECT_TRUE(a.evaluate(x, true));   // needs Jacobians now
  EXPECT_FALSE(a.evaluate(x, false));
  const double y[3] = {0.1, 0.2, 0.4};
  EXPECT_TRUE(a.evaluate(y, false));
  EXPECT_EQ(a.evaluation_count(), 3);
}

TEST(FinalizeResult, DowngradesSuccessWhenTheRecheckFindsViolations) {
  Program p = make_program();
  ProgramAssembly a(p);
  Result r;
  r.status = Status::kSuccess;
  Options o;
  finalize_result(a, {1.5, 0.0, 0.0}, o, r);
  EXPECT_EQ(r.status, Status::kInfeasible);
  EXPECT_DOUBLE_EQ(r.max_violation, 2.25);
  Result ok;
  ok.status = Status::kSuccess;
  finalize_result(a, {0.0, 0.0, 0.0}, o, ok);
  EXPECT_EQ(ok.status, Status::kSuccess);
}

namespace tp = test_problems;

// min (x0 - 2)^2 + (x1 + 1)^2 as one scalar cost row (gradient (2 (x0 - 2), 2 (x1 + 1))), with
// the given bounds on both variables.
Program shifted_quadratic(double lower, double upper) {
  Program p("shifted");
  p.add_variables("x", 2, lower, upper);
  p.emplace<tp::FunctionEvaluator>("f", RowType::kCost, 1, std::vector<int>{0, 1},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = (x[0] - 2) * (x[0] - 2) + (x[1] + 1) * (x[1] + 1);
                                     if (j) {
                                       j[0] = 2 * (x[0] - 2);
                                       j[1] = 2 * (x[1] + 1);
                                     }
                                   });
  return p;
}

TEST(Stationarity, ZeroAtAnUnconstrainedMinimumAndRelativeGradientElsewhere) {
  Program p = shifted_quadratic(-kInf, kInf);
  ProgramAssembly a(p);
  const double optimum[] = {2.0, -1.0};
  EXPECT_NEAR(a.stationarity(optimum, 1e-6), 0.0, 1e-15);
  // Gradient (-4, 2) and nothing to balance it: |P r| / max(1, |grad|) = 4 / 4.
  const double start[] = {0.0, 0.0};
  EXPECT_DOUBLE_EQ(a.stationarity(start, 1e-6), 1.0);
  // Below 1 the gradient is measured absolutely: (0.2, 0) -> 0.2.
  const double near[] = {2.1, -1.0};
  EXPECT_NEAR(a.stationarity(near, 1e-6), 0.2, 1e-12);
}

TEST(Stationarity, ActiveBoundsAbsorbOnlyOutwardGradients) {
  // On [0, 1]^2 the minimum is (1, 0): both gradients point out of the box there.
  Program p = shifted_quadratic(0.0, 1.0);
  ProgramAssembly a(p);
  const double corner[] = {1.0, 0.0};
  EXPECT_NEAR(a.stationarity(corner, 1e-6), 0.0, 1e-15);
  // At (0, 1) the gradient (-4, 4) points into the box at both bounds: nothing absorbs it.
  const double wrong_corner[] = {0.0, 1.0};
  EXPECT_DOUBLE_EQ(a.stationarity(wrong_corner, 1e-6), 1.0);
  // Within active_tolerance of a bound counts as at it.
  const double almost[] = {1.0 - 1e-7, 1e-7};
  EXPECT_LT(a.stationarity(almost, 1e-6), 1e-6);
  EXPECT_GT(a.stationarity(almost, 1e-9), 0.5);
}

TEST(Stationarity, ConstantVariablesAreIgnored) {
  Program p = shifted_quadratic(-kInf, kInf);
  p.set_bounds(1, 3.0, 3.0);  // x1 == 3: gradient 8 in x1, which no bound multiplier sign limits
  ProgramAssembly a(p);
  const double x[] = {2.0, 3.0};
  EXPECT_NEAR(a.stationarity(x, 1e-6), 0.0, 1e-15);
  const double off[] = {1.0, 3.0};
  EXPECT_DOUBLE_EQ(a.stationarity(off, 1e-6), 0.25);  // |-2| / max(1, |(-2, 8)|_inf)
}

TEST(Stationarity, MultipliersOfActiveRowsBalanceTheGradientWithTheRightSign) {
  tp::TestProgram t = tp::active_inequality();  // x* = (1, 1, 1): x0 + x1 <= 2 and x2 <= 1 active
  ProgramAssembly a(t.program);
  EXPECT_NEAR(a.stationarity(t.x_star.data(), 1e-6), 0.0, 1e-12);
  // On the row x0 + x1 = 2 but off the optimum: the multiplier cannot cancel (-2, 0).
  const double along[] = {2.0, 0.0, 1.0};
  EXPECT_GT(a.stationarity(along, 1e-6), 0.1);
  // At (0.5, 0.5, 1) the row is inactive (-1) and the gradient (-3, -3, -4) is unbalanced in x0, x1.
  const double inside[] = {0.5, 0.5, 1.0};
  EXPECT_DOUBLE_EQ(a.stationarity(inside, 1e-6), 0.75);

  // The same row as an upper bound of the distance to a target inside it: at the boundary point
  // nearest to (0, 0, 1) the gradient pulls inwards, which needs a negative multiplier; the check
  // releases the row and measures the unbalanced gradient.
  Program q("pulled_inwards");
  q.add_variables("x", 2);
  tp::add_target_rows(q, "target", {0, 1}, {0, 0});
  q.emplace<tp::FunctionEvaluator>("x0+x1<=2", RowType::kInequality, 1, std::vector<int>{0, 1},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = x[0] + x[1] - 2.0;
                                     if (j) {
                                       j[0] = 1;
                                       j[1] = 1;
                                     }
                                   });
  ProgramAssembly b(q);
  const double boundary[] = {1.0, 1.0};
  EXPECT_DOUBLE_EQ(b.stationarity(boundary, 1e-6), 1.0);  // gradient (2, 2), lambda = -2 refused
}

TEST(Stationarity, ReleasesWrongSignRowsAndBoundsToFindTheMultipliers) {
  // min -x0 - x1 with x0 in [0, 1] and the rows x0 <= 0, x1 <= 0, -x1 <= 0, all active at (0, 0),
  // which is a KKT point: multipliers 1 (x0 <= 0), 1 (x1 <= 0), 0 (-x1 <= 0), bound multiplier 0.
  // The first estimate holds x0 by its bound (so x0 <= 0 gets no multiplier, which leaves
  // -1 < 0 at the lower bound: released) and splits the pair on x1 into (0.5, -0.5) (the
  // negative one is released); only after both releases does the estimate reach 0.
  Program p("releases");
  p.add_variable("x0", 0.0, 1.0);
  p.add_variable("x1");
  p.emplace<tp::FunctionEvaluator>("f", RowType::kCost, 1, std::vector<int>{0, 1},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = -x[0] - x[1];
                                     if (j) j[0] = j[1] = -1;
                                   });
  p.emplace<tp::FunctionEvaluator>("x0<=0", RowType::kInequality, 1, std::vector<int>{0},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = x[0];
                                     if (j) j[0] = 1;
                                   });
  p.emplace<tp::FunctionEvaluator>("x1=0 as a pair", RowType::kInequality, 2, std::vector<int>{1},
                                   [](const double* x, double* r, double* j) {
                                     r[0] = x[0];
                                     r[1] = -x[0];
                                     if (j) {
                                       j[0] = 1;
                                       j[1] = -1;
                                     }
                                   });
  ProgramAssembly a(p);
  const double origin[] = {0.0, 0.0};
  EXPECT_LT(a.stationarity(origin, 1e-6), 1e-9);
}

TEST(Stationarity, EqualitiesAndRankDeficientRows) {
  tp::TestProgram t = tp::hs071();  // published x* to 7 digits; multipliers of both rows non-zero
  ProgramAssembly a(t.program);
  EXPECT_LT(a.stationarity(t.x_star.data(), 1e-6), 1e-5);
  EXPECT_GT(a.stationarity(t.x0.data(), 1e-6), 1e-2);
  // A duplicated active row (singular normal equations) changes nothing.
  tp::TestProgram u = tp::hs071();
  u.program.emplace<tp::FunctionEvaluator>("sphere=40 again", RowType::kEquality, 1, std::vector<int>{0, 1, 2, 3},
                                           [](const double* x, double* r, double* j) {
                                             r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;
                                             if (j) {
                                               for (int i = 0; i < 4; ++i) j[i] = 2 * x[i];
                                             }
                                           });
  ProgramAssembly b(u.program);
  EXPECT_LT(b.stationarity(u.x_star.data(), 1e-6), 1e-5);
}

TEST(FinalizeResult, DowngradesSuccessAtANonStationaryFeasiblePoint) {
  Program p = shifted_quadratic(0.0, 1.0);
  ProgramAssembly a(p);
  Options o;
  Result early;
  early.status = Status::kSuccess;
  early.message = "converged";
  finalize_result(a, {0.5, 0.5}, o, early);
  EXPECT_EQ(early.status, Status::kNotStationary);
  EXPECT_DOUBLE_EQ(early.stationarity, 1.0);
  EXPECT_NE(early.message.find("converged (first-order check: projected Lagrangian gradient 1"), std::string::npos)
      << early.message;
  EXPECT_TRUE(early.violations.empty());
  EXPECT_EQ(early.max_violation, 0.0);

  Result converged;
  converged.status = Status::kSuccess;
  finalize_result(a, {1.0, 0.0}, o, converged);
  EXPECT_EQ(converged.status, Status::kSuccess) << converged.message;
  EXPECT_NEAR(converged.stationarity, 0.0, 1e-15);

  // The tolerance decides: 0.2 passes at 0.25 and fails at the default.
  Program q = shifted_quadratic(-kInf, kInf);
  ProgramAssembly b(q);
  for (double tolerance : {0.25, Options{}.stationarity_tolerance}) {
    Result near;
    near.status = Status::kSuccess;
    Options with = o;
    with.stationarity_tolerance = tolerance;
    finalize_result(b, {2.1, -1.0}, with, near);
    EXPECT_EQ(near.status, tolerance > 0.2 ? Status::kSuccess : Status::kNotStationary) << near.message;
    EXPECT_NEAR(near.stationarity, 0.2, 1e-12);
  }

  // Other statuses are the backend's; a limit at a non-stationary point is left unmeasured.
  Result limit;
  limit.status = Status::kIterationLimit;
  finalize_result(a, {0.5, 0.5}, o, limit);
  EXPECT_EQ(limit.status, Status::kIterationLimit);
  EXPECT_TRUE(std::isnan(limit.stationarity));
  // A violated point is kInfeasible, whatever its gradient.
  Result outside;
  outside.status = Status::kSuccess;
  finalize_result(a, {1.5, 0.0}, o, outside);
  EXPECT_EQ(outside.status, Status::kInfeasible);
  EXPECT_TRUE(std::isnan(outside.stationarity));
}

class ThrowingRow : public Evaluator {
 public:
  explicit ThrowingRow(bool internal) : Evaluator("throwing", RowType::kEquality, 1, {0}), internal_(internal) {}
  void evaluate(const double*, double*, double*) const override {
    if (internal_) DVR_DEMAND(false, "broken invariant");
    throw std::runtime_error("sensor offline");
  }

 private:
  bool internal_;
};

TEST(FinalizeResult, EvaluatorFailureAtTheFinalPointIsASolverErrorUnlessInternal) {
  Program p("throwing");
  p.add_variable("x");
  p.emplace<ThrowingRow>(false);
  ProgramAssembly a(p);
  Result r;
  r.status = Status::kSuccess;
  finalize_result(a, {0.0}, Options{}, r);
  EXPECT_EQ(r.status, Status::kSolverError);
  EXPECT_NE(r.message.find("sensor offline"), std::string::npos) << r.message;

  Program q("broken");
  q.add_variable("x");
  q.emplace<ThrowingRow>(true);
  ProgramAssembly b(q);
  Result s;
  EXPECT_THROW(finalize_result(b, {0.0}, Options{}, s), core::InternalError);
}

TEST(SolverRegistry, UnknownIdIsAnInputErrorListingKnownIds) {
  try {
    make_solver("nope");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown solver backend 'nope' (known: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ipopt"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvr::solvers
