// The three bound levels of an action sequence (logic-geometric programming):
//   pose:     the key configuration of the newest action only, every earlier key and switch
//             fixed at the parent's pose-bound solution (one free slice: fast, optimistic);
//   sequence: one key configuration per action, jointly, with first-order (velocity-like)
//             costs between consecutive keys;
//   path:     the full trajectory (steps_per_phase slices per action, k-order control costs,
//             collision avoidance), initialized by interpolating the sequence bound's keys.
// Feasible = the solver converged (Status::kSuccess) and the largest constraint violation is at
// most BoundOptions::feasibility_tolerance (1e-3 by default: millimeters and milliradians, the
// accuracy of the kinematic model). Infeasible results list the violated rows as
// "feature@slice". Solver errors come back as infeasible results, never as exceptions.
// solve_path does not solve a path whose sequence bound is infeasible (the result says so, see
// BoundOptions::solve_infeasible_paths).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/bound_level.h"
#include "motion/path_problem.h"
#include "solvers/solver.h"

namespace dvr::motion {

// The level enum is shared with logic/ (core/bound_level.h).
using core::BoundLevel;
inline const char* to_string(BoundLevel level) { return core::bound_level_name(level); }

struct BoundOptions {
  BoundOptions() { solver_options.tolerance = 1e-6; }
  std::string solver = "ipopt";
  solvers::Options solver_options;     // tolerance 1e-6; feasibility_tolerance is overwritten below
  double feasibility_tolerance = 1e-3;
  int steps_per_phase = 10;            // path level
  double phase_duration = 1.0;         // s
  int order = 2;                       // path level control costs
  bool collisions = true;              // collision rows (scene permitting)
  // Sequence bound: collision rows at its key slices too (the pairs the path checks at the key's
  // slice, contact windows of zero slices around each switch, arm vs arm pairs left out; with
  // curvature). A subset of the path's rows, so still a relaxation; it rejects placements into
  // other objects and hands in the table. The pose bound never has them.
  bool key_collisions = false;
  // Ipopt, path level only: solve first with nlp_scaling_method none, mu_strategy adaptive and
  // recalc_y yes, stopping as "acceptable" when feasible with a stalled objective (unless
  // solver_options.backend sets these; 4-8x fewer iterations on the handover path, see
  // docs/architecture.md), and when that attempt is not feasible, repeat the path from scratch with Ipopt's
  // defaults, so that no verdict is worse than with the defaults alone. Iterations and time of
  // both attempts are reported.
  bool tuned_ipopt = true;
  // solve_path with an infeasible sequence bound returns that verdict (the sequence bound is a
  // relaxation of the path) without solving the path, unless this is set.
  bool solve_infeasible_paths = false;

  // Fast verdicts (docs/benchmarks.md, "Path verdicts"). Ipopt only: stop a solve as infeasible
  // once its best constraint violation has fallen by less than `stall_reduction` (relative) in
  // `stall_iterations` iterations (the Ipopt backend options of the same names; 0: off), per
  // level; and an iteration limit per level (0: solver_options.max_iterations).
  int sequence_stall_iterations = 0;
  int path_stall_iterations = 0;
  double stall_reduction = 0.01;
  int sequence_max_iterations = 0;
  int path_max_iterations = 0;
};

struct BoundResult {
  BoundLevel level = BoundLevel::kPath;
  int num_actions = 0;
  bool feasible = false;
  double cost = 0.0;
  double max_violation = 0.0;
  std::vector<solvers::Violation> violations;
  solvers::Result solver;
  double seconds = 0.0;          // set-up plus solve
  int num_variables = 0;
  int jacobian_nonzeros = 0;     // constraint + residual Jacobian entries
  bool ipopt_tuned = false;      // solved with the tuned Ipopt options (BoundOptions::tuned_ipopt)
  bool ipopt_fallback = false;   // the tuned Ipopt attempt was not feasible, the defaults decided
  bool from_sequence_bound = false;  // path level: infeasible because the sequence bound is
                                     // (violations, keys and solver fields are the sequence's)
  int collision_rounds = 0;      // path level: re-solves after adding collision pairs that the
                                 // solution brought within the margin without a row
  std::vector<Eigen::VectorXd> keys;               // active joints at the end of each phase
  std::map<int, Eigen::VectorXd> switch_values;    // by switch index
  std::shared_ptr<PathProblem> problem;            // the solved problem (path level: trajectory)
  std::string summary() const;
};

// Builds the spec of the first n actions (phase i + 1 ends action i).
using SpecBuilder = std::function<PathSpec(int num_actions)>;

BoundResult solve_pose_bound(const SpecBuilder& build, int num_actions, const BoundOptions& options,
                             const BoundResult* parent = nullptr);
BoundResult solve_sequence_bound(const SpecBuilder& build, int num_actions, const BoundOptions& options);
BoundResult solve_path(const SpecBuilder& build, int num_actions, const BoundOptions& options,
                       const BoundResult* sequence = nullptr);
BoundResult solve_bound(BoundLevel level, const SpecBuilder& build, int num_actions, const BoundOptions& options);

// Solves one assembled problem (any timing) and fills the common result fields.
BoundResult solve_problem(std::shared_ptr<PathProblem> problem, const std::vector<double>& x0, BoundLevel level,
                          int num_actions, const BoundOptions& options);

}  // namespace dvr::motion
