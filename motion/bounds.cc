#include "motion/bounds.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/stopwatch.h"
#include "solvers/assembly.h"

namespace dvr::motion {

std::string BoundResult::summary() const {
  std::ostringstream out;
  out << to_string(level) << " bound (" << num_actions << " actions): " << (feasible ? "feasible" : "infeasible")
      << ", cost " << cost << ", max violation " << max_violation << ", " << solver.iterations << " iterations, "
      << seconds * 1e3 << " ms, " << num_variables << " variables, " << jacobian_nonzeros << " Jacobian non-zeros ["
      << solver.solver_id << ": " << solvers::to_string(solver.status)
      << (solver.message.empty() ? "" : ", " + solver.message) << "]"
      << (from_sequence_bound ? " (decided by the sequence bound, a relaxation of the path)" : "");
  for (std::size_t i = 0; i < violations.size() && i < 5; ++i) {
    out << (i ? "; " : "\n  violated: ") << violations[i].label << " = " << violations[i].value;
  }
  if (violations.size() > 5) out << "; ... (" << violations.size() << " rows)";
  return out.str();
}

namespace {
// BoundOptions' fast-verdict settings of `level` (stall detection, iteration limit) applied to
// the solver options of one attempt; keys the caller set in solver_options.backend win.
void apply_verdict_settings(const BoundOptions& options, BoundLevel level, solvers::Options& so) {
  const int stall = level == BoundLevel::kPath       ? options.path_stall_iterations
                    : level == BoundLevel::kSequence ? options.sequence_stall_iterations
                                                     : 0;
  if (stall > 0 && options.solver == "ipopt") {
    so.backend.emplace("stall_iterations", std::to_string(stall));
    so.backend.emplace("stall_reduction", std::to_string(options.stall_reduction));
  }
  const int limit = level == BoundLevel::kPath       ? options.path_max_iterations
                    : level == BoundLevel::kSequence ? options.sequence_max_iterations
                                                     : 0;
  if (limit > 0) so.max_iterations = limit;
}

// The tuned options pay at the path level only (pose and sequence bounds: 15-30 % fewer
// iterations when they succeed, but up to 4x more before failing on an infeasible scene).
bool uses_tuned_ipopt(const BoundOptions& options) { return options.solver == "ipopt" && options.tuned_ipopt; }
}  // namespace

BoundResult solve_problem(std::shared_ptr<PathProblem> problem, const std::vector<double>& x0, BoundLevel level,
                          int num_actions, const BoundOptions& options) {
  core::Stopwatch watch;
  BoundResult out;
  out.level = level;
  out.num_actions = num_actions;
  out.num_variables = problem->program().num_variables();
  {
    solvers::ProgramAssembly a(problem->program());
    out.jacobian_nonzeros = static_cast<int>(a.constraint_jacobian_rows().size() + a.residual_jacobian_rows().size());
  }
  solvers::Options so = options.solver_options;
  so.feasibility_tolerance = options.feasibility_tolerance;
  auto solver = solvers::make_solver(options.solver);
  apply_verdict_settings(options, level, so);
  // NLopt's quasi-Newton backends start from an identity Hessian; at the path level the control
  // costs' curvature (~1 / tau^4) needs the objective scaled (nlopt objective_scale auto: 5-10x
  // fewer evaluations). Key-configuration bounds (tau = one phase) are better off unscaled.
  if (level == BoundLevel::kPath && options.solver.rfind("nlopt/", 0) == 0) {
    so.backend.emplace("objective_scale", "auto");
  }
  if (level == BoundLevel::kPath && uses_tuned_ipopt(options)) {
    // Unscaled rows and the adaptive barrier update (see BoundOptions::tuned_ipopt).
    so.backend.emplace("nlp_scaling_method", "none");
    so.backend.emplace("mu_strategy", "adaptive");
    so.backend.emplace("recalc_y", "yes");
    // Stop as "acceptable" once the iterates have been feasible (violation <= 1e-4) with an
    // objective that changes by less than 1e-4 relative for 10 iterations, whatever the dual
    // infeasibility: collision rows switch closest features and can leave Ipopt cycling near a
    // feasible optimum at mu = 1e-11 (the 6-action pick-place chain of motion_bench: 1000
    // iterations and the fallback before, 120-155 with it). The verdict is about feasibility;
    // the cost of such a point is reported as it is.
    so.backend.emplace("acceptable_tol", "1e3");
    so.backend.emplace("acceptable_iter", "10");
    so.backend.emplace("acceptable_obj_change_tol", "1e-4");
    so.backend.emplace("acceptable_constr_viol_tol", "1e-4");
  }
  // Violated constant rows (a grasp wider than the gripper opens, an object too low to grasp,
  // crossed hands, a region out of reach) decide without a solve: every point violates them, at
  // this level and at the path, whose rows include them.
  std::vector<solvers::Violation> fixed = problem->constant_violations(options.feasibility_tolerance);
  if (fixed.empty()) {
    out.solver = solver->solve(problem->program(), x0, so);
  } else {
    out.solver.status = solvers::Status::kInfeasible;
    out.solver.message = "constant rows violated, not solved";
    out.solver.solver_id = options.solver;
    out.solver.x = x0;
    out.solver.max_violation = 0.0;
    for (const solvers::Violation& v : fixed) out.solver.max_violation = std::max(out.solver.max_violation, std::abs(v.value));
    out.solver.violations = std::move(fixed);
  }
  out.ipopt_tuned = level == BoundLevel::kPath && uses_tuned_ipopt(options);
  out.feasible = out.solver.status == solvers::Status::kSuccess &&
                 out.solver.max_violation <= options.feasibility_tolerance;
  out.cost = out.solver.cost;
  out.max_violation = out.solver.max_violation;
  out.violations = out.solver.violations;
  const std::vector<double>& x = out.solver.x.empty() ? x0 : out.solver.x;
  const Timing& timing = problem->timing();
  for (int p = 0; p < timing.phases; ++p) out.keys.push_back(problem->joints(x, timing.slice(p + 1.0)));
  for (int i = 0; i < problem->num_switches(); ++i) out.switch_values[i] = problem->switch_values(x, i);
  out.problem = std::move(problem);
  out.seconds = watch.seconds();
  return out;
}

namespace {

constexpr int kMaxCollisionRounds = 3;

// Runs `attempt` with the tuned Ipopt options and, when that is not feasible, again with the
// backend's defaults from scratch (iterations and time of both attempts are counted), so that a
// verdict is never worse than with the defaults alone.
template <typename Attempt>
BoundResult with_fallback(const BoundOptions& options, Attempt attempt) {
  BoundResult r = attempt(options);
  if (r.feasible || !uses_tuned_ipopt(options)) return r;
  BoundOptions plain = options;
  plain.tuned_ipopt = false;
  const int first_iterations = r.solver.iterations;
  const double first_seconds = r.seconds;
  r = attempt(plain);
  r.solver.iterations += first_iterations;
  r.seconds += first_seconds;
  r.ipopt_fallback = true;
  return r;
}

// Solves `problem` from x0 with its collision rows (selected at the start configuration by the
// constructor and here at x0), re-checks every allowed pair at the solution, adds rows for pairs
// that the solution brought within the margin without one and re-solves warm-started, at most
// kMaxCollisionRounds times. Pairs still violated without a row make the result infeasible.
BoundResult solve_with_collision_rounds(std::shared_ptr<PathProblem> problem, const std::vector<double>& x0,
                                        BoundLevel level, int n, const BoundOptions& options) {
  const PathSpec& spec = problem->spec();
  problem->add_collision_rows(x0, spec.collisions.cutoff);
  BoundResult r = solve_problem(problem, x0, level, n, options);
  int iterations = r.solver.iterations;
  for (int round = 0; round < kMaxCollisionRounds && spec.collisions.enabled && r.feasible; ++round) {
    std::vector<PathProblem::CollisionViolation> missing;
    for (const auto& v : problem->collision_violations(r.solver.x, options.feasibility_tolerance)) {
      if (!v.has_row) missing.push_back(v);
    }
    if (missing.empty()) break;
    problem->add_collision_rows(missing);
    problem->add_collision_rows(r.solver.x, spec.collisions.cutoff);
    const std::vector<double> warm = r.solver.x;
    const int rounds = r.collision_rounds;
    r = solve_problem(problem, warm, level, n, options);
    iterations += r.solver.iterations;
    r.collision_rounds = rounds + 1;
  }
  if (spec.collisions.enabled) {
    for (const auto& v : problem->collision_violations(r.solver.x, options.feasibility_tolerance)) {
      if (v.has_row) continue;  // already among the solver's violations
      r.feasible = false;
      r.violations.push_back({"collision(" + v.pair + ")@" + std::to_string(v.slice), solvers::RowType::kInequality,
                              spec.collisions.margin - v.distance});
    }
  }
  r.solver.iterations = iterations;
  return r;
}

void check_actions(int n) { DVR_DEMAND(n >= 1, "a bound needs at least one action, got " << n); }

// The spec of a key-configuration bound (one slice per action): no end stop; collision rows at
// every key slice when `key_collisions` (arm vs arm pairs excepted).
PathSpec level_spec(const SpecBuilder& build, int n, bool key_collisions) {
  PathSpec spec = build(n);
  spec.stop_at_end = false;
  spec.collisions.enabled = spec.collisions.enabled && key_collisions;
  spec.collisions.from = 0.0;
  spec.collisions.to = -1.0;
  // Arm vs arm rows at the keys: a subset of the path's rows, left out because at a handover
  // key the two hands are necessarily close and Ipopt, started from the keys of the start
  // configuration, failed on feasible top-top handovers with them (Restoration_Failed).
  spec.collisions.robot_robot = false;
  // The collision rows keep their curvature (CollisionSpec::curvature): without it Ipopt wrongly
  // declared a reachable top grasp next to another box infeasible (occupied.yaml, grasp right
  // b1 m4: Infeasible_Problem_Detected after 44 iterations; with it feasible after 21).
  return spec;
}

}  // namespace

BoundResult solve_pose_bound(const SpecBuilder& build, int n, const BoundOptions& options, const BoundResult* parent) {
  check_actions(n);
  BoundResult computed_parent;
  if (n > 1 && parent == nullptr) {
    computed_parent = solve_pose_bound(build, n - 1, options, nullptr);
    parent = &computed_parent;
  }
  core::Stopwatch watch;
  if (parent && !parent->feasible) {
    // The chain of pose bounds cannot continue from an infeasible parent: its verdict decides
    // (keys: the parent's, the last one repeated for the newest action).
    BoundResult r = *parent;
    r.num_actions = n;
    if (!r.keys.empty()) r.keys.push_back(r.keys.back());
    r.solver.iterations = 0;
    r.seconds = watch.seconds();
    return r;
  }
  // The newest key configuration only, without collision rows: fast and optimistic. (Collision
  // rows at the newest key would make the greedy chain of pose bounds reject sequences whose
  // earlier keys, fixed at their own pose bounds, leave no collision-free completion: a grasp
  // chosen too low for the later placement, for example. The sequence bound can have them,
  // BoundOptions::key_collisions.)
  PathSpec spec = level_spec(build, n, false);
  Timing timing{n, 1, options.phase_duration, 1};
  FixedPrefix fixed;
  if (parent) {
    DVR_DEMAND(parent->num_actions == n - 1, "pose bound parent has " << parent->num_actions << " actions, expected "
                                                                   << n - 1);
    fixed.slices = parent->keys;
    fixed.switches = parent->switch_values;
  }
  auto problem = std::make_shared<PathProblem>(spec, timing, fixed);
  std::vector<double> x0 = problem->initial_guess();
  if (parent && !parent->keys.empty()) {
    for (int j = 0; j < problem->num_active(); ++j) x0[static_cast<std::size_t>(problem->slice_variable(n - 1, j))] = parent->keys.back()[j];
  }
  BoundResult r = solve_problem(problem, x0, BoundLevel::kPose, n, options);
  r.seconds = watch.seconds();
  return r;
}

BoundResult solve_sequence_bound(const SpecBuilder& build, int n, const BoundOptions& options) {
  check_actions(n);
  core::Stopwatch watch;
  // A relaxation, as the pose bound (also with key collisions: a subset of the path's rows).
  PathSpec spec = level_spec(build, n, options.collisions && options.key_collisions);
  Timing timing{n, 1, options.phase_duration, 1};
  auto problem = std::make_shared<PathProblem>(spec, timing);
  BoundResult r = solve_with_collision_rounds(problem, problem->initial_guess(), BoundLevel::kSequence, n, options);
  r.seconds = watch.seconds();
  return r;
}

BoundResult solve_path(const SpecBuilder& build, int n, const BoundOptions& options, const BoundResult* sequence) {
  check_actions(n);
  core::Stopwatch watch;
  BoundResult computed;
  if (sequence == nullptr) {
    computed = solve_sequence_bound(build, n, options);
    sequence = &computed;
  }
  PathSpec spec = build(n);
  spec.collisions.enabled = spec.collisions.enabled && options.collisions;
  Timing timing{n, options.steps_per_phase, options.phase_duration, options.order};
  if (!sequence->feasible && !options.solve_infeasible_paths) {
    // The sequence bound is a relaxation of the path: its infeasibility decides.
    BoundResult r = *sequence;
    r.level = BoundLevel::kPath;
    r.from_sequence_bound = true;  // iterations, variables, non-zeros: the sequence bound's
    r.problem = std::make_shared<PathProblem>(spec, timing);
    r.solver.x = r.problem->interpolated_guess(sequence->keys, sequence->switch_values);
    r.seconds = watch.seconds();
    return r;
  }
  BoundResult r = with_fallback(options, [&](const BoundOptions& o) {
    // A fresh problem per attempt: the collision rounds of a failed attempt added rows.
    auto problem = std::make_shared<PathProblem>(spec, timing);
    return solve_with_collision_rounds(problem, problem->interpolated_guess(sequence->keys, sequence->switch_values),
                                       BoundLevel::kPath, n, o);
  });
  r.seconds = watch.seconds();
  return r;
}

BoundResult solve_bound(BoundLevel level, const SpecBuilder& build, int n, const BoundOptions& options) {
  switch (level) {
    case BoundLevel::kPose: return solve_pose_bound(build, n, options);
    case BoundLevel::kSequence: return solve_sequence_bound(build, n, options);
    case BoundLevel::kPath: return solve_path(build, n, options);
  }
  return {};
}

}  // namespace dvr::motion
