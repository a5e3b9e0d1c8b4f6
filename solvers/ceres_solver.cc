// ceres/auglag: an augmented-Lagrangian outer loop around Ceres 2.1's bounded trust-region
// least-squares solver.
//
// Structure: every program variable (but a constant, see below) is its own Ceres parameter
// block of size 1 (bounds through SetParameterLower/UpperBound), and every row of the program
// (each residual and each constraint row) is its own residual block over exactly the variables of its non-zero Jacobian
// entries, so Ceres sees the full sparsity, also inside one large evaluator. The evaluators run
// once per Ceres evaluation, through ProgramAssembly, in a ceres::EvaluationCallback; the row
// cost functions only read the stacked values (so evaluators need not be thread-safe even with
// num_threads > 1).
//
// Residuals (Ceres minimizes 1/2 ||F||^2, so every row is scaled to make that equal to the
// augmented Lagrangian of f = sum r^2, whose multipliers are then the program's own):
//   sum-of-squares row r:   sqrt(2 s) r   (s: backend option objective_scale, default 1)
//   equality row g:         sqrt(mu) (g + lambda / mu)
//   inequality row h <= 0:  sqrt(mu) max(0, h + lambda / mu)
// Between inner solves: lambda <- lambda + mu g, lambda_ineq <- max(0, lambda + mu h); mu grows by
// `penalty_growth` when the complementarity-aware violation V = max(|g|, |max(h, -lambda/mu)|)
// did not fall below `violation_decrease` times its previous value.
//
// objective_scale s weighs the objective against the constraint penalties: the inner solves see
// s f + penalty terms (the multipliers are then those of s f).
// Path NLPs whose control costs are large against millimetre constraint tolerances converge in
// fewer rounds with s < 1, as with Ipopt's obj_scaling_factor.
//
// penalty_update per_row: one penalty per constraint row, grown only for a row whose own violation
// (above the feasibility tolerance) did not fall below violation_decrease times its last value;
// infeasible then needs V to stall with every violated row at max_penalty. (scalar: one penalty
// for all rows, grown when V stalls.)
// row_scaling gradient: each constraint row weighed by s_i = 1 / (its largest gradient entry at
// the start), clamped to [1e-3, 1e3]; the residuals above read s_i g, V is judged unscaled.
//
// max_inner_iterations (0: none) caps each round's inner solve; a capped round is an inexact
// inner solution whose multiplier update goes on, and it never ends the solve as a success.
//
// Stopping: success when the inner solve converged and V <= feasibility_tolerance (V bounds the
// true violation); kInfeasible when mu is at `max_penalty` and V stalls above the tolerance;
// kIterationLimit when the total of inner trust-region iterations reaches max_iterations or the
// outer loop reaches `max_outer_iterations`; kTimeLimit from the wall-clock budget, which each
// inner solve receives as max_solver_time_in_seconds and which is checked between outer
// iterations.
//
// Variables with equal bounds are constants: they are left out of the parameter blocks (Ceres
// rejects a bound pair with lower == upper), and rows that read only constants are not added.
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
constexpr double kMaxMultiplier = 1e20;

// What the row cost functions share: the stacked values at the current point, the penalty and
// the multipliers (constraints in assembly order: equalities first).
struct SharedState {
  ProgramAssembly* assembly = nullptr;
  const double* x = nullptr;  // the user memory Ceres evaluates at
  std::vector<double> residuals, constraints, residual_jac, constraint_jac;
  std::vector<double> lambda;
  std::vector<double> mu;  // the penalty of each constraint row (all equal unless per_row_penalty)
  std::vector<double> row_scale;  // each constraint row's weight s (row_scaling; 1 without)
  int m_eq = 0;
  double residual_scale = std::sqrt(2.0);  // sqrt(2 objective_scale)
  bool failed = false;  // evaluation at the current point threw
  std::exception_ptr error;
};

// Ceres calls this before every evaluation, with the candidate point already in user memory.
class AssemblyCallback : public ceres::EvaluationCallback {
 public:
  explicit AssemblyCallback(SharedState* state) : state_(state) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    SharedState& s = *state_;
    try {
      s.assembly->evaluate(s.x, evaluate_jacobians);
      s.assembly->residuals(s.residuals.data());
      s.assembly->constraints(s.constraints.data());
      if (evaluate_jacobians) {
        s.assembly->residual_jacobian(s.residual_jac.data());
        s.assembly->constraint_jacobian(s.constraint_jac.data());
      }
      s.failed = false;
    } catch (...) {
      s.failed = true;
      if (!s.error) {
        s.error = std::current_exception();
      }
    }
  }

 private:
  SharedState* state_;
};

// One row of the program as one residual block. `entries` lists, per parameter block, the
// indices of the Jacobian triplets of this row that fall on that variable (several when an
// evaluator reads the same variable twice).
class RowCost : public ceres::CostFunction {
 public:
  enum class Kind { kResidual, kEquality, kInequality };
  RowCost(const SharedState* state, Kind kind, int row, std::vector<int> block_begin, std::vector<int> entries)
      : state_(state), kind_(kind), row_(row), block_begin_(std::move(block_begin)), entries_(std::move(entries)) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->assign(block_begin_.size() - 1, 1);
  }

  bool Evaluate(double const* const*, double* residual, double** jacobians) const override {
    const SharedState& s = *state_;
    if (s.failed) return false;
    double value = 0.0, scale = 0.0;
    switch (kind_) {
      case Kind::kResidual:
        scale = s.residual_scale;
        value = scale * s.residuals[row_];
        break;
      case Kind::kEquality: {
        const double root = std::sqrt(s.mu[row_]);
        scale = root * s.row_scale[row_];
        value = scale * s.constraints[row_] + s.lambda[row_] / root;
        break;
      }
      case Kind::kInequality: {
        const double t = s.row_scale[row_] * s.constraints[row_] + s.lambda[row_] / s.mu[row_];
        scale = t > 0 ? std::sqrt(s.mu[row_]) * s.row_scale[row_] : 0.0;
        value = t > 0 ? std::sqrt(s.mu[row_]) * t : 0.0;
        break;
      }
    }
    if (!std::isfinite(value)) return false;
    residual[0] = value;
    if (jacobians) {
      const std::vector<double>& jac = kind_ == Kind::kResidual ? s.residual_jac : s.constraint_jac;
      for (std::size_t u = 0; u + 1 < block_begin_.size(); ++u) {
        if (!jacobians[u]) continue;
        double d = 0.0;
        for (int k = block_begin_[u]; k < block_begin_[u + 1]; ++k) d += jac[static_cast<std::size_t>(entries_[k])];
        jacobians[u][0] = scale * d;
        if (!std::isfinite(jacobians[u][0])) return false;
      }
    }
    return true;
  }

 private:
  const SharedState* state_;
  Kind kind_;
  int row_;
  std::vector<int> block_begin_;  // size blocks + 1, offsets into entries_
  std::vector<int> entries_;
};

// Groups Jacobian triplets by row, and within a row by column: for each row, its distinct
// columns and the triplet indices of each.
struct RowStructure {
  std::vector<std::vector<std::pair<int, std::vector<int>>>> rows;  // set-up only
  RowStructure(int num_rows, const std::vector<int>& trip_rows, const std::vector<int>& trip_cols)
      : rows(static_cast<std::size_t>(num_rows)) {
    for (std::size_t k = 0; k < trip_rows.size(); ++k) {
      auto& cols = rows[static_cast<std::size_t>(trip_rows[k])];
      auto it = std::find_if(cols.begin(), cols.end(), [&](const auto& c) { return c.first == trip_cols[k]; });
      if (it == cols.end()) {
        cols.push_back({trip_cols[k], {}});
        it = cols.end() - 1;
      }
      it->second.push_back(static_cast<int>(k));
    }
  }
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
    c.cost_rows = false;
    c.notes =
        "augmented Lagrangian around Ceres' trust-region least squares; the objective must be sum-of-squares rows "
        "(refuses scalar cost rows)";
    return c;
  }
  // One iteration here is one inner trust-region step; the augmented Lagrangian needs several
  // hundred per outer round on a 20-step handover path.
  BackendDefaults defaults() const override { return {5000, "inner trust-region steps"}; }
  void validate_options(const std::map<std::string, std::string>& backend) const override;
  Result solve(const Program& program, const std::vector<double>& x0, const Options& options) override;
};

// The typed backend options (defaults from the common options). Linear-solver combinations that
// Ceres itself rejects are found at solve time.
struct CeresSettings {
  double initial_penalty, penalty_growth, max_penalty, violation_decrease;
  double objective_scale;
  long max_outer;
  long max_inner;  // inner trust-region steps per outer round (0: all that remain)
  bool per_row_penalty;
  bool row_scaling;
  double function_tolerance, gradient_tolerance, parameter_tolerance;
  long num_threads;
  std::string linear_solver, strategy;
};

const std::vector<std::string> kKnownOptions = {
    "function_tolerance", "gradient_tolerance", "initial_penalty",      "linear_solver",
    "max_inner_iterations", "max_outer_iterations", "max_penalty", "num_threads", "objective_scale", "parameter_tolerance",
    "penalty_growth",     "penalty_update",     "row_scaling",     "trust_region_strategy", "violation_decrease"};

CeresSettings read_settings(const Options& options) {
  const BackendOptions bo(kId, options.backend, kKnownOptions);
  CeresSettings st;
  st.initial_penalty = bo.get_double("initial_penalty", 10.0, 1e-12, 1e12);
  st.penalty_growth = bo.get_double("penalty_growth", 10.0, 1.0 + 1e-9, 1e6);
  st.max_penalty = bo.get_double("max_penalty", 1e10, 1e-12, 1e16);
  st.violation_decrease = bo.get_double("violation_decrease", 0.25, 0.0, 1.0);
  st.objective_scale = bo.get_double("objective_scale", 1.0, 1e-12, 1e12);
  st.max_outer = bo.get_int("max_outer_iterations", 50, 1);
  st.max_inner = bo.get_int("max_inner_iterations", 0, 0);
  st.row_scaling = bo.get_choice("row_scaling", "none", {"none", "gradient"}) == "gradient";
  st.per_row_penalty = bo.get_choice("penalty_update", "scalar", {"scalar", "per_row"}) == "per_row";
  // Inner solves must be tighter than the outer tolerance: the multiplier update reads the
  // constraint values at the inner solution, and Ceres' relative cost-change test fires early on
  // an augmented Lagrangian whose remaining decrease is of order mu * violation^2.
  st.function_tolerance = bo.get_double("function_tolerance", options.tolerance * 1e-4, 0.0);
  st.gradient_tolerance = bo.get_double("gradient_tolerance", options.tolerance * 1e-2, 0.0);
  st.parameter_tolerance = bo.get_double("parameter_tolerance", options.tolerance * 1e-2, 0.0);
  st.num_threads = bo.get_int("num_threads", 1, 1, 256);
  st.linear_solver = bo.get_choice("linear_solver", "auto",
                                   {"auto", "dense_qr", "dense_normal_cholesky", "sparse_normal_cholesky", "cgnr"});
  st.strategy = bo.get_choice("trust_region_strategy", "levenberg_marquardt", {"levenberg_marquardt", "dogleg"});
  return st;
}

void CeresAuglagSolver::validate_options(const std::map<std::string, std::string>& backend) const {
  Options o;
  o.backend = backend;
  read_settings(o);
}

Result CeresAuglagSolver::solve(const Program& program, const std::vector<double>& x0, const Options& options) {
  core::Deadline deadline(options.time_limit_seconds > 0 ? options.time_limit_seconds : HUGE_VAL);
  Result result;
  result.solver_id = kId;
  result.solver_version = version();

  const CeresSettings st = read_settings(options);
  const BackendOptions bo(kId, options.backend, kKnownOptions);
  const double initial_penalty = st.initial_penalty, penalty_growth = st.penalty_growth, max_penalty = st.max_penalty;
  const double violation_decrease = st.violation_decrease;
  const long max_outer = st.max_outer, num_threads = st.num_threads;
  const double function_tolerance = st.function_tolerance, gradient_tolerance = st.gradient_tolerance;
  const double parameter_tolerance = st.parameter_tolerance;
  const std::string linear_solver = st.linear_solver, strategy = st.strategy;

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
  assembly.clamp_to_bounds(x);

  SharedState state;
  state.assembly = &assembly;
  state.x = x.data();
  state.residual_scale = std::sqrt(2.0 * st.objective_scale);
  state.m_eq = assembly.num_equalities();
  state.residuals.resize(static_cast<std::size_t>(assembly.num_residuals()));
  state.constraints.resize(static_cast<std::size_t>(assembly.num_constraints()));
  state.residual_jac.resize(assembly.residual_jacobian_rows().size());
  state.constraint_jac.resize(assembly.constraint_jacobian_rows().size());
  state.lambda.assign(static_cast<std::size_t>(assembly.num_constraints()), 0.0);
  state.mu.assign(static_cast<std::size_t>(assembly.num_constraints()), std::min(initial_penalty, max_penalty));
  state.row_scale.assign(static_cast<std::size_t>(assembly.num_constraints()), 1.0);
  if (st.row_scaling && assembly.num_constraints() > 0) {
    // Each constraint row weighed by 1 / (the largest magnitude of its gradient at the start),
    // clamped to [1e-3, 1e3]: rows in different units (a velocity row reads positions over tau)
    // then weigh alike in the squared violation. Feasibility is still judged unscaled.
    std::vector<double> largest(state.row_scale.size(), 0.0);
    try {
      assembly.evaluate(x.data(), true);
      assembly.constraint_jacobian(state.constraint_jac.data());
    } catch (const core::InternalError&) {
      throw;
    } catch (const std::exception&) {
      state.constraint_jac.assign(state.constraint_jac.size(), 0.0);  // unscaled; the solve reports the error
    }
    const auto& rows = assembly.constraint_jacobian_rows();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      double& l = largest[static_cast<std::size_t>(rows[k])];
      l = std::max(l, std::abs(state.constraint_jac[k]));
    }
    for (std::size_t i = 0; i < largest.size(); ++i) {
      if (largest[i] > 0 && std::isfinite(largest[i])) state.row_scale[i] = std::clamp(1.0 / largest[i], 1e-3, 1e3);
    }
  }
  // Per-row mode: each row's last violation, against which its own decrease is judged.
  std::vector<double> row_v_prev(static_cast<std::size_t>(assembly.num_constraints()), HUGE_VAL);
  AssemblyCallback callback(&state);
  // Cost functions and the callback outlive the problem (declared first, destroyed last).
  std::vector<std::unique_ptr<RowCost>> costs;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.evaluation_callback = &callback;
  ceres::Problem problem(problem_options);
  std::vector<bool> in_problem(static_cast<std::size_t>(n), false);
  int used_variables = 0;
  const bool has_constraints = assembly.num_constraints() > 0;
  // A variable with equal bounds is a constant (x holds its value after the clamp above). It is
  // no parameter block at all: Ceres rejects a lower bound equal to the upper one.
  auto constant = [&](int col) { return assembly.lower_bounds()[col] == assembly.upper_bounds()[col]; };
  auto add_rows = [&](const RowStructure& structure, int first_row, int end_row, RowCost::Kind kind) {
    std::vector<double*> blocks;
    for (int row = first_row; row < end_row; ++row) {
      const auto& cols = structure.rows[static_cast<std::size_t>(row)];
      // A row without Jacobian entries on a non-constant variable cannot be moved (re-checked at
      // the end).
      if (std::all_of(cols.begin(), cols.end(), [&](const auto& c) { return constant(c.first); })) continue;
      std::vector<int> begin{0}, entries;
      blocks.clear();
      for (const auto& [col, triplets] : cols) {
        if (constant(col)) continue;
        entries.insert(entries.end(), triplets.begin(), triplets.end());
        begin.push_back(static_cast<int>(entries.size()));
        blocks.push_back(&x[static_cast<std::size_t>(col)]);
        if (!in_problem[static_cast<std::size_t>(col)]) {
          in_problem[static_cast<std::size_t>(col)] = true;
          ++used_variables;
        }
      }
      costs.push_back(std::make_unique<RowCost>(&state, kind, row, std::move(begin), std::move(entries)));
      problem.AddResidualBlock(costs.back().get(), nullptr, blocks);
    }
  };
  {
    const RowStructure residual_rows(assembly.num_residuals(), assembly.residual_jacobian_rows(),
                                     assembly.residual_jacobian_cols());
    add_rows(residual_rows, 0, assembly.num_residuals(), RowCost::Kind::kResidual);
    const RowStructure constraint_rows(assembly.num_constraints(), assembly.constraint_jacobian_rows(),
                                       assembly.constraint_jacobian_cols());
    add_rows(constraint_rows, 0, state.m_eq, RowCost::Kind::kEquality);
    add_rows(constraint_rows, state.m_eq, assembly.num_constraints(), RowCost::Kind::kInequality);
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

  const int max_iterations = resolved_max_iterations(options, defaults());
  double v_prev = HUGE_VAL;
  result.status = Status::kIterationLimit;
  result.message = "outer iteration cap (max_outer_iterations = " + std::to_string(max_outer) + ") reached";
  if (used_variables == 0) {
    result.status = Status::kSuccess;
    result.message = "no residuals: nothing to minimize";
  }
  // Ceres keeps bounds by projecting trust-region steps; while the unconstrained step points out
  // of the box its model and actual decrease disagree and the inner solve can stop short. So a
  // variable at a bound whose augmented-Lagrangian gradient points outwards is held constant for
  // an inner solve, and the active set is re-derived at the inner solution until it settles.
  std::vector<double*> blocks;
  std::vector<int> block_var;
  for (int i = 0; i < n; ++i) {
    if (in_problem[static_cast<std::size_t>(i)]) {
      blocks.push_back(&x[static_cast<std::size_t>(i)]);
      block_var.push_back(i);
    }
  }
  std::vector<char> fixed(blocks.size(), 0), previous_fixed;
  std::vector<double> al_gradient;
  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.parameter_blocks = blocks;
  evaluate_options.num_threads = static_cast<int>(num_threads);
  auto derive_active_set = [&] {
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      if (fixed[k]) problem.SetParameterBlockVariable(blocks[k]);
      fixed[k] = 0;
    }
    if (!program.has_bounds()) return;
    double cost = 0.0;
    if (!problem.Evaluate(evaluate_options, &cost, nullptr, &al_gradient, nullptr)) return;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const int i = block_var[k];
      const double xi = x[static_cast<std::size_t>(i)];
      if ((xi <= assembly.lower_bounds()[i] && al_gradient[k] > 0) ||
          (xi >= assembly.upper_bounds()[i] && al_gradient[k] < 0)) {
        fixed[k] = 1;
        problem.SetParameterBlockConstant(blocks[k]);
      }
    }
  };
  constexpr int kMaxActiveSetPasses = 8;

  for (long outer = 0; used_variables > 0 && outer < max_outer; ++outer) {
    bool stop = false;
    bool inexact = false;  // the round ended at max_inner_iterations
    ceres::Solver::Summary summary;
    for (int pass = 0; pass < kMaxActiveSetPasses && !stop; ++pass) {
      derive_active_set();
      if (pass > 0 && fixed == previous_fixed) break;  // the last inner solve already had this set
      previous_fixed = fixed;
      if (deadline.expired()) {
        result.status = Status::kTimeLimit;
        result.message = "time limit reached between inner solves";
        stop = true;
        break;
      }
      if (result.iterations >= max_iterations) {
        result.status = Status::kIterationLimit;
        result.message = "max_iterations (" + std::to_string(max_iterations) + " inner iterations) reached";
        stop = true;
        break;
      }
      const int remaining = max_iterations - result.iterations;
      const bool capped = st.max_inner > 0 && st.max_inner < remaining;
      so.max_num_iterations = capped ? static_cast<int>(st.max_inner) : remaining;
      so.max_solver_time_in_seconds = std::isfinite(deadline.remaining()) ? std::max(deadline.remaining(), 1e-9) : 1e9;
      summary = ceres::Solver::Summary();
      ceres::Solve(so, &problem, &summary);
      // summary.iterations includes the initial evaluation (iteration 0), and is empty when every
      // block is held constant.
      result.iterations += std::max(0, static_cast<int>(summary.iterations.size()) - 1);
      if (options.verbosity >= 1) {
        core::logger().info("{}: outer {} pass {} mu {:.3g}: {}", kId, outer, pass,
                            state.mu.empty() ? 0.0 : *std::max_element(state.mu.begin(), state.mu.end()),
                            summary.BriefReport());
      } else if (core::logger().should_log(spdlog::level::trace)) {
        core::logger().trace("{}: outer {} pass {}: {}", kId, outer, pass, summary.BriefReport());
      }
      const bool out_of_time = deadline.expired() || summary.message.find("time") != std::string::npos;
      if (state.error) {
        apply_evaluator_exception(state.error, kId, result);
        stop = true;
      } else if (summary.termination_type == ceres::NO_CONVERGENCE && capped && !out_of_time) {
        // The round's step cap (max_inner_iterations): an inexact inner solution, on to the
        // multiplier update.
        inexact = true;
        break;
      } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
        result.status = out_of_time ? Status::kTimeLimit : Status::kIterationLimit;
        result.message = "Ceres: " + summary.message;
        stop = true;
      } else if (summary.termination_type != ceres::CONVERGENCE && summary.termination_type != ceres::USER_SUCCESS) {
        result.status = Status::kSolverError;
        result.message = "Ceres: " + summary.message;
        stop = true;
      }
    }
    if (stop) break;
    if (!has_constraints) {
      result.status = Status::kSuccess;
      result.message = "Ceres: " + summary.message;
      break;
    }
    // Multiplier update at the inner solution; V is the complementarity-aware violation.
    double v = 0.0;
    try {
      assembly.evaluate(x.data(), false);
    } catch (const core::InternalError&) {
      throw;
    } catch (const std::exception& e) {
      result.status = Status::kSolverError;
      result.message = std::string(kId) + ": evaluation failed: " + e.what();
      break;
    }
    assembly.constraints(state.constraints.data());
    const double tol = options.feasibility_tolerance;
    bool violated_rows_at_cap = true;  // per-row mode: every row above the tolerance has mu at its cap
    for (int i = 0; i < assembly.num_constraints(); ++i) {
      const std::size_t u = static_cast<std::size_t>(i);
      const double g = state.row_scale[u] * state.constraints[u];
      double& lambda = state.lambda[u];
      double& mu = state.mu[u];
      double vi = 0.0;
      if (!std::isfinite(g)) {
        vi = HUGE_VAL;
      } else if (i < state.m_eq) {
        vi = std::abs(g);
        lambda = std::clamp(lambda + mu * g, -kMaxMultiplier, kMaxMultiplier);
      } else {
        vi = std::abs(std::max(g, -lambda / mu));
        lambda = std::min(std::max(0.0, lambda + mu * g), kMaxMultiplier);
      }
      vi /= state.row_scale[u];  // judged in the row's own units
      v = std::max(v, vi);
      if (st.per_row_penalty && vi > tol) {
        // A row whose own violation did not fall enough gets a larger penalty; the others keep
        // theirs, so the inner solves weigh the rows that resist more (each row's weight in the
        // squared violation moves, and with it the stationary points of that violation).
        if (!(vi <= violation_decrease * row_v_prev[u])) mu = std::min(mu * penalty_growth, max_penalty);
        if (mu < max_penalty) violated_rows_at_cap = false;
      }
      row_v_prev[u] = vi;
    }
    const double mu_max = *std::max_element(state.mu.begin(), state.mu.end());
    if (options.verbosity >= 1) {
      core::logger().info("{}: outer {}: violation {:.3g}", kId, outer, v);
    } else {
      core::logger().trace("{}: outer {}: violation {:.3g}, penalty {:.3g}{}", kId, outer, v, mu_max,
                           inexact ? " (inner solve capped)" : "");
    }
    if (v <= tol && inexact) {
      v_prev = v;  // feasible but not yet stationary: another round at the same penalty
      continue;
    }
    if (v <= tol) {
      result.status = Status::kSuccess;
      result.message = "converged after " + std::to_string(outer + 1) + " outer iterations (violation " +
                       std::to_string(v) + ", penalty " + std::to_string(mu_max) + ")";
      break;
    }
    const bool stalled = !(v <= violation_decrease * v_prev);
    const bool at_cap = st.per_row_penalty ? violated_rows_at_cap : mu_max >= max_penalty;
    if (stalled && at_cap) {
      result.status = Status::kInfeasible;
      result.message = "constraint violation stalls at " + std::to_string(v) + " with the penalty at its cap " +
                       std::to_string(max_penalty);
      break;
    }
    if (stalled && !st.per_row_penalty) {
      for (double& mu : state.mu) mu = std::min(mu * penalty_growth, max_penalty);
    }
    v_prev = v;
  }
  result.evaluations = assembly.evaluation_count();
  core::logger().debug("{}: {}", kId, result.message);
  finalize_result(assembly, x, options, result);
  return finish(result);
}

}  // namespace

void register_ceres_backend(SolverRegistry& registry) {
  registry.add(kId, [] { return std::make_unique<CeresAuglagSolver>(); }, "augmented Lagrangian around Ceres");
}

}  // namespace dvr::solvers
