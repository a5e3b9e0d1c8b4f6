// The NLP solver abstraction: capabilities, options, a backend-independent result, and the
// registry of backends by id ("ipopt", "nlopt/slsqp", "ceres/auglag", ...).
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/registry.h"
#include "solvers/program.h"

namespace dvr::solvers {

// Every backend maps its native outcome into this enum; finalize_result (solvers/assembly.h)
// then re-checks a kSuccess at the returned point and downgrades it when that fails.
enum class Status {
  kSuccess,         // converged: feasible within Options::feasibility_tolerance and first-order
                    // stationary within Options::stationarity_tolerance (both re-checked)
  kInfeasible,      // stopped (converged or locally stuck) with violated constraints
  kIterationLimit,  // hit max_iterations
  kTimeLimit,       // hit time_limit_seconds, or stopped by core::request_interrupt (backends that
                    // poll it: ipopt); the point reached is returned, not a verdict
  kSolverError,     // numerical failure, invalid problem, backend exception
  kUnsupported,     // the program needs something this backend cannot do (see reason)
  kNotStationary    // the backend stopped as converged at a feasible point that fails the
                    // first-order check: an early stop, a feasible point but not an optimum
};
const char* to_string(Status status);  // "success", "infeasible", "iteration_limit", ...

struct Capabilities {
  bool equalities = false;
  bool inequalities = false;
  bool bounds = false;
  bool needs_gradients = true;
  bool exploits_sum_of_squares = false;  // uses the Gauss-Newton / residual structure
  bool cost_rows = true;                 // accepts scalar RowType::kCost rows (false: the
                                         // objective must be sum-of-squares rows)
  std::string notes;                     // e.g. "refuses equality constraints (MMA is for <= 0)"
  bool dual_warm_start = false;          // reports Result::duals and starts from Options::warm_duals
};

// Lagrange multipliers: one per constraint row in ProgramAssembly's order (the equality rows,
// then the inequality rows, each in evaluator order) and one per variable for its lower and its
// upper bound (both >= 0; 0 for an infinite bound).
struct Duals {
  std::vector<double> rows, lower, upper;
  bool empty() const { return rows.empty() && lower.empty() && upper.empty(); }
  // Whether the sizes are those of a program with `num_variables` variables and
  // `num_constraints` equality and inequality rows.
  bool fits(int num_variables, int num_constraints) const {
    return static_cast<int>(rows.size()) == num_constraints && static_cast<int>(lower.size()) == num_variables &&
           static_cast<int>(upper.size()) == num_variables;
  }
};

struct Options {
  double tolerance = 1e-8;              // optimality / step tolerance handed to the backend
  double feasibility_tolerance = 1e-6;  // max violation accepted as feasible (shared re-check)
  // Largest relative projected gradient of the Lagrangian accepted as first-order stationary
  // (the shared check, Result::stationarity; see finalize_result in solvers/assembly.h). A net
  // for early stops, which measure about 0.1-1, not a precision target: converged runs of the
  // shipped backends measured up to 5.5e-3 (COBYLA on HS038) on data/nlp and 7.3e-3 (SLSQP) on
  // the planner's pose bounds (docs/extending.md, "Status mapping and the shared re-check").
  double stationarity_tolerance = 1e-2;
  // In the backend's unit (BackendDefaults::iteration_unit); <= 0: the backend's own default
  // (Solver::defaults().max_iterations).
  int max_iterations = 1000;
  double time_limit_seconds = 0.0;      // <= 0 or +inf: no limit
  int verbosity = 0;                    // 0 silent, 1 summary, 2+ backend output
  // Backend-specific options, string-keyed and string-valued; each backend parses its own and
  // rejects an unknown key with core::InputError naming it.
  std::map<std::string, std::string> backend;
  // Multipliers to start from, with x0 (a warm start: the same program solved again, or with
  // rows appended). Backends with Capabilities::dual_warm_start use them when they fit the
  // program (Duals::fits); the others, and a misfit, start as without.
  std::shared_ptr<const Duals> warm_duals;
};

// A constraint row violated at the returned point.
struct Violation {
  std::string label;  // Evaluator::row_label()
  RowType type;
  double value;       // row value (equality: |value| > tol; inequality: value > tol)
};

struct Result {
  Status status = Status::kSolverError;
  std::string message;              // the backend's own words for its outcome
  std::vector<double> x;
  double cost = 0.0;                // objective at x (costs + sums of squares)
  double max_violation = 0.0;       // max over equalities |g|, inequalities max(g, 0), bounds
  // The shared first-order check at x (ProgramAssembly::stationarity): the projected gradient of
  // the Lagrangian relative to the gradients it balances. Measured when the backend reported
  // success at a feasible point; NaN when not measured.
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  std::vector<Violation> violations;
  int iterations = 0;
  int evaluations = 0;              // objective/constraint evaluation rounds
  // The backend's multipliers at the end of its run (backends with
  // Capabilities::dual_warm_start; empty otherwise). With a best feasible iterate returned in
  // place of the last one (Ipopt's keep_feasible_iterate) they are the last iterate's.
  Duals duals;
  double wall_seconds = 0.0;
  std::string solver_id;
  std::string solver_version;
  bool success() const { return status == Status::kSuccess; }
};

// What a backend decides for itself when the caller leaves it open.
struct BackendDefaults {
  int max_iterations = 1000;                 // used when Options::max_iterations <= 0
  std::string iteration_unit = "iterations";  // what Result::iterations and max_iterations count
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string id() const = 0;
  virtual std::string version() const = 0;
  virtual Capabilities capabilities() const = 0;
  // The backend's own defaults (e.g. Ipopt 1000 iterations, ceres/auglag 5000 inner trust-region
  // steps, nlopt/* 3000 objective evaluations). Stubs return BackendDefaults{}.
  virtual BackendDefaults defaults() const = 0;
  // Checks backend options without solving, as solve() would before any work: throws
  // core::InputError for an unknown key or a malformed / out-of-range value, with the option's
  // key as InputLocation::key. Lets configuration files be checked at load time. Stubs (library
  // not in this build) accept anything: they cannot know the options.
  virtual void validate_options(const std::map<std::string, std::string>& backend) const = 0;
  // x0 must have program.num_variables() entries. Throws core::InputError for an unknown or
  // malformed backend option; returns Status::kUnsupported (with a reason) for programs the
  // backend cannot handle. Never throws for numerical failure (kSolverError instead). An
  // exception thrown by an evaluator ends the solve: core::InternalError propagates, any other
  // exception becomes kSolverError with its message (apply_evaluator_exception in assembly.h).
  virtual Result solve(const Program& program, const std::vector<double>& x0, const Options& options) = 0;
};

using SolverRegistry = core::Registry<Solver>;
// The backends of this build, all registered (stubs included, reporting "not available").
SolverRegistry& solver_registry();
// Convenience: solver_registry().create(id); unknown ids throw core::InputError.
std::unique_ptr<Solver> make_solver(const std::string& id);
// Whether a backend's library is compiled in (false for stubs).
bool solver_available(const std::string& id);
// The row kinds and bounds of `program` that `caps` excludes ("equality rows", "inequality rows",
// "bounds", "scalar cost rows", comma-separated); empty when the capabilities cover the program.
// A backend must refuse (kUnsupported) what they exclude; it may still refuse a covered program
// for a reason its notes give (e.g. the NLopt backends' dense-size limit).
std::string capability_gaps(const Capabilities& caps, const Program& program);
// options.max_iterations when positive, else the backend's default.
inline int resolved_max_iterations(const Options& options, const BackendDefaults& defaults) {
  return options.max_iterations > 0 ? options.max_iterations : defaults.max_iterations;
}

}  // namespace dvr::solvers
