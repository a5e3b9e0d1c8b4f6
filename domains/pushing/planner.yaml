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
  # Path attempts, tried in turn until one is feasible: three short Ipopt runs with different
  # barrier and scaling settings (a portfolio), each stopped after 250 iterations, after 100
  # without a 5 % lower violation, or 25 after its best feasible iterate. The verdicts of
  # these non-converging NLPs depend on such settings, so several short runs find more feasible
  # pushes than two long ones, in less time (docs/benchmarks.md, "Pushing", fifth round).
  levels:
    pose: [ipopt]
    sequence:
      - {solver: ipopt, max_iterations: 300, options: {keep_feasible_iterate: "yes"}}
    path:
      - solver: ipopt
        max_iterations: 250
        options: {nlp_scaling_method: none, mu_strategy: adaptive, recalc_y: "yes", stall_iterations: 100,
                  stall_reduction: 0.05, keep_feasible_iterate: "yes", feasible_stall_iterations: 25}
      - solver: ipopt
        max_iterations: 250
        options: {nlp_scaling_method: none, mu_strategy: monotone, mu_init: 0.1, recalc_y: "yes",
                  stall_iterations: 100, stall_reduction: 0.05, keep_feasible_iterate: "yes",
                  feasible_stall_iterations: 25}
      - solver: ipopt
        max_iterations: 250
        options: {stall_iterations: 100, stall_reduction: 0.05, keep_feasible_iterate: "yes", feasible_stall_iterations: 25}
