// The three bound levels of an action sequence (logic-geometric programming):
//   pose:     the key configuration of the newest action only, every earlier key and switch
//             fixed at the parent's pose-bound solution (one free slice: fast, optimistic);
//   sequence: one key configuration per action, jointly, with first-order (velocity-like)
//             costs between consecutive keys;
//   path:     the full trajectory (steps_per_phase slices per action, k-order control costs,
//             collision avoidance), initialized by interpolating the sequence bound's keys.
// Feasible = the solver returned a point (converged, or stopped by its iteration or time limit)
// whose largest constraint violation is at most BoundOptions::feasibility_tolerance (1e-3 by default: millimeters and milliradians, the
// accuracy of the kinematic model). Infeasible results list the violated rows as
// "feature@slice". Solver errors come back as infeasible results, never as exceptions.
// solve_path does not solve a path whose sequence bound is infeasible (the result says so, see
// BoundOptions::solve_infeasible_paths).
//
// Which backends solve a level, with which options, and what to try when that fails, is data:
// BoundOptions::levels holds one solvers::SolverPlan (ordered attempts) per level, by default
// from motion/configs/bounds.yaml (embedded in the binary). This file never names a backend.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/bound_level.h"
#include "core/config.h"
#include "core/stopwatch.h"
#include "motion/path_problem.h"
#include "solvers/attempts.h"
#include "solvers/solver.h"

namespace dvr::motion {

// The level enum is shared with logic/ (core/bound_level.h).
using core::BoundLevel;
inline const char* to_string(BoundLevel level) { return core::bound_level_name(level); }

// A second start for an infeasible path: the sequence bound solved again with `sequence` (the
// cached sequence bound is not changed), then the path from its keys with `path`.
struct PathRestart {
  solvers::SolverPlan sequence, path;
};

// One solver plan per bound level, and the path's restarts.
struct LevelPlans {
  solvers::SolverPlan pose, sequence, path;
  // Tried in order when no attempt of `path` is feasible (and the path was solved, not decided
  // by an infeasible sequence bound): local NLP verdicts depend on the start, and a sequence
  // bound solved with other settings gives another one. Empty by default.
  std::vector<PathRestart> path_restarts;
  const solvers::SolverPlan& at(BoundLevel level) const;
  solvers::SolverPlan& at(BoundLevel level);
};

struct BoundOptions {
  // The shipped defaults: motion/configs/bounds.yaml (default_bound_options()).
  BoundOptions();
  // The in-class values below (solver tolerance 1e-6, max_iterations 0: the backend's default)
  // and no solver attempts at all: the base that default_bound_options() parses the file onto.
  struct NoDefaults {};
  explicit BoundOptions(NoDefaults);

  // The base of every solver attempt: tolerance (1e-6 in the default file), max_iterations (<= 0:
  // the backend's own default, solvers::Solver::defaults()), time limit, verbosity. An attempt's
  // own max_iterations / tolerance / time limit replace these. `backend` options are added to
  // every attempt and replace the attempt's value of the same key (an experiment knob: dvr
  // motion solve --backend-option). feasibility_tolerance is overwritten by the one below.
  solvers::Options solver_options;
  // The caller's time budget for everything solved with these options (default: none), e.g. what
  // a search has left. Every solver attempt's time limit is capped at what remains; a solve that
  // the cap cuts short, or that starts after the budget is spent, is stopped (BoundResult::stopped)
  // rather than infeasible. A copy keeps the same end time.
  core::Deadline deadline;
  double feasibility_tolerance = 1e-3;
  int steps_per_phase = 10;            // path level
  // Sequence level (and the path's key-collision start): slices per phase, dividing
  // steps_per_phase. With 2 the keys include each phase's mid time (a push's contact start),
  // and the path starts from all of them.
  int sequence_steps_per_phase = 1;
  double phase_duration = 1.0;         // s
  int order = 2;                       // path level control costs
  bool collisions = true;              // collision rows (scene permitting)
  // Sequence bound: collision rows at its key slices too, the table pairs only (robot links and
  // held objects vs static shapes; contact windows of zero slices around each switch; with
  // curvature), checked at the collision-free keys and solved again from them when violated. A
  // subset of the path's rows, so still a relaxation: it rejects hands, arms and held objects in
  // the table at the keys, and it gives the path a better start. The pose bound never has them.
  bool key_collisions = false;
  // solve_path starts the path from keys solved again with collision rows at the key slices
  // (every pair class but arm vs arm, the sequence level's attempts) when those are feasible,
  // else from the sequence bound's keys. That solve starts from the sequence bound's keys (which
  // are the start as they are when they clear the rows), and, when it is infeasible, from the
  // start configuration. A start only: the verdicts of the bounds do not change. With it a flat
  // top-top handover path that 825 iterations from the collision-free keys left infeasible
  // solved in 40 (docs/benchmarks.md, "Path verdicts").
  bool path_start_key_collisions = false;
  // solve_path with an infeasible sequence bound returns that verdict (the sequence bound is a
  // relaxation of the path) without solving the path, unless this is set.
  bool solve_infeasible_paths = false;
  // Collision rows at every level: a row whose distance exceeds the margin by more than this (m)
  // at the point where the solver asks for the Hessian adds no curvature (CollisionSpec::
  // curvature_slack). +inf: every collision row always.
  double collision_curvature_slack = std::numeric_limits<double>::infinity();
  // Path level: the motion between slices is checked at this many substeps per interval
  // (CollisionSpec::between_substeps): rows where a pair comes within the margin between two
  // slices, and a path that penetrates between slices is infeasible. 0: off (the rows see the
  // slices only, and a link may pass through another between two of them).
  int collision_between_substeps = 0;
  // Path level: the intervals that enter or leave a declared contact (a push's approach and
  // retreat) are checked at this many substeps instead, for the contact's pair, down to its
  // penetration (CollisionSpec::contact_substeps, ContactSpec::penetration). 0: as
  // collision_between_substeps.
  int collision_contact_substeps = 0;
  // Collision rounds of a solve with collision rows (CollisionSpec::rounds): after a feasible
  // solve, pairs that came within the margin without a row (at the slices, and between them with
  // collision_between_substeps) get rows and the problem is solved again warm-started, at most
  // this many times. A solution that still violates such a pair after the last round is
  // infeasible. 0: no re-solve, the first solution is only checked.
  int collision_rounds = 3;
  // Each collision round's re-solve starts from the previous solve's multipliers as well as its
  // point (the rows added start at 0), with backends that report and take multipliers
  // (solvers::Capabilities::dual_warm_start: ipopt); otherwise from the point only.
  bool collision_round_duals = false;

  // The solver attempts of each level (the default file: Ipopt at the pose and sequence levels;
  // at the path level Ipopt with tuned options, then Ipopt's defaults).
  LevelPlans levels;
  // Per backend id: the plans use_backend() installs; an empty plan (or an id not listed) means
  // one attempt with that backend's defaults.
  std::map<std::string, LevelPlans> backend_levels;

  // Every level solved by backend `id`: backend_levels[id] where given, else the backend's
  // defaults. Throws core::InputError (key `key`, e.g. a command's "--solver") for an
  // unregistered id.
  void use_backend(const std::string& id, const std::string& key = "solver");
};

// The shipped defaults (motion/configs/bounds.yaml, embedded at configure time), parsed once.
const BoundOptions& default_bound_options();

// Reads bound options from YAML on top of `base` (keys absent keep base's values):
//   feasibility_tolerance, tolerance, max_iterations, time_limit_seconds (common solver options
//   of every attempt), steps_per_phase, sequence_steps_per_phase, phase_duration, order,
//   collisions, key_collisions, path_start_key_collisions, collision_curvature_slack (m or inf),
//   collision_between_substeps (0, or 2-100), collision_contact_substeps (0, or 2-100), collision_rounds (0-10), solve_infeasible_paths,
//   levels: {pose: PLAN, sequence: PLAN, path: PLAN,           (each optional)
//            path_restarts: [{sequence: PLAN, path: PLAN}, ...]}
//   backends: {ID: {pose: PLAN, sequence: PLAN, path: PLAN, path_restarts: [...]}}  (use_backend's)
// where PLAN is one attempt or a list (solvers/attempts.h): a backend id or {solver: ID,
// options: {k: v}, max_iterations: n, tolerance: t, time_limit_seconds: s}. A null node gives
// `base`. Unknown keys, out-of-range values, unknown backend ids and backend options the backend
// rejects throw core::InputError naming file, line and key path.
BoundOptions parse_bound_options(const core::ConfigNode& node, const BoundOptions& base = default_bound_options());
// parse_bound_options of a YAML file.
BoundOptions load_bound_options(const std::string& path, const BoundOptions& base = default_bound_options());

struct BoundResult {
  BoundLevel level = BoundLevel::kPath;
  int num_actions = 0;
  bool feasible = false;
  double cost = 0.0;
  double max_violation = 0.0;
  std::vector<solvers::Violation> violations;
  solvers::Result solver;        // the deciding attempt's result; iterations: summed over all attempts
  double seconds = 0.0;          // set-up plus solve (all attempts)
  int num_variables = 0;
  int jacobian_nonzeros = 0;     // constraint + residual Jacobian entries
  // Every solver attempt run for this level, in order (BoundOptions::levels); the deciding one
  // (the first feasible, or the last) is attempts[deciding_attempt]. Path results decided by the
  // sequence bound carry the sequence bound's attempts. With LevelPlans::path_restarts, each
  // restart's sequence and path attempts follow; an infeasible path's deciding attempt stays the
  // last of the first path plan.
  std::vector<solvers::AttemptReport> attempts;
  int deciding_attempt = -1;
  bool started_from_key_collisions = false;  // path level: see BoundOptions::path_start_key_collisions
  int path_restart = 0;  // path level: 0 when decided from the given sequence bound, else the
                         // 1-based index of the deciding LevelPlans::path_restarts entry
  // Infeasible only because the solve was cut short: by BoundOptions::deadline (the attempt's own
  // configured limit did not bind) or by an interrupt (core::request_interrupt). Not a verdict:
  // callers must not cache or report it as infeasible.
  bool stopped = false;
  // Infeasible by constant rows (decided without a solve) that lie within the first
  // refuted_prefix actions: that prefix's bound is infeasible as well. 0: decided by a solve, or
  // feasible.
  int refuted_prefix = 0;
  // Key levels: infeasible because a shorter sequence's bound is, that sequence by name (set by
  // a caller that knows the sequences, planning::SceneEvaluator's action relaxations; the
  // violations and solver fields are that bound's). Empty otherwise.
  std::string relaxation;
  bool from_sequence_bound = false;  // path level: infeasible because the sequence bound is
                                     // (violations, keys and solver fields are the sequence's)
  int collision_rounds = 0;      // path level: re-solves after adding collision pairs that the
                                 // solution brought within the margin without a row
  std::vector<Eigen::VectorXd> keys;               // active joints at the end of each phase
  std::map<int, Eigen::VectorXd> switch_values;    // by switch index
  // Active joints at every slice of the solved problem (key_slices_per_phase per phase), and
  // the coordinates of moving switches (Switch::moving) at every slice of their range as (phase
  // time, value), by switch index: the path's initial guess interpolates them.
  std::vector<Eigen::VectorXd> key_slices;
  int key_slices_per_phase = 1;
  std::map<int, std::vector<std::pair<double, Eigen::VectorXd>>> switch_keys;
  std::shared_ptr<PathProblem> problem;            // the solved problem (path level: trajectory)
  std::string summary() const;
  // The actions (1-based, ascending, distinct) whose rows are among `violations`: a row at slice
  // t belongs to the action whose phase holds the slice's end time (t + 1) / key_slices_per_phase
  // (phase time (i - 1, i] is action i). Rows whose label carries no slice ("...@t") are left
  // out. Empty when feasible. A hint of where the infeasibility shows, not a proof.
  std::vector<int> violated_actions() const;
};

// Builds the spec of the first n actions (phase i + 1 ends action i).
using SpecBuilder = std::function<PathSpec(int num_actions)>;

BoundResult solve_pose_bound(const SpecBuilder& build, int num_actions, const BoundOptions& options,
                             const BoundResult* parent = nullptr);
BoundResult solve_sequence_bound(const SpecBuilder& build, int num_actions, const BoundOptions& options);
BoundResult solve_path(const SpecBuilder& build, int num_actions, const BoundOptions& options,
                       const BoundResult* sequence = nullptr);
BoundResult solve_bound(BoundLevel level, const SpecBuilder& build, int num_actions, const BoundOptions& options);

// Solves one assembled problem (any timing) from x0 with the plan of `level`
// (options.levels.at(level); every attempt from x0) and fills the common result fields. The
// problem is reused across attempts, so it must not change during a solve (no collision rounds).
BoundResult solve_problem(std::shared_ptr<PathProblem> problem, const std::vector<double>& x0, BoundLevel level,
                          int num_actions, const BoundOptions& options);

}  // namespace dvr::motion
