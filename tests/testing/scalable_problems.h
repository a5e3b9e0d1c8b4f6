// Scalable sparse test programs with known optima, written against the Evaluator API, shared by
// the solver tests and bench/solvers. Header-only (no GoogleTest dependency).
//   chained Rosenbrock:  f = sum_{i<n-1} 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2  as 2(n-1)
//                        sum-of-squares rows; f* = 0 at x* = 1 (start 0.5).
//   banded equality:     min sum_i (x_i - t_i)^2  s.t.  g_i = x_i^3 + x_{i+1}^2 + x_{i+2} - 3 = 0
//                        (i < n-2), with t = 1 + J(1)^T lambda / 2 for lambda_i = 0.1 so that
//                        x* = 1 is a strict local minimizer (KKT holds, Lagrangian Hessian
//                        2 I + diag(0.6, 0.2) terms is positive definite): f* = |J^T lambda|^2 / 4.
// Preconditions: n >= 2 (Rosenbrock), n >= 3 (banded).
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "solvers/program.h"

namespace dvr::testing {

// Rows r_2i = 10 (x_{i+1} - x_i^2), r_2i+1 = 1 - x_i over all n variables, sparse Jacobian.
class ChainedRosenbrockRows : public solvers::Evaluator {
 public:
  ChainedRosenbrockRows(int first_variable, int n)
      : Evaluator("chained_rosenbrock", solvers::RowType::kSumOfSquares, 2 * (n - 1), range(first_variable, n)),
        n_(n) {}
  std::vector<solvers::SparsityEntry> jacobian_sparsity() const override {
    std::vector<solvers::SparsityEntry> s;
    for (int i = 0; i + 1 < n_; ++i) {
      s.push_back({2 * i, i});
      s.push_back({2 * i, i + 1});
      s.push_back({2 * i + 1, i});
    }
    return s;
  }
  void evaluate(const double* x, double* rows, double* jac) const override {
    for (int i = 0; i + 1 < n_; ++i) {
      rows[2 * i] = 10.0 * (x[i + 1] - x[i] * x[i]);
      rows[2 * i + 1] = 1.0 - x[i];
      if (jac) {
        jac[3 * i] = -20.0 * x[i];
        jac[3 * i + 1] = 10.0;
        jac[3 * i + 2] = -1.0;
      }
    }
  }
  // Residual curvature: only r_2i is nonlinear, d2 r_2i / dx_i^2 = -20.
  bool has_hessian() const override { return true; }
  std::vector<solvers::SparsityEntry> hessian_sparsity() const override {
    std::vector<solvers::SparsityEntry> s;
    for (int i = 0; i + 1 < n_; ++i) s.push_back({i, i});
    return s;
  }
  void hessian(const double*, const double* w, double* values) const override {
    for (int i = 0; i + 1 < n_; ++i) values[i] = -20.0 * w[2 * i];
  }
  std::string row_label(int row) const override { return "rosenbrock[" + std::to_string(row) + "]"; }

  static std::vector<int> range(int first, int n) {
    std::vector<int> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = first + i;
    return v;
  }

 private:
  int n_;
};

// Without the residual-curvature Hessian, the assembly uses pure Gauss-Newton.
class ChainedRosenbrockRowsGaussNewton : public ChainedRosenbrockRows {
 public:
  using ChainedRosenbrockRows::ChainedRosenbrockRows;
  bool has_hessian() const override { return false; }
};

// g_i = x_i^3 + x_{i+1}^2 + x_{i+2} - 3 for i < n - 2, with its exact Hessian.
class BandedConstraintRows : public solvers::Evaluator {
 public:
  explicit BandedConstraintRows(int n)
      : Evaluator("band", solvers::RowType::kEquality, n - 2, ChainedRosenbrockRows::range(0, n)), n_(n) {}
  std::vector<solvers::SparsityEntry> jacobian_sparsity() const override {
    std::vector<solvers::SparsityEntry> s;
    for (int i = 0; i + 2 < n_; ++i) {
      for (int k = 0; k < 3; ++k) s.push_back({i, i + k});
    }
    return s;
  }
  void evaluate(const double* x, double* rows, double* jac) const override {
    for (int i = 0; i + 2 < n_; ++i) {
      rows[i] = x[i] * x[i] * x[i] + x[i + 1] * x[i + 1] + x[i + 2] - 3.0;
      if (jac) {
        jac[3 * i] = 3.0 * x[i] * x[i];
        jac[3 * i + 1] = 2.0 * x[i + 1];
        jac[3 * i + 2] = 1.0;
      }
    }
  }
  bool has_hessian() const override { return true; }
  std::vector<solvers::SparsityEntry> hessian_sparsity() const override {
    std::vector<solvers::SparsityEntry> s;
    for (int i = 0; i < n_ - 1; ++i) s.push_back({i, i});  // x_{n-1} enters linearly only
    return s;
  }
  void hessian(const double* x, const double* w, double* values) const override {
    for (int i = 0; i < n_ - 1; ++i) values[i] = 0.0;
    for (int i = 0; i + 2 < n_; ++i) {
      values[i] += 6.0 * x[i] * w[i];
      values[i + 1] += 2.0 * w[i];
    }
  }
  std::string row_label(int row) const override { return "band[" + std::to_string(row) + "]"; }

 private:
  int n_;
};

// Rows x_i - t_i (sum of squares).
class ShiftRows : public solvers::Evaluator {
 public:
  explicit ShiftRows(std::vector<double> targets)
      : Evaluator("shift", solvers::RowType::kSumOfSquares, static_cast<int>(targets.size()),
                  ChainedRosenbrockRows::range(0, static_cast<int>(targets.size()))),
        t_(std::move(targets)) {}
  std::vector<solvers::SparsityEntry> jacobian_sparsity() const override {
    std::vector<solvers::SparsityEntry> s;
    for (int i = 0; i < num_rows(); ++i) s.push_back({i, i});
    return s;
  }
  void evaluate(const double* x, double* rows, double* jac) const override {
    for (int i = 0; i < num_rows(); ++i) {
      rows[i] = x[i] - t_[static_cast<std::size_t>(i)];
      if (jac) jac[i] = 1.0;
    }
  }
  bool has_hessian() const override { return true; }  // linear rows: zero curvature
  std::vector<solvers::SparsityEntry> hessian_sparsity() const override { return {}; }
  void hessian(const double*, const double*, double*) const override {}

 private:
  std::vector<double> t_;
};

struct ScalableProblem {
  solvers::Program program;
  std::vector<double> x0;
  double f_star = 0.0;
  std::vector<double> x_star;
};

// `gauss_newton_only`: omit the residual curvature (pure 2 J^T J Hessian).
inline ScalableProblem chained_rosenbrock(int n, bool gauss_newton_only = false) {
  DVR_DEMAND(n >= 2, "chained Rosenbrock needs n >= 2, got " << n);
  ScalableProblem p{solvers::Program("chained_rosenbrock_" + std::to_string(n)), {}, 0.0, {}};
  p.program.add_variables("x", n);
  if (gauss_newton_only) {
    p.program.emplace<ChainedRosenbrockRowsGaussNewton>(0, n);
  } else {
    p.program.emplace<ChainedRosenbrockRows>(0, n);
  }
  // x0 = 0.5: Ipopt needs the same number of iterations for every n, so times show the cost of
  // an iteration. (-1.2, 1, ...) leads to the local minimum f ~ 3.98662 near x_0 = -1 for
  // n >= 4; GENROSE's x_i = i / (n + 1) needs O(n) iterations (walking the curved valley).
  p.x0.assign(static_cast<std::size_t>(n), 0.5);
  p.x_star.assign(static_cast<std::size_t>(n), 1.0);
  return p;
}

inline ScalableProblem banded_equality(int n) {
  DVR_DEMAND(n >= 3, "banded problem needs n >= 3, got " << n);
  constexpr double kLambda = 0.1;
  // J(1) rows: (3, 2, 1) at columns (i, i+1, i+2); (J^T lambda)_j = lambda * sum of the
  // coefficients that column j receives.
  std::vector<double> jt_lambda(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i + 2 < n; ++i) {
    jt_lambda[static_cast<std::size_t>(i)] += 3.0 * kLambda;
    jt_lambda[static_cast<std::size_t>(i + 1)] += 2.0 * kLambda;
    jt_lambda[static_cast<std::size_t>(i + 2)] += 1.0 * kLambda;
  }
  std::vector<double> targets(static_cast<std::size_t>(n));
  double f_star = 0.0;
  for (int j = 0; j < n; ++j) {
    targets[static_cast<std::size_t>(j)] = 1.0 + 0.5 * jt_lambda[static_cast<std::size_t>(j)];
    f_star += 0.25 * jt_lambda[static_cast<std::size_t>(j)] * jt_lambda[static_cast<std::size_t>(j)];
  }
  ScalableProblem p{solvers::Program("banded_equality_" + std::to_string(n)), {}, f_star, {}};
  p.program.add_variables("x", n);
  p.program.emplace<ShiftRows>(targets);
  p.program.emplace<BandedConstraintRows>(n);
  p.x0.assign(static_cast<std::size_t>(n), 0.5);
  p.x_star.assign(static_cast<std::size_t>(n), 1.0);
  return p;
}

}  // namespace dvr::testing
