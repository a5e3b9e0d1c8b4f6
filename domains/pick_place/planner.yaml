# The pick-and-place planner configuration (`dvr plan` uses it unless --config names another).
search:
  strategy: multibound   # bfs | multibound | guided (with --model) | classifier | cost
  max_length: 6          # longest action sequence considered
  time_budget: 600       # seconds, wall clock
  max_solutions: 1
  prune: sequence        # bfs only: cut subtrees whose sequence bound is infeasible (a relaxation)
  # guided and cost: a leaf refuted by its sequence bound has its prefixes bounded too, and the
  # shortest infeasible one is cut (a proof); false: the paper's Algorithm 1, leaves only.
  refute_prefixes: true
  # guided and cost: an infeasible path's violated actions lower the score of every leaf that
  # repeats one of them after the same independent actions (placing b1 on the goal while b2 has
  # not moved), by this factor per failure; a reordering, so the search stays complete. 1: off.
  failure_penalty: 0.1
  # guided and cost: a failure whose key differs only in how the object was held (the same
  # placement after another grasp) lowers the leaf by this weaker factor (in [failure_penalty, 1];
  # 1: off). On the measured sets it solved two known-solvable budget scenes and gave three
  # longer plans (docs/benchmarks.md, "Guided search: a coarse failure penalty").
  coarse_failure_penalty: 0.5
# A first grasp of an object is bounded once as the one-action sequence from the start, and an
# infeasible one decides every sequence bound that contains it (planning/evaluator.h).
evaluator:
  relax_actions: true
bounds:                  # motion/configs/bounds.yaml is the base; these keys replace its values
  steps_per_phase: 10
  phase_duration: 1.0
  feasibility_tolerance: 1.0e-3
  # The path starts from keys solved with collision rows at the key slices when those are
  # feasible (motion/bounds.h): on the measured sets it turned slow infeasible verdicts of
  # feasible handover paths into fast feasible ones.
  path_start_key_collisions: true
  # A collision row farther than 1 cm beyond the margin where Ipopt asks for the Hessian adds no
  # curvature (its finite-difference second derivatives were 95 % of the Hessian's cost, and such
  # a row's multiplier is zero at a solution). Path NLPs about 2x faster at the same verdicts on
  # the measured sets (docs/benchmarks.md, "Collision curvature only near contact").
  collision_curvature_slack: 0.01
  # The motion between two slices is checked at 8 points per interval: rows where a pair comes
  # within the margin there, and a path still penetrating between slices is infeasible. Without
  # it 39 of the 269 plans guided search found on seed 1000 had a link or a held box pass through
  # another body between two slices, by up to 7 cm (docs/benchmarks.md, "Collisions between slices").
  collision_between_substeps: 8
  # Each collision round's re-solve starts from the last solve's multipliers too (Ipopt's warm
  # start; the rows added start at 0): on 40 measured paths of 3-6 actions 13 % fewer Ipopt
  # iterations and 12 % less time; on the 300 scenes of seed 1000 the same verdicts in 3 % less
  # time (docs/benchmarks.md, "Collision rounds from the last multipliers").
  collision_round_duals: true
  levels:
    # Pose bounds are solved for every node multibound expands: nlopt/slsqp solves one in about
    # 1 ms (Ipopt: 8-15 ms) and reaches Ipopt's verdict on every pose bound of the shipped motion
    # scenes (tests/motion/bound_options_test.cc). Sequence and path levels use Ipopt.
    pose: [nlopt/slsqp, ipopt]
    # Every sequence bound and path that Ipopt leaves at a feasible iterate without converging
    # (iteration limit, stall) returns the best such iterate: feasibility is what the search asks.
    # When Ipopt declares a sequence bound locally infeasible, a second attempt with the adaptive
    # barrier and unscaled rows (a sampled direct grasp at the edge of reach needed it: the bound
    # is a relaxation that bfs prunes with, so a false verdict would cut a feasible subtree), and
    # a third that starts in Ipopt's restoration phase (minimizing the violation first): a grasp
    # alone that both ended at 2.9 mm of depth, Infeasible_Problem_Detected, while its 2-action
    # extension was feasible (docs/benchmarks.md, "Path verdicts", seed 37).
    sequence:
      - {solver: ipopt, options: {keep_feasible_iterate: "yes"}}
      - {solver: ipopt, options: {keep_feasible_iterate: "yes", mu_strategy: adaptive, nlp_scaling_method: none}}
      - {solver: ipopt, options: {keep_feasible_iterate: "yes", start_with_resto: "yes"}}
    # Fast path verdicts (docs/benchmarks.md, "Path verdicts"): each attempt stops after 600
    # iterations, or as infeasible once its best constraint violation fell by less than 5 % in
    # 150 iterations, or once a feasible iterate's cost has not fallen by 0.1 % in 50 iterations
    # (that iterate is the plan). Shorter stall windows (50, 100) and lower caps stopped feasible
    # paths in the measurement. The tuned options first, then Ipopt's defaults as the fallback.
    path:
      - solver: ipopt
        max_iterations: 600
        options: &fast_verdicts
          nlp_scaling_method: none
          mu_strategy: adaptive
          recalc_y: "yes"
          acceptable_tol: 1e3
          acceptable_iter: 10
          acceptable_obj_change_tol: 1e-4
          acceptable_constr_viol_tol: 1e-4
          stall_iterations: 150
          stall_reduction: 0.05
          keep_feasible_iterate: "yes"
          feasible_stall_iterations: 50
      - solver: ipopt
        max_iterations: 600
        options: {stall_iterations: 150, stall_reduction: 0.05, keep_feasible_iterate: "yes", feasible_stall_iterations: 50}
