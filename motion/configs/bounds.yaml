# Default options of the bound levels (motion/bounds.h: pose, sequence, path). This file is data:
# CMake embeds it into dvr at configure time (motion/embedded_bounds.cc.in), so the binary needs
# no source tree. `dvr motion solve --config FILE` reads a file of the same form on top of these
# defaults (keys it omits keep the values below); a planner config embeds one under `bounds:`
# (motion::parse_bound_options).
#
# Solver attempts: per level an ordered list; an attempt is a backend id or
#   {solver: ID, options: {KEY: VALUE}, max_iterations: N, tolerance: T, time_limit_seconds: S}.
# The next attempt runs, from scratch with the same initialization, only when the previous one
# was not feasible, so a verdict is never worse than with the last attempt alone. Unset common
# options come from the top-level keys below; an unset iteration limit is the backend's own
# (ipopt 1000 iterations, ceres/auglag 5000 inner steps, nlopt/* 3000 evaluations).

feasibility_tolerance: 1e-3   # largest violation of a feasible bound (m, rad)
tolerance: 1e-6               # solver optimality / step tolerance of every attempt that sets none
steps_per_phase: 10           # path level
sequence_steps_per_phase: 1   # sequence level (must divide steps_per_phase); the path starts from its slices
phase_duration: 1.0           # s
order: 2                      # Markov order of the path's control costs (1 or 2)
collisions: true              # collision rows (scene permitting)
key_collisions: false         # also at the sequence bound's key slices
path_start_key_collisions: false # the path starts from keys solved with collision rows (motion/bounds.h)
solve_infeasible_paths: false # solve a path whose sequence bound is infeasible
collision_between_substeps: 0 # path level: check (and add rows) between slices at n - 1 points per interval (0: off)
collision_contact_substeps: 0 # path level: intervals entering or leaving a contact at n - 1 points instead (0: as above)
collision_rounds: 3           # re-solves after adding rows for pairs a solution brought within the margin (0-10)
collision_round_duals: false  # each re-solve also starts from the last multipliers (backends that take them: ipopt)

# What the bounds run unless a backend is chosen (dvr motion solve --solver ID uses `backends`).
levels:
  pose: [ipopt]
  sequence: [ipopt]
  path: &ipopt_path
    # Unscaled rows and the adaptive barrier update: 4-8x fewer iterations on the handover path;
    # "acceptable" once feasible (violation <= 1e-4) with an objective changing by less than
    # 1e-4 relative for 10 iterations, whatever the dual infeasibility (collision rows switch
    # closest features and can leave Ipopt cycling near a feasible optimum). See
    # docs/architecture.md, "Bound levels". Less robust, hence the fallback.
    - solver: ipopt
      options:
        nlp_scaling_method: none
        mu_strategy: adaptive
        recalc_y: "yes"
        acceptable_tol: 1e3
        acceptable_iter: 10
        acceptable_obj_change_tol: 1e-4
        acceptable_constr_viol_tol: 1e-4
    # Ipopt's defaults, from scratch.
    - ipopt

# Per backend: the attempts per level when one backend is chosen for every level. A level not
# listed is one attempt with the backend's defaults; a backend not listed likewise at every level.
# A section (and `levels:`) may also list path_restarts: [{sequence: PLAN, path: PLAN}], tried in
# order when the path is infeasible: the sequence bound solved again with its own plan, then the
# path from those keys (motion/bounds.h; domains/pushing/planner.yaml uses one for ceres/auglag).
backends:
  ipopt:
    path: *ipopt_path
  # NLopt's quasi-Newton matrices start at the identity while the path's control costs have a
  # curvature of order 1 / tau^4: scale the objective (5-10x fewer evaluations). Key-configuration
  # bounds (tau = one phase) are better off unscaled.
  nlopt/slsqp:
    path: [{solver: nlopt/slsqp, options: {objective_scale: auto}}]
  nlopt/auglag:
    path: [{solver: nlopt/auglag, options: {objective_scale: auto}}]
  nlopt/mma:
    path: [{solver: nlopt/mma, options: {objective_scale: auto}}]
  nlopt/ccsaq:
    path: [{solver: nlopt/ccsaq, options: {objective_scale: auto}}]
  nlopt/cobyla:
    path: [{solver: nlopt/cobyla, options: {objective_scale: auto}}]
