// Tests of solvers/problem_file.{h,cc}: the shipped problem files load into programs whose
// derivatives match finite differences and whose published optima are consistent; malformed files
// give InputErrors naming the file and the field (or line and column for JSON syntax).
#include "solvers/problem_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "solvers/assembly.h"
#include "tests/testing/jacobian_check.h"
#include "tests/testing/test_paths.h"

namespace dvr::solvers {
namespace {

std::string shipped(const std::string& name) { return testing::source_dir() + "/data/nlp/" + name; }

std::string error_of(const std::string& text) {
  try {
    parse_problem_file(text, "bad.json");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

// A one-problem file with name P, n = 2, x0 and the given further fields.
std::string one_problem(const std::string& fields) {
  return R"({"problems": [{"name": "P", "n": 2, "x0": [0, 0], )" + fields + "}]}";
}

TEST(ProblemFileTest, LoadsReferenceProblemsWithTheirStructure) {
  const auto problems = load_problem_file(shipped("reference_problems.json"));
  ASSERT_EQ(problems.size(), 10u);
  const TestProblem& hs071 = problems[7];
  EXPECT_EQ(hs071.name, "HS071");
  EXPECT_EQ(hs071.program.num_variables(), 4);
  EXPECT_EQ(hs071.program.num_rows(RowType::kCost), 1);
  EXPECT_EQ(hs071.program.num_rows(RowType::kEquality), 1);
  EXPECT_EQ(hs071.program.num_rows(RowType::kInequality), 1);
  EXPECT_EQ(hs071.x0, (std::vector<double>{1, 5, 5, 1}));
  EXPECT_DOUBLE_EQ(hs071.program.variable(2).lower, 1.0);
  EXPECT_DOUBLE_EQ(hs071.program.variable(2).upper, 5.0);
  ASSERT_TRUE(hs071.f_star.has_value());
  EXPECT_DOUBLE_EQ(*hs071.f_star, 17.0140173);
  EXPECT_TRUE(hs071.feasible);
  EXPECT_NE(hs071.source.find("Hock & Schittkowski"), std::string::npos);
  EXPECT_EQ(hs071.program.evaluators()[1]->row_label(0), "constraints[0]");
  EXPECT_EQ(hs071.program.evaluators()[2]->row_type(), RowType::kEquality);

  const TestProblem& rosenbrock = problems[0];
  EXPECT_EQ(rosenbrock.program.variable(0).lower, -kInf);
  EXPECT_EQ(rosenbrock.program.variable(0).upper, kInf);
  EXPECT_FALSE(rosenbrock.program.has_bounds());
  const TestProblem& hs035 = problems[2];
  EXPECT_DOUBLE_EQ(hs035.program.variable(0).lower, 0.0);
  EXPECT_EQ(hs035.program.variable(0).upper, kInf);

  const TestProblem& infeasible = problems[9];
  EXPECT_FALSE(infeasible.feasible);
  EXPECT_FALSE(infeasible.f_star.has_value());
  EXPECT_FALSE(infeasible.x_star.has_value());
}

TEST(ProblemFileTest, NamedConstraintsLabelTheirRows) {
  const auto problems = load_problem_file(shipped("extra_problems.json"));
  const TestProblem* hs014 = nullptr;
  for (const auto& p : problems) {
    if (p.name == "HS014") hs014 = &p;
  }
  ASSERT_NE(hs014, nullptr);
  std::vector<std::string> constraint_labels;
  for (const auto& e : hs014->program.evaluators()) {
    if (e->row_type() == RowType::kEquality || e->row_type() == RowType::kInequality) constraint_labels.push_back(e->row_label(0));
  }
  EXPECT_EQ(constraint_labels, (std::vector<std::string>{"line", "ellipse"}));
}

TEST(ProblemFileTest, SumOfSquaresObjectivesBecomeResidualRows) {
  const auto split = load_problem_file(shipped("reference_problems.json"));
  const auto whole = load_problem_file(shipped("reference_problems.json"), ProblemFileOptions{false});
  // ROSENBROCK2: 100 (x1 - x0^2)^2 + (1 - x0)^2 -> two residuals; HS071 is not a sum of squares.
  EXPECT_TRUE(split[0].objective_is_sum_of_squares);
  EXPECT_EQ(split[0].program.num_rows(RowType::kSumOfSquares), 2);
  EXPECT_EQ(split[0].program.num_rows(RowType::kCost), 0);
  EXPECT_FALSE(split[7].objective_is_sum_of_squares);
  EXPECT_EQ(split[7].program.num_rows(RowType::kCost), 1);
  ASSERT_EQ(split.size(), whole.size());
  for (std::size_t i = 0; i < split.size(); ++i) {
    SCOPED_TRACE(split[i].name);
    EXPECT_FALSE(whole[i].objective_is_sum_of_squares);
    EXPECT_EQ(whole[i].program.num_rows(RowType::kSumOfSquares), 0);
    // Same objective either way, at x0.
    ProgramAssembly a(split[i].program), b(whole[i].program);
    EXPECT_NEAR(a.cost_at(split[i].x0.data()), b.cost_at(whole[i].x0.data()), 1e-12 * std::max(1.0, std::fabs(b.cost_at(whole[i].x0.data()))));
  }
}

class ShippedProblemTest : public ::testing::TestWithParam<std::string> {};

// Every shipped problem: derivatives agree with finite differences at x0 and x*, and the
// published optimum is consistent with the formulas (f(x*) = f*, x* feasible).
TEST_P(ShippedProblemTest, DerivativesAndPublishedOptimaAreConsistent) {
  for (const TestProblem& p : load_problem_file(shipped(GetParam()))) {
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(testing::derivatives_match_finite_differences(p.program, p.x0));
    if (!p.x_star) continue;
    EXPECT_TRUE(testing::derivatives_match_finite_differences(p.program, *p.x_star));
    ProgramAssembly assembly(p.program);
    ASSERT_TRUE(p.f_star.has_value());
    // x* is published to about 10 digits; f is Lipschitz-small there.
    EXPECT_NEAR(assembly.cost_at(p.x_star->data()), *p.f_star, 1e-6 * std::max(1.0, std::fabs(*p.f_star)));
    EXPECT_LE(assembly.max_violation(p.x_star->data()), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedProblemTest, ::testing::Values("reference_problems.json", "extra_problems.json"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('_')); });

TEST(ProblemFileTest, InfeasibleProblemsCannotBeSatisfiedAtTheirLeastViolatingPoint) {
  // Independent check that the shipped infeasible problems really are infeasible: the least
  // violation is attained at a known point (derived in their source fields) and is positive.
  for (const TestProblem& p : load_problem_file(shipped("extra_problems.json"))) {
    if (p.name != "INFEASIBLE_BOX_HALFPLANE") continue;
    ProgramAssembly assembly(p.program);
    const double corner[] = {1.0, 1.0};
    EXPECT_NEAR(assembly.max_violation(corner), 1.0, 1e-12);
  }
}

TEST(ProblemFileTest, ReportsJsonSyntaxErrorsWithLineAndColumn) {
  const std::string text = "{\"problems\": [\n  {\"name\": \"P\",\n   \"n\": 2,,\n  }]}";
  const std::string message = error_of(text);
  EXPECT_EQ(message.rfind("bad.json:3:11: invalid JSON: syntax error", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

// Found by fuzzing (fuzz/fuzz_problem_file): a number that overflows a double made nlohmann's
// parser throw out_of_range (406), which escaped instead of the one-line error.
TEST(ProblemFileTest, NumberOverflowIsAnInputError) {
  try {
    parse_problem_file("{\"problems\": [{\"name\": \"p\", \"n\": 1e30810}]}", "big.json");
    ADD_FAILURE() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "big.json: invalid JSON: number overflow parsing '1e30810'");
  }
}

TEST(ProblemFileTest, ReportsFieldErrorsWithTheirPath) {
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "bounds": [[0, 1], [2, "a"]])")),
            "bad.json: problems[0].bounds[1][1]: expected a number, got the string \"a\" (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "bounds": [[0, 1], [2, 1]])")),
            "bad.json: problems[0].bounds[1]: lower bound 2 is greater than upper bound 1 (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "bounds": [[0, 1]])")),
            "bad.json: problems[0].bounds: expected an array of 2 [lower, upper] pairs, got an array [[0,1]] (problem P)");
  EXPECT_EQ(error_of(R"({"problems": [{"name": "P", "n": 2, "x0": [0], "objective": "1"}]})"),
            "bad.json: problems[0].x0: expected an array of 2 numbers (n = 2), got an array [0] (problem P)");
  EXPECT_EQ(error_of(R"({"problems": [{"name": "P", "n": 2.5, "x0": [0], "objective": "1"}]})"),
            "bad.json: problems[0].n: expected a positive integer, got 2.5 (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("constraints": [])")),
            "bad.json: problems[0]: missing required key 'objective' (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "constraints": [{"expr": "x[1]", "type": "ineq"}])")),
            "bad.json: problems[0].constraints[0].type: expected \"eq\" or \"ineq_le0\", got the string \"ineq\" (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "objectiv": "x[1]")")),
            "bad.json: problems[0].objectiv: unknown key (known: bounds, comment, constraints, f_star, feasible, n, "
            "name, objective, source, x0, x_star) (problem P)");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "feasible": false, "f_star": 1.0)")),
            "bad.json: problems[0].f_star: an infeasible problem (feasible: false) has no optimum: expected null (problem P)");
  EXPECT_EQ(error_of(R"({"problems": [{"name": "P", "n": 1, "x0": [0], "objective": "1"},
                                       {"name": "P", "n": 1, "x0": [0], "objective": "1"}]})"),
            "bad.json: problems[1].name: duplicate problem name 'P'");
  EXPECT_EQ(error_of(R"([1, 2])"), "bad.json: expected a JSON object with a \"problems\" array, got an array [1,2]");
  EXPECT_EQ(error_of(R"({"problem": []})"), "bad.json: problem: unknown key (known: comment, format, problems)");
}

TEST(ProblemFileTest, ReportsExpressionErrorsWithProblemFieldAndColumn) {
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[0]", "constraints": [{"expr": "x[0]", "type": "eq"},
                                                                          {"expr": "x[0] + (x[1]", "type": "eq"}])")),
            "bad.json: problem P: constraints[1].expr: column 13: expected ')', got end of expression");
  EXPECT_EQ(error_of(one_problem(R"("objective": "x[2]*x[0]")")),
            "bad.json: problem P: objective: column 3: x[2] is out of range: the problem has 2 variables (x[0]..x[1])");
}

TEST(ProblemFileTest, MissingFileIsAnInputErrorNamingIt) {
  try {
    load_problem_file("no/such/problems.json");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/problems.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvr::solvers
