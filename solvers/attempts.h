// Solver attempts as data: an ordered list of (backend, backend options, overrides of the common
// options), run one after the other until one is feasible, e.g. "Ipopt with tuned options first,
// Ipopt with its defaults as a fallback". Callers say which backends they use in configuration,
// never by testing backend names in code.
//
// YAML form (parse_attempt / parse_plan): an attempt is a backend id ("nlopt/slsqp") or a map
//   {solver: ipopt, options: {mu_strategy: adaptive}, max_iterations: 200, tolerance: 1e-6,
//    time_limit_seconds: 5}
// and a plan is one attempt or a sequence of them. Unknown backend ids, unknown or malformed
// backend options (Solver::validate_options) and bad values throw core::InputError naming the file,
// line and key path, at load time.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "solvers/solver.h"

namespace dvr::solvers {

struct SolverAttempt {
  std::string solver;                          // a registered backend id
  std::map<std::string, std::string> options;  // backend options of this attempt
  // Overrides of the common options; unset: the caller's base options decide (whose
  // max_iterations <= 0 means the backend's default, Solver::defaults()).
  std::optional<int> max_iterations;
  std::optional<double> tolerance;
  std::optional<double> time_limit_seconds;

  // The options of this attempt: `base` with the overrides above, and backend options = this
  // attempt's, then base.backend on top (a caller's explicit backend option replaces the
  // attempt's value for the same key).
  Options resolve(const Options& base) const;
  // One line for logs and summaries: "ipopt {mu_strategy: adaptive, ...}, max_iterations 200".
  std::string describe() const;
};

// An ordered list of attempts; never empty once parsed or built with single().
struct SolverPlan {
  std::vector<SolverAttempt> attempts;
  static SolverPlan single(const std::string& solver_id);  // one attempt, the backend's defaults
  bool empty() const { return attempts.empty(); }
  std::string describe() const;  // attempts joined by " -> "
};

// What happened in one attempt.
struct AttemptReport {
  std::string solver;          // backend id
  Status status = Status::kSolverError;
  bool feasible = false;       // the caller's verdict (e.g. a bound's feasibility, not only the status)
  int iterations = 0;          // in the backend's unit (Solver::defaults().iteration_unit)
  double seconds = 0.0;        // wall time of the attempt as the caller measured it
};

// Solves from scratch with the given attempt and its resolved options and says how it went
// (the callback owns its problem and result; the runner only sequences attempts).
using AttemptFunction = std::function<AttemptReport(const SolverAttempt& attempt, const Options& options)>;

// Runs plan.attempts in order, each with attempt.resolve(base), until one reports feasible; the
// returned reports (one per attempt run, in order, solver ids filled in) end with the deciding
// attempt. An empty plan is a programming error (DVR_DEMAND).
std::vector<AttemptReport> run_plan(const SolverPlan& plan, const Options& base, const AttemptFunction& run);

// Checks every attempt against the registry: the id is registered and its backend options are
// known and well-formed. Throws core::InputError (key "solver" or the option's key).
void validate_plan(const SolverPlan& plan);

// Parse one attempt / a plan from YAML (see the header comment), validated. Throws core::InputError
// naming file, line and key path.
SolverAttempt parse_attempt(const core::ConfigNode& node);
SolverPlan parse_plan(const core::ConfigNode& node);

}  // namespace dvr::solvers
