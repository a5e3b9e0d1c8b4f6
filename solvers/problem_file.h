// Test NLPs written in a JSON file (format of data/nlp/reference_problems.json, documented in
// docs/extending.md, "Adding a solver test problem"), loaded into solvers::Program objects whose
// evaluators are parsed expressions with exact AD derivatives. Objective -> one kCost row, or,
// when it is recognizably a weighted sum of even powers (Expression::parse_sum_of_squares), one
// kSumOfSquares row per residual (so Gauss-Newton backends such as Ceres accept it); each
// constraint -> one kEquality ("eq": expr == 0) or kInequality ("ineq_le0": expr <= 0) row. Throws core::InputError naming the file and the field path (problems[3].bounds[1]), or
// line and column for JSON syntax errors.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "solvers/program.h"

namespace dvr::solvers {

struct TestProblem {
  std::string name;
  Program program;
  std::vector<double> x0;
  std::optional<double> f_star;               // known optimal objective (none if infeasible/unknown)
  std::optional<std::vector<double>> x_star;  // a known minimizer
  bool feasible = true;
  std::string source;  // where the problem and its optimum come from
  bool objective_is_sum_of_squares = false;  // the objective became kSumOfSquares rows
};

struct ProblemFileOptions {
  // Split sum-of-squares objectives into residual rows (false: always one kCost row).
  bool detect_sum_of_squares = true;
};

// Reads and parses a problem file; `path` is used in error messages as given.
std::vector<TestProblem> load_problem_file(const std::string& path, const ProblemFileOptions& options = {});
// Parses problem-file text; `file_label` names the input in error messages.
std::vector<TestProblem> parse_problem_file(const std::string& json_text, const std::string& file_label,
                                            const ProblemFileOptions& options = {});

// The shipped reference problems, relative to the repository root.
constexpr const char* kReferenceProblemFile = "data/nlp/reference_problems.json";

}  // namespace dvr::solvers
