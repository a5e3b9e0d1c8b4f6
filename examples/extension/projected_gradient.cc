// Backend "example/projected_gradient": minimizes the objective of a program (cost rows plus
// squared residuals) over its variable bounds by projected steepest descent with an Armijo
// backtracking search along the projection arc (step t: y = P(x - t grad f(x)), accepted when
// f(y) <= f(x) + 1e-4 grad f(x).(y - x); the next search starts from t / shrink). It stops when
// the projected gradient |x - P(x - grad f)|_inf is below tolerance * max(1, |grad f|_inf).
// It cannot handle equality or inequality rows and says so (kUnsupported). Slow on
// ill-conditioned problems (first order, no scaling): a demonstration, not a production backend.
// Backend options: initial_step (> 0, default 1), shrink (in (0, 1), default 0.5).
#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "core/log.h"
#include "core/stopwatch.h"
#include "extension.h"
#include "solvers/assembly.h"
#include "solvers/backend_options.h"

namespace dvr_extension {
namespace {

using dvr::solvers::Status;

const char* const kId = "example/projected_gradient";

struct Settings {
  double initial_step = 1.0;
  double shrink = 0.5;
};

Settings read_settings(const std::map<std::string, std::string>& backend) {
  const dvr::solvers::BackendOptions options(kId, backend, {"initial_step", "shrink"});
  Settings s;
  s.initial_step = options.get_double("initial_step", s.initial_step, 1e-12, 1e12);
  s.shrink = options.get_double("shrink", s.shrink, 1e-3, 0.999);
  return s;
}

class ProjectedGradientSolver final : public dvr::solvers::Solver {
 public:
  std::string id() const override { return kId; }
  std::string version() const override { return "0.1"; }
  dvr::solvers::Capabilities capabilities() const override {
    dvr::solvers::Capabilities c;
    c.bounds = true;
    c.needs_gradients = true;
    c.notes = "bounds only (projected steepest descent); refuses equality and inequality rows";
    return c;
  }
  dvr::solvers::BackendDefaults defaults() const override { return {20000, "projected gradient steps"}; }
  void validate_options(const std::map<std::string, std::string>& backend) const override { read_settings(backend); }

  dvr::solvers::Result solve(const dvr::solvers::Program& program, const std::vector<double>& x0,
                             const dvr::solvers::Options& options) override {
    dvr::core::Stopwatch watch;
    const Settings settings = read_settings(options.backend);  // InputError before any work
    dvr::solvers::Result result;
    result.solver_id = id();
    result.solver_version = version();
    result.x = x0;
    dvr::solvers::ProgramAssembly assembly(program);
    if (assembly.num_constraints() > 0) {
      result.status = Status::kUnsupported;
      result.message = id() + " handles only variable bounds; use ipopt or nlopt/slsqp (program has " +
                       std::to_string(assembly.num_equalities()) + " equality and " +
                       std::to_string(assembly.num_inequalities()) + " inequality rows)";
      return result;
    }
    const int n = assembly.num_variables();
    const auto& lo = assembly.lower_bounds();
    const auto& hi = assembly.upper_bounds();
    auto project = [&](std::vector<double>& v) {
      for (int i = 0; i < n; ++i) v[i] = std::clamp(v[i], lo[i], hi[i]);
    };
    std::vector<double> x = x0, grad(static_cast<std::size_t>(n)), trial(static_cast<std::size_t>(n));
    project(x);
    const int max_steps = dvr::solvers::resolved_max_iterations(options, defaults());
    const dvr::core::Deadline deadline(options.time_limit_seconds);
    double step = settings.initial_step;
    int steps = 0;
    try {
      result.status = Status::kIterationLimit;
      result.message = "step limit reached";
      while (true) {
        assembly.evaluate(x.data(), true);
        const double f = assembly.objective();
        assembly.gradient(grad.data());
        double pg = 0.0, gmax = 0.0;
        for (int i = 0; i < n; ++i) {
          pg = std::max(pg, std::abs(x[i] - std::clamp(x[i] - grad[i], lo[i], hi[i])));
          gmax = std::max(gmax, std::abs(grad[i]));
        }
        if (pg <= options.tolerance * std::max(1.0, gmax)) {
          result.status = Status::kSuccess;
          result.message = "projected gradient below tolerance";
          break;
        }
        if (steps >= max_steps) break;
        if (deadline.expired()) {
          result.status = Status::kTimeLimit;
          result.message = "time limit reached";
          break;
        }
        bool accepted = false;
        for (; step > 1e-20; step *= settings.shrink) {
          for (int i = 0; i < n; ++i) trial[i] = x[i] - step * grad[i];
          project(trial);
          double decrease = 0.0;
          for (int i = 0; i < n; ++i) decrease += grad[i] * (trial[i] - x[i]);
          assembly.evaluate(trial.data(), false);
          if (assembly.objective() <= f + 1e-4 * decrease) {
            accepted = true;
            break;
          }
        }
        if (!accepted) {  // no descent along the arc: as converged as round-off allows
          result.status = Status::kSuccess;
          result.message = "no further decrease along the projection arc";
          break;
        }
        x.swap(trial);
        step /= settings.shrink;
        ++steps;
      }
    } catch (...) {
      apply_evaluator_exception(std::current_exception(), id(), result);
    }
    result.iterations = steps;
    result.evaluations = assembly.evaluation_count();
    finalize_result(assembly, x, options, result);  // shared feasibility and first-order re-check
    result.wall_seconds = watch.seconds();
    if (options.verbosity >= 1) {
      dvr::core::logger().info("{}: {} after {} steps, f = {:.10g}", id(), dvr::solvers::to_string(result.status),
                               steps, result.cost);
    }
    return result;
  }
};

}  // namespace

void register_projected_gradient_backend(dvr::solvers::SolverRegistry& registry) {
  registry.add(kId, [] { return std::make_unique<ProjectedGradientSolver>(); },
               "projected steepest descent with Armijo backtracking (bounds only; example extension)");
}

}  // namespace dvr_extension
