// Small programs written directly against the Evaluator API, with analytic derivatives and known
// optima, shared by the NLopt and Ceres backend tests. Each builder returns the program together
// with its start point and (where known) the optimum.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "solvers/program.h"

namespace dvr::solvers::test_problems {

// An evaluator from a function that fills rows and, when asked, the dense row-major Jacobian over
// its local variables (the default dense sparsity).
class FunctionEvaluator : public Evaluator {
 public:
  using Fn = std::function<void(const double* x, double* rows, double* jac)>;
  FunctionEvaluator(std::string name, RowType type, int rows, std::vector<int> vars, Fn fn)
      : Evaluator(std::move(name), type, rows, std::move(vars)), fn_(std::move(fn)) {}
  void evaluate(const double* x, double* rows, double* jac) const override { fn_(x, rows, jac); }

 private:
  Fn fn_;
};

// Sum-of-squares rows x_i - target_i over `vars` (identity Jacobian): |x - target|^2.
inline void add_target_rows(Program& p, const std::string& name, const std::vector<int>& vars,
                            const std::vector<double>& target) {
  const int n = static_cast<int>(vars.size());
  p.emplace<FunctionEvaluator>(name, RowType::kSumOfSquares, n, vars, [n, target](const double* x, double* r, double* j) {
    for (int i = 0; i < n; ++i) r[i] = x[i] - target[static_cast<std::size_t>(i)];
    if (j) {
      for (int k = 0; k < n * n; ++k) j[k] = k % (n + 1) == 0 ? 1.0 : 0.0;
    }
  });
}

struct TestProgram {
  Program program;
  std::vector<double> x0;
  double f_star = 0.0;
  std::vector<double> x_star;
};

// Hock-Schittkowski 71: min x0 x3 (x0 + x1 + x2) + x2  s.t.  x0 x1 x2 x3 >= 25,
// sum x_i^2 = 40, 1 <= x <= 5; x0 = (1, 5, 5, 1). The objective is one scalar cost row.
inline TestProgram hs071() {
  TestProgram t{Program("hs071"), {1, 5, 5, 1}, 17.0140173, {1.0, 4.7429996, 3.8211500, 1.3794083}};
  t.program.add_variables("x", 4, 1.0, 5.0);
  t.program.emplace<FunctionEvaluator>("objective", RowType::kCost, 1, std::vector<int>{0, 1, 2, 3},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
                                         if (j) {
                                           j[0] = x[3] * (2 * x[0] + x[1] + x[2]);
                                           j[1] = x[0] * x[3];
                                           j[2] = x[0] * x[3] + 1;
                                           j[3] = x[0] * (x[0] + x[1] + x[2]);
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("product>=25", RowType::kInequality, 1, std::vector<int>{0, 1, 2, 3},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = 25.0 - x[0] * x[1] * x[2] * x[3];
                                         if (j) {
                                           j[0] = -x[1] * x[2] * x[3];
                                           j[1] = -x[0] * x[2] * x[3];
                                           j[2] = -x[0] * x[1] * x[3];
                                           j[3] = -x[0] * x[1] * x[2];
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("sphere=40", RowType::kEquality, 1, std::vector<int>{0, 1, 2, 3},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;
                                         if (j) {
                                           for (int i = 0; i < 4; ++i) j[i] = 2 * x[i];
                                         }
                                       });
  return t;
}

// HS071's constraints with a sum-of-squares objective ||x - c||^2, c = (1, 2, 3, 4): the optimum is
// the projection of c onto the sphere of radius sqrt(40), x* = sqrt(40/30) c, where the product
// constraint is inactive (x0 x1 x2 x3 = 24 * 16/9 > 25) and the bounds too. f* = (sqrt 40 - sqrt 30)^2.
inline TestProgram hs071_sum_of_squares() {
  const double s = std::sqrt(40.0 / 30.0);
  TestProgram t{Program("hs071_sos"), {1, 5, 5, 1}, std::pow(std::sqrt(40.0) - std::sqrt(30.0), 2),
                {s, 2 * s, 3 * s, 4 * s}};
  t.program.add_variables("x", 4, 1.0, 5.0);
  t.program.emplace<FunctionEvaluator>("distance", RowType::kSumOfSquares, 4, std::vector<int>{0, 1, 2, 3},
                                       [](const double* x, double* r, double* j) {
                                         for (int i = 0; i < 4; ++i) r[i] = x[i] - (i + 1);
                                         if (j) {
                                           for (int k = 0; k < 16; ++k) j[k] = (k % 5 == 0) ? 1.0 : 0.0;
                                         }
                                       });
  Program& p = t.program;
  p.emplace<FunctionEvaluator>("product>=25", RowType::kInequality, 1, std::vector<int>{0, 1, 2, 3},
                               [](const double* x, double* r, double* j) {
                                 r[0] = 25.0 - x[0] * x[1] * x[2] * x[3];
                                 if (j) {
                                   j[0] = -x[1] * x[2] * x[3];
                                   j[1] = -x[0] * x[2] * x[3];
                                   j[2] = -x[0] * x[1] * x[3];
                                   j[3] = -x[0] * x[1] * x[2];
                                 }
                               });
  p.emplace<FunctionEvaluator>("sphere=40", RowType::kEquality, 1, std::vector<int>{0, 1, 2, 3},
                               [](const double* x, double* r, double* j) {
                                 r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;
                                 if (j) {
                                   for (int i = 0; i < 4; ++i) j[i] = 2 * x[i];
                                 }
                               });
  return t;
}

// Rosenbrock's chained function as sum-of-squares rows 10 (x_{i+1} - x_i^2) and 1 - x_i, one
// evaluator per consecutive pair (sparse structure); optimum x = 1, f = 0. Start -1.2, 1, -1.2, ...
inline TestProgram chained_rosenbrock(int n) {
  TestProgram t{Program("chained_rosenbrock"), {}, 0.0, std::vector<double>(static_cast<std::size_t>(n), 1.0)};
  t.program.add_variables("x", n);
  for (int i = 0; i < n; ++i) t.x0.push_back(i % 2 == 0 ? -1.2 : 1.0);
  for (int i = 0; i + 1 < n; ++i) {
    t.program.emplace<FunctionEvaluator>("rosenbrock[" + std::to_string(i) + "]", RowType::kSumOfSquares, 2,
                                         std::vector<int>{i, i + 1}, [](const double* x, double* r, double* j) {
                                           r[0] = 10.0 * (x[1] - x[0] * x[0]);
                                           r[1] = 1.0 - x[0];
                                           if (j) {
                                             j[0] = -20.0 * x[0];
                                             j[1] = 10.0;
                                             j[2] = -1.0;
                                             j[3] = 0.0;
                                           }
                                         });
  }
  return t;
}

// min (x0 - 2)^2 + (x1 + 1)^2 over [0, 1]^2: both bounds active, x* = (1, 0), f* = 2.
inline TestProgram bound_active() {
  TestProgram t{Program("bound_active"), {0.5, 0.5}, 2.0, {1.0, 0.0}};
  t.program.add_variables("x", 2, 0.0, 1.0);
  t.program.emplace<FunctionEvaluator>("target", RowType::kSumOfSquares, 2, std::vector<int>{0, 1},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] - 2.0;
                                         r[1] = x[1] + 1.0;
                                         if (j) {
                                           j[0] = 1;
                                           j[1] = 0;
                                           j[2] = 0;
                                           j[3] = 1;
                                         }
                                       });
  return t;
}

// min (x0 - 2)^2 + (x1 - 2)^2 + (x2 - 3)^2  s.t.  x0 + x1 <= 2, x2 <= 1 (a bound):
// x* = (1, 1, 1), f* = 1 + 1 + 4 = 6 with the inequality (multiplier 2) and the bound active.
inline TestProgram active_inequality() {
  TestProgram t{Program("active_inequality"), {0.0, 0.0, 0.0}, 6.0, {1.0, 1.0, 1.0}};
  t.program.add_variables("x", 3);
  t.program.set_bounds(2, -kInf, 1.0);
  t.program.emplace<FunctionEvaluator>("target", RowType::kSumOfSquares, 3, std::vector<int>{0, 1, 2},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] - 2.0;
                                         r[1] = x[1] - 2.0;
                                         r[2] = x[2] - 3.0;
                                         if (j) {
                                           for (int k = 0; k < 9; ++k) j[k] = (k % 4 == 0) ? 1.0 : 0.0;
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("x0+x1<=2", RowType::kInequality, 1, std::vector<int>{0, 1},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] + x[1] - 2.0;
                                         if (j) {
                                           j[0] = 1;
                                           j[1] = 1;
                                         }
                                       });
  return t;
}

// HS035 as one scalar cost row: min 9 - 8x0 - 6x1 - 4x2 + 2x0^2 + 2x1^2 + x2^2 + 2x0x1 + 2x0x2
// s.t. x0 + x1 + 2x2 <= 3, x >= 0; x* = (4/3, 7/9, 4/9), f* = 1/9. Inequalities only.
inline TestProgram hs035() {
  TestProgram t{Program("hs035"), {0.5, 0.5, 0.5}, 1.0 / 9.0, {4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0}};
  t.program.add_variables("x", 3, 0.0, kInf);
  t.program.emplace<FunctionEvaluator>(
      "objective", RowType::kCost, 1, std::vector<int>{0, 1, 2}, [](const double* x, double* r, double* j) {
        r[0] = 9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] * x[0] + 2 * x[1] * x[1] + x[2] * x[2] +
               2 * x[0] * x[1] + 2 * x[0] * x[2];
        if (j) {
          j[0] = -8 + 4 * x[0] + 2 * x[1] + 2 * x[2];
          j[1] = -6 + 4 * x[1] + 2 * x[0];
          j[2] = -4 + 2 * x[2] + 2 * x[0];
        }
      });
  t.program.emplace<FunctionEvaluator>("sum<=3", RowType::kInequality, 1, std::vector<int>{0, 1, 2},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] + x[1] + 2 * x[2] - 3;
                                         if (j) {
                                           j[0] = 1;
                                           j[1] = 1;
                                           j[2] = 2;
                                         }
                                       });
  return t;
}

// Hock-Schittkowski 37: min -x0 x1 x2  s.t.  0 <= x0 + 2 x1 + 2 x2 <= 72 (two inequality rows),
// 0 <= x <= 42; x* = (24, 12, 12), f* = -3456. The start (10, 10, 10) is feasible and not
// stationary (gradient -(100, 100, 100), no active row or bound). Scalar cost row.
inline TestProgram hs037() {
  TestProgram t{Program("hs037"), {10, 10, 10}, -3456.0, {24, 12, 12}};
  t.program.add_variables("x", 3, 0.0, 42.0);
  t.program.emplace<FunctionEvaluator>("objective", RowType::kCost, 1, std::vector<int>{0, 1, 2},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = -x[0] * x[1] * x[2];
                                         if (j) {
                                           j[0] = -x[1] * x[2];
                                           j[1] = -x[0] * x[2];
                                           j[2] = -x[0] * x[1];
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("0<=sum<=72", RowType::kInequality, 2, std::vector<int>{0, 1, 2},
                                       [](const double* x, double* r, double* j) {
                                         const double sum = x[0] + 2 * x[1] + 2 * x[2];
                                         r[0] = sum - 72;
                                         r[1] = -sum;
                                         if (j) {
                                           const double d[] = {1, 2, 2, -1, -2, -2};
                                           for (int k = 0; k < 6; ++k) j[k] = d[k];
                                         }
                                       });
  return t;
}

// Infeasible: the unit disc x0^2 + x1^2 <= 1 and the half-plane x0 + x1 >= 3 do not meet.
// `equalities` turns both into equalities (circle and line, also disjoint). Objective
// (x0 - 0.5)^2 + (x1 - 0.5)^2 as sum of squares.
inline TestProgram infeasible(bool equalities) {
  TestProgram t{Program(equalities ? "infeasible_eq" : "infeasible_ineq"), {0.2, 0.1}, 0.0, {}};
  t.program.add_variables("x", 2, -10.0, 10.0);
  const RowType type = equalities ? RowType::kEquality : RowType::kInequality;
  t.program.emplace<FunctionEvaluator>("target", RowType::kSumOfSquares, 2, std::vector<int>{0, 1},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] - 0.5;
                                         r[1] = x[1] - 0.5;
                                         if (j) {
                                           j[0] = 1;
                                           j[1] = 0;
                                           j[2] = 0;
                                           j[3] = 1;
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("disc", type, 1, std::vector<int>{0, 1},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
                                         if (j) {
                                           j[0] = 2 * x[0];
                                           j[1] = 2 * x[1];
                                         }
                                       });
  t.program.emplace<FunctionEvaluator>("x0+x1>=3", type, 1, std::vector<int>{0, 1},
                                       [](const double* x, double* r, double* j) {
                                         r[0] = 3.0 - x[0] - x[1];
                                         if (j) {
                                           j[0] = -1;
                                           j[1] = -1;
                                         }
                                       });
  return t;
}

}  // namespace dvr::solvers::test_problems
