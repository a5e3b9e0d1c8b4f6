// Backend "ipopt": Ipopt 3.11 (Debian coinor-libipopt) through its TNLP interface, with the
// assembly's sparse constraint Jacobian and, by default, the assembly's Lagrangian Hessian
// (Gauss-Newton 2 J^T J of the sum-of-squares rows plus evaluator-supplied second derivatives);
// backend option hessian_approximation: limited-memory switches to Ipopt's L-BFGS.
//
// Thread safety: every solve runs behind one process-wide mutex. Ipopt 3.11 uses the sequential
// MUMPS (libdmumps_seq), whose Fortran code keeps global state and is not re-entrant, so two
// Ipopt solves must never overlap. Concurrent callers therefore queue; the time limit counts the
// wait (it is a wall-clock budget from the call of solve()).
//
// Time limit: Ipopt 3.11 has only max_cpu_time (process CPU time, all threads), so the wall-clock
// budget is also enforced here, checked once per iteration in intermediate_callback.
//
// Fixed cost per solve: Ipopt 3.11 times every task with getrusage (always on; 3.11 has no
// timing_statistics option) and MUMPS 5.5 walks its whole structure by field name on every call
// (dmumps_compute_memory_save: about a third of a tiny solve); neither is configurable. What is
// cheap here is not registering Ipopt's options again per solve (see make_application).
//
// Options: tolerance -> tol, max_iterations -> max_iter (<= 0: 1000), time_limit_seconds ->
// max_cpu_time (plus the wall-clock check), verbosity -> print_level (0: no console output at
// all). Backend options are the typed whitelist in known_options() below; an unknown key, a
// malformed value or a value Ipopt rejects is a core::InputError (also from validate_options(),
// which checks values against Ipopt's option registry without solving). Status mapping: see the switch at the end of solve().
// An interrupt (core::request_interrupt, polled once per iteration) ends the solve as kTimeLimit
// with "(interrupted)" in the message.
// dvr's own backend options (not Ipopt's): stall_iterations N (0: off) and stall_reduction r
// (default 0.01) stop a solve as kInfeasible once the best constraint violation seen so far
// (Ipopt's inf_pr, also during restoration) is above the feasibility tolerance and has not
// fallen below (1 - r) times the best of N iterations earlier: a run that no longer gets closer
// to feasibility (for example stuck in the restoration phase) ends instead of running to
// max_iter. Checked in intermediate_callback. keep_feasible_iterate yes (dvr; default no): every
// regular iterate whose inf_pr is small is re-checked with the shared violation test; when the
// run ends without success (iteration limit, stall, local infeasibility, restoration failure)
// after such an iterate was within the feasibility tolerance (by Ipopt's inf_pr, which is at most
// the unscaled violation; the point returned passes the shared re-check), the one with the lowest
// objective is returned with status kIterationLimit (kTimeLimit when the clock stopped it) and
// the message "... best feasible iterate k returned": a feasible point, not an optimum. Ipopt can cycle around a feasible optimum with collision rows switching closest
// features and stop wherever the cycle is at its iteration limit. With feasible_stall_iterations N
// > 0 too (dvr), the run stops once the best feasible iterate's cost has not fallen by 0.1 %
// (relative) for N iterations, and returns that iterate.
// Multipliers: Result::duals holds Ipopt's final z_L, z_U and lambda (the last iterate's, also
// when a kept feasible iterate is returned). Options::warm_duals that fit the program switch on
// warm_start_init_point for that solve and are handed to Ipopt in get_starting_point; the
// warm_start_*_push / _frac options tune how far Ipopt moves them into the interior.
// Evaluator exceptions are captured and handled after Ipopt returns (apply_evaluator_exception:
// InternalError propagates, others give kSolverError); Ipopt's own failures never throw.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpOrigIpoptNLP.hpp>
#include <coin/IpTNLPAdapter.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpoptConfig.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/stopwatch.h"
#include "solvers/assembly.h"
#include "solvers/backends.h"

namespace dvr::solvers {
namespace {

constexpr const char* kId = "ipopt";
// Ipopt treats |bound| >= 1e19 as "no bound" (nlp_lower_bound_inf / nlp_upper_bound_inf).
constexpr double kIpoptInf = 2e19;

enum class OptionType { kInt, kDouble, kString };

// Backend options passed through to Ipopt (after typed parsing; Ipopt then validates ranges and
// enumerated values). tol, max_iter, max_cpu_time-by-default and print_level-by-default come from
// the common options; hessian_approximation is interpreted here.
const std::map<std::string, OptionType>& known_options() {
  static const std::map<std::string, OptionType> options = {
      {"hessian_approximation", OptionType::kString},  // exact (default) | gauss-newton | limited-memory
      {"acceptable_tol", OptionType::kDouble},
      {"acceptable_iter", OptionType::kInt},
      {"acceptable_constr_viol_tol", OptionType::kDouble},
      {"acceptable_dual_inf_tol", OptionType::kDouble},
      {"acceptable_compl_inf_tol", OptionType::kDouble},
      {"acceptable_obj_change_tol", OptionType::kDouble},
      {"alpha_for_y", OptionType::kString},
      {"bound_frac", OptionType::kDouble},
      {"bound_push", OptionType::kDouble},
      {"bound_relax_factor", OptionType::kDouble},
      {"compl_inf_tol", OptionType::kDouble},
      {"constr_viol_tol", OptionType::kDouble},
      {"derivative_test", OptionType::kString},
      {"derivative_test_tol", OptionType::kDouble},
      {"derivative_test_perturbation", OptionType::kDouble},
      {"derivative_test_print_all", OptionType::kString},
      {"diverging_iterates_tol", OptionType::kDouble},
      {"dual_inf_tol", OptionType::kDouble},
      {"expect_infeasible_problem", OptionType::kString},
      {"first_hessian_perturbation", OptionType::kDouble},
      {"fixed_variable_treatment", OptionType::kString},
      {"honor_original_bounds", OptionType::kString},
      {"limited_memory_max_history", OptionType::kInt},
      {"limited_memory_update_type", OptionType::kString},
      {"linear_solver", OptionType::kString},
      {"max_cpu_time", OptionType::kDouble},
      {"max_hessian_perturbation", OptionType::kDouble},
      {"max_soc", OptionType::kInt},
      {"mehrotra_algorithm", OptionType::kString},
      {"min_hessian_perturbation", OptionType::kDouble},
      {"mu_init", OptionType::kDouble},
      {"mu_oracle", OptionType::kString},
      {"mu_strategy", OptionType::kString},
      {"mumps_mem_percent", OptionType::kInt},
      {"mumps_permuting_scaling", OptionType::kInt},
      {"mumps_pivot_order", OptionType::kInt},
      {"mumps_pivtol", OptionType::kDouble},
      {"mumps_pivtolmax", OptionType::kDouble},
      {"mumps_scaling", OptionType::kInt},
      {"neg_curv_test_tol", OptionType::kDouble},
      {"nlp_scaling_method", OptionType::kString},
      {"obj_scaling_factor", OptionType::kDouble},
      {"perturb_always_cd", OptionType::kString},
      {"perturb_dec_fact", OptionType::kDouble},
      {"perturb_inc_fact", OptionType::kDouble},
      {"perturb_inc_fact_first", OptionType::kDouble},
      {"print_level", OptionType::kInt},
      {"print_timing_statistics", OptionType::kString},
      {"recalc_y", OptionType::kString},
      {"reuse_application", OptionType::kString},  // dvr: yes (default) | no, see make_application
      {"feasible_stall_iterations", OptionType::kInt},  // dvr: see the header comment
      {"keep_feasible_iterate", OptionType::kString},  // dvr: see the header comment
      {"stall_iterations", OptionType::kInt},      // dvr: see the header comment
      {"stall_reduction", OptionType::kDouble},    // dvr
      {"start_with_resto", OptionType::kString},
      {"tiny_step_tol", OptionType::kDouble},
      // Only read when the solve starts from Options::warm_duals (warm_start_init_point is set by
      // the backend then, never by the caller: a warm start without multipliers cannot start).
      {"warm_start_bound_frac", OptionType::kDouble},
      {"warm_start_bound_push", OptionType::kDouble},
      {"warm_start_mult_bound_push", OptionType::kDouble},
      {"warm_start_mult_init_max", OptionType::kDouble},
      {"warm_start_slack_bound_frac", OptionType::kDouble},
      {"warm_start_slack_bound_push", OptionType::kDouble},
      {"watchdog_shortened_iter_trigger", OptionType::kInt},
  };
  return options;
}

// Keys users might try that are common options instead.
const std::map<std::string, std::string>& common_option_hints() {
  static const std::map<std::string, std::string> hints = {
      {"tol", "tolerance"}, {"max_iter", "max_iterations"}, {"max_wall_time", "time_limit_seconds"}};
  return hints;
}

struct ParsedOption {
  OptionType type;
  int int_value = 0;
  double double_value = 0.0;
  std::string string_value;
};

[[noreturn]] void option_error(const std::string& message) {
  throw core::InputError(core::InputLocation{}, std::string(kId) + ": " + message);
}

std::string known_option_list() {
  std::string out;
  for (const auto& [key, type] : known_options()) out += (out.empty() ? "" : ", ") + key;
  return out;
}

ParsedOption parse_option(const std::string& key, const std::string& text) {
  auto it = known_options().find(key);
  if (it == known_options().end()) {
    std::string hint;
    if (auto h = common_option_hints().find(key); h != common_option_hints().end()) {
      hint = " (use the common option '" + h->second + "')";
    }
    option_error("unknown backend option '" + key + "'" + hint + " (known: " + known_option_list() + ")");
  }
  ParsedOption parsed;
  parsed.type = it->second;
  const char* begin = text.c_str();
  char* end = nullptr;
  switch (parsed.type) {
    case OptionType::kInt: {
      errno = 0;
      const long value = std::strtol(begin, &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE || value < -2147483647L || value > 2147483647L) {
        option_error("backend option '" + key + "': " + core::expected_got("an integer", "\"" + text + "\""));
      }
      parsed.int_value = static_cast<int>(value);
      break;
    }
    case OptionType::kDouble: {
      errno = 0;
      const double value = std::strtod(begin, &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
        option_error("backend option '" + key + "': " + core::expected_got("a number", "\"" + text + "\""));
      }
      parsed.double_value = value;
      break;
    }
    case OptionType::kString:
      if (text.empty()) option_error("backend option '" + key + "': " + core::expected_got("a value", "\"\""));
      parsed.string_value = text;
      break;
  }
  return parsed;
}

const char* return_status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

// Ipopt's view of a ProgramAssembly. Evaluation errors thrown by evaluators are captured (Ipopt
// would swallow them) and handled by solve() once Ipopt has returned.
class ProgramTnlp : public Ipopt::TNLP {
 public:
  // `warm` (may be null) must fit the assembly (Duals::fits) when given.
  ProgramTnlp(ProgramAssembly& assembly, const std::vector<double>& x0, bool exact_hessian,
              const core::Deadline& deadline, const Duals* warm)
      : a_(assembly), x0_(x0), exact_hessian_(exact_hessian), deadline_(deadline), warm_(warm), x_final_(x0) {}

  void set_keep_feasible(bool keep, double tolerance, int stall) {
    keep_feasible_ = keep;
    keep_tolerance_ = tolerance;
    feasible_stall_ = stall;
  }
  bool feasible_stalled() const { return feasible_stalled_; }
  const std::vector<double>& best_feasible() const { return best_x_; }
  int best_feasible_iteration() const { return best_iteration_; }

  // Stall detection (stall_iterations > 0): see the header comment.
  void set_stall(int iterations, double reduction, double tolerance) {
    stall_iterations_ = iterations;
    stall_reduction_ = reduction;
    stall_tolerance_ = tolerance;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = a_.num_variables();
    m = a_.num_constraints();
    nnz_jac_g = static_cast<Ipopt::Index>(a_.constraint_jacobian_rows().size());
    nnz_h_lag = exact_hessian_ ? static_cast<Ipopt::Index>(a_.hessian_rows().size()) : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = std::max(a_.lower_bounds()[i], -kIpoptInf);
      x_u[i] = std::min(a_.upper_bounds()[i], kIpoptInf);
    }
    const int m_eq = a_.num_equalities();
    for (Ipopt::Index j = 0; j < m; ++j) {
      g_l[j] = j < m_eq ? 0.0 : -kIpoptInf;
      g_u[j] = 0.0;
    }
    return true;
  }

  // Ipopt asks for multipliers only with warm_start_init_point, which solve() sets when it was
  // given fitting Options::warm_duals.
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_l,
                          Ipopt::Number* z_u, Ipopt::Index, bool init_lambda, Ipopt::Number* lambda) override {
    if ((init_z || init_lambda) && warm_ == nullptr) return false;
    if (init_x) std::copy(x0_.begin(), x0_.end(), x);
    if (init_z) {
      std::copy(warm_->lower.begin(), warm_->lower.end(), z_l);
      std::copy(warm_->upper.begin(), warm_->upper.end(), z_u);
    }
    if (init_lambda) std::copy(warm_->rows.begin(), warm_->rows.end(), lambda);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    return guarded([&] {
      // Values and Jacobians together: most trial points are accepted and then need both.
      a_.evaluate(x, true);
      obj_value = a_.objective();
    });
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    return guarded([&] {
      a_.evaluate(x, true);
      a_.gradient(grad_f);
    });
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    return guarded([&] {
      a_.evaluate(x, true);
      a_.constraints(g);
    });
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele_jac, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      const auto& rows = a_.constraint_jacobian_rows();
      const auto& cols = a_.constraint_jacobian_cols();
      for (Ipopt::Index k = 0; k < nele_jac; ++k) {
        iRow[k] = rows[k];
        jCol[k] = cols[k];
      }
      return true;
    }
    return guarded([&] {
      a_.evaluate(x, true);
      a_.constraint_jacobian(values);
    });
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (!exact_hessian_) return false;
    if (values == nullptr) {
      const auto& rows = a_.hessian_rows();
      const auto& cols = a_.hessian_cols();
      for (Ipopt::Index k = 0; k < nele_hess; ++k) {
        iRow[k] = rows[k];
        jCol[k] = cols[k];
      }
      return true;
    }
    return guarded([&] {
      a_.evaluate(x, true);
      a_.hessian(obj_factor, lambda, values);
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_l,
                         const Ipopt::Number* z_u, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (x != nullptr) x_final_.assign(x, x + n);
    if (z_l != nullptr && z_u != nullptr && lambda != nullptr) {
      duals_.lower.assign(z_l, z_l + n);
      duals_.upper.assign(z_u, z_u + n);
      duals_.rows.assign(lambda, lambda + m);
    }
    have_final_ = true;
  }
  const Duals& duals() const { return duals_; }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    last_iteration_ = std::max(last_iteration_, static_cast<int>(iter));
    // inf_pr is at most the unscaled violation (Ipopt's row scaling factors are <= 1), so this
    // filter never skips an iterate that is within the tolerance.
    if (keep_feasible_ && mode == Ipopt::RegularMode && inf_pr <= keep_tolerance_ && ip_data && ip_cq) {
      keep_if_feasible(*ip_data, *ip_cq, static_cast<int>(iter), obj);
    }
    if (feasible_stall_ > 0 && !best_x_.empty() && iter - improved_iteration_ >= feasible_stall_) {
      feasible_stalled_ = true;
      return false;
    }
    if (stall_iterations_ > 0 && iter >= 0) {
      const double best = best_violation_.empty() ? inf_pr : std::min(best_violation_.back(), inf_pr);
      best_violation_.resize(static_cast<std::size_t>(iter) + 1, best);
      best_violation_[static_cast<std::size_t>(iter)] = best;
      if (iter >= stall_iterations_ && best > stall_tolerance_ &&
          best > (1.0 - stall_reduction_) * best_violation_[static_cast<std::size_t>(iter - stall_iterations_)]) {
        stalled_ = true;
        return false;
      }
    }
    if (deadline_.expired()) {
      stopped_at_deadline_ = true;
      return false;
    }
    if (core::interrupt_requested()) {
      interrupted_ = true;
      return false;
    }
    return true;
  }

  const std::vector<double>& final_x() const { return x_final_; }
  bool have_final() const { return have_final_; }
  int last_iteration() const { return last_iteration_; }
  bool stopped_at_deadline() const { return stopped_at_deadline_; }
  bool stalled() const { return stalled_; }

 private:
  // Records the current iterate (in the program's variable order, through Ipopt's TNLPAdapter)
  // when Ipopt's own numbers say it is within the tolerance with the lowest objective so far; the
  // shared re-check runs once, on the point returned.
  void keep_if_feasible(const Ipopt::IpoptData& data, Ipopt::IpoptCalculatedQuantities& cq, int iter, double obj) {
    if (!best_x_.empty() && obj >= best_cost_) return;
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(cq.GetIpoptNLP()));
    if (orig == nullptr || !Ipopt::IsValid(data.curr())) return;
    auto* adapter = dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp()));
    if (adapter == nullptr) return;
    if (best_x_.empty() || obj < best_cost_ - 1e-3 * std::abs(best_cost_)) improved_iteration_ = iter;
    best_x_.resize(static_cast<std::size_t>(a_.num_variables()));
    adapter->ResortX(*data.curr()->x(), best_x_.data());
    best_cost_ = obj;
    best_iteration_ = iter;
  }

 public:
  bool interrupted() const { return interrupted_; }
  std::exception_ptr evaluator_error() const { return evaluator_error_; }

 private:
  template <typename F>
  bool guarded(F&& body) {
    try {
      body();
      return true;
    } catch (...) {
      if (!evaluator_error_) evaluator_error_ = std::current_exception();
      // Ipopt turns a thrown non-Ipopt exception into NonIpopt_Exception_Thrown and stops.
      throw;
    }
  }

  ProgramAssembly& a_;
  const std::vector<double>& x0_;
  bool exact_hessian_;
  const core::Deadline& deadline_;
  const Duals* warm_;
  Duals duals_;
  std::vector<double> x_final_;
  bool have_final_ = false;
  int last_iteration_ = 0;
  bool stopped_at_deadline_ = false;
  int stall_iterations_ = 0;
  double stall_reduction_ = 0.01, stall_tolerance_ = 0.0;
  std::vector<double> best_violation_;  // per iteration: the smallest inf_pr so far
  bool stalled_ = false;
  bool keep_feasible_ = false;
  double keep_tolerance_ = 0.0;
  std::vector<double> best_x_;  // the best feasible iterate by Ipopt's numbers (keep_feasible_iterate)
  double best_cost_ = 0.0;
  int best_iteration_ = -1;
  int feasible_stall_ = 0, improved_iteration_ = 0;
  bool feasible_stalled_ = false;
  bool interrupted_ = false;
  std::exception_ptr evaluator_error_;
};

std::mutex& ipopt_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Constructing an IpoptApplication registers all of Ipopt's ~400 options (strings, maps,
// allocations): about 0.3-0.5 ms of CPU per solve, 10-15 % of a tiny program's solve. The
// registry is read-only after registration, so it is built once and every solve gets a fresh
// application (fresh options list and algorithm objects, nothing carried over from the previous
// solve) on top of it. Two journalists: one without any journal (verbosity 0: nothing printed, not
// even the banner) and one with the console journal; Initialize() sets the console journal's
// print level per solve and adds no journal (output_file is not among the options passed
// through). Used under ipopt_mutex() only: Ipopt's SmartPtr reference counts are not atomic.
struct SharedIpopt {
  Ipopt::SmartPtr<Ipopt::RegisteredOptions> registered;
  Ipopt::SmartPtr<Ipopt::Journalist> quiet, console;
};

const SharedIpopt& shared_ipopt() {
  static const SharedIpopt shared = [] {
    SharedIpopt s;
    // The console journal is created the way IpoptApplication(true) creates it.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> with_console = new Ipopt::IpoptApplication(true);
    s.registered = with_console->RegOptions();
    s.console = with_console->Jnlst();
    s.quiet = new Ipopt::Journalist();
    return s;
  }();
  return shared;
}

// A fresh application on the shared registry (reuse_application no: Ipopt's own constructor, which
// registers everything again; kept to measure the difference side by side).
Ipopt::SmartPtr<Ipopt::IpoptApplication> make_application(bool console, bool reuse_registry) {
  if (!reuse_registry) return new Ipopt::IpoptApplication(console);
  const SharedIpopt& shared = shared_ipopt();
  const Ipopt::SmartPtr<Ipopt::Journalist>& journalist = console ? shared.console : shared.quiet;
  return new Ipopt::IpoptApplication(shared.registered, new Ipopt::OptionsList(shared.registered, journalist),
                                     journalist);
}

// Whether Ipopt's option registry accepts `value` for `key` (ranges, enumerations), without
// solving. A scratch options list on the shared registry; nothing is printed.
bool ipopt_accepts(const std::string& key, const ParsedOption& option) {
  Ipopt::SmartPtr<Ipopt::OptionsList> list =
      new Ipopt::OptionsList(shared_ipopt().registered, new Ipopt::Journalist());
  switch (option.type) {
    case OptionType::kInt: return list->SetIntegerValue(key, option.int_value);
    case OptionType::kDouble: return list->SetNumericValue(key, option.double_value);
    case OptionType::kString: return list->SetStringValue(key, option.string_value);
  }
  return false;
}

// hessian_approximation is interpreted here: whether the exact (assembled) Hessian is used.
bool exact_hessian_choice(const std::string& v) {
  if (v == "limited-memory") return false;
  if (v != "exact" && v != "gauss-newton") {
    option_error("backend option 'hessian_approximation': " +
                 core::expected_got("exact, gauss-newton or limited-memory", "\"" + v + "\""));
  }
  return true;
}

// reuse_application (dvr's own): yes (default) builds applications on the shared registry.
bool reuse_choice(const std::string& v) {
  if (v != "yes" && v != "no") {
    option_error("backend option 'reuse_application': " + core::expected_got("yes or no", "\"" + v + "\""));
  }
  return v == "yes";
}

int print_level_for(int verbosity) {
  if (verbosity <= 0) return 0;
  if (verbosity == 1) return 3;
  return std::min(12, 5 + (verbosity - 2));
}

class IpoptSolver : public Solver {
 public:
  std::string id() const override { return kId; }
  std::string version() const override { return IPOPT_VERSION; }
  Capabilities capabilities() const override {
    Capabilities c;
    c.equalities = true;
    c.inequalities = true;
    c.bounds = true;
    c.needs_gradients = true;
    c.exploits_sum_of_squares = true;
    c.dual_warm_start = true;
    c.notes =
        "interior point with MUMPS; Hessian: Gauss-Newton + supplied (default) or limited-memory; "
        "solves serialized process-wide (MUMPS is not thread-safe); time limit checked per iteration";
    return c;
  }

  BackendDefaults defaults() const override { return {1000, "Ipopt iterations"}; }

  void validate_options(const std::map<std::string, std::string>& backend) const override {
    std::lock_guard<std::mutex> lock(ipopt_mutex());  // the shared registry (see SharedIpopt)
    for (const auto& [key, value] : backend) {
      try {
        const ParsedOption parsed = parse_option(key, value);
        if (key == "hessian_approximation") {
          exact_hessian_choice(parsed.string_value);
        } else if (key == "reuse_application") {
          reuse_choice(parsed.string_value);
        } else if (key == "stall_iterations") {
          if (parsed.int_value < 0) option_error("backend option 'stall_iterations': " + core::expected_got("an integer >= 0", value));
        } else if (key == "stall_reduction") {
          if (!(parsed.double_value > 0.0 && parsed.double_value < 1.0)) {
            option_error("backend option 'stall_reduction': " + core::expected_got("a number in (0, 1)", value));
          }
        } else if (key == "feasible_stall_iterations") {
          if (parsed.int_value < 0) {
            option_error("backend option 'feasible_stall_iterations': " + core::expected_got("an integer >= 0", value));
          }
        } else if (key == "keep_feasible_iterate") {
          if (parsed.string_value != "yes" && parsed.string_value != "no") {
            option_error("backend option 'keep_feasible_iterate': " + core::expected_got("yes or no", "\"" + value + "\""));
          }
        } else if (!ipopt_accepts(key, parsed)) {
          option_error("backend option '" + key + "': Ipopt rejected the value \"" + value + "\"");
        }
      } catch (const core::InputError& e) {
        throw core::InputError(core::InputLocation{"", 0, 0, key}, e.message());
      }
    }
  }

  Result solve(const Program& program, const std::vector<double>& x0, const Options& options) override {
    core::Deadline deadline(options.time_limit_seconds > 0 ? options.time_limit_seconds
                                                           : std::numeric_limits<double>::infinity());
    core::Stopwatch watch;
    DVR_DEMAND(static_cast<int>(x0.size()) == program.num_variables(),
               "x0 has " << x0.size() << " values, program " << program.name() << " has " << program.num_variables()
                         << " variables");

    // Parse every backend option before any work so that a typo never costs a solve.
    std::map<std::string, ParsedOption> parsed;
    for (const auto& [key, value] : options.backend) parsed.emplace(key, parse_option(key, value));
    bool exact_hessian = true;
    if (auto it = parsed.find("hessian_approximation"); it != parsed.end()) {
      exact_hessian = exact_hessian_choice(it->second.string_value);
      parsed.erase(it);
    }
    bool reuse_registry = true;
    if (auto it = parsed.find("reuse_application"); it != parsed.end()) {
      reuse_registry = reuse_choice(it->second.string_value);
      parsed.erase(it);
    }
    int stall_iterations = 0;
    double stall_reduction = 0.01;
    bool keep_feasible = false;
    int feasible_stall = 0;
    if (auto it = parsed.find("feasible_stall_iterations"); it != parsed.end()) {
      feasible_stall = it->second.int_value;
      if (feasible_stall < 0) option_error("backend option 'feasible_stall_iterations': " + core::expected_got("an integer >= 0", options.backend.at("feasible_stall_iterations")));
      parsed.erase(it);
    }
    if (auto it = parsed.find("keep_feasible_iterate"); it != parsed.end()) {
      const std::string& v = it->second.string_value;
      if (v != "yes" && v != "no") option_error("backend option 'keep_feasible_iterate': " + core::expected_got("yes or no", "\"" + v + "\""));
      keep_feasible = v == "yes";
      parsed.erase(it);
    }
    if (auto it = parsed.find("stall_iterations"); it != parsed.end()) {
      stall_iterations = it->second.int_value;
      if (stall_iterations < 0) option_error("backend option 'stall_iterations': " + core::expected_got("an integer >= 0", options.backend.at("stall_iterations")));
      parsed.erase(it);
    }
    if (auto it = parsed.find("stall_reduction"); it != parsed.end()) {
      stall_reduction = it->second.double_value;
      if (!(stall_reduction > 0.0 && stall_reduction < 1.0)) option_error("backend option 'stall_reduction': " + core::expected_got("a number in (0, 1)", options.backend.at("stall_reduction")));
      parsed.erase(it);
    }

    Result result;
    result.solver_id = kId;
    result.solver_version = version();
    ProgramAssembly assembly(program);

    if (program.num_variables() == 0) {
      // Nothing to optimize (Ipopt rejects n = 0): the program is what its constant rows say.
      result.status = Status::kSuccess;
      result.message = "no variables";
      finalize_result(assembly, x0, options, result);
      result.wall_seconds = watch.seconds();
      return result;
    }

    std::lock_guard<std::mutex> lock(ipopt_mutex());
    if (deadline.expired()) {
      result.status = Status::kTimeLimit;
      result.message = "time limit reached before Ipopt started (waiting for the Ipopt mutex)";
      finalize_result(assembly, x0, options, result);
      result.wall_seconds = watch.seconds();
      return result;
    }

    int print_level = print_level_for(options.verbosity);
    if (auto it = parsed.find("print_level"); it != parsed.end()) print_level = it->second.int_value;
    // Without a console journalist nothing is printed at all, not even Ipopt's banner (which is
    // insuppressible on the console in 3.11).
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = make_application(print_level > 0, reuse_registry);
    Ipopt::SmartPtr<Ipopt::OptionsList> ipopt_options = app->Options();
    auto set_or_fail = [&](const std::string& key, const ParsedOption& option, const std::string& text) {
      bool ok = false;
      switch (option.type) {
        case OptionType::kInt: ok = ipopt_options->SetIntegerValue(key, option.int_value); break;
        case OptionType::kDouble: ok = ipopt_options->SetNumericValue(key, option.double_value); break;
        case OptionType::kString: ok = ipopt_options->SetStringValue(key, option.string_value); break;
      }
      if (!ok) option_error("backend option '" + key + "': Ipopt rejected the value \"" + text + "\"");
    };

    ipopt_options->SetNumericValue("tol", options.tolerance);
    ipopt_options->SetIntegerValue("max_iter", resolved_max_iterations(options, defaults()));
    if (options.time_limit_seconds > 0) ipopt_options->SetNumericValue("max_cpu_time", options.time_limit_seconds);
    ipopt_options->SetIntegerValue("print_level", std::max(0, std::min(12, print_level_for(options.verbosity))));
    // Aim Ipopt's own feasibility tests at the shared re-check, so that a converged run is not
    // downgraded afterwards (Ipopt's defaults are 1e-4 and, for "acceptable", 1e-2).
    ipopt_options->SetNumericValue("constr_viol_tol", std::min(1e-4, options.feasibility_tolerance));
    ipopt_options->SetNumericValue("acceptable_constr_viol_tol", std::min(1e-2, options.feasibility_tolerance));
    ipopt_options->SetStringValue("hessian_approximation", exact_hessian ? "exact" : "limited-memory");
    for (const auto& [key, option] : parsed) set_or_fail(key, option, options.backend.at(key));
    const Duals* warm = options.warm_duals && options.warm_duals->fits(assembly.num_variables(), assembly.num_constraints())
                            ? options.warm_duals.get()
                            : nullptr;
    if (warm != nullptr) ipopt_options->SetStringValue("warm_start_init_point", "yes");

    // Initialize("") skips reading an ipopt.opt file from the working directory.
    Ipopt::ApplicationReturnStatus status = app->Initialize("");
    if (status != Ipopt::Solve_Succeeded) {
      result.status = Status::kSolverError;
      result.message = std::string("Ipopt initialization failed: ") + return_status_name(status);
      finalize_result(assembly, x0, options, result);
      result.wall_seconds = watch.seconds();
      return result;
    }

    Ipopt::SmartPtr<ProgramTnlp> tnlp = new ProgramTnlp(assembly, x0, exact_hessian, deadline, warm);
    tnlp->set_stall(stall_iterations, stall_reduction, options.feasibility_tolerance);
    tnlp->set_keep_feasible(keep_feasible, options.feasibility_tolerance, keep_feasible ? feasible_stall : 0);
    try {
      status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
    } catch (const std::exception& e) {
      status = Ipopt::Unrecoverable_Exception;
      result.message = std::string("exception from Ipopt: ") + e.what() + "; ";
    } catch (...) {
      status = Ipopt::Unrecoverable_Exception;
      result.message = "unknown exception from Ipopt; ";
    }
    // An evaluator that threw: InternalError propagates, anything else is a solver error (the
    // same policy in every backend, see apply_evaluator_exception).
    if (tnlp->evaluator_error()) {
      apply_evaluator_exception(tnlp->evaluator_error(), kId, result);
      result.x = x0;
      result.evaluations = assembly.evaluation_count();
      result.wall_seconds = watch.seconds();
      return result;
    }

    if (status == Ipopt::Invalid_Option && !options.backend.empty()) {
      // Accepted by the option registry but unusable in this build, e.g. linear_solver ma27
      // without the HSL library (the Debian package has MUMPS only).
      std::string given;
      for (const auto& [key, value] : options.backend) given += (given.empty() ? "" : ", ") + key + " = " + value;
      option_error("Ipopt rejected the backend options at solve time (Invalid_Option; given: " + given +
                   "; only linear_solver mumps is available in this build)");
    }
    result.evaluations = assembly.evaluation_count();
    result.iterations = tnlp->last_iteration();
    if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
    result.message += return_status_name(status);
    if (exact_hessian && !assembly.hessian_complete()) {
      result.message += " (Hessian without the curvature of evaluators that supply none)";
    }

    const std::vector<double>& x = tnlp->final_x();
    const double violation = assembly.max_violation(x.data());
    switch (status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
      case Ipopt::Feasible_Point_Found:
      // Steps below machine precision at a feasible point: as converged as Ipopt can get; the
      // shared re-check turns it into kInfeasible when constraints are violated.
      case Ipopt::Search_Direction_Becomes_Too_Small:
        result.status = Status::kSuccess;
        break;
      case Ipopt::Infeasible_Problem_Detected:
        result.status = Status::kInfeasible;
        break;
      case Ipopt::Restoration_Failed:
        result.status = violation > options.feasibility_tolerance ? Status::kInfeasible : Status::kSolverError;
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        result.status = Status::kIterationLimit;
        break;
      case Ipopt::Maximum_CpuTime_Exceeded:
        result.status = Status::kTimeLimit;
        break;
      case Ipopt::User_Requested_Stop:
        if (tnlp->feasible_stalled()) {
          result.status = Status::kIterationLimit;  // replaced by the best feasible iterate below
          result.message += " (feasible, its cost stalled for " + std::to_string(feasible_stall) + " iterations)";
        } else if (tnlp->stalled()) {
          result.status = Status::kInfeasible;
          result.message += " (stalled: the constraint violation fell by less than " + std::to_string(stall_reduction) +
                            " relative in " + std::to_string(stall_iterations) + " iterations)";
        } else if (tnlp->stopped_at_deadline()) {
          result.status = Status::kTimeLimit;
          result.message += " (wall-clock time limit)";
        } else if (tnlp->interrupted()) {
          // core::request_interrupt (SIGINT/SIGTERM in the CLI): a stop from outside like a
          // time limit, not a numerical failure; the point reached is returned.
          result.status = Status::kTimeLimit;
          result.message += " (interrupted)";
        } else {
          result.status = Status::kSolverError;
        }
        break;
      default:
        result.status = Status::kSolverError;
        break;
    }
    bool kept = false;
    // An iterate lies within Ipopt's relaxed bounds (bound_relax_factor, 1e-8 relative), up to
    // that much outside the variable bounds; the kept point is moved onto them (Ipopt does the
    // same for its final point, honor_original_bounds).
    std::vector<double> best = tnlp->best_feasible();
    if (!best.empty()) assembly.clamp_to_bounds(best);
    if (result.status != Status::kSuccess && result.status != Status::kSolverError && !best.empty() &&
        assembly.max_violation(best.data()) <= options.feasibility_tolerance) {
      // A feasible point, not a certified optimum: the status stays a limit (kTimeLimit when the
      // clock stopped the run, else kIterationLimit), never kSuccess.
      if (result.status != Status::kTimeLimit) result.status = Status::kIterationLimit;
      result.message += "; stopped before convergence, best feasible iterate " +
                        std::to_string(tnlp->best_feasible_iteration()) + " returned";
      finalize_result(assembly, best, options, result);
      kept = true;
    }
    if (!kept) finalize_result(assembly, x, options, result);
    result.duals = tnlp->duals();
    result.wall_seconds = watch.seconds();
    return result;
  }
};

}  // namespace

void register_ipopt_backend(SolverRegistry& registry) {
  registry.add(kId, [] { return std::make_unique<IpoptSolver>(); }, "Ipopt " IPOPT_VERSION " interior point");
}

}  // namespace dvr::solvers
