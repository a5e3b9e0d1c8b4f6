// Tests of solvers/expression.{h,cc}: grammar, values and gradients against hand-computed
// derivatives, Hessians against central finite differences of the AD gradient, sparsity, errors.
#include "solvers/expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace dvr::solvers {
namespace {

double eval(const std::string& text, const std::vector<double>& x_global) {
  const Expression e = Expression::parse(text, static_cast<int>(x_global.size()));
  std::vector<double> local;
  for (int i : e.variables()) local.push_back(x_global[static_cast<std::size_t>(i)]);
  return e.value(local.data());
}

// Message of the InputError thrown by parsing `text` (empty if none).
std::string parse_error(const std::string& text, int n = 4) {
  try {
    Expression::parse(text, n, core::InputLocation{"p.json", 0, 0, "problem P: objective"});
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExpressionTest, EvaluatesArithmeticWithPythonPrecedence) {
  EXPECT_DOUBLE_EQ(eval("1 + 2*3", {}), 7.0);
  EXPECT_DOUBLE_EQ(eval("(1 + 2)*3", {}), 9.0);
  EXPECT_DOUBLE_EQ(eval("2**3**2", {}), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(eval("-2**2", {}), -4.0);     // unary minus binds looser than **
  EXPECT_DOUBLE_EQ(eval("2**-1", {}), 0.5);
  EXPECT_DOUBLE_EQ(eval("8/4/2", {}), 1.0);      // left-associative
  EXPECT_DOUBLE_EQ(eval("1 - 2 - 3", {}), -4.0);
  EXPECT_DOUBLE_EQ(eval("--3", {}), 3.0);
  EXPECT_DOUBLE_EQ(eval("+3 * -x[0]", {2.0}), -6.0);
  EXPECT_DOUBLE_EQ(eval("1e-3 + 2.5E2 + .5 + 3.", {}), 0.001 + 250.0 + 0.5 + 3.0);
  EXPECT_DOUBLE_EQ(eval("  x[ 1 ]*x[0] ", {3.0, 4.0}), 12.0);
}

TEST(ExpressionTest, EvaluatesFunctionsAndPowers) {
  const std::vector<double> x{0.7, -1.3, 2.0};
  EXPECT_DOUBLE_EQ(eval("sin(x[0]) + cos(x[1])", x), std::sin(0.7) + std::cos(-1.3));
  EXPECT_DOUBLE_EQ(eval("exp(x[1]) * log(x[2])", x), std::exp(-1.3) * std::log(2.0));
  EXPECT_DOUBLE_EQ(eval("sqrt(x[2])", x), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(eval("x[1]**3", x), -1.3 * -1.3 * -1.3);  // integer power of a negative base
  EXPECT_DOUBLE_EQ(eval("x[1]**-2", x), 1.0 / (1.3 * 1.3));
  EXPECT_DOUBLE_EQ(eval("x[2]**1.5", x), std::pow(2.0, 1.5));
  EXPECT_NEAR(eval("x[2]**x[0]", x), std::pow(2.0, 0.7), 1e-14);
  EXPECT_DOUBLE_EQ(eval("x[0]**0", x), 1.0);
}

TEST(ExpressionTest, ReferencesOnlyUsedVariablesInGlobalOrder) {
  const Expression e = Expression::parse("x[4]*x[1] + x[4] - 2*x[1]", 6);
  EXPECT_EQ(e.variables(), (std::vector<int>{1, 4}));
  const double local[] = {3.0, 5.0};  // x[1] = 3, x[4] = 5
  EXPECT_DOUBLE_EQ(e.value(local), 15.0 + 5.0 - 6.0);
}

TEST(ExpressionTest, GradientMatchesHandComputedDerivatives) {
  // f = 100 (x1 - x0^2)^2 + (1 - x0)^2 (Rosenbrock)
  const Expression e = Expression::parse("100*(x[1]-x[0]**2)**2 + (1-x[0])**2", 2);
  const double x[] = {-1.2, 1.0};
  double g[2];
  const double f = e.gradient(x, g);
  const double a = x[1] - x[0] * x[0];
  EXPECT_DOUBLE_EQ(f, 100 * a * a + (1 - x[0]) * (1 - x[0]));
  EXPECT_NEAR(g[0], -400 * x[0] * a - 2 * (1 - x[0]), 1e-12);
  EXPECT_NEAR(g[1], 200 * a, 1e-12);

  // f = sin(x0) * exp(x1) / x2 + sqrt(x0) * log(x2)
  const Expression h = Expression::parse("sin(x[0])*exp(x[1])/x[2] + sqrt(x[0])*log(x[2])", 3);
  const double y[] = {0.8, -0.4, 1.7};
  double gy[3];
  h.gradient(y, gy);
  EXPECT_NEAR(gy[0], std::cos(y[0]) * std::exp(y[1]) / y[2] + 0.5 / std::sqrt(y[0]) * std::log(y[2]), 1e-13);
  EXPECT_NEAR(gy[1], std::sin(y[0]) * std::exp(y[1]) / y[2], 1e-13);
  EXPECT_NEAR(gy[2], -std::sin(y[0]) * std::exp(y[1]) / (y[2] * y[2]) + std::sqrt(y[0]) / y[2], 1e-13);
}

TEST(ExpressionTest, GradientOfVariableExponentPower) {
  const Expression e = Expression::parse("x[0]**x[1]", 2);
  const double x[] = {1.7, 2.3};
  double g[2];
  e.gradient(x, g);
  EXPECT_NEAR(g[0], x[1] * std::pow(x[0], x[1] - 1), 1e-12);
  EXPECT_NEAR(g[1], std::pow(x[0], x[1]) * std::log(x[0]), 1e-12);
}

// Central differences of the AD gradient, one column per local variable.
std::vector<std::vector<double>> fd_hessian_of_gradient(const Expression& e, std::vector<double> x) {
  const int n = e.num_local_variables();
  std::vector<std::vector<double>> h(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n)));
  std::vector<double> gp(static_cast<std::size_t>(n)), gm(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double step = 1e-6 * std::max(1.0, std::fabs(x[static_cast<std::size_t>(j)]));
    const double xj = x[static_cast<std::size_t>(j)];
    x[static_cast<std::size_t>(j)] = xj + step;
    e.gradient(x.data(), gp.data());
    x[static_cast<std::size_t>(j)] = xj - step;
    e.gradient(x.data(), gm.data());
    x[static_cast<std::size_t>(j)] = xj;
    for (int i = 0; i < n; ++i) {
      h[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          (gp[static_cast<std::size_t>(i)] - gm[static_cast<std::size_t>(i)]) / (2 * step);
    }
  }
  return h;
}

void expect_hessian_matches_fd(const std::string& text, int n, const std::vector<double>& x_local, double weight) {
  SCOPED_TRACE(text);
  const Expression e = Expression::parse(text, n);
  ASSERT_EQ(e.num_local_variables(), static_cast<int>(x_local.size()));
  const auto& sparsity = e.hessian_sparsity();
  std::vector<double> values(sparsity.size());
  e.hessian(x_local.data(), weight, values.data());
  const auto fd = fd_hessian_of_gradient(e, x_local);
  const int nl = e.num_local_variables();
  std::vector<std::vector<double>> ad(static_cast<std::size_t>(nl), std::vector<double>(static_cast<std::size_t>(nl), 0.0));
  for (std::size_t k = 0; k < sparsity.size(); ++k) {
    const auto [r, c] = sparsity[k];
    ASSERT_GE(r, c);
    ad[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = values[k];
    ad[static_cast<std::size_t>(c)][static_cast<std::size_t>(r)] = values[k];
  }
  for (int r = 0; r < nl; ++r) {
    for (int c = 0; c < nl; ++c) {
      const double expected = weight * fd[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      EXPECT_NEAR(ad[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)], expected,
                  1e-6 * std::max(1.0, std::fabs(expected)))
          << "entry (" << r << ", " << c << ")";
    }
  }
}

TEST(ExpressionTest, HessianMatchesFiniteDifferencesOfGradient) {
  expect_hessian_matches_fd("100*(x[1]-x[0]**2)**2 + (1-x[0])**2", 2, {-1.2, 1.0}, 1.0);
  expect_hessian_matches_fd("x[0]**2*x[3] + sin(x[3]-x[4]) - 1", 5, {0.7, 1.75, 2.0}, -2.5);
  expect_hessian_matches_fd("sin(x[0])*exp(x[1])/x[2] + sqrt(x[0])*log(x[2])", 3, {0.8, -0.4, 1.7}, 0.5);
  expect_hessian_matches_fd("x[0]**x[1] + x[1]**1.5 / cos(x[0])", 2, {1.3, 0.9}, 1.0);
  expect_hessian_matches_fd("-x[0]*x[1]*x[2]*x[3]", 4, {0.8, 0.7, 0.6, 0.9}, 1.0);
}

TEST(ExpressionTest, HessianOverManyVariablesUsesSeveralChunkPasses) {
  // 11 variables > kChunk: several inner/outer chunk passes, including off-diagonal blocks.
  std::string text = "0";
  std::vector<double> x;
  for (int i = 0; i < 11; ++i) {
    text += " + sin(x[" + std::to_string(i) + "])*x[" + std::to_string((i + 5) % 11) + "]**2";
    x.push_back(0.1 * (i + 1));
  }
  expect_hessian_matches_fd(text, 11, x, 1.5);
  const Expression e = Expression::parse(text, 11);
  std::vector<double> g(11);
  e.gradient(x.data(), g.data());
  for (int i = 0; i < 11; ++i) {
    const int j = (i + 6) % 11;  // the term whose squared variable is x[i]: sin(x[j]) * x[i]^2
    const double expected = std::cos(x[static_cast<std::size_t>(i)]) * x[static_cast<std::size_t>((i + 5) % 11)] *
                                x[static_cast<std::size_t>((i + 5) % 11)] +
                            2 * std::sin(x[static_cast<std::size_t>(j)]) * x[static_cast<std::size_t>(i)];
    EXPECT_NEAR(g[static_cast<std::size_t>(i)], expected, 1e-13) << i;
  }
}

TEST(ExpressionTest, HessianSparsityOmitsLinearInteractions) {
  // Linear: no second derivatives at all.
  EXPECT_TRUE(Expression::parse("x[0] + 3*x[1] - 4", 2).hessian_sparsity().empty());
  // (x0 - x1)^2 + x2: the x2 row and column are structurally zero.
  const auto s = Expression::parse("(x[0]-x[1])**2 + x[2]", 3).hessian_sparsity();
  EXPECT_EQ(s, (std::vector<SparsityEntry>{{0, 0}, {1, 0}, {1, 1}}));
  // x0 * x1: only the cross term.
  EXPECT_EQ(Expression::parse("x[0]*x[1]", 2).hessian_sparsity(), (std::vector<SparsityEntry>{{1, 0}}));
  // x0 / x1: cross term and the denominator's diagonal.
  EXPECT_EQ(Expression::parse("x[0]/x[1]", 2).hessian_sparsity(), (std::vector<SparsityEntry>{{1, 0}, {1, 1}}));
}

TEST(ExpressionTest, ConstantSubexpressionsAreFolded) {
  const Expression e = Expression::parse("2*3 + x[0]*(4-1)", 1);
  // 6 x0 3 * + : five instructions after folding (2*3 -> 6, 4-1 -> 3).
  EXPECT_EQ(e.code().size(), 5u);
  const double x[] = {2.0};
  EXPECT_DOUBLE_EQ(e.value(x), 12.0);
}

TEST(ExpressionTest, EvaluatorExposesRowJacobianAndHessian) {
  ExpressionEvaluator ev("constraints[0]", RowType::kEquality, Expression::parse("x[3]**2 - x[1]", 5));
  EXPECT_EQ(ev.variables(), (std::vector<int>{1, 3}));
  EXPECT_EQ(ev.num_rows(), 1);
  EXPECT_EQ(ev.row_label(0), "constraints[0]");
  const double x[] = {2.0, 3.0};  // x1 = 2, x3 = 3
  double row = 0, jac[2] = {0, 0};
  ev.evaluate(x, &row, nullptr);
  EXPECT_DOUBLE_EQ(row, 7.0);
  ev.evaluate(x, &row, jac);
  EXPECT_DOUBLE_EQ(jac[0], -1.0);
  EXPECT_DOUBLE_EQ(jac[1], 6.0);
  ASSERT_TRUE(ev.has_hessian());
  EXPECT_EQ(ev.hessian_sparsity(), (std::vector<SparsityEntry>{{1, 1}}));
  const double w = 3.0;
  double h = 0;
  ev.hessian(x, &w, &h);
  EXPECT_DOUBLE_EQ(h, 6.0);
}

// sum of squared residuals at x (global values).
double sum_of_squares(const std::vector<Expression>& residuals, const std::vector<double>& x) {
  double total = 0.0;
  for (const Expression& r : residuals) {
    std::vector<double> local;
    for (int i : r.variables()) local.push_back(x[static_cast<std::size_t>(i)]);
    const double v = r.value(local.data());
    total += v * v;
  }
  return total;
}

TEST(ExpressionTest, SplitsSumsOfSquaresIntoResiduals) {
  const std::vector<std::vector<double>> points = {{-1.2, 1.0, 0.3, 2.0, -0.7}, {0.5, -2.0, 1.5, 0.1, 3.0}};
  struct Case {
    std::string text;
    std::size_t residuals;
  };
  const std::vector<Case> cases = {
      {"100*(x[1]-x[0]**2)**2 + (1-x[0])**2", 2},
      {"(x[0]-x[1])**2 + (x[2]-1)**2 + (x[3]-1)**4 + (x[4]-1)**6", 4},
      {"x[0]**2/4 + 10.1*((x[1]-1)**2 + x[0]**4) - -(x[2]**2) + 0", 4},
      {"-(-3*(x[3]-x[4])**2)", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const auto residuals = Expression::parse_sum_of_squares(c.text, 5);
    ASSERT_TRUE(residuals.has_value());
    EXPECT_EQ(residuals->size(), c.residuals);
    for (const auto& x : points) EXPECT_NEAR(sum_of_squares(*residuals, x), eval(c.text, x), 1e-12 * std::max(1.0, eval(c.text, x)));
  }
  // The Rosenbrock residuals are 10 (x1 - x0^2) and 1 - x0, in order.
  const auto rosenbrock = Expression::parse_sum_of_squares("100*(x[1]-x[0]**2)**2 + (1-x[0])**2", 2);
  const double x[] = {-1.2, 1.0};
  EXPECT_NEAR((*rosenbrock)[0].value(x), 10 * (1.0 - 1.44), 1e-14);
  EXPECT_EQ((*rosenbrock)[1].variables(), (std::vector<int>{0}));
  EXPECT_NEAR((*rosenbrock)[1].value(x), 2.2, 1e-14);
}

TEST(ExpressionTest, RejectsObjectivesThatAreNotSumsOfSquares) {
  for (const std::string text : {"(x[0]-1)*(x[1]-1) + x[0]**2", "x[0]**2 + 1", "-x[0]**2", "x[0]**2 - x[1]**2", "x[0]**3",
                                 "x[0] + x[1]", "sin(x[0])**2 * x[1]", "(x[0]**2)/x[1]"}) {
    EXPECT_FALSE(Expression::parse_sum_of_squares(text, 2).has_value()) << text;
  }
  EXPECT_NE(parse_error("(x[0]**2"), "");  // still a parse error, not "not a sum of squares"
  EXPECT_THROW(Expression::parse_sum_of_squares("(x[0]**2", 2), core::InputError);
}

TEST(ExpressionTest, ErrorsNameLocationAndColumn) {
  EXPECT_EQ(parse_error("x[0] + (x[1]*2"), "p.json: problem P: objective: column 15: expected ')', got end of expression");
  EXPECT_EQ(parse_error("x[0] + x[9]"), "p.json: problem P: objective: column 10: x[9] is out of range: the problem has 4 variables (x[0]..x[3])");
  EXPECT_EQ(parse_error("tan(x[0])"), "p.json: problem P: objective: column 1: unknown name 'tan' (variables are x[i]; functions: cos, exp, log, sin, sqrt)");
  EXPECT_EQ(parse_error("x[0]^2"), "p.json: problem P: objective: column 5: '^' is not an operator; use ** for powers");
  EXPECT_EQ(parse_error("2 x[0]"), "p.json: problem P: objective: column 3: unexpected 'x' after a complete expression (missing operator?)");
  EXPECT_EQ(parse_error("x[0] +"), "p.json: problem P: objective: column 7: expected a number, x[i], a function call or '(', got end of expression");
  EXPECT_EQ(parse_error(""), "p.json: problem P: objective: column 1: empty expression");
  EXPECT_EQ(parse_error("1e+ * 2"), "p.json: problem P: objective: column 1: malformed number '1e+'");
  EXPECT_EQ(parse_error("x(0)"), "p.json: problem P: objective: column 2: expected '[' after 'x', got '('");
  EXPECT_EQ(parse_error("x[-1]"), "p.json: problem P: objective: column 3: expected a non-negative integer index in x[...], got '-'");
  EXPECT_EQ(parse_error("(x[0]))"), "p.json: problem P: objective: column 7: unmatched ')'");
  EXPECT_EQ(parse_error("sqrt x[0]"), "p.json: problem P: objective: column 6: expected '(' after 'sqrt', got 'x'");
  EXPECT_EQ(parse_error("x[0] ** * 2"), "p.json: problem P: objective: column 9: expected a number, x[i], a function call or '(', got '*'");
}

TEST(ExpressionTest, DeeplyNestedInputIsAnErrorNotACrash) {
  const std::string text = std::string(5000, '(') + "x[0]" + std::string(5000, ')');
  const std::string message = parse_error(text);
  EXPECT_NE(message.find("nested too deeply"), std::string::npos) << message;
}

TEST(ExpressionTest, LongSumsEvaluateBeyondTheInlineStack) {
  // Right-nested sums need one stack slot per level: exercises the heap fallback.
  std::string text;
  for (int i = 0; i < 40; ++i) text += "x[0] + (";
  text += "x[0]";
  text += std::string(40, ')');
  const Expression e = Expression::parse(text, 1);
  EXPECT_GT(e.max_stack_depth(), 32);
  const double x[] = {0.5};
  double g = 0;
  EXPECT_DOUBLE_EQ(e.gradient(x, &g), 41 * 0.5);
  EXPECT_DOUBLE_EQ(g, 41.0);
}

}  // namespace
}  // namespace dvr::solvers
