#include "motion/bounds.h"

#include <algorithm>
#include <cstdio>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/stopwatch.h"
#include "solvers/assembly.h"

namespace dvr::motion {

namespace embedded {
const std::string& default_bounds_yaml();  // generated from motion/configs/bounds.yaml
}

const solvers::SolverPlan& LevelPlans::at(BoundLevel level) const {
  switch (level) {
    case BoundLevel::kPose: return pose;
    case BoundLevel::kSequence: return sequence;
    case BoundLevel::kPath: return path;
  }
  return path;
}

solvers::SolverPlan& LevelPlans::at(BoundLevel level) {
  return const_cast<solvers::SolverPlan&>(static_cast<const LevelPlans&>(*this).at(level));
}

BoundOptions::BoundOptions() : BoundOptions(default_bound_options()) {}

BoundOptions::BoundOptions(NoDefaults) {
  solver_options.tolerance = 1e-6;
  solver_options.max_iterations = 0;  // the backend's own default
}

void BoundOptions::use_backend(const std::string& id, const std::string& key) {
  if (!solvers::solver_registry().contains(id)) {
    throw core::InputError({"", 0, 0, key}, "unknown solver backend '" + id +
                                                     "' (known: " + solvers::solver_registry().joined_names() + ")");
  }
  const auto it = backend_levels.find(id);
  for (BoundLevel level : {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath}) {
    const bool configured = it != backend_levels.end() && !it->second.at(level).empty();
    levels.at(level) = configured ? it->second.at(level) : solvers::SolverPlan::single(id);
  }
  levels.path_restarts = it != backend_levels.end() ? it->second.path_restarts : std::vector<PathRestart>{};
}

namespace {

constexpr BoundLevel kLevels[] = {BoundLevel::kPose, BoundLevel::kSequence, BoundLevel::kPath};

LevelPlans parse_level_plans(const core::ConfigNode& node, LevelPlans plans) {
  node.require_only_keys({"pose", "sequence", "path", "path_restarts"});
  for (BoundLevel level : kLevels) {
    if (auto plan = node.find(to_string(level))) plans.at(level) = solvers::parse_plan(*plan);
  }
  if (auto restarts = node.find("path_restarts")) {
    if (!restarts->is_sequence()) {
      restarts->fail(core::expected_got("a list of {sequence: PLAN, path: PLAN}", "'" + restarts->scalar_text() + "'"));
    }
    plans.path_restarts.clear();
    for (std::size_t i = 0; i < restarts->size(); ++i) {
      const core::ConfigNode r = (*restarts)[i];
      if (!r.is_map()) r.fail(core::expected_got("a map {sequence: PLAN, path: PLAN}", "'" + r.scalar_text() + "'"));
      r.require_only_keys({"sequence", "path"});
      PathRestart restart;
      for (const char* key : {"sequence", "path"}) {
        const auto plan = r.find(key);
        if (!plan) r.fail(std::string("missing key '") + key + "' (a restart needs a sequence and a path plan)");
        (std::string(key) == "sequence" ? restart.sequence : restart.path) = solvers::parse_plan(*plan);
      }
      plans.path_restarts.push_back(std::move(restart));
    }
  }
  return plans;
}

double positive(const core::ConfigNode& node, const std::string& what) {
  const double v = node.as<double>();
  if (!(v > 0.0) || !std::isfinite(v)) node.fail(core::expected_got(what, node.scalar_text()));
  return v;
}

double nonnegative(const core::ConfigNode& node, const std::string& what) {
  const double v = node.as<double>();
  if (!(v >= 0.0) || !std::isfinite(v)) node.fail(core::expected_got(what, node.scalar_text()));
  return v;
}

int int_in(const core::ConfigNode& node, int lo, int hi) {
  const int v = node.as<int>();
  if (v < lo || v > hi) {
    node.fail(core::expected_got("an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                                 node.scalar_text()));
  }
  return v;
}

}  // namespace

BoundOptions parse_bound_options(const core::ConfigNode& node, const BoundOptions& base) {
  BoundOptions o = base;
  if (node.is_null()) return o;
  if (!node.is_map()) node.fail(core::expected_got("a map of bound options", "'" + node.scalar_text() + "'"));
  node.require_only_keys({"feasibility_tolerance", "tolerance", "max_iterations", "time_limit_seconds",
                          "steps_per_phase", "sequence_steps_per_phase", "phase_duration", "order", "collisions", "key_collisions", "path_start_key_collisions",
                          "collision_curvature_slack", "collision_between_substeps", "collision_contact_substeps",
                          "collision_rounds", "collision_round_duals", "solve_infeasible_paths", "levels",
                          "backends"});
  if (auto v = node.find("feasibility_tolerance")) o.feasibility_tolerance = positive(*v, "a positive number");
  if (auto v = node.find("tolerance")) o.solver_options.tolerance = positive(*v, "a positive number");
  if (auto v = node.find("max_iterations")) o.solver_options.max_iterations = int_in(*v, 1, 1000000000);
  if (auto v = node.find("time_limit_seconds")) {
    o.solver_options.time_limit_seconds = positive(*v, "a positive number of seconds");
  }
  if (auto v = node.find("steps_per_phase")) o.steps_per_phase = int_in(*v, 1, 1000);
  if (auto v = node.find("sequence_steps_per_phase")) o.sequence_steps_per_phase = int_in(*v, 1, 1000);
  if (o.steps_per_phase % o.sequence_steps_per_phase != 0) {
    const std::optional<core::ConfigNode> v = node.find("sequence_steps_per_phase");
    (v ? *v : node).fail("sequence_steps_per_phase " + std::to_string(o.sequence_steps_per_phase) +
                         " must divide steps_per_phase " + std::to_string(o.steps_per_phase));
  }
  if (auto v = node.find("phase_duration")) o.phase_duration = positive(*v, "a positive duration in seconds");
  if (auto v = node.find("order")) o.order = int_in(*v, 1, 2);
  if (auto v = node.find("collisions")) o.collisions = v->as<bool>();
  if (auto v = node.find("key_collisions")) o.key_collisions = v->as<bool>();
  if (auto v = node.find("path_start_key_collisions")) o.path_start_key_collisions = v->as<bool>();
  if (auto v = node.find("solve_infeasible_paths")) o.solve_infeasible_paths = v->as<bool>();
  if (auto v = node.find("collision_curvature_slack")) {
    o.collision_curvature_slack = v->scalar_text() == "inf" ? std::numeric_limits<double>::infinity()
                                                            : nonnegative(*v, "a distance in m >= 0, or inf");
  }
  if (auto v = node.find("collision_between_substeps")) {
    o.collision_between_substeps = int_in(*v, 0, 100);
    if (o.collision_between_substeps == 1) v->fail(core::expected_got("0 (off) or 2-100 substeps", "1"));
  }
  if (auto v = node.find("collision_contact_substeps")) {
    o.collision_contact_substeps = int_in(*v, 0, 100);
    if (o.collision_contact_substeps == 1) v->fail(core::expected_got("0 (as collision_between_substeps) or 2-100 substeps", "1"));
  }
  if (auto v = node.find("collision_rounds")) o.collision_rounds = int_in(*v, 0, 10);
  if (auto v = node.find("collision_round_duals")) o.collision_round_duals = v->as<bool>();
  if (auto levels = node.find("levels")) o.levels = parse_level_plans(*levels, o.levels);
  if (auto backends = node.find("backends")) {
    for (const std::string& id : backends->keys()) {
      const core::ConfigNode section = (*backends)[id];
      if (!solvers::solver_registry().contains(id)) {
        // The key's own line: require_only_keys-style location of the offending key.
        section.fail("unknown solver backend '" + id + "' (known: " + solvers::solver_registry().joined_names() + ")");
      }
      o.backend_levels[id] = parse_level_plans(section, o.backend_levels[id]);
    }
  }
  for (BoundLevel level : kLevels) {
    if (o.levels.at(level).empty()) {
      core::InputLocation where = node.location();
      where.column = 0;
      where.key = std::string("levels.") + to_string(level);
      throw core::InputError(where, "missing: no solver attempts for the " + std::string(to_string(level)) + " level");
    }
  }
  return o;
}

BoundOptions load_bound_options(const std::string& path, const BoundOptions& base) {
  return parse_bound_options(core::ConfigNode::load_file(path), base);
}

const BoundOptions& default_bound_options() {
  static const BoundOptions defaults = parse_bound_options(
      core::ConfigNode::load_string(embedded::default_bounds_yaml(), "motion/configs/bounds.yaml (embedded)"),
      BoundOptions(BoundOptions::NoDefaults{}));
  return defaults;
}

std::string BoundResult::summary() const {
  std::ostringstream out;
  out << to_string(level) << " bound (" << num_actions << " actions): " << (feasible ? "feasible" : "infeasible")
      << ", cost " << cost << ", max violation " << max_violation << ", " << solver.iterations << " iterations, "
      << seconds * 1e3 << " ms, " << num_variables << " variables, " << jacobian_nonzeros << " Jacobian non-zeros ["
      << solver.solver_id << ": " << solvers::to_string(solver.status)
      << (solver.message.empty() ? "" : ", " + solver.message) << "]"
      << (from_sequence_bound ? " (decided by the sequence bound, a relaxation of the path)" : "");
  if (attempts.size() > 1) {
    out << "\n  attempts:";
    for (std::size_t i = 0; i < attempts.size(); ++i) {
      const solvers::AttemptReport& a = attempts[i];
      out << (i ? ";" : "") << " " << i + 1 << ". " << a.solver << ": " << solvers::to_string(a.status)
          << (a.feasible ? ", feasible" : "") << ", " << a.iterations << " iterations, " << a.seconds * 1e3 << " ms"
          << (static_cast<int>(i) == deciding_attempt ? " (decided)" : "");
    }
  }
  for (std::size_t i = 0; i < violations.size() && i < 5; ++i) {
    out << (i ? "; " : "\n  violated: ") << violations[i].label << " = " << violations[i].value;
  }
  if (violations.size() > 5) out << "; ... (" << violations.size() << " rows)";
  return out.str();
}

std::vector<int> BoundResult::violated_actions() const {
  std::vector<int> out;
  if (feasible) return out;
  Timing timing;
  timing.steps_per_phase = std::max(1, key_slices_per_phase);
  for (const solvers::Violation& v : violations) {
    // Row labels end with "@<slice>" (PathProblem's evaluators and collision checks).
    const std::size_t at = v.label.rfind('@');
    if (at == std::string::npos) continue;
    const char* first = v.label.data() + at + 1;
    const char* last = v.label.data() + v.label.size();
    int slice = 0;
    const auto [end, error] = std::from_chars(first, last, slice);
    if (error != std::errc() || end != last || first == last || slice < 0) continue;
    const int action = timing.action_of_slice(slice);
    if (num_actions > 0 && action > num_actions) continue;
    out.push_back(action);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

bool has_budget(const core::Deadline& d) { return d.budget() > 0 && std::isfinite(d.budget()); }

// One solve of `problem` from x0 with backend `solver_id` and fully resolved solver options, whose
// time limit `deadline` caps (BoundOptions::deadline).
BoundResult solve_once(const std::shared_ptr<PathProblem>& problem, const std::vector<double>& x0, BoundLevel level,
                       int num_actions, const std::string& solver_id, const solvers::Options& so,
                       double feasibility_tolerance, const core::Deadline& deadline) {
  core::Stopwatch watch;
  BoundResult out;
  out.level = level;
  out.num_actions = num_actions;
  out.num_variables = problem->program().num_variables();
  out.jacobian_nonzeros = problem->program().jacobian_nonzeros();
  solvers::Options capped = so;
  bool deadline_binds = false;  // the deadline, not the attempt's own limit, bounds this solve
  bool spent = false;           // no time left to start
  if (has_budget(deadline)) {
    const double left = deadline.remaining();
    if (left <= 0) {
      spent = true;
    } else if (!(so.time_limit_seconds > 0 && so.time_limit_seconds <= left)) {
      capped.time_limit_seconds = left;
      deadline_binds = true;
    }
  }
  // Violated constant rows (a grasp wider than the gripper opens, an object too low to grasp,
  // crossed hands, a region out of reach) decide without a solve: every point violates them, at
  // this level and at the path, whose rows include them.
  std::vector<solvers::Violation> fixed = problem->constant_violations(feasibility_tolerance, &out.refuted_prefix);
  if (fixed.empty() && spent) {
    out.solver.status = solvers::Status::kTimeLimit;
    out.solver.message = "the caller's time budget was spent before the solve";
    out.solver.solver_id = solver_id;
    out.solver.x = x0;
    out.solver.max_violation = std::numeric_limits<double>::infinity();
  } else if (fixed.empty()) {
    auto solver = solvers::make_solver(solver_id);
    out.solver = solver->solve(problem->program(), x0, capped);
  } else {
    out.solver.status = solvers::Status::kInfeasible;
    out.solver.message = "constant rows violated, not solved";
    out.solver.solver_id = solver_id;
    out.solver.x = x0;
    out.solver.max_violation = 0.0;
    for (const solvers::Violation& v : fixed) out.solver.max_violation = std::max(out.solver.max_violation, std::abs(v.value));
    out.solver.violations = std::move(fixed);
  }
  // Frictionless face contacts (ContactSpec::normal_force_only): the solver's forces are normal
  // to the tolerance of the tangential rows only; their projection onto the normal replaces them
  // when the shared re-check at the projected point (solvers::finalize_result: violation, and a
  // success's first-order check) is no worse. The projection moves the other rows by at most the
  // tangential part it removes.
  if (!out.solver.x.empty() && problem->num_contacts() > 0) {
    std::vector<double> projected = out.solver.x;
    if (problem->project_normal_forces(projected)) {
      solvers::ProgramAssembly assembly(problem->program());
      solvers::Result checked = out.solver;
      solvers::finalize_result(assembly, projected, so, checked);
      if (checked.max_violation <= std::max(out.solver.max_violation, feasibility_tolerance)) {
        out.solver = std::move(checked);
      } else if (core::logger().should_log(spdlog::level::debug)) {
        const solvers::Violation* worst = nullptr;
        for (const solvers::Violation& v : checked.violations) {
          if (!worst || std::abs(v.value) > std::abs(worst->value)) worst = &v;
        }
        core::logger().debug("normal-force projection not kept: violation {:.3g} ({}), the solver's point {:.3g}",
                             checked.max_violation, worst ? worst->label : "a bound", out.solver.max_violation);
      }
    }
  }
  // Feasibility is the existence of a point within the tolerance: a backend stopped by its
  // iteration or time limit at such a point (e.g. Ipopt's keep_feasible_iterate), or stopped as
  // converged where the shared first-order check fails (kNotStationary), proves it as well as a
  // converged one; its cost is reported as it is (not an optimum).
  const solvers::Status st = out.solver.status;
  out.feasible = (st == solvers::Status::kSuccess || st == solvers::Status::kIterationLimit ||
                  st == solvers::Status::kTimeLimit || st == solvers::Status::kNotStationary) &&
                 !out.solver.x.empty() && out.solver.max_violation <= feasibility_tolerance;
  out.stopped = !out.feasible && fixed.empty() &&
                (spent || (deadline_binds && st == solvers::Status::kTimeLimit) || core::interrupt_requested());
  out.cost = out.solver.cost;
  out.max_violation = out.solver.max_violation;
  out.violations = out.solver.violations;
  const std::vector<double>& x = out.solver.x.empty() ? x0 : out.solver.x;
  const Timing& timing = problem->timing();
  for (int p = 0; p < timing.phases; ++p) out.keys.push_back(problem->joints(x, timing.slice(p + 1.0)));
  // Only a sequence bound starts a path, so only it keeps every slice and the moving switches'
  // values over their intervals (interpolated_guess reads them).
  const bool starts_path = level == BoundLevel::kSequence;
  out.key_slices_per_phase = timing.steps_per_phase;
  if (starts_path) {
    for (int t = 0; t < timing.num_slices(); ++t) out.key_slices.push_back(problem->joints(x, t));
  }
  for (int i = 0; i < problem->num_switches(); ++i) {
    out.switch_values[i] = problem->switch_values(x, i);
    if (!starts_path || !problem->switch_spec(i).moving || problem->switch_variable(i, 0) < 0) continue;
    std::vector<std::pair<double, Eigen::VectorXd>>& k = out.switch_keys[i];
    for (int t = problem->switch_slice(i); t <= problem->switch_last_slice(i); ++t) {
      k.emplace_back(timing.time_of_slice(t), problem->switch_values_at(x, i, t));
    }
  }
  out.problem = problem;
  out.seconds = watch.seconds();
  return out;
}

// Runs the plan of `level`: `attempt(solver_id, options)` solves from scratch and returns its
// BoundResult. The next attempt runs only when the previous one was not feasible; the deciding
// attempt's result is returned with the iterations and seconds of all attempts summed and every
// attempt reported.
template <typename Attempt>
BoundResult run_level_plan(BoundLevel level, const BoundOptions& options, Attempt attempt) {
  solvers::Options base = options.solver_options;
  base.feasibility_tolerance = options.feasibility_tolerance;
  BoundResult last;
  int iterations = 0;
  double seconds = 0.0;
  bool stopped = false;
  std::vector<solvers::AttemptReport> reports =
      solvers::run_plan(options.levels.at(level), base, [&](const solvers::SolverAttempt& a, const solvers::Options& so) {
        core::Stopwatch watch;  // the attempt's own set-up (a fresh problem) included
        last = attempt(a.solver, so);
        stopped = stopped || last.stopped;
        solvers::AttemptReport report;
        report.status = last.solver.status;
        report.feasible = last.feasible;
        report.iterations = last.solver.iterations;
        report.seconds = watch.seconds();
        iterations += report.iterations;
        seconds += report.seconds;
        return report;
      });
  last.solver.iterations = iterations;
  last.seconds = seconds;
  // An earlier attempt cut short might have been the feasible one.
  last.stopped = stopped && !last.feasible;
  last.attempts = std::move(reports);
  last.deciding_attempt = static_cast<int>(last.attempts.size()) - 1;
  return last;
}

}  // namespace

BoundResult solve_problem(std::shared_ptr<PathProblem> problem, const std::vector<double>& x0, BoundLevel level,
                          int num_actions, const BoundOptions& options) {
  return run_level_plan(level, options, [&](const std::string& id, const solvers::Options& so) {
    return solve_once(problem, x0, level, num_actions, id, so, options.feasibility_tolerance, options.deadline);
  });
}

namespace {

// Solves `problem` from x0 with its collision rows (selected at the start configuration by the
// constructor and here at x0), re-checks every allowed pair at the solution, adds rows for pairs
// that the solution brought within the margin without one and re-solves warm-started, at most
// CollisionSpec::rounds times, all with the same backend and options (one attempt). Pairs still
// violated without a row make the result infeasible.
BoundResult solve_with_collision_rounds(const std::shared_ptr<PathProblem>& problem, const std::vector<double>& x0,
                                        BoundLevel level, int n, const std::string& solver_id,
                                        const solvers::Options& so, double feasibility_tolerance,
                                        const core::Deadline& deadline) {
  core::Stopwatch watch;
  const PathSpec& spec = problem->spec();
  problem->add_collision_rows(x0, spec.collisions.cutoff);
  BoundResult r = solve_once(problem, x0, level, n, solver_id, so, feasibility_tolerance, deadline);
  int iterations = r.solver.iterations;
  const int between = spec.collisions.enabled ? spec.collisions.between_substeps : 0;
  const int contact_between = spec.collisions.enabled ? spec.collisions.contact_substeps : 0;
  const double margin = spec.collisions.margin;
  // Whether the last solve was checked and nothing without a row came within the margin: then the
  // final checks below would find nothing (the rows it has hold within the tolerance).
  bool clean = false;
  for (int round = 0; round < spec.collisions.rounds && spec.collisions.enabled && r.feasible; ++round) {
    std::vector<PathProblem::CollisionViolation> missing, missing_between;
    for (const auto& v : problem->collision_violations(r.solver.x, feasibility_tolerance)) {
      if (!v.has_row) missing.push_back(v);
    }
    for (const auto& v : problem->between_slice_collisions(r.solver.x, between, margin - feasibility_tolerance,
                                                              contact_between, true)) {
      if (!v.has_row) missing_between.push_back(v);
    }
    if (missing.empty() && missing_between.empty()) {
      clean = true;
      break;
    }
    const solvers::Program& program = problem->program();
    const int equalities = program.num_rows(solvers::RowType::kEquality);
    problem->add_collision_rows(missing);
    problem->add_between_slice_rows(missing_between);
    problem->add_collision_rows(r.solver.x, spec.collisions.cutoff);
    const std::vector<double> warm = r.solver.x;
    const int rounds = r.collision_rounds;
    solvers::Options round_options = so;
    // Collision rows are inequalities, appended after the program's rows: the old multipliers
    // are a prefix of the new ones (ProgramAssembly's row order).
    if (spec.collisions.round_duals && !r.solver.duals.empty() &&
        program.num_rows(solvers::RowType::kEquality) == equalities) {
      auto duals = std::make_shared<solvers::Duals>(std::move(r.solver.duals));
      duals->rows.resize(static_cast<std::size_t>(equalities + program.num_rows(solvers::RowType::kInequality)), 0.0);
      round_options.warm_duals = std::move(duals);
    }
    r = solve_once(problem, warm, level, n, solver_id, round_options, feasibility_tolerance, deadline);
    iterations += r.solver.iterations;
    r.collision_rounds = rounds + 1;
  }
  if (spec.collisions.enabled && !clean) {
    for (const auto& v : problem->collision_violations(r.solver.x, feasibility_tolerance)) {
      if (v.has_row) continue;  // already among the solver's violations
      r.feasible = false;
      r.violations.push_back({"collision(" + v.pair + ")@" + std::to_string(v.slice), solvers::RowType::kInequality,
                              spec.collisions.margin - v.distance});
    }
    // Between slices a path may not penetrate (the margin is the rows' buffer at their points).
    for (const auto& v : problem->between_slice_collisions(r.solver.x, between, -feasibility_tolerance, contact_between)) {
      r.feasible = false;
      char at[32];
      std::snprintf(at, sizeof at, "%.3f", v.slice + v.fraction);
      r.violations.push_back({"collision_between(" + v.pair + ")@" + at, solvers::RowType::kInequality, -v.distance});
    }
  }
  r.solver.iterations = iterations;
  r.seconds = watch.seconds();
  return r;
}

void check_actions(int n) { DVR_DEMAND(n >= 1, "a bound needs at least one action, got " << n); }

// The spec of a key-configuration bound (one slice per action): no end stop; collision rows at
// every key slice when `key_collisions`: the table pairs only, or with `all_pairs` every pair
// class but arm vs arm (the path's start, BoundOptions::path_start_key_collisions).
PathSpec level_spec(const SpecBuilder& build, int n, const BoundOptions& options, bool key_collisions,
                    bool all_pairs = false) {
  PathSpec spec = build(n);
  spec.collisions.curvature_slack = options.collision_curvature_slack;
  spec.collisions.rounds = options.collision_rounds;
  spec.collisions.round_duals = options.collision_round_duals;
  spec.stop_at_end = false;
  spec.collisions.enabled = spec.collisions.enabled && key_collisions;
  spec.collisions.from = 0.0;
  spec.collisions.to = -1.0;
  // The keys check the table pairs only (robot links and held objects vs static shapes), a subset
  // of the path's rows. Arm vs arm, arm vs object and object vs object rows at a lone key made
  // Ipopt reject feasible sequences (bench/planning/verdict_bench, docs/benchmarks.md "Path
  // verdicts"): a top-top handover's palms, a finger next to a neighbouring box are non-convex
  // constraints, and a lone key has no path to move around them.
  spec.collisions.robot_robot = false;
  spec.collisions.robot_object = all_pairs;
  spec.collisions.object_object = all_pairs;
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
  PathSpec spec = level_spec(build, n, options, false);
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
  // No collision rows: the problem does not change during a solve, so the attempts share it.
  BoundResult r = solve_problem(problem, x0, BoundLevel::kPose, n, options);
  r.seconds = watch.seconds();
  return r;
}

BoundResult solve_sequence_bound(const SpecBuilder& build, int n, const BoundOptions& options) {
  check_actions(n);
  core::Stopwatch watch;
  // A relaxation: the skill rows at the key slices, and with key collisions a subset of the
  // path's collision rows there. Those are added in a second step: the collision-free keys are
  // checked against them and, when some are violated, solved again from there with the rows
  // (started from the start configuration instead, Ipopt failed on feasible sequences).
  const PathSpec spec = level_spec(build, n, options, false);
  const bool key_collisions = options.collisions && options.key_collisions;
  const PathSpec spec_kc = key_collisions ? level_spec(build, n, options, true) : PathSpec();
  const Timing timing{n, options.sequence_steps_per_phase, options.phase_duration, 1};
  BoundResult r = run_level_plan(BoundLevel::kSequence, options, [&](const std::string& id, const solvers::Options& so) {
    auto problem = std::make_shared<PathProblem>(spec, timing);
    BoundResult free = solve_once(problem, problem->initial_guess(), BoundLevel::kSequence, n, id, so,
                                  options.feasibility_tolerance, options.deadline);
    if (!free.feasible || !key_collisions || !spec_kc.collisions.enabled) return free;
    // A fresh problem per attempt: the collision rounds of a failed attempt add rows.
    auto with_rows = std::make_shared<PathProblem>(spec_kc, timing);
    const std::vector<double>& x = free.solver.x;
    DVR_DEMAND(static_cast<int>(x.size()) == with_rows->program().num_variables(),
               "key collisions changed the sequence bound's variables");
    if (with_rows->collision_violations(x, options.feasibility_tolerance).empty()) {
      free.problem = with_rows;  // the keys are clear of every pair the key problem checks
      return free;
    }
    BoundResult kc = solve_with_collision_rounds(with_rows, x, BoundLevel::kSequence, n, id, so,
                                                 options.feasibility_tolerance, options.deadline);
    kc.solver.iterations += free.solver.iterations;
    return kc;
  });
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
  spec.collisions.curvature_slack = options.collision_curvature_slack;
  spec.collisions.rounds = options.collision_rounds;
  spec.collisions.round_duals = options.collision_round_duals;
  spec.collisions.between_substeps = options.collision_between_substeps;
  spec.collisions.contact_substeps = options.collision_contact_substeps;
  Timing timing{n, options.steps_per_phase, options.phase_duration, options.order};
  if (!sequence->feasible && !options.solve_infeasible_paths) {
    // The sequence bound is a relaxation of the path: its infeasibility decides.
    BoundResult r = *sequence;
    r.level = BoundLevel::kPath;
    r.from_sequence_bound = true;  // iterations, variables, non-zeros, attempts: the sequence bound's
    r.problem = std::make_shared<PathProblem>(spec, timing);
    r.solver.x = r.problem->interpolated_guess(sequence->key_slices, sequence->switch_values, sequence->switch_keys,
                                               sequence->key_slices_per_phase);
    r.seconds = watch.seconds();
    return r;
  }
  // The path starts from the keys of the sequence bound, or (path_start_key_collisions) from keys
  // solved again with collision rows when those are feasible.
  auto path_from = [&](const BoundResult& sequence_bound, const BoundOptions& opts) {
    const BoundResult* keys = &sequence_bound;
    BoundResult start;
    bool from_key_collisions = false;
    if (opts.path_start_key_collisions && spec.collisions.enabled) {
      const PathSpec kc_spec = level_spec(build, n, opts, true, true);
      const Timing kc_timing{n, opts.sequence_steps_per_phase, opts.phase_duration, 1};
      // First from the sequence bound's keys (the same slices; they satisfy every row but the
      // added collision rows, and when they clear those too they are the start as they are),
      // then, when that solve is infeasible, from the start configuration.
      auto key_start = [&](bool from_keys) {
        return run_level_plan(BoundLevel::kSequence, opts, [&](const std::string& id, const solvers::Options& so) {
          auto problem = std::make_shared<PathProblem>(kc_spec, kc_timing);
          if (!from_keys) {
            return solve_with_collision_rounds(problem, problem->initial_guess(), BoundLevel::kSequence, n, id, so,
                                               opts.feasibility_tolerance, opts.deadline);
          }
          const std::vector<double> x0 =
              problem->interpolated_guess(sequence_bound.key_slices, sequence_bound.switch_values,
                                          sequence_bound.switch_keys, sequence_bound.key_slices_per_phase);
          if (problem->collision_violations(x0, opts.feasibility_tolerance).empty()) {
            BoundResult clear = sequence_bound;
            clear.solver.iterations = 0;
            return clear;
          }
          return solve_with_collision_rounds(problem, x0, BoundLevel::kSequence, n, id, so, opts.feasibility_tolerance,
                                             opts.deadline);
        });
      };
      core::Stopwatch start_watch;
      const bool have_keys = sequence_bound.feasible && !sequence_bound.key_slices.empty();
      if (have_keys) start = key_start(true);
      if (!start.feasible && !start.stopped) start = key_start(false);
      if (start.feasible) {
        keys = &start;
        from_key_collisions = true;
      }
      core::logger().debug("path start: keys with collision rows {}, {} iterations, {:.6f} s",
                           start.feasible ? "feasible" : "infeasible", start.solver.iterations, start_watch.seconds());
    }
    BoundResult r = run_level_plan(BoundLevel::kPath, opts, [&](const std::string& id, const solvers::Options& so) {
      // A fresh problem per attempt: the collision rounds of a failed attempt added rows.
      auto problem = std::make_shared<PathProblem>(spec, timing);
      return solve_with_collision_rounds(problem,
                                         problem->interpolated_guess(keys->key_slices, keys->switch_values,
                                                                     keys->switch_keys, keys->key_slices_per_phase),
                                         BoundLevel::kPath, n, id, so, opts.feasibility_tolerance, opts.deadline);
    });
    r.started_from_key_collisions = from_key_collisions;
    return r;
  };
  BoundResult r = path_from(*sequence, options);
  // Restarts: another sequence bound (its own plan), then the path from it with the restart's plan.
  // The first feasible path decides; otherwise the first path's verdict stands. Iterations and
  // attempts of every solve are summed and reported in order.
  const std::vector<PathRestart>& restarts = options.levels.path_restarts;
  for (std::size_t i = 0; i < restarts.size() && !r.feasible && !r.stopped; ++i) {
    BoundOptions restart_options = options;
    restart_options.levels.sequence = restarts[i].sequence;
    restart_options.levels.path = restarts[i].path;
    restart_options.levels.path_restarts.clear();
    BoundResult again = solve_sequence_bound(build, n, restart_options);
    int iterations = again.solver.iterations;
    std::vector<solvers::AttemptReport> attempts = again.attempts;
    bool stopped = again.stopped;
    if (!stopped && (again.feasible || options.solve_infeasible_paths)) {
      BoundResult path = path_from(again, restart_options);
      iterations += path.solver.iterations;
      stopped = path.stopped;
      if (path.feasible) {
        path.path_restart = static_cast<int>(i) + 1;
        path.solver.iterations += r.solver.iterations + again.solver.iterations;
        attempts.insert(attempts.end(), path.attempts.begin(), path.attempts.end());
        attempts.insert(attempts.begin(), r.attempts.begin(), r.attempts.end());
        path.deciding_attempt = static_cast<int>(attempts.size()) - 1;
        path.attempts = std::move(attempts);
        r = std::move(path);
        break;
      }
      attempts.insert(attempts.end(), path.attempts.begin(), path.attempts.end());
    }
    // Still infeasible: the first path's verdict and solution stand, with this restart's work added.
    r.solver.iterations += iterations;
    r.attempts.insert(r.attempts.end(), attempts.begin(), attempts.end());
    r.stopped = stopped;  // cut short: the restart might have found one
  }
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
