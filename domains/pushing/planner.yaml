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
  # The motion between slices (docs/benchmarks.md, "Collisions between slices"): every interval at
  # 7 points, and the intervals that enter or leave a push's contact at 31, where the blade comes
  # to the face and may sink in no deeper than the touch allows (ContactSpec::penetration).
  # Without these checks the blade went up to 24 mm into the object between slices.
  collision_between_substeps: 8
  collision_contact_substeps: 32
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
  # With --solver ceres/auglag (BoundOptions::use_backend): per-row penalties (each row's penalty
  # grows only while its own violation stalls) and two starts. One scalar penalty let the squared
  # violation settle in points where every row is a little off (the object drifting without force);
  # per-row penalties leave them. The verdicts of these local solves depend on the start: the
  # sequence bound with the objective weighed 1e-6 starts the prism's, the box's shaft and the
  # two-push paths; the one weighed 1e-4 with rows scaled by their gradients starts the pentagon's.
  # So the path is tried from one, then (path_restarts) from the other, each with both settings.
  # With these the two backends agree on every one-push sequence of the shipped scenes
  # (docs/benchmarks.md, "Pushing", "ceres/auglag with per-row penalties and a restart").
  backends:
    ceres/auglag:
      sequence: &ceres_weak_objective
        {solver: ceres/auglag, max_iterations: 20000,
         options: {objective_scale: 1.0e-6, max_inner_iterations: 200, penalty_update: per_row}}
      path:
        - &ceres_scaled_rows
          {solver: ceres/auglag, max_iterations: 20000,
           options: {objective_scale: 1.0e-4, max_inner_iterations: 200, row_scaling: gradient, penalty_update: per_row}}
        - *ceres_weak_objective
      path_restarts:
        - sequence: *ceres_scaled_rows
          path: [*ceres_weak_objective, *ceres_scaled_rows]
