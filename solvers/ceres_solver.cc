// ceres/auglag: an augmented-Lagrangian outer loop around Ceres 2.1's bounded trust-region
// least-squares solver.
//
// Structure: every program variable is its own Ceres parameter block of size 1 (bounds through
// SetParameterLower/UpperBound), and every evaluator becomes one residual block over the blocks
// of its own variables, so Ceres sees the program's sparsity and can use a sparse linear solver.
// Within an evaluator the Jacobian is handed over dense (its declared sparsity is scattered).
//
// Residuals (Ceres minimizes 1/2 ||F||^2, so every row is scaled to make that equal to the
// augmented Lagrangian of f = sum r^2, whose multipliers are then the program's own):
//   sum-of-squares row r:   sqrt(2) r
//   equality row g:         sqrt(mu) (g + lambda / mu)
//   inequality row h <= 0:  sqrt(mu) max(0, h + lambda / mu)
// Between inner solves: lambda <- lambda + mu g, lambda_ineq <- max(0, lambda + mu h); mu grows by
// `penalty_growth` when the complementarity-aware violation V = max(|g|, |max(h, -lambda/mu)|)
// did not fall below `violation_decrease` times its previous value.
//
// Stopping: success when the inner solve converged and V <= feasibility_tolerance (V bounds the
// true violation); kInfeasible when mu is at `max_penalty` and V stalls above the tolerance;
// kIterationLimit when the total of inner trust-region iterations reaches max_iterations or the
// outer loop reaches `max_outer_iterations`; kTimeLimit from the wall-clock budget, which each
// inner solve receives as max_solver_time_in_seconds and which is checked between outer
// iterations.
//
// Scalar cost rows (RowType::kCost) cannot be least-squares residuals without knowing a lower
// bound of the cost, so programs with them are refused with kUnsupported.
#include <ceres/ceres.h>
#include <ceres/version.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/stopwatch.h"
#include "solvers/assembly.h"
#include "solvers/backend_options.h"
#include "solvers/backends.h"

namespace dvr::solvers {
namespace {

constexpr const char* kId = "ceres/auglag";

struct PenaltyState {
  double mu = 10.0;
  // First exception thrown by an evaluator inside Ceres (Evaluate then reports failure).
  std::exception_ptr error;
  std::string error_message;
};

// One evaluator as one residual block. Scratch buffers are per block: Ceres evaluates a residual
// block from one thread at a time, so they need no locking.
class EvaluatorCost : public ceres::CostFunction {
 public:
  EvaluatorCost(const Evaluator& evaluator, std::vector<int> block_of_local, int num_blocks, PenaltyState* state)
      : evaluator_(evaluator),
        type_(evaluator.row_type()),
        block_of_local_(std::move(block_of_local)),
        sparsity_(evaluator.jacobian_sparsity()),
        state_(state),
        x_local_(static_cast<std::size_t>(evaluator.num_local_variables())),
        rows_(static_cast<std::size_t>(evaluator.num_rows())),
        jac_(sparsity_.size()),
        row_scale_(static_cast<std::size_t>(evaluator.num_rows())),
        lambda_(static_cast<std::size_t>(evaluator.num_rows()), 0.0) {
    set_num_residuals(evaluator.num_rows());
    mutable_parameter_block_sizes()->assign(static_cast<std::size_t>(num_blocks), 1);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (std::size_t j = 0; j < x_local_.size(); ++j) x_local_[j] = parameters[block_of_local_[j]][0];
    try {
      evaluator_.evaluate(x_local_.data(), rows_.data(), jacobians ? jac_.data() : nullptr);
    } catch (...) {
      if (!state_->error) {
        state_->error = std::current_exception();
        try {
          throw;
        } catch (const std::exception& e) {
          state_->error_message = e.what();
        } catch (...) {
          state_->error_message = "unknown exception";
        }
      }
      return false;
    }
    const int m = num_residuals();
    const double mu = state_->mu;
    const double s = type_ == RowType::kSumOfSquares ? std::sqrt(2.0) : std::sqrt(mu);
    for (int r = 0; r < m; ++r) {
      double scale = s;
      switch (type_) {
        case RowType::kSumOfSquares:
          residuals[r] = s * rows_[r];
          break;
        case RowType::kEquality:
          residuals[r] = s * (rows_[r] + lambda_[r] / mu);
          break;
        case RowType::kInequality: {
          const double t = rows_[r] + lambda_[r] / mu;
          residuals[r] = t > 0 ? s * t : 0.0;
          if (t <= 0) scale = 0.0;
          break;
        }
        case RowType::kCost:
          return false;  // refused before the solve
      }
      if (!std::isfinite(residuals[r])) return false;
      row_scale_[r] = scale;
    }
    if (jacobians) {
      const int blocks = static_cast<int>(parameter_block_sizes().size());
      for (int u = 0; u < blocks; ++u) {
        if (jacobians[u]) std::fill(jacobians[u], jacobians[u] + m, 0.0);
      }
      for (std::size_t k = 0; k < sparsity_.size(); ++k) {
        const auto [r, c] = sparsity_[k];
        double* column = jacobians[block_of_local_[c]];
        if (column) column[r] += row_scale_[r] * jac_[k];
      }
      for (int u = 0; u < blocks; ++u) {
        if (!jacobians[u]) continue;
        for (int r = 0; r < m; ++r) {
          if (!std::isfinite(jacobians[u][r])) return false;
        }
      }
    }
    return true;
  }

  // Multiplier update at the global point x; returns this block's V (see the file comment).
  double update_multipliers(const std::vector<double>& x) {
    const std::vector<int>& vars = evaluator_.variables();
    for (std::size_t j = 0; j < vars.size(); ++j) x_local_[j] = x[static_cast<std::size_t>(vars[j])];
    evaluator_.evaluate(x_local_.data(), rows_.data(), nullptr);
    const double mu = state_->mu;
    double v = 0.0;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const double g = rows_[r];
      if (!std::isfinite(g)) return HUGE_VAL;
      if (type_ == RowType::kEquality) {
        v = std::max(v, std::abs(g));
        lambda_[r] = std::clamp(lambda_[r] + mu * g, -kMaxMultiplier, kMaxMultiplier);
      } else {
        v = std::max(v, std::abs(std::max(g, -lambda_[r] / mu)));
        lambda_[r] = std::min(std::max(0.0, lambda_[r] + mu * g), kMaxMultiplier);
      }
    }
    return v;
  }

  RowType type() const { return type_; }

 private:
  static constexpr double kMaxMultiplier = 1e20;
  const Evaluator& evaluator_;
  RowType type_;
  std::vector<int> block_of_local_;
  std::vector<SparsityEntry> sparsity_;
  PenaltyState* state_;
  mutable std::vector<double> x_local_, rows_, jac_, row_scale_;
  std::vector<double> lambda_;
};

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

class CeresAuglagSolver : public Solver {
 public:
  std::string id() const override { return kId; }
  std::string version() const override { return std::string("Ceres ") + CERES_VERSION_STRING; }
  Capabilities capabilities() const override {
    Capabilities c;
    c.equalities = true;
    c.inequalities = true;
    c.bounds = true;
    c.needs_gradients = true;
    c.exploits_sum_of_squares = true;
    c.notes =
        "augmented Lagrangian around Ceres' trust-region least squares; the objective must be sum-of-squares rows "
        "(refuses scalar cost rows)";
    return c;
  }
  Result solve(const Program& program, const std::vector<double>& x0, const Options& options) override;
};

const std::vector<std::string> kKnownOptions = {
    "function_tolerance", "gradient_tolerance", "initial_penalty",      "linear_solver",
    "max_outer_iterations", "max_penalty",      "num_threads",          "parameter_tolerance",
    "penalty_growth",     "trust_region_strategy", "violation_decrease"};

Result CeresAuglagSolver::solve(const Program& program, const std::vector<double>& x0, const Options& options) {
  core::Deadline deadline(options.time_limit_seconds > 0 ? options.time_limit_seconds : HUGE_VAL);
  Result result;
  result.solver_id = kId;
  result.solver_version = version();

  const BackendOptions bo(kId, options.backend, kKnownOptions);
  const double initial_penalty = bo.get_double("initial_penalty", 10.0, 1e-12, 1e12);
  const double penalty_growth = bo.get_double("penalty_growth", 10.0, 1.0 + 1e-9, 1e6);
  const double max_penalty = bo.get_double("max_penalty", 1e10, 1e-12, 1e16);
  const double violation_decrease = bo.get_double("violation_decrease", 0.25, 0.0, 1.0);
  const long max_outer = bo.get_int("max_outer_iterations", 50, 1);
  const double function_tolerance = bo.get_double("function_tolerance", options.tolerance, 0.0);
  const double gradient_tolerance = bo.get_double("gradient_tolerance", options.tolerance * 1e-2, 0.0);
  const double parameter_tolerance = bo.get_double("parameter_tolerance", options.tolerance, 0.0);
  const long num_threads = bo.get_int("num_threads", 1, 1, 256);
  const std::string linear_solver =
      bo.get_choice("linear_solver", "auto",
                    {"auto", "dense_qr", "dense_normal_cholesky", "sparse_normal_cholesky", "cgnr"});
  const std::string strategy =
      bo.get_choice("trust_region_strategy", "levenberg_marquardt", {"levenberg_marquardt", "dogleg"});

  const int n = program.num_variables();
  DVR_DEMAND(static_cast<int>(x0.size()) == n, kId << ": x0 has " << x0.size() << " values for " << n << " variables");
  auto finish = [&](Result& r) -> Result& {
    r.wall_seconds = deadline.elapsed();
    return r;
  };
  if (program.has_rows(RowType::kCost)) {
    result.status = Status::kUnsupported;
    result.message = std::string(kId) +
                     ": the objective has scalar cost rows, which a least-squares solver cannot take as residuals; "
                     "write it as sum-of-squares rows or use ipopt / nlopt";
    result.x = x0;
    return finish(result);
  }

  ProgramAssembly assembly(program);
  std::vector<double> x(x0);
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], assembly.lower_bounds()[i], assembly.upper_bounds()[i]);

  PenaltyState state;
  state.mu = std::min(initial_penalty, max_penalty);
  // Cost functions outlive the problem (declared first, destroyed last).
  std::vector<std::unique_ptr<EvaluatorCost>> costs;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<bool> in_problem(static_cast<std::size_t>(n), false);
  int used_variables = 0;
  bool has_constraints = false;
  for (const auto& owned : program.evaluators()) {
    const Evaluator& e = *owned;
    if (e.num_rows() == 0 || e.num_local_variables() == 0) continue;  // constant: re-checked at the end
    // Ceres forbids a parameter block twice in one residual block: map repeated variables.
    std::vector<int> unique_vars, block_of_local;
    for (int v : e.variables()) {
      auto it = std::find(unique_vars.begin(), unique_vars.end(), v);
      block_of_local.push_back(static_cast<int>(it - unique_vars.begin()));
      if (it == unique_vars.end()) unique_vars.push_back(v);
    }
    costs.push_back(std::make_unique<EvaluatorCost>(e, std::move(block_of_local), static_cast<int>(unique_vars.size()),
                                                    &state));
    std::vector<double*> blocks;
    for (int v : unique_vars) {
      blocks.push_back(&x[static_cast<std::size_t>(v)]);
      if (!in_problem[static_cast<std::size_t>(v)]) {
        in_problem[static_cast<std::size_t>(v)] = true;
        ++used_variables;
      }
    }
    problem.AddResidualBlock(costs.back().get(), nullptr, blocks);
    has_constraints = has_constraints || e.row_type() != RowType::kSumOfSquares;
  }
  for (int i = 0; i < n; ++i) {
    if (!in_problem[static_cast<std::size_t>(i)]) continue;
    if (std::isfinite(assembly.lower_bounds()[i])) problem.SetParameterLowerBound(&x[i], 0, assembly.lower_bounds()[i]);
    if (std::isfinite(assembly.upper_bounds()[i])) problem.SetParameterUpperBound(&x[i], 0, assembly.upper_bounds()[i]);
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = strategy == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  if (linear_solver == "auto") {
    const bool sparse_ok = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                           ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
    so.linear_solver_type = used_variables <= 50 || !sparse_ok ? ceres::DENSE_QR : ceres::SPARSE_NORMAL_CHOLESKY;
  } else {
    ceres::StringToLinearSolverType(upper(linear_solver), &so.linear_solver_type);
  }
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  so.function_tolerance = function_tolerance;
  so.gradient_tolerance = gradient_tolerance;
  so.parameter_tolerance = parameter_tolerance;
  so.num_threads = static_cast<int>(num_threads);
  // Ceres logs through glog; keep it quiet unless asked.
  so.logging_type = options.verbosity >= 2 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.minimizer_progress_to_stdout = options.verbosity >= 2;
  {
    std::string why;
    so.max_num_iterations = 1;
    if (!so.IsValid(&why)) throw core::InputError(bo.location("linear_solver"), "rejected by Ceres: " + why);
  }

  const int max_iterations = std::max(0, options.max_iterations);
  double v_prev = HUGE_VAL;
  result.status = Status::kIterationLimit;
  result.message = "outer iteration cap (max_outer_iterations = " + std::to_string(max_outer) + ") reached";
  if (used_variables == 0) {
    result.status = Status::kSuccess;
    result.message = "no residuals: nothing to minimize";
  }
  for (long outer = 0; used_variables > 0 && outer < max_outer; ++outer) {
    if (deadline.expired()) {
      result.status = Status::kTimeLimit;
      result.message = "time limit reached between outer iterations";
      break;
    }
    if (result.iterations >= max_iterations) {
      result.status = Status::kIterationLimit;
      result.message = "max_iterations (" + std::to_string(max_iterations) + " inner iterations) reached";
      break;
    }
    so.max_num_iterations = max_iterations - result.iterations;
    so.max_solver_time_in_seconds = std::isfinite(deadline.remaining()) ? std::max(deadline.remaining(), 1e-9) : 1e9;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    result.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    result.evaluations += std::max(0, summary.num_residual_evaluations) + std::max(0, summary.num_jacobian_evaluations);
    if (options.verbosity >= 1) {
      core::logger().info("{}: outer {} mu {:.3g}: {}", kId, outer, state.mu, summary.BriefReport());
    }
    if (state.error) {
      try {
        std::rethrow_exception(state.error);
      } catch (const core::InternalError&) {
        throw;
      } catch (...) {
        result.status = Status::kSolverError;
        result.message = std::string(kId) + ": evaluation failed: " + state.error_message;
      }
      break;
    }
    if (summary.termination_type == ceres::NO_CONVERGENCE) {
      const bool out_of_time = deadline.expired() || summary.message.find("time") != std::string::npos;
      result.status = out_of_time ? Status::kTimeLimit : Status::kIterationLimit;
      result.message = "Ceres: " + summary.message;
      break;
    }
    if (summary.termination_type != ceres::CONVERGENCE && summary.termination_type != ceres::USER_SUCCESS) {
      result.status = Status::kSolverError;
      result.message = "Ceres: " + summary.message;
      break;
    }
    if (!has_constraints) {
      result.status = Status::kSuccess;
      result.message = "Ceres: " + summary.message;
      break;
    }
    double v = 0.0;
    for (auto& c : costs) {
      if (c->type() != RowType::kSumOfSquares) v = std::max(v, c->update_multipliers(x));
    }
    if (options.verbosity >= 1) core::logger().info("{}: outer {}: violation {:.3g}", kId, outer, v);
    if (v <= options.feasibility_tolerance) {
      result.status = Status::kSuccess;
      result.message = "converged after " + std::to_string(outer + 1) + " outer iterations (violation " +
                       std::to_string(v) + ", penalty " + std::to_string(state.mu) + ")";
      break;
    }
    const bool stalled = !(v <= violation_decrease * v_prev);
    if (stalled && state.mu >= max_penalty) {
      result.status = Status::kInfeasible;
      result.message = "constraint violation stalls at " + std::to_string(v) + " with the penalty at its cap " +
                       std::to_string(max_penalty);
      break;
    }
    if (stalled) state.mu = std::min(state.mu * penalty_growth, max_penalty);
    v_prev = v;
  }
  finalize_result(assembly, x, options, result);
  return finish(result);
}

}  // namespace

void register_ceres_backend(SolverRegistry& registry) {
  registry.add(kId, [] { return std::make_unique<CeresAuglagSolver>(); }, "augmented Lagrangian around Ceres");
}

}  // namespace dvr::solvers
