// Finite-difference checks of an Evaluator's derivatives, for tests of every evaluator (solver
// test problems, motion features, kinematics). Central differences with a step relative to |x|;
// an entry passes when |analytic - numeric| <= absolute_tolerance + relative_tolerance *
// max(|analytic|, |numeric|). Entries outside the declared sparsity count as analytic zeros, so a
// missing sparsity entry is caught too. Points are LOCAL to the evaluator (its variables(), in
// order). Nothing throws: problems (wrong sizes, duplicate or out-of-range sparsity, non-finite
// values) are reported as failures.
//
//   EXPECT_TRUE(dvr::testing::jacobian_matches_finite_differences(evaluator, {0.3, -1.2}));
//   EXPECT_TRUE(dvr::testing::derivatives_match_finite_differences(program, x));  // all evaluators
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solvers/program.h"

namespace dvr::testing {

struct DerivativeCheckOptions {
  double step = 1e-6;  // h_j = step * max(1, |x_j|)
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-6;
};

struct DerivativeCheckReport {
  bool ok = true;
  // Worst entry: error ratio |analytic - numeric| / allowed (ok iff <= 1), its row and local
  // column (Jacobian: row of the evaluator; Hessian: (r, c) with r >= c), values, and whether it
  // lies outside the declared sparsity.
  double worst_ratio = 0.0;
  int worst_row = -1;
  int worst_col = -1;
  double analytic = 0.0;
  double numeric = 0.0;
  bool outside_sparsity = false;
  int entries_checked = 0;  // dense entries compared (declared or not)
  std::string message;      // one line: "evaluator 'e': J(1, 0): analytic 3 vs numeric 2.5 ..."
};

// Jacobian of `evaluator` at x_local against central differences of its rows.
DerivativeCheckReport check_jacobian(const solvers::Evaluator& evaluator, const std::vector<double>& x_local,
                                     const DerivativeCheckOptions& options = {});

// Supplied Hessian sum_i weights[i] d^2 row_i / dx^2 (lower triangle at hessian_sparsity())
// against central differences of the analytic Jacobian, weighted the same way. Requires
// evaluator.has_hessian() (reported as a failure otherwise) and num_rows() weights.
DerivativeCheckReport check_hessian(const solvers::Evaluator& evaluator, const std::vector<double>& x_local,
                                    const std::vector<double>& weights, const DerivativeCheckOptions& options = {});

// GoogleTest wrappers: success, or failure carrying the report's message.
::testing::AssertionResult jacobian_matches_finite_differences(const solvers::Evaluator& evaluator,
                                                               const std::vector<double>& x_local,
                                                               const DerivativeCheckOptions& options = {});
::testing::AssertionResult hessian_matches_finite_differences(const solvers::Evaluator& evaluator,
                                                              const std::vector<double>& x_local,
                                                              const std::vector<double>& weights,
                                                              const DerivativeCheckOptions& options = {});
// Every evaluator of `program` at the global point x (num_variables() values): its Jacobian,
// and its Hessian when supplied (weights 1, 1.25, 1.5, ... so that rows are told apart).
::testing::AssertionResult derivatives_match_finite_differences(const solvers::Program& program,
                                                                const std::vector<double>& x,
                                                                const DerivativeCheckOptions& options = {});

}  // namespace dvr::testing
