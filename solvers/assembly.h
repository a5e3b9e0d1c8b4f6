// Stacks the evaluators of a Program into the global quantities backends need: objective and
// gradient, constraint vector (equalities first, then inequalities) with its sparse Jacobian,
// the sum-of-squares residual vector with its Jacobian, and a Lagrangian Hessian (Gauss-Newton
// 2 J^T J from the sum-of-squares rows plus evaluator-supplied second derivatives), together
// with the shared post-solve checks (feasibility, first-order stationarity). All structures are
// built once at construction; the evaluation calls allocate nothing (the post-solve checks,
// which run once per solve, do). Not thread-safe (one assembly per solve).
#pragma once

#include <array>
#include <exception>
#include <vector>

#include "solvers/program.h"
#include "solvers/solver.h"

namespace dvr::solvers {

class ProgramAssembly {
 public:
  explicit ProgramAssembly(const Program& program);

  const Program& program() const { return program_; }
  int num_variables() const { return n_; }
  int num_equalities() const { return m_eq_; }
  int num_inequalities() const { return m_ineq_; }
  int num_constraints() const { return m_eq_ + m_ineq_; }
  int num_residuals() const { return m_sos_; }
  bool has_cost_rows() const { return has_cost_; }

  // Triplet structure (global row, global column) of the constraint Jacobian, the residual
  // Jacobian and the lower triangle (row >= col) of the Lagrangian Hessian.
  const std::vector<int>& constraint_jacobian_rows() const { return cj_rows_; }
  const std::vector<int>& constraint_jacobian_cols() const { return cj_cols_; }
  const std::vector<int>& residual_jacobian_rows() const { return rj_rows_; }
  const std::vector<int>& residual_jacobian_cols() const { return rj_cols_; }
  const std::vector<int>& hessian_rows() const { return h_rows_; }
  const std::vector<int>& hessian_cols() const { return h_cols_; }

  // Evaluates every evaluator at x (n values) unless the cached point equals x and the cache
  // already holds what is asked (`with_jacobian`). Returns true when evaluators were run.
  bool evaluate(const double* x, bool with_jacobian);

  // Accessors for the point of the last evaluate(); the Jacobian ones need with_jacobian.
  double objective() const;                      // sum of cost rows + sum of squared residuals
  void gradient(double* grad) const;             // n values
  void constraints(double* g) const;             // num_constraints() values
  void constraint_jacobian(double* values) const;  // constraint_jacobian_rows().size() values
  void residuals(double* r) const;               // num_residuals() values
  void residual_jacobian(double* values) const;  // residual_jacobian_rows().size() values
  // Lagrangian Hessian  objective_factor * H_f + sum_i multipliers[i] * H_gi  at the last point
  // (evaluated with Jacobians), where H_f uses 2 J^T J for the residuals and evaluator-supplied
  // Hessians where present. `multipliers` has num_constraints() values (may be null if m = 0).
  void hessian(double objective_factor, const double* multipliers, double* values);
  // Whether every cost and constraint evaluator supplies second derivatives (then hessian() is
  // exact up to the Gauss-Newton term; otherwise it omits their curvature).
  bool hessian_complete() const { return hessian_complete_; }

  // Shared feasibility re-check at x: equalities |g|, inequalities max(g, 0), bounds.
  double max_violation(const double* x);
  std::vector<Violation> violations(const double* x, double tolerance);
  // Objective at x (evaluates).
  double cost_at(const double* x);

  // Shared first-order check at x (evaluates with Jacobians): the projected gradient of the
  // Lagrangian with least-squares multiplier estimates, relative to the gradients it balances.
  // Active set: every equality, each inequality with g >= -active_tolerance, each bound within
  // active_tolerance of x (a variable with equal bounds is a constant). The multipliers of the
  // active rows minimise |grad f + J^T lambda| over the variables not held by an active bound
  // (sparse normal equations); an active inequality with lambda < 0 and a bound whose multiplier
  // would have the wrong sign are released and the estimate repeated (a few passes). With the
  // final estimate, inequality multipliers clipped at 0, r = grad f + J^T lambda:
  //   measure = max_i |P(r)_i| / max(1, |grad f|_inf, max_k |lambda_k| |J_k|_inf),
  // where P keeps r_i of a free variable, min(r_i, 0) at a lower bound, max(r_i, 0) at an upper
  // bound, 0 for a constant. 0 at a KKT point (up to round-off), about 1 where nothing balances
  // the objective gradient (e.g. an interior non-stationary point). Any multipliers give an
  // upper bound of the best attainable measure, so the estimate never makes a point look more
  // stationary than it is.
  double stationarity(const double* x, double active_tolerance);

  int evaluation_count() const { return evaluations_; }
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }
  // Moves every variable of x (num_variables() values) onto its bounds where it lies outside.
  void clamp_to_bounds(std::vector<double>& x) const;

 private:
  struct Block {
    const Evaluator* evaluator;
    RowType type;
    int row_offset;        // into its type's global row range (constraints: eq then ineq)
    int jac_offset;        // into the constraint or residual Jacobian values (or -1 for cost)
    std::vector<int> vars;
    std::vector<SparsityEntry> sparsity;
    std::vector<double> x_local, rows, jac;
    // Gauss-Newton pairs for residual blocks: (jac index a, jac index b, hessian index).
    std::vector<std::array<int, 3>> gn_pairs;
    // Supplied Hessian entries mapped to global Hessian indices.
    std::vector<int> hess_index;
    std::vector<double> hess_values, hess_weights;
  };
  const Program& program_;
  int n_ = 0, m_eq_ = 0, m_ineq_ = 0, m_sos_ = 0;
  bool has_cost_ = false;
  bool hessian_complete_ = true;
  std::vector<Block> blocks_;
  std::vector<int> cj_rows_, cj_cols_, rj_rows_, rj_cols_, h_rows_, h_cols_;
  std::vector<double> lower_, upper_;
  std::vector<double> cached_x_;
  bool cache_valid_ = false;
  bool cache_has_jacobian_ = false;
  int evaluations_ = 0;
};

// The backends' shared policy for an exception an evaluator threw during a solve (captured
// with std::current_exception in the backend's callback): a core::InternalError (a broken
// precondition, i.e. a programming error) is rethrown to the caller; any other exception ends
// the solve with Status::kSolverError and its message, like a numerical failure.
void apply_evaluator_exception(const std::exception_ptr& error, const std::string& solver_id, Result& result);

// Fills the common fields of a Result from the final point: x, cost, max_violation,
// violations (with options.feasibility_tolerance), and re-checks a backend's "success": a
// violation above options.feasibility_tolerance makes it kInfeasible; at a feasible point,
// stationarity(x, options.feasibility_tolerance) is stored in result.stationarity and above
// options.stationarity_tolerance makes it kNotStationary (the backend stopped early: a feasible
// point, not a certified optimum). Other statuses are kept as the backend set them. An
// evaluator exception at the final point follows apply_evaluator_exception's policy
// (InternalError propagates, else kSolverError).
void finalize_result(ProgramAssembly& assembly, const std::vector<double>& x, const Options& options,
                     Result& result);

}  // namespace dvr::solvers
