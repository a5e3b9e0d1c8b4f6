// NLopt 2.7 backends (C API): nlopt/slsqp, nlopt/auglag (L-BFGS inner solver), nlopt/mma,
// nlopt/ccsaq, nlopt/cobyla.
//
// NLopt wants constraint gradients dense and row-major (m x n), so the sparse Jacobian of the
// assembly is scattered into a dense buffer on every call: these backends are meant for small
// programs. SLSQP additionally keeps a dense n x n quasi-Newton matrix. Programs whose dense
// storage would exceed `max_dense_entries` are refused with kUnsupported rather than exhausting
// memory.
//
// Iterations: NLopt exposes no iteration count, only objective evaluations. Here one iteration is
// one objective evaluation: Options::max_iterations becomes NLopt's maxeval (default 3000; backend
// option `max_evaluations` overrides it) and Result::iterations == Result::evaluations == NLopt's count.
// AUGLAG evaluates the objective once more per outer iteration outside its inner solver, so it
// can end up to two evaluations above the cap. Options::tolerance becomes ftol_rel and xtol_rel
// (overridable; COBYLA's xtol_rel is at least 1e-6, see below). Options::time_limit_seconds is
// NLopt's maxtime, a wall clock checked between evaluations. Options::verbosity >= 1 logs a
// summary through core::logger(); NLopt itself prints nothing.
//
// Outcome mapping: SUCCESS / STOPVAL / FTOL / XTOL and ROUNDOFF_LIMITED -> kSuccess, then the
// shared re-check (finalize_result) downgrades a point with violated constraints to kInfeasible
// and a feasible one that fails the first-order check to kNotStationary (AUGLAG returns the best
// feasible point it saw with FTOL_REACHED when its multipliers all return to 0, e.g. the start);
// MAXEVAL -> kIterationLimit; MAXTIME -> kTimeLimit; FAILURE -> kInfeasible when the returned
// point violates constraints (SLSQP's "incompatible constraints"), else kSolverError;
// INVALID_ARGS, OUT_OF_MEMORY, an evaluator exception -> kSolverError. A stall test (see Context)
// ends runs that cycle at an infeasible point as kInfeasible. Backend option `objective_scale`
// (a number, "auto" or "gradient", see Settings; AUGLAG's default is "gradient" on programs with
// constraint rows) rescales the objective NLopt sees.
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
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

struct AlgorithmSpec {
  const char* id;
  nlopt_algorithm algorithm;
  bool equalities;
  bool needs_gradients;
  bool dense_square;  // keeps n x n matrices internally (SLSQP, COBYLA)
  const char* notes;
};

const AlgorithmSpec kAlgorithms[] = {
    {"nlopt/slsqp", NLOPT_LD_SLSQP, true, true, true,
     "sequential quadratic programming; dense n x n quasi-Newton matrix and dense constraint gradients: small "
     "programs only; 'roundoff limited' with violated constraints is reported infeasible"},
    {"nlopt/auglag", NLOPT_AUGLAG, true, true, false,
     "augmented Lagrangian with an L-BFGS inner solver; dense constraint gradients; an infeasible program "
     "usually ends at the evaluation limit (AUGLAG has no stall test)"},
    {"nlopt/mma", NLOPT_LD_MMA, false, true, false,
     "method of moving asymptotes; refuses equality constraints (MMA is for <= 0); dense constraint gradients"},
    {"nlopt/ccsaq", NLOPT_LD_CCSAQ, false, true, false,
     "conservative convex separable quadratic approximations; refuses equality constraints; dense constraint "
     "gradients"},
    {"nlopt/cobyla", NLOPT_LN_COBYLA, true, false, true,
     "derivative-free linear approximations; slow in many variables; equalities accepted (NLopt 2.7)"},
};

std::string nlopt_version_string() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return "NLopt " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using OptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

// What the callbacks share. Scratch buffers are sized once, before nlopt_optimize.
struct Context {
  ProgramAssembly* assembly = nullptr;
  nlopt_opt opt = nullptr;
  int n = 0;
  int m_eq = 0;
  std::vector<double> g;    // all constraints (equalities first)
  std::vector<double> jac;  // constraint Jacobian triplet values
  // (triplet index, dense offset inside its group's m_group x n block), per group.
  std::vector<std::pair<int, long>> eq_entries, ineq_entries;
  int verbosity = 0;
  double objective_scale = 1.0;  // backend option objective_scale: NLopt sees scale * f
  std::exception_ptr error;
  // Stall test: SLSQP (and AUGLAG at times) can cycle for ever on an infeasible program. When no
  // objective evaluation has reduced the smallest violation seen so far by 1% (nor reached the
  // feasibility tolerance) for `stall_limit` consecutive evaluations, the run stops as infeasible.
  double feasibility_tolerance = 1e-6;
  double best_violation = HUGE_VAL;
  long since_improvement = 0;
  long stall_limit = 0;  // 0: off
  bool stalled = false;
};

// Called once per objective evaluation (NLopt's unit of work; SLSQP may repeat a point).
void observe_point(Context& c) {
  if (c.stall_limit <= 0 || c.g.empty()) return;
  c.assembly->constraints(c.g.data());
  double v = 0.0;
  for (int i = 0; i < static_cast<int>(c.g.size()); ++i) {
    const double gi = c.g[static_cast<std::size_t>(i)];
    v = std::max(v, std::isnan(gi) ? HUGE_VAL : (i < c.m_eq ? std::abs(gi) : gi));
  }
  if (v <= c.feasibility_tolerance || v < 0.99 * c.best_violation) {
    c.best_violation = std::min(c.best_violation, v);
    c.since_improvement = 0;
  } else if (++c.since_improvement >= c.stall_limit) {
    c.stalled = true;
    nlopt_force_stop(c.opt);
  }
}

// Callbacks run inside C code: exceptions must not cross it. They are stored and NLopt is told to
// stop; solve() turns them into kSolverError (or rethrows an InternalError, a programming error).
void capture(Context& c) {
  if (!c.error) {
    c.error = std::current_exception();
  }
  nlopt_force_stop(c.opt);
}

// How objective_scale is chosen (backend option; see Settings).
enum class ScaleRule { kFixed, kGaussNewton, kGradient };

// The scale of `rule` at the start x: 1 / (mean over variables of 2 sum_i J_ij^2 of the residual
// rows) for kGaussNewton, 1 / |grad f|_inf for kGradient; at most 1, and 1 when the start cannot
// be evaluated (the solve itself reports the failing evaluator).
double start_scale(ProgramAssembly& assembly, const std::vector<double>& x, ScaleRule rule) {
  if (assembly.num_variables() == 0 || (rule == ScaleRule::kGaussNewton && assembly.num_residuals() == 0)) return 1.0;
  std::vector<double> values(rule == ScaleRule::kGaussNewton ? assembly.residual_jacobian_rows().size()
                                                             : static_cast<std::size_t>(assembly.num_variables()));
  try {
    assembly.evaluate(x.data(), true);
    if (rule == ScaleRule::kGaussNewton) {
      assembly.residual_jacobian(values.data());
    } else {
      assembly.gradient(values.data());
    }
  } catch (const core::InternalError&) {
    throw;
  } catch (...) {
    return 1.0;
  }
  double size = 0.0;
  for (double v : values) size = rule == ScaleRule::kGaussNewton ? size + 2.0 * v * v : std::max(size, std::abs(v));
  if (rule == ScaleRule::kGaussNewton) size /= assembly.num_variables();
  return std::isfinite(size) && size > 1.0 ? 1.0 / size : 1.0;
}

double objective_callback(unsigned n, const double* x, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  try {
    c.assembly->evaluate(x, grad != nullptr);
    observe_point(c);
    if (grad) {
      c.assembly->gradient(grad);
      if (c.objective_scale != 1.0) {
        for (unsigned i = 0; i < n; ++i) grad[i] *= c.objective_scale;
      }
    }
    const double f = c.objective_scale * c.assembly->objective();
    if (c.verbosity >= 3) core::logger().info("nlopt: f = {:.10g}", f);
    return f;
  } catch (...) {
    capture(c);
    if (grad) std::fill(grad, grad + n, 0.0);
    return HUGE_VAL;
  }
}

void constraint_group(Context& c, bool equality, unsigned m, double* result, const double* x, double* grad) {
  try {
    c.assembly->evaluate(x, grad != nullptr);
    c.assembly->constraints(c.g.data());
    const int offset = equality ? 0 : c.m_eq;
    std::copy(c.g.begin() + offset, c.g.begin() + offset + m, result);
    if (grad) {
      c.assembly->constraint_jacobian(c.jac.data());
      std::fill(grad, grad + static_cast<long>(m) * c.n, 0.0);
      for (const auto& [k, dense] : equality ? c.eq_entries : c.ineq_entries) grad[dense] += c.jac[k];
    }
  } catch (...) {
    capture(c);
    std::fill(result, result + m, HUGE_VAL);
  }
}

void equality_callback(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  constraint_group(*static_cast<Context*>(data), true, m, result, x, grad);
}
void inequality_callback(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  constraint_group(*static_cast<Context*>(data), false, m, result, x, grad);
}

class NloptSolver : public Solver {
 public:
  explicit NloptSolver(const AlgorithmSpec& spec) : spec_(spec) {}

  std::string id() const override { return spec_.id; }
  std::string version() const override { return nlopt_version_string(); }
  Capabilities capabilities() const override {
    Capabilities c;
    c.equalities = spec_.equalities;
    c.inequalities = true;
    c.bounds = true;
    c.needs_gradients = spec_.needs_gradients;
    c.exploits_sum_of_squares = false;
    c.notes = spec_.notes;
    return c;
  }

  // One NLopt iteration here is one objective evaluation; the motion layer's bounds need up to
  // a few thousand (the CLI's default before backends had their own).
  BackendDefaults defaults() const override { return {3000, "objective evaluations"}; }
  void validate_options(const std::map<std::string, std::string>& backend) const override {
    Options o;
    o.backend = backend;
    settings(o);
  }

  Result solve(const Program& program, const std::vector<double>& x0, const Options& options) override;

 private:
  // The typed backend options with their defaults from the common options; throws InputError.
  struct Settings {
    double ftol_rel, ftol_abs, xtol_rel, xtol_abs, stopval;
    long max_evaluations;
    double constraint_tol, max_dense, local_ftol_rel, local_xtol_rel;
    long vector_storage;
    double initial_step;
    ScaleRule scale_rule;
    bool scale_given;  // objective_scale set by the caller
    double fixed_scale;
    long stall_evaluations;  // -1: the default, which depends on the number of variables
  };
  Settings settings(const Options& options) const {
    const BackendOptions bo(id(), options.backend, known_options());
    Settings st{};
    st.ftol_rel = bo.get_double("ftol_rel", options.tolerance, 0.0);
    st.ftol_abs = bo.get_double("ftol_abs", 0.0, 0.0);
    // COBYLA in NLopt 2.7 cycles at roundoff instead of stopping when its trust radius must
    // shrink below about 1e-7 relative, so its default step tolerance is not finer than 1e-6.
    const double default_xtol = spec_.needs_gradients ? options.tolerance : std::max(options.tolerance, 1e-6);
    st.xtol_rel = bo.get_double("xtol_rel", default_xtol, 0.0);
    st.xtol_abs = bo.get_double("xtol_abs", 0.0, 0.0);
    st.stopval = bo.get_double("stopval", -HUGE_VAL);
    st.max_evaluations = bo.get_int("max_evaluations", resolved_max_iterations(options, defaults()), 1);
    st.constraint_tol = bo.get_double("constraint_tolerance", options.feasibility_tolerance, 0.0);
    st.max_dense = bo.get_double("max_dense_entries", 2e7, 1.0);
    st.local_ftol_rel = bo.get_double("local_ftol_rel", options.tolerance, 0.0);
    st.local_xtol_rel = bo.get_double("local_xtol_rel", options.tolerance, 0.0);
    st.vector_storage = bo.get_int("vector_storage", 0, 0, 100000);
    st.initial_step = bo.get_double("initial_step", 0.0, 0.0);
    // objective_scale: NLopt minimizes scale * f. "auto" divides by the mean Gauss-Newton
    // curvature 2 sum_i J_ij^2 of the sum-of-squares rows at the start (when above 1): SLSQP's
    // quasi-Newton matrix starts as the identity, and a badly scaled objective costs it hundreds
    // of iterations (the motion layer's control costs have curvature ~1e5). "gradient" divides
    // by the largest objective gradient entry at the start (when above 1). Without the option:
    // "gradient" for AUGLAG on a program with constraint rows (see solve()), else 1. AUGLAG's
    // first penalty is 10 whatever the size of f when the start is feasible (Birgin and
    // Martinez' rule 2|f| / |c|^2 needs a violation), so a steep objective outruns it (HS037,
    // third_party_notes/nlopt.md).
    st.scale_given = bo.has("objective_scale");
    const std::string scale_text = st.scale_given ? options.backend.at("objective_scale") : "1";
    st.scale_rule = scale_text == "auto"       ? ScaleRule::kGaussNewton
                    : scale_text == "gradient" ? ScaleRule::kGradient
                                               : ScaleRule::kFixed;
    st.fixed_scale = st.scale_rule != ScaleRule::kFixed ? 1.0 : bo.get_double("objective_scale", 1.0, 1e-12);
    st.stall_evaluations = bo.has("stall_evaluations") ? bo.get_int("stall_evaluations", 0, 0) : -1;
    return st;
  }

  std::vector<std::string> known_options() const {
    std::vector<std::string> keys = {"ftol_rel",           "ftol_abs", "xtol_rel",          "xtol_abs",
                                     "stopval",            "max_evaluations", "constraint_tolerance",
                                     "max_dense_entries", "stall_evaluations", "objective_scale"};
    if (spec_.algorithm == NLOPT_AUGLAG) {
      for (const char* k : {"local_ftol_rel", "local_xtol_rel", "vector_storage"}) keys.emplace_back(k);
    }
    if (!spec_.needs_gradients) keys.emplace_back("initial_step");
    std::sort(keys.begin(), keys.end());
    return keys;
  }

  AlgorithmSpec spec_;
};

Result NloptSolver::solve(const Program& program, const std::vector<double>& x0, const Options& options) {
  core::Stopwatch watch;
  Result result;
  result.solver_id = id();
  result.solver_version = version();

  // Options first: a bad option is an error whatever the program.
  const Settings st = settings(options);
  const double ftol_rel = st.ftol_rel, ftol_abs = st.ftol_abs, xtol_rel = st.xtol_rel, xtol_abs = st.xtol_abs;
  const double stopval = st.stopval, constraint_tol = st.constraint_tol, max_dense = st.max_dense;
  const double local_ftol_rel = st.local_ftol_rel, local_xtol_rel = st.local_xtol_rel, initial_step = st.initial_step;
  const long max_evaluations = st.max_evaluations, vector_storage = st.vector_storage;
  const double fixed_scale = st.fixed_scale;
  const int n = program.num_variables();
  const long stall_evaluations = st.stall_evaluations >= 0 ? st.stall_evaluations : std::max(500L, 20L * (n + 1));

  DVR_DEMAND(static_cast<int>(x0.size()) == n, id() << ": x0 has " << x0.size() << " values for " << n << " variables");

  auto refuse = [&](const std::string& why) {
    result.status = Status::kUnsupported;
    result.message = id() + ": " + why;
    result.x = x0;
    result.wall_seconds = watch.seconds();
    return result;
  };
  const int m_eq = program.num_rows(RowType::kEquality);
  const int m_ineq = program.num_rows(RowType::kInequality);
  // AUGLAG's penalty has to match the objective only where there are constraint rows (bounds go
  // to its L-BFGS as they are); an unconstrained program keeps its own objective.
  const ScaleRule scale_rule = !st.scale_given && spec_.algorithm == NLOPT_AUGLAG && m_eq + m_ineq > 0
                                   ? ScaleRule::kGradient
                                   : st.scale_rule;
  if (m_eq > 0 && !spec_.equalities) {
    return refuse("MMA/CCSAQ handle only inequality constraints; use nlopt/slsqp or nlopt/auglag (program has " +
                  std::to_string(m_eq) + " equality rows)");
  }
  const double dense_entries = static_cast<double>(std::max(m_eq, m_ineq)) * n +
                               (spec_.dense_square ? 0.5 * static_cast<double>(n) * (n + 1) : 0.0);
  if (dense_entries > max_dense) {
    std::ostringstream why;
    why << "needs about " << dense_entries << " dense matrix entries (n = " << n << ", " << m_eq << " equalities, "
        << m_ineq << " inequalities), above max_dense_entries = " << max_dense << "; NLopt is for small programs";
    return refuse(why.str());
  }

  ProgramAssembly assembly(program);
  // NLopt rejects a start outside the bounds (INVALID_ARGS); start from the nearest point inside.
  std::vector<double> x(x0);
  assembly.clamp_to_bounds(x);
  if (n == 0) {
    result.status = Status::kSuccess;
    result.message = "no variables";
    finalize_result(assembly, x, options, result);
    result.wall_seconds = watch.seconds();
    return result;
  }

  OptHandle opt(nlopt_create(spec_.algorithm, static_cast<unsigned>(n)));
  if (!opt) {
    result.status = Status::kSolverError;
    result.message = id() + ": nlopt_create failed";
    result.x = x;
    return result;
  }
  Context ctx;
  ctx.assembly = &assembly;
  ctx.opt = opt.get();
  ctx.objective_scale = scale_rule == ScaleRule::kFixed ? fixed_scale : start_scale(assembly, x, scale_rule);
  if (options.verbosity >= 1 && scale_rule != ScaleRule::kFixed) {
    core::logger().info("{}: objective_scale = {:.3g}", id(), ctx.objective_scale);
  }
  ctx.n = n;
  ctx.m_eq = m_eq;
  ctx.verbosity = options.verbosity;
  ctx.feasibility_tolerance = options.feasibility_tolerance;
  ctx.stall_limit = stall_evaluations;
  ctx.g.resize(static_cast<std::size_t>(m_eq + m_ineq));
  ctx.jac.resize(assembly.constraint_jacobian_rows().size());
  for (std::size_t k = 0; k < ctx.jac.size(); ++k) {
    const int row = assembly.constraint_jacobian_rows()[k];
    const int col = assembly.constraint_jacobian_cols()[k];
    if (row < m_eq) {
      ctx.eq_entries.emplace_back(static_cast<int>(k), static_cast<long>(row) * n + col);
    } else {
      ctx.ineq_entries.emplace_back(static_cast<int>(k), static_cast<long>(row - m_eq) * n + col);
    }
  }

  // Set-up calls fail only on invalid arguments; collect the first failure.
  nlopt_result setup = NLOPT_SUCCESS;
  auto check = [&](nlopt_result r) {
    if (r < 0 && setup >= 0) setup = r;
  };
  check(nlopt_set_lower_bounds(opt.get(), assembly.lower_bounds().data()));
  check(nlopt_set_upper_bounds(opt.get(), assembly.upper_bounds().data()));
  check(nlopt_set_min_objective(opt.get(), objective_callback, &ctx));
  if (m_eq > 0) {
    const std::vector<double> tol(static_cast<std::size_t>(m_eq), constraint_tol);
    check(nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(m_eq), equality_callback, &ctx, tol.data()));
  }
  if (m_ineq > 0) {
    const std::vector<double> tol(static_cast<std::size_t>(m_ineq), constraint_tol);
    check(nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(m_ineq), inequality_callback, &ctx,
                                           tol.data()));
  }
  check(nlopt_set_ftol_rel(opt.get(), ftol_rel));
  check(nlopt_set_ftol_abs(opt.get(), ftol_abs));
  check(nlopt_set_xtol_rel(opt.get(), xtol_rel));
  check(nlopt_set_xtol_abs1(opt.get(), xtol_abs));
  check(nlopt_set_stopval(opt.get(), stopval));
  check(nlopt_set_maxeval(opt.get(), static_cast<int>(max_evaluations)));
  if (options.time_limit_seconds > 0) check(nlopt_set_maxtime(opt.get(), options.time_limit_seconds));
  if (initial_step > 0) check(nlopt_set_initial_step1(opt.get(), initial_step));
  if (spec_.algorithm == NLOPT_AUGLAG) {
    // The local optimizer is copied by set_local_optimizer; AUGLAG hands it the remaining
    // evaluation and time budget of each outer iteration itself.
    OptHandle local(nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(n)));
    if (!local) {
      setup = NLOPT_OUT_OF_MEMORY;
    } else {
      check(nlopt_set_ftol_rel(local.get(), local_ftol_rel));
      check(nlopt_set_xtol_rel(local.get(), local_xtol_rel));
      if (vector_storage > 0) check(nlopt_set_vector_storage(local.get(), static_cast<unsigned>(vector_storage)));
      check(nlopt_set_local_optimizer(opt.get(), local.get()));
    }
  }
  if (setup < 0) {
    const char* msg = nlopt_get_errmsg(opt.get());
    result.status = Status::kSolverError;
    result.message = id() + ": set-up failed: " + nlopt_result_to_string(setup) + (msg ? std::string(": ") + msg : "");
    result.x = x;
    result.wall_seconds = watch.seconds();
    return result;
  }

  double minf = HUGE_VAL;
  const nlopt_result rc = nlopt_optimize(opt.get(), x.data(), &minf);
  result.evaluations = nlopt_get_numevals(opt.get());
  result.iterations = result.evaluations;
  const char* errmsg = nlopt_get_errmsg(opt.get());
  result.message = std::string("NLopt: ") + nlopt_result_to_string(rc) + (errmsg ? std::string(": ") + errmsg : "");

  bool failure_may_be_infeasible = false;
  switch (rc) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    // Roundoff-limited: NLopt cannot make progress. The shared re-check below turns it into
    // kInfeasible when constraints are violated; otherwise the point is feasible and kept.
    case NLOPT_ROUNDOFF_LIMITED:
      result.status = Status::kSuccess;
      break;
    case NLOPT_MAXEVAL_REACHED:
      result.status = Status::kIterationLimit;
      break;
    case NLOPT_MAXTIME_REACHED:
      result.status = Status::kTimeLimit;
      break;
    case NLOPT_FAILURE:
      // SLSQP reports e.g. incompatible linearized constraints this way: stuck, possibly infeasible.
      result.status = Status::kSolverError;
      failure_may_be_infeasible = true;
      break;
    default:  // INVALID_ARGS, OUT_OF_MEMORY, FORCED_STOP
      result.status = Status::kSolverError;
      break;
  }
  if (ctx.stalled) {
    result.status = Status::kSolverError;
    result.message = id() + ": stopped after " + std::to_string(stall_evaluations) +
                     " evaluations without reducing the constraint violation (smallest seen " +
                     std::to_string(ctx.best_violation) + ")";
    failure_may_be_infeasible = true;
  }
  if (ctx.error) {
    apply_evaluator_exception(ctx.error, id(), result);
    failure_may_be_infeasible = false;
  }
  // nlopt_optimize leaves x at the best point it found (the last one for some failures). If the
  // final evaluation throws, max_violation stays 0 and the status stays kSolverError.
  finalize_result(assembly, x, options, result);
  if (failure_may_be_infeasible && result.max_violation > options.feasibility_tolerance) {
    result.status = Status::kInfeasible;
  }
  result.wall_seconds = watch.seconds();
  if (options.verbosity >= 1) {
    core::logger().info("{}: {} after {} evaluations, f = {:.10g}, max violation {:.3g}", id(), to_string(result.status),
                        result.evaluations, result.cost, result.max_violation);
  }
  return result;
}

}  // namespace

void register_nlopt_backends(SolverRegistry& registry) {
  for (const AlgorithmSpec& spec : kAlgorithms) {
    registry.add(spec.id, [spec] { return std::make_unique<NloptSolver>(spec); }, spec.notes);
  }
}

}  // namespace dvr::solvers
