# The pushing planner configuration (`dvr plan` uses it unless --config names another).
search:
  strategy: bfs          # bfs | multibound | guided (with --model) | classifier | cost
  max_length: 4          # grasp, one or two pushes, final
  time_budget: 600       # seconds, wall clock
  max_solutions: 1
  prune: none            # pushing verdicts come from path NLPs only (see below)
datagen:
  exhaustive: true       # dvr datagen: the path NLP of every sequence (72 for a box, 42 for a triangle)
bounds:                  # motion/configs/bounds.yaml is the base; these keys replace its values
  steps_per_phase: 10
  sequence_steps_per_phase: 2   # keys at each phase's middle too: a push's contact start (the path starts from them)
  phase_duration: 1.0
  feasibility_tolerance: 1.0e-3
  # A push needs the path's slices: its key-level bounds (one slice per phase) only start the
  # path; they are not relaxations of it, so an infeasible sequence bound decides nothing.
  solve_infeasible_paths: true
  # Objective scaling (Ipopt's obj_scaling_factor, 1e-4 at both levels): the control costs are
  # about 1e3 at the start while the rows must hold to 1 mm, so unscaled, Ipopt needs multipliers
  # of 1e3-1e6, its Hessian regularisation grows to 1e5-1e9 and its steps become gradient steps.
  # Scaled, the path attempts reach a feasible push in a third of the iterations and find more of
  # them (docs/benchmarks.md, "Pushing", sixth round). The start (sequence level) must be scaled
  # too: scaled path attempts from an unscaled start found a third as many pushes.
  # Path attempts, tried in turn until one is feasible: two short Ipopt runs (monotone barrier
  # from mu_init 0.1, then the adaptive barrier), each stopped after 250 iterations, after 100
  # without a 5 % lower violation, or 25 after its best feasible iterate. The verdicts of these
  # local NLPs depend on such settings, so two short runs find more feasible pushes than one
  # long one.
  levels:
    pose: [ipopt]
    sequence:
      - {solver: ipopt, max_iterations: 300, options: {keep_feasible_iterate: "yes", obj_scaling_factor: 1.0e-4}}
    path:
      - solver: ipopt
        max_iterations: 250
        options: {nlp_scaling_method: none, mu_strategy: monotone, mu_init: 0.1, recalc_y: "yes",
                  stall_iterations: 100, stall_reduction: 0.05, keep_feasible_iterate: "yes",
                  feasible_stall_iterations: 25, obj_scaling_factor: 1.0e-4}
      - solver: ipopt
        max_iterations: 250
        options: {nlp_scaling_method: none, mu_strategy: adaptive, recalc_y: "yes", stall_iterations: 100,
                  stall_reduction: 0.05, keep_feasible_iterate: "yes", feasible_stall_iterations: 25,
                  obj_scaling_factor: 1.0e-4}
  # With --solver ceres/auglag (BoundOptions::use_backend): the objective weighed 1e-5 against the
  # penalties, and at most 200 trust-region steps per outer round so that the multipliers move on.
  # It finds box_one_push's blade push but not yet the others (docs/benchmarks.md, "Pushing",
  # sixth round; 1e-5 since the per-pair collision evaluators, where 1e-6 lost that push).
  backends:
    ceres/auglag:
      sequence: [{solver: ceres/auglag, max_iterations: 20000, options: {objective_scale: 1.0e-5, max_inner_iterations: 200}}]
      path: [{solver: ceres/auglag, max_iterations: 20000, options: {objective_scale: 1.0e-5, max_inner_iterations: 200}}]
